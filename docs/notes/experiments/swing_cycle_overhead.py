"""Experiment: wall time of one swing cycle of ``StepStabilizer.compute`` (compiled plan and the Python
around it), for an A/B of two checkouts (docs/notes/stepping.md, round of 2026-12-23).

Scenario B, foothold 0.45 m ahead, 0.7 m/s, minimum swing 0.3 s, no CoP margin (as a checkout
without ``cop_margin`` plans): the controller commits at its first cycle, then the 9 swing cycles
of each of 30 controllers are timed (states from the first plan's controls), 5 runs; run it from
outside the repository so that ``PYTHONPATH`` picks the checkout::

    cd /tmp && PYTHONPATH=/path/to/checkout python /path/to/swing_cycle_overhead.py
"""

from __future__ import annotations

import inspect
import time

import numpy as np

from vhip.analysis.stepping import DT, LIMITS, scenario
from vhip.model.pendulum import integrate_unchecked
from vhip.stepping import StepStabilizer

G = 9.81


def swing_states(stance, target, com):
    """A controller that has just committed to the step, and the next 9 states of its swing."""
    extra = {"cop_margin": 0.0} if "cop_margin" in inspect.signature(StepStabilizer).parameters else {}
    controller = StepStabilizer(stance, [target], min_step_time=0.3, dt=DT, **extra, **LIMITS)
    c, v = com.copy(), np.array([0.7, 0.0, 0.0])
    controls = controller.compute(c, v)
    states = []
    for _ in range(9):
        c, v = integrate_unchecked(c, v, np.asarray(controls.cop), controls.lambda_i, DT, G)
        states.append((c, v))
    return controller, states


def main() -> None:
    stance, target, com = scenario("B", 0.45)
    for controller, states in [swing_states(stance, target, com) for _ in range(3)]:  # warm up
        for c, v in states:
            controller.compute(c, v)
    per_cycle = []
    for _ in range(5):
        runs = [swing_states(stance, target, com) for _ in range(30)]
        start = time.perf_counter()
        for controller, states in runs:
            for c, v in states:
                controller.compute(c, v)
        per_cycle.append((time.perf_counter() - start) / (30 * 9) * 1e6)
    print(
        "per swing cycle [us], 5 runs:", [round(x) for x in per_cycle], "median", round(np.median(per_cycle))
    )


if __name__ == "__main__":
    main()
