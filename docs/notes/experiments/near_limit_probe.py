"""Experiment: where the swing-limit verdicts near the limit spend their time (docs/notes/stepping.md).

Scenario B, d = 0.45, T = 0.3 s, N = 10 (lambda in [0.1 g, 2 g]). Three parts, quoted in the notes
("Second round of 2026-12-18"):

    python docs/notes/experiments/near_limit_probe.py times   # per-state verdict time, compiled loop
    python docs/notes/experiments/near_limit_probe.py grids   # latest step at N = 10 / 20 / 40, bound
    python docs/notes/experiments/near_limit_probe.py order   # scan orders on random capturable cases
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from numba import njit

import vhip
from vhip.analysis.stepping import LIMITS, G, scenario
from vhip.problem.status import Code
from vhip.stepping.bound import interval_bound, rejects
from vhip.stepping.capturable import landing_pairs, setup
from vhip.stepping.core import prepare_rows, state_of
from vhip.stepping.model import MAX_VERTICES, horizontal_vertices
from vhip.stepping.timing import SCAN_POINTS, latest_at_omega, latest_step
from vhip.stepping.verdict import hull_omega_range, one_step_code

STEP_TIME = 0.3


@njit
def _repeat_verdict(com, comd, verts, nv, pairs, limits, grid, step_time, reps):
    rows = np.zeros((4, MAX_VERTICES + 2))
    best = np.empty(grid.shape[1])
    code = 0
    for _ in range(reps):
        code, _ = one_step_code(com, comd, verts, nv, pairs[0], limits[0], grid, step_time, False, rows, best)
    return code


@njit
def _scan(rows, nv, st, limits, grid, w_lo, w_hi):
    """Latest step and the mu = 0 bound at each omega_i of the scan of ``latest_step``."""
    n = grid.shape[1] - 1
    lo, hi, cand = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
    work = np.empty((6, n + 1))
    lo_env, hi_env = np.empty((3, 9)), np.empty((3, 9))
    ts, keys = np.empty(SCAN_POINTS), np.empty(SCAN_POINTS)
    for k in range(SCAN_POINTS):
        w = w_lo + (w_hi - w_lo) * k / (SCAN_POINTS - 1)
        ts[k] = latest_at_omega(w, rows, nv, st, limits, grid, lo, hi, work, cand, math.inf)[0]
        keys[k] = interval_bound(rows, nv, st, limits, w, w, math.inf, 1, lo_env, hi_env)
    return ts, keys


def kernel_inputs(stance, target, com, comd, nb_steps=10):
    """What ``one_step_code`` hands the latest-step search: rows, state, limits, grid, omega_i range."""
    data = setup(0.8, LIMITS["lambda_min"], LIMITS["lambda_max"], STEP_TIME, nb_steps, G)
    pair = landing_pairs(stance, [target])[0]
    verts = horizontal_vertices(stance)
    st = state_of(np.asarray(com, float), np.asarray(comd, float), pair)
    rows = np.zeros((4, MAX_VERTICES + 2))
    cap = math.sqrt(LIMITS["lambda_max"])
    w_lo, w_hi = hull_omega_range(verts, len(verts), st, pair, cap)
    prepare_rows(verts, len(verts), pair, rows)
    w_lo, w_hi = max(w_lo, math.sqrt(LIMITS["lambda_min"])), min(w_hi, cap)
    return rows, len(verts), st, data.limits.record[0], data.limits.grid, w_lo, w_hi


def times() -> None:
    stance, target, com = scenario("B", 0.45)
    data = setup(0.8, LIMITS["lambda_min"], LIMITS["lambda_max"], STEP_TIME, 10, G)
    pairs = landing_pairs(stance, [target])
    verts = horizontal_vertices(stance)
    com = np.asarray(com, float)
    for speed in (0.4, 0.6, 0.85, 0.9, 0.98, 1.1, 1.2, 1.5, 1.8):
        args = (
            com,
            np.array([speed, 0.0, 0.0]),
            verts,
            len(verts),
            pairs,
            data.limits.record,
            data.limits.grid,
        )
        code = _repeat_verdict(*args, STEP_TIME, 1)
        reps = 200 if speed != 0.98 else 5
        samples = []
        for _ in range(5):
            start = time.perf_counter()
            _repeat_verdict(*args, STEP_TIME, reps)
            samples.append((time.perf_counter() - start) / reps * 1e6)
        verdict = "yes" if code == Code.FEASIBLE_VERDICT.value else "no "
        print(f"{speed:.2f} m/s: {verdict} {np.median(samples):8.1f} us")


def grids() -> None:
    stance, target, com = scenario("B", 0.45)
    for speed in (0.96, 0.97, 0.98, 0.99, 1.0):
        found = []
        for nb_steps in (10, 20, 40):
            rows, nv, st, lim, grid, w_lo, w_hi = kernel_inputs(stance, target, com, [speed, 0, 0], nb_steps)
            found.append(
                latest_step(rows, nv, st, lim, grid, w_lo, w_hi, np.empty(nb_steps + 1), math.inf)[0]
            )
        rejected, bound = rejects(rows, nv, st, lim, w_lo, w_hi, STEP_TIME)
        print(
            f"{speed:.2f} m/s: latest N=10 {found[0]:.4f}, N=20 {found[1]:.4f}, N=40 {found[2]:.4f}; "
            f"bound {bound:.4f}{' (proves no)' if rejected else ''}"
        )


def _key_argmax(keys: np.ndarray) -> tuple[int, int]:
    """Discrete ternary search for the largest key: (index, keys evaluated)."""
    lo, hi, seen = 0, len(keys) - 1, set()
    while hi - lo > 2:
        m1, m2 = lo + (hi - lo) // 3, hi - (hi - lo) // 3
        seen.update((m1, m2))
        if keys[m1] < keys[m2]:
            lo = m1 + 1
        else:
            hi = m2 - 1
    seen.update(range(lo, hi + 1))
    return max(range(lo, hi + 1), key=lambda k: keys[k]), len(seen)


def order() -> None:
    foot = lambda x, y=0.0, z=0.0: vhip.Contact([x, y, z], half_sizes=(0.12, 0.06))  # noqa: E731
    stance = foot(0.0)
    targets = [
        foot(0.3),
        foot(0.45, 0.1),
        foot(0.4, -0.15, 0.1),
        foot(0.35, 0, -0.1),
        foot(0.2, 0.25),
        foot(-0.3),
    ]
    rng = np.random.default_rng(3)
    rows_out = []
    for _ in range(400):
        com = [rng.uniform(-0.3, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.7, 0.9)]
        comd = [rng.uniform(-1, 2.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3)]
        for target in targets:
            rows, nv, st, lim, grid, w_lo, w_hi = kernel_inputs(stance, target, com, comd)
            if not w_lo <= w_hi:
                continue
            ts, keys = _scan(rows, nv, st, lim, grid, w_lo, w_hi)
            if not (ts >= STEP_TIME).any():
                continue
            first_hit = int(np.argmax(ts >= STEP_TIME))
            ascending = int(((ts >= 0.0) & (np.arange(SCAN_POINTS) < first_hit)).sum())
            start, evaluated = _key_argmax(keys)
            by_key = sorted(range(SCAN_POINTS), key=lambda k: (abs(k - start), k))
            hit = next(j for j, k in enumerate(by_key) if ts[k] >= STEP_TIME)
            keyed = sum(1 for k in by_key[:hit] if ts[k] >= 0.0)
            rows_out.append((ascending, keyed, evaluated, ts.max()))
    r = np.array(rows_out, float)
    near = r[r[:, 3] < 0.36]
    print(f"{len(r)} capturable cases; keys evaluated per case {r[:, 2].mean():.1f}")
    print(
        f"hit at the first feasible sample: increasing order {(r[:, 0] == 0).mean():.1%}, "
        f"by key {(r[:, 1] == 0).mean():.1%}"
    )
    print(
        f"near T ({len(near)} cases, latest < 0.36 s): feasible samples before a hit, "
        f"increasing {near[:, 0].mean():.1f}, by key {near[:, 1].mean():.1f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("part", choices=["times", "grids", "order"])
    {"times": times, "grids": grids, "order": order}[parser.parse_args().part]()


if __name__ == "__main__":
    main()
