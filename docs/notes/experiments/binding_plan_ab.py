"""plan_step with a binding swing-time limit: median wall time [us] of the public call and the plan's cost.

Seven problems of the notes' scenario B (feet of half-sizes 0.12 x 0.06 m, lambda in [0.1 g, 2 g],
rest 0.8 m above the foothold) where the cost-optimal profile would land before the minimum swing time.
Run it from two checkouts one after the other to compare them (the figures of docs/notes/stepping.md):

    PYTHONPATH=<checkout> python docs/notes/experiments/binding_plan_ab.py
"""

from __future__ import annotations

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


def main() -> None:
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
