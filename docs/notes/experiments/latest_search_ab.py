"""Experiment: the latest-step search on 400 random cases, for an A/B of two checkouts.

100 random states x 4 footholds (flat, lateral, 0.1 m up, 0.1 m down; T = 0.3 s, N = 10, lambda in
[0.1 g, 2 g]): the full search's time per verdict on one thread (median of 3 batches), and three
binding public plans (scenario B, d = 0.45, 0.85 / 0.9 / 0.95 m/s, medians of 5). ``--save FILE``
keeps the codes and latest step times, ``--compare FILE`` compares with them. Run for each checkout,
side by side on the same machine (quoted in docs/notes/stepping.md, "Timings"):

    PYTHONPATH=/path/to/old python docs/notes/experiments/latest_search_ab.py --save /tmp/old.npz
    PYTHONPATH=/path/to/new python docs/notes/experiments/latest_search_ab.py --compare /tmp/old.npz
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

import vhip
from vhip.analysis.stepping import LIMITS, scenario
from vhip.stepping import one_step_codes, plan_step

STEP_TIME = 0.3


def foot(x: float, y: float = 0.0, z: float = 0.0) -> vhip.Contact:
    return vhip.Contact([x, y, z], half_sizes=(0.12, 0.06))


def cases() -> tuple[vhip.Contact, list[vhip.Contact], np.ndarray, np.ndarray]:
    rng = np.random.default_rng(11)
    m = 100
    coms = np.column_stack([rng.uniform(-0.3, 0.1, m), rng.uniform(-0.1, 0.1, m), rng.uniform(0.7, 0.9, m)])
    comds = np.column_stack([rng.uniform(0.2, 2.0, m), rng.uniform(-0.3, 0.3, m), rng.uniform(-0.3, 0.3, m)])
    return foot(0.0), [foot(0.3), foot(0.45, 0.1), foot(0.4, -0.15, 0.1), foot(0.35, 0.0, -0.1)], coms, comds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--save", metavar="FILE.npz")
    parser.add_argument("--compare", metavar="FILE.npz")
    args = parser.parse_args()
    stance, targets, coms, comds = cases()
    numba.set_num_threads(1)
    one_step_codes(stance, targets, coms[:2], comds[:2], min_step_time=STEP_TIME, **LIMITS)  # compile
    times = []
    for _ in range(3):
        start = time.perf_counter()
        codes, latest = one_step_codes(stance, targets, coms, comds, min_step_time=STEP_TIME, **LIMITS)
        times.append(time.perf_counter() - start)
    per_verdict = np.median(times) / codes.size * 1e6
    b_stance, b_target, com = scenario("B", 0.45)
    plans = []
    for speed in (0.85, 0.9, 0.95):
        plan_step(b_stance, [b_target], com, [speed, 0, 0], min_step_time=STEP_TIME, **LIMITS)
        runs = []
        for _ in range(5):
            start = time.perf_counter()
            plan_step(b_stance, [b_target], com, [speed, 0, 0], min_step_time=STEP_TIME, **LIMITS)
            runs.append(time.perf_counter() - start)
        plans.append(np.median(runs) * 1e6)
    print(
        f"{vhip.__file__}: full search {per_verdict:.0f} us per verdict (one thread); binding plan_step "
        "0.85 / 0.9 / 0.95 m/s: " + " / ".join(f"{t:.0f}" for t in plans) + " us"
    )
    if args.save:
        np.savez(args.save, codes=codes, latest=latest)
    if args.compare:
        ref = np.load(args.compare)
        both = np.isfinite(latest) & np.isfinite(ref["latest"]) & (ref["latest"] > 0.0)
        rel = (latest[both] - ref["latest"][both]) / ref["latest"][both]
        changed = int((codes != ref["codes"]).sum())
        print(f"codes: {changed} of {codes.size} differ; latest step ({both.sum()} finite, positive):")
        print(
            f"  relative change median {np.median(rel):.1e}, lowest {rel.min():.2e}, highest {rel.max():.2e}"
        )


if __name__ == "__main__":
    main()
