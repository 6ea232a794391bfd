"""Experiment: latest-step search times on flat ground, up and down a step, for an A/B of two checkouts.

Scenario B (CoM 0.8 m above the stance foot), T = 0.3 s, N = 10: the foothold 0.45 m ahead on flat
ground, and 0.3 m ahead 0.15 m down or up, at forward speeds around each limit. For each state, the
compiled ``latest_step`` stopping at T (what a verdict runs once the bound has not decided) and the
full search (what a binding plan runs), each repeated 20 times in a compiled loop, median of 5.
Run it for each checkout, side by side (quoted in docs/notes/stepping.md, "Third round"):

    PYTHONPATH=/path/to/old/checkout python docs/notes/experiments/stairs_latest_ab.py
    PYTHONPATH=/path/to/new/checkout python docs/notes/experiments/stairs_latest_ab.py
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

import vhip
from vhip.stepping.timing import latest_step

sys.path.insert(0, str(Path(vhip.__file__).resolve().parents[1] / "docs" / "notes" / "experiments"))
from near_limit_probe import kernel_inputs  # the checkout's own copy

STEP_TIME = 0.3
CASES = (
    [("flat, d = 0.45", 0.45, 0.0, v) for v in (0.85, 0.9, 0.95, 0.97, 0.98)]
    + [("down 0.15, d = 0.30", 0.30, -0.15, v) for v in (0.5, 0.6, 0.65, 0.7, 0.71, 0.72, 0.75)]
    + [("up 0.15, d = 0.30", 0.30, 0.15, v) for v in (0.6, 0.7, 0.72, 0.73)]
)


@njit
def _repeat(rows, nv, st, lim, grid, w_lo, w_hi, stop_at, reps):
    best = np.empty(grid.shape[1])
    t = 0.0
    for _ in range(reps):
        t = latest_step(rows, nv, st, lim, grid, w_lo, w_hi, best, stop_at)[0]
    return t


def main() -> None:
    print(vhip.__file__)
    for label, distance, rise, speed in CASES:
        stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
        target = vhip.Contact([distance, 0.0, rise], half_sizes=(0.12, 0.06))
        args = kernel_inputs(stance, target, [0.0, 0.0, 0.8], [speed, 0.0, 0.0])
        cells = []
        for stop_at, name in ((STEP_TIME, "stop at T"), (math.inf, "full")):
            t = _repeat(*args, stop_at, 1)
            samples = []
            for _ in range(5):
                start = time.perf_counter()
                _repeat(*args, stop_at, 20)
                samples.append((time.perf_counter() - start) / 20 * 1e6)
            cells.append(f"{name}: t = {t:.5f} s, {np.median(samples):8.1f} us")
        print(f"{label}, {speed:.2f} m/s | " + " | ".join(cells), flush=True)


if __name__ == "__main__":
    main()
