"""Experiment: the stepping controller's time per control cycle where the finer swing grid acts.

Closed loops of ``vhip.analysis.stepping`` (dt = 0.03 s) at and below the first-cycle limits of the
cells where the swing replans switch to the grid of 2N; for each run, whether it came to rest, the
grids its swing used, and the median and largest wall time of ``StepStabilizer.compute`` over its
first 12 cycles. Quoted in docs/notes/stepping.md ("Why the closed loop fell short"):

    python docs/notes/experiments/swing_cycle_times.py            # the default swing_refinements
    python docs/notes/experiments/swing_cycle_times.py --none     # no finer grid
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from vhip.analysis.stepping import DT, LIMITS, came_to_rest, scenario
from vhip.simulation.simulate import simulate
from vhip.stepping import StepStabilizer

RUNS = (
    ("B", 0.60, 0.2, 1.42),
    ("B", 0.60, 0.2, 1.44),
    ("B", 0.60, 0.2, 1.46),
    ("A", 0.45, 0.4, 2.18),
    ("A", 0.45, 0.4, 2.20),
    ("A", 0.45, 0.4, 2.21),
    ("B", 0.45, 0.3, 0.90),
    ("B", 0.45, 0.3, 0.96),
)


class TimedStepStabilizer(StepStabilizer):
    """A StepStabilizer that records the wall time of each cycle and the grid of its swing plans."""

    def reset(self) -> None:
        super().reset()
        self.cycle_times: list[float] = []
        self.grids: set[int] = set()

    def compute(self, com, comd):
        start = time.perf_counter()
        try:
            return super().compute(com, comd)
        finally:
            self.cycle_times.append(time.perf_counter() - start)
            self.grids.add(self.swing_nb_steps)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--none", action="store_true", help="swing_refinements=() (no finer grid)")
    args = parser.parse_args()
    refinements = () if args.none else None
    first = True
    for name, distance, step_time, speed in RUNS:
        stance, target, com = scenario(name, distance)
        controller = TimedStepStabilizer(
            stance, [target], min_step_time=step_time, dt=DT, swing_refinements=refinements, **LIMITS
        )
        result = simulate(controller, com, [speed, 0, 0], dt=DT, duration=6.0, stop_at_rest=True)
        times = np.array(controller.cycle_times[:12]) * 1e6
        if first:  # the first cycle of the process loads the kernels
            times, first = times[1:], False
        print(
            f"{name} d={distance} T={step_time} v={speed}: rest={came_to_rest(result)} "
            f"grids={sorted(controller.grids)} cycle median/max {np.median(times):.0f}/{times.max():.0f} us"
        )


if __name__ == "__main__":
    main()
