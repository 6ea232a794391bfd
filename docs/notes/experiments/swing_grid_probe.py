"""Experiment: why the stepping controller fell short of the first-cycle limit (docs/notes/stepping.md).

From the first state of a scenario of ``vhip.analysis.stepping``, one control cycle (dt = 0.03 s) is
held with every constant control of a grid (stiffnesses x CoPs along the sole), and the latest step
time of the state it leaves is searched on the grid of N = 10; then, for the controller's own first
control, on grids of N = 10, 20 and 40. Quoted in the notes ("Why the closed loop fell short"):

    python docs/notes/experiments/swing_grid_probe.py B 0.60 0.2 1.44
    python docs/notes/experiments/swing_grid_probe.py A 0.45 0.4 2.20
"""

from __future__ import annotations

import argparse

import numpy as np

from vhip.analysis.stepping import DT, LIMITS, G, scenario
from vhip.model.pendulum import integrate_unchecked
from vhip.stepping import StepStabilizer, one_step_codes


def latest(stance, target, com, comd, min_step_time: float, nb_steps: int) -> float:
    """Latest step time [s] of a state (full search)."""
    _, t = one_step_codes(
        stance, [target], com[None], comd[None], min_step_time=min_step_time, nb_steps=nb_steps, **LIMITS
    )
    return float(t[0, 0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", choices=["A", "B"])
    parser.add_argument("distance", type=float, help="foothold ahead of the stance foot [m]")
    parser.add_argument("step_time", type=float, help="minimum swing time T [s]")
    parser.add_argument("speed", type=float, help="initial forward speed [m/s]")
    parser.add_argument("--stiffnesses", type=int, default=41)
    parser.add_argument("--cops", type=int, default=25)
    args = parser.parse_args()
    stance, target, com = scenario(args.scenario, args.distance)
    comd = np.array([args.speed, 0.0, 0.0])
    left = args.step_time - DT
    controller = StepStabilizer(
        stance, [target], min_step_time=args.step_time, dt=DT, swing_refinements=(), **LIMITS
    )
    controls = controller.compute(com, comd)
    print(
        f"first plan: step at {controller.last_plan.step_time:.4f} s, lambda_i {controls.lambda_i:.3f} s^-2"
    )
    best = (-np.inf, 0.0, 0.0)
    toe_heel = stance.world_vertices[:, 0]
    for lam in np.linspace(LIMITS["lambda_min"], LIMITS["lambda_max"], args.stiffnesses):
        for x in np.linspace(toe_heel.min(), toe_heel.max(), args.cops):
            c1, v1 = integrate_unchecked(com, comd, np.array([x, 0.0, 0.0]), lam, DT, G)
            t = latest(stance, target, c1, v1, left, 10)
            if t > best[0]:
                best = (t, lam, x)
    print(
        f"best constant control over the first cycle: latest step {best[0]:.5f} s at N = 10 "
        f"(lambda {best[1]:.3f} s^-2, CoP x {best[2]:.3f} m); {left:.3f} s are left"
    )
    c1, v1 = integrate_unchecked(com, comd, np.asarray(controls.cop), controls.lambda_i, DT, G)
    for n in (10, 20, 40):
        t0 = latest(stance, target, com, comd, args.step_time, n)
        t1 = latest(stance, target, c1, v1, left, n)
        print(f"N = {n:2d}: latest step {t0:.4f} s from the first state, {t1:.4f} s one cycle later")


if __name__ == "__main__":
    main()
