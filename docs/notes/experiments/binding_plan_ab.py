"""plan_step with a binding swing-time limit: median wall time [us] of the public call and the plan's cost.

Seven problems of the notes' scenario B (feet of half-sizes 0.12 x 0.06 m, lambda in [0.1 g, 2 g],
rest 0.8 m above the foothold) where the cost-optimal profile would land before the minimum swing time.
Run it from two checkouts one after the other to compare them (the figures of docs/notes/stepping.md):

    PYTHONPATH=<checkout> python docs/notes/experiments/binding_plan_ab.py

With ``--random OUT.json``, 60 random binding problems that have a plan instead (footholds 0.3-0.6 m
ahead, +-0.15 m aside, CoM within 5 cm of the stance point and 0.75-0.85 m high, 0.5-1.6 m/s forward,
+-0.2 m/s aside and vertical, T = 0.2 or 0.3 s; seed 0): the median, 90th percentile and largest
time, the costs saved to OUT.json; ``--compare A.json B.json`` gives the cost ratios B / A.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from vhip.model.contact import Contact
from vhip.stepping import plan_step

G = 9.81
KW = {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G}


def foot(x: float, y: float = 0.0) -> Contact:
    return Contact([x, y, 0.0], half_sizes=(0.12, 0.06))


CASES = [
    *((f"B d=0.45, {v} m/s, T=0.3", foot(0.45), [v, 0.0, 0.0], 0.3) for v in (0.85, 0.9, 0.95)),
    *((f"B d=0.30, {v} m/s, T=0.2", foot(0.30), [v, 0.0, 0.0], 0.2) for v in (0.75, 0.8)),
    ("B d=0.60, 1.4 m/s, T=0.2", foot(0.60), [1.4, 0.0, 0.0], 0.2),
    ("diagonal (0.40, 0.15), 0.8 m/s, T=0.3", foot(0.40, 0.15), [0.8, 0.2, 0.0], 0.3),
]


def random_cases(count: int = 60, seed: int = 0) -> list:
    """Binding problems with a plan: every switch of the cost-optimal profile steps before T."""
    rng = np.random.default_rng(seed)
    stance = foot(0.0)
    cases = []
    while len(cases) < count:
        target = foot(rng.uniform(0.3, 0.6), rng.uniform(-0.15, 0.15))
        com = [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.75, 0.85)]
        comd = [rng.uniform(0.5, 1.6), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)]
        step_time = float(rng.choice([0.2, 0.3]))
        free = plan_step(stance, [target], com, comd, **KW)
        if free.found and free.step_time_range[1] < step_time:  # even its latest switch is too early
            if plan_step(stance, [target], com, comd, min_step_time=step_time, **KW).found:
                cases.append((target, com, comd, step_time))
    return cases


def run_random(out: str) -> None:
    stance = foot(0.0)
    cases = random_cases()
    for target, com, comd, step_time in cases:  # compile and warm up
        plan_step(stance, [target], com, comd, min_step_time=step_time, **KW)
    times, costs = [], []
    for target, com, comd, step_time in cases:
        runs = []
        for _ in range(7):
            start = time.perf_counter()
            plan = plan_step(stance, [target], com, comd, min_step_time=step_time, **KW)
            runs.append(time.perf_counter() - start)
        times.append(np.median(runs))
        costs.append(plan.cost if plan.found else None)
    times = 1e6 * np.array(times)
    found = sum(c is not None for c in costs)
    print(f"{len(cases)} problems, {found} plans: time median {np.median(times):.0f} us, "
          f"p90 {np.percentile(times, 90):.0f} us, max {times.max():.0f} us")  # fmt: skip
    with open(out, "w") as f:
        json.dump({"costs": costs, "times_us": times.tolist()}, f)


def compare(a: str, b: str) -> None:
    with open(a) as f:
        ca = json.load(f)["costs"]
    with open(b) as f:
        cb = json.load(f)["costs"]
    ratios = np.array([y / x for x, y in zip(ca, cb, strict=True) if x is not None and y is not None])
    lower, higher = np.sum(ratios < 1 - 1e-6), np.sum(ratios > 1 + 1e-6)
    print(f"{len(ratios)} pairs: cost ratio median {np.median(ratios):.4f}, min {ratios.min():.4f}, "
          f"max {ratios.max():.4f}; lower in {lower}, higher in {higher} (by more than 1e-6)")  # fmt: skip


def main() -> None:
    if len(sys.argv) > 2 and sys.argv[1] == "--random":
        return run_random(sys.argv[2])
    if len(sys.argv) > 3 and sys.argv[1] == "--compare":
        return compare(sys.argv[2], sys.argv[3])
    stance, com = foot(0.0), [0.0, 0.0, 0.8]
    for _, target, comd, step_time in CASES:  # compile and warm up
        plan_step(stance, [target], com, comd, min_step_time=step_time, **KW)
    print("| problem | time [us] | cost [s^-4] | step time [s] |")
    print("| --- | --- | --- | --- |")
    for label, target, comd, step_time in CASES:
        times = []
        for _ in range(21):
            start = time.perf_counter()
            plan = plan_step(stance, [target], com, comd, min_step_time=step_time, **KW)
            times.append(time.perf_counter() - start)
        print(f"| {label} | {1e6 * np.median(times):.0f} | {plan.cost:.2f} | {plan.step_time:.4f} |")


if __name__ == "__main__":
    main()
