"""StepStabilizer's binding_profile in closed loop: "latest" (default) against "cheapest".

For the notes' cells with a swing-time limit (scenario B, feet 0.12 x 0.06 m, lambda in
[0.1 g, 2 g], no CoP margin, dt = 0.03 s), the largest speed on the 0.01 m/s grid brought to rest
with each profile (searched down from the first-cycle verdict's limit + 0.02), and the plan time per
cycle (median and largest over the runs at 0.1, 0.05 and 0.01 m/s below that limit). Run it from a
checkout (about a minute):

    PYTHONPATH=. python docs/notes/experiments/binding_profile_probe.py
"""

from __future__ import annotations

import numpy as np

from vhip.analysis.stepping import DT, LIMITS, NOTES_COP_MARGIN, came_to_rest, scenario, verdict_range
from vhip.simulation.simulate import simulate
from vhip.stepping.controller import StepStabilizer

CELLS = [("B", 0.30, 0.2), ("B", 0.30, 0.3), ("B", 0.45, 0.2), ("B", 0.45, 0.3), ("B", 0.45, 0.4),
         ("B", 0.60, 0.2), ("B", 0.60, 0.3)]  # fmt: skip


def run(name, distance, step_time, speed, profile):
    stance, target, com = scenario(name, distance)
    controller = StepStabilizer(stance, [target], min_step_time=step_time, dt=DT, cop_margin=NOTES_COP_MARGIN,
                                binding_profile=profile, **LIMITS)  # fmt: skip
    result = simulate(controller, com, [speed, 0.0, 0.0], dt=DT, duration=6.0, stop_at_rest=True)
    return came_to_rest(result), controller.plan_times


def main() -> None:
    print("| cell | verdict limit | latest: limit, plan median / max [us] "
          "| cheapest: limit, plan median / max [us] |")  # fmt: skip
    print("| --- | --- | --- | --- |")
    for name, distance, step_time in CELLS:
        grid = np.round(np.arange(0.01, 3.0, 0.01), 2)
        limit = verdict_range(name, distance, step_time, grid)[1]
        row = [f"{name} d={distance} T={step_time}", f"{limit:.2f}"]
        for profile in ("latest", "cheapest"):
            v = round(limit + 0.02, 2)
            while v > 0.0 and not run(name, distance, step_time, v, profile)[0]:
                v = round(v - 0.01, 2)
            times = []
            for dv in (0.1, 0.05, 0.01):
                times += run(name, distance, step_time, round(limit - dv, 2), profile)[1]
            times = 1e6 * np.array(times)
            row.append(f"{v:.2f}, {np.median(times):.0f} / {times.max():.0f}")
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
