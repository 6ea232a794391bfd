"""Experiment: the latest-step search against a strict multi-start IPOPT on random steps (stepping notes).

Random states and footholds: flat ground, up and down a step of up to 0.25 m (foothold 0.25-0.5 m
ahead, up to 0.1 m aside; CoM 0.7-0.95 m high, 0.3-1.1 m/s forward, +-0.3 m/s vertical; lambda in
[0.1 g, 2 g], N = 10). For each state with a finite latest step, the search's value
(``one_step_codes``, full search) and the best of :func:`vhip.stepping.reference.solve_reference`
(``starts`` per switch segment, tolerances 1e-12). Quoted in docs/notes/stepping.md ("Third round"):

    python docs/notes/experiments/latest_step_vs_ipopt.py --cases 40 --seed 5

About 1 s per case (IPOPT); needs the ``ipopt`` extra.
"""

from __future__ import annotations

import argparse

import numpy as np

import vhip
from vhip.stepping.capturable import one_step_codes
from vhip.stepping.reference import solve_reference

G = 9.81
LIMITS = {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G}


def foot(x: float, y: float = 0.0, z: float = 0.0) -> vhip.Contact:
    return vhip.Contact([x, y, z], half_sizes=(0.12, 0.06))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=40)
    parser.add_argument("--seed", type=int, default=5)
    parser.add_argument("--starts", type=int, default=4, help="IPOPT starts per switch segment")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    ratios = []
    while len(ratios) < args.cases:
        d, dz, y = rng.uniform(0.25, 0.5), rng.uniform(-0.25, 0.25), rng.uniform(-0.1, 0.1)
        v, vz, z = rng.uniform(0.3, 1.1), rng.uniform(-0.3, 0.3), rng.uniform(0.7, 0.95)
        stance, target, com, comd = foot(0.0), foot(d, y, dz), [0.0, 0.0, z], [v, 0.0, vz]
        _, latest = one_step_codes(stance, [target], com, comd, min_step_time=1e-3, **LIMITS)
        t = float(latest[0, 0])
        if not 0.0 < t < 1.5:  # no plan, or no step needed (inf): nothing to compare
            continue
        ref = solve_reference(stance, target, com, comd, objective="latest", starts=args.starts, **LIMITS)
        if not ref.found:
            continue
        ratios.append(t / ref.step_time)
        print(
            f"d {d:.3f} rise {dz:+.3f} aside {y:+.3f} v {v:.3f} vz {vz:+.3f} z {z:.3f}: "
            f"search {t:.5f} s, IPOPT {ref.step_time:.5f} s, ratio {ratios[-1]:.6f}",
            flush=True,
        )
    r = np.array(ratios)
    print(
        f"{len(r)} cases: {np.sum(np.abs(r - 1) <= 1e-6)} equal within 1e-6 relative, "
        f"{np.sum(r < 1 - 1e-6)} below (lowest ratio {r.min():.4f}), {np.sum(r > 1 + 1e-6)} above"
    )


if __name__ == "__main__":
    main()
