"""Experiment: ankle torques checked exactly along each plan instead of a fixed CoP region.

Pendulum only (no MuJoCo run), JVRC-1's one-foot limits from ``vhip.humanoid.physics``: each
10 ms cycle takes the largest CoP gain of the adaptive grid whose plan keeps the ankle moments
``(r(t) - a) x m lambda(t) (c(t) - r(t))`` within 100 N m about both ankle axes, on the whole
sole with the 5 mm margin; then bisects the largest push per direction. ``region`` mode uses the
library's fixed actuation region instead. Quoted in docs/notes/humanoid.md (latest round).

    python docs/notes/experiments/ankle_torque_plan.py 0.83 ankle      # or: 0.86 ankle, 0.83 region
    python docs/notes/experiments/ankle_torque_plan.py 0.83 ankle lateral,forward
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np
import pinocchio as pin

from vhip.control import Stabilizer3D
from vhip.control.plan import plan_trajectory
from vhip.exceptions import NoSolutionFound
from vhip.humanoid.physics.balance import PLAN_FRICTION, joint_world_axis
from vhip.humanoid.physics.simulate import RunOptions, setup
from vhip.model import integrate

G = 9.81
TAU = 100.0  # ankle torque limit [N m]
GAINS = [2.0] + [1.0 + 0.7**i for i in range(1, 24)]  # the adaptive CoP gain grid
DIRECTIONS = {
    "forward": (1.0, 0.0),
    "backward": (-1.0, 0.0),
    "lateral": (0.0, -1.0),
    "45 deg": (math.sqrt(0.5), -math.sqrt(0.5)),
}
TIMES = np.concatenate([np.linspace(0.0, 0.3, 31), np.linspace(0.32, 2.5, 40)])


def main(height: float, mode: str, names: list[str]) -> None:
    ready = setup(RunOptions(support="one", target_height=height))
    robot, planning = ready.physics.robot, ready.limits
    limits, mass = planning.limits, robot.mass
    pin.forwardKinematics(robot.model, robot.data, ready.q0)
    pin.computeJointJacobians(robot.model, robot.data, ready.q0)
    pin.updateFramePlacements(robot.model, robot.data)
    ankle, pitch_axis = joint_world_axis(robot, "R_ANKLE_P")
    _, roll_axis = joint_world_axis(robot, "R_ANKLE_R")
    print(
        f"H={height} l [{limits.lambda_min:.2f}, {limits.lambda_max:.2f}], reach {planning.max_height:.3f} m"
    )
    common = dict(
        cop_margin=planning.cop_margin, friction=PLAN_FRICTION, mass=mass, max_height=planning.max_height
    )
    if mode == "ankle":
        region = planning.point_mass_region
        stabs = [
            Stabilizer3D(region, height, limits.lambda_min, limits.lambda_max, cop_gain=k, **common)
            for k in GAINS
        ]
    else:
        stabs = [Stabilizer3D(limits.cop_region, height, limits.lambda_min, limits.lambda_max, **common)]

    def torques_ok(plan) -> bool:
        force = mass * plan.lambda_[:, None] * (plan.com - plan.cop)
        moment = np.cross(plan.cop - ankle, force)
        return bool(np.all(np.abs(moment @ pitch_axis) <= TAU) and np.all(np.abs(moment @ roll_axis) <= TAU))

    def controls_for(c, v):
        for stab in stabs:
            try:
                u = stab.compute(c, v)
            except NoSolutionFound:
                continue
            if u.fallback is not None:
                continue
            if u.at_rest or mode != "ankle" or torques_ok(plan_trajectory(u, c, v, TIMES, gravity=G)):
                return u
        return None

    rest = limits.cop_region.position + np.array([0.0, 0.0, height])

    def recovers(vx: float, vy: float) -> bool:
        c, v = rest.copy(), np.array([vx, vy, 0.0])
        for _ in range(300):
            u = controls_for(c, v)
            if u is None:
                return False
            c, v = integrate(c, v, u.cop, u.lambda_i, 0.01, G)
        return bool(np.linalg.norm(c - rest) < 0.01 and np.linalg.norm(v) < 0.02)

    for name in names:
        unit = DIRECTIONS[name]
        start, lo, hi = time.time(), 0.0, 0.6
        for _ in range(7):
            mid = 0.5 * (lo + hi)
            if recovers(mid * unit[0], mid * unit[1]):
                lo = mid
            else:
                hi = mid
        print(f"H={height} {mode} {name}: {lo:.3f} m/s ({time.time() - start:.0f} s)", flush=True)


if __name__ == "__main__":
    main(float(sys.argv[1]), sys.argv[2], sys.argv[3].split(",") if len(sys.argv) > 3 else list(DIRECTIONS))
