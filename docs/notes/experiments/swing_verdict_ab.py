"""Experiment: swing-limit verdict times per state and the T = 0.3 s map rate, for an A/B of two checkouts.

The 100 states of ``python -m vhip.analysis.stepping --bench`` (scenario B, d = 0.45, forward speeds
0.3-1.9 m/s, T = 0.3 s, ``full_search=False``), each timed 5 times inside one compiled batch (median
of 3), and the 41 x 31 foothold map at 0.8 m/s (median of 3). Run it for each checkout, side by side
on the same machine (quoted in docs/notes/stepping.md, "Timings"):

    PYTHONPATH=/path/to/old/checkout python docs/notes/experiments/swing_verdict_ab.py
    PYTHONPATH=/path/to/new/checkout python docs/notes/experiments/swing_verdict_ab.py

``--closed-loop`` instead times the stepping controller's plans per cycle (``StepStabilizer.plan_times``,
B, d = 0.45, T = 0.3 s, at 0.8, 0.9 and 0.95 m/s; median and largest per run, medians of 3 runs).
"""

from __future__ import annotations

import sys
import time

import numpy as np

import vhip
from vhip._jit import ensure_compiled
from vhip.analysis.stepping import DT, LIMITS, G, scenario
from vhip.simulation.simulate import simulate
from vhip.stepping.capturable import landing_pairs, setup
from vhip.stepping.controller import StepStabilizer
from vhip.stepping.maps import FootholdGrid, foothold_map
from vhip.stepping.model import horizontal_vertices
from vhip.stepping.verdict import batch_codes


def per_state_times(copies: int = 5) -> np.ndarray:
    """Time [us] of each state's verdict (the batch repeats the state ``copies`` times)."""
    ensure_compiled("stepping")  # the kernel is called directly: purge a cache of other sources first
    stance, target, com = scenario("B", 0.45)
    verts = horizontal_vertices(stance)
    data = setup(0.8, LIMITS["lambda_min"], LIMITS["lambda_max"], 0.3, 10, G)
    pairs = landing_pairs(stance, [target])
    speeds = np.random.default_rng(0).uniform(0.3, 1.9, 1000)[:100]  # as the bench draws them
    codes = np.empty((copies, 1), np.int64)
    latest = np.empty((copies, 1))
    coms = np.tile(com, (copies, 1))
    times = []
    for speed in speeds:
        comds = np.tile([speed, 0.0, 0.0], (copies, 1))
        args = (coms, comds, verts, len(verts), pairs, data.limits.record, data.limits.grid, 0.3, False)
        batch_codes(*args, codes, latest)
        samples = []
        for _ in range(3):
            start = time.perf_counter()
            batch_codes(*args, codes, latest)
            samples.append(time.perf_counter() - start)
        times.append(np.median(samples) / copies * 1e6)
    return np.array(times)


def closed_loop_times() -> None:
    """Plan time per cycle of the stepping controller, median and largest of a run (medians of 3 runs)."""
    for speed in (0.8, 0.9, 0.95):
        medians, largest = [], []
        for _ in range(3):
            stance, target, com = scenario("B", 0.45)
            controller = StepStabilizer(stance, [target], min_step_time=0.3, dt=DT, **LIMITS)
            simulate(controller, com, [speed, 0.0, 0.0], dt=DT, duration=6.0, stop_at_rest=True)
            # per cycle (older checkouts: per plan, the same here but for cycles on a finer swing grid)
            times = np.array(getattr(controller, "cycle_plan_times", controller.plan_times)) * 1e6
            medians.append(np.median(times))
            largest.append(times.max())
        median, most = np.median(medians), np.median(largest)
        print(f"{speed} m/s: {len(times)} cycles, median {median:.0f} us, max {most:.0f} us")


def main() -> None:
    print(vhip.__file__)
    if "--closed-loop" in sys.argv[1:]:
        closed_loop_times()
        return
    t = per_state_times()
    print(
        f"stop at T: median {np.median(t):.1f} us, p90 {np.percentile(t, 90):.1f} us, "
        f"max {t.max():.0f} us, mean {t.mean():.0f} us"
    )
    stance, _, com = scenario("B", 0.45)
    grid = FootholdGrid(x=np.linspace(-0.8, 0.8, 41), y=np.linspace(-0.6, 0.6, 31))
    rates = [
        foothold_map(stance, grid, com, [0.8, 0, 0], min_step_time=0.3, full_search=False, **LIMITS).rate
        for _ in range(3)
    ]
    print(f"map T = 0.3 s, stop at T: median {np.median(rates):.0f} footholds/s")


if __name__ == "__main__":
    main()
