r"""The paper's push-recovery scenario adapted to JVRC-1, with its initial whole-body pose.

:func:`vhip.scenarios.push_recovery` (tilted foothold, initial CoM speed about
1.4 m/s) with the JVRC sole polygon and the paper's target height
:data:`TARGET_HEIGHT` of 0.8 m above the contact point. The kinematic demo
bounds the plan's CoM height by JVRC-1's reach (``Stabilizer3D(max_height=...)``,
:func:`vhip.humanoid.physics.stance.one_foot_reach`: 0.884 m, the CoM height
above the sole with the stance knee bent 0.25 rad, minus 1 cm). The
pendulum's initial CoM is the robot's CoM in its initial pose, solved by IK so
that the stance sole lies on the contact and the CoM is at the scenario's
start point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .. import scenarios
from .._optional import require
from ..model import Contact
from .errors import IKError
from .ik import STANCE_SOLE, IKTasks, rotz
from .robot import SOLE_HALF_SIZES, Robot

#: Stationary CoM height above the contact point [m] (see the module docstring).
TARGET_HEIGHT = 0.8
#: Height of the free sole above the contact point [m].
FREE_FOOT_HEIGHT = 0.08
#: Free sole offset from the CoM in the heading frame [m]: under the left hip.
FREE_FOOT_OFFSET = (0.0, 0.18)


@dataclass
class HumanoidScenario:
    """Push-recovery scenario adapted to JVRC-1.

    Attributes:
        contact: Stance foothold (tilted), polygon = JVRC sole [m].
        com: Initial CoM, the robot's CoM in its initial pose [m].
        comd: Initial CoM velocity [m/s].
        target_height: Stationary CoM height above the contact point [m].
        lambda_bounds: Stiffness bounds [s^-2].
        gravity: Gravity [m s^-2].
        heading: Yaw of the pelvis and of the free foot [rad].
        q0: Initial configuration (Pinocchio convention, free-flyer first).
    """

    contact: Contact
    com: NDArray[np.float64]
    comd: NDArray[np.float64]
    target_height: float
    lambda_bounds: tuple[float, float]
    gravity: float
    heading: float
    q0: NDArray[np.float64] = field(repr=False)


def free_sole_target(com: NDArray, heading: float, offset: NDArray, height: float) -> tuple[NDArray, NDArray]:
    """Free sole pose: hovering at ``height`` [m], at a fixed horizontal offset [m] from the CoM."""
    R = rotz(heading)
    p = np.array([com[0], com[1], height]) + R @ np.array([offset[0], offset[1], 0.0])
    return p, R


def seed_configuration(robot: Robot, com: NDArray, heading: float) -> NDArray:
    """Rough initial guess: pelvis below the CoM, facing ``heading``, knees bent."""
    pin = require("pinocchio")
    q = pin.neutral(robot.model)
    q[:3] = [com[0], com[1], com[2] - 0.05]
    quat = pin.Quaternion(rotz(heading))
    q[3:7] = [quat.x, quat.y, quat.z, quat.w]
    bends = {"HIP_P": -0.3, "KNEE": 0.6, "ANKLE_P": -0.3}
    for side in ("R_", "L_"):
        for joint, angle in bends.items():
            q[robot.joint_index(side + joint)[0]] = angle
    for side, sign in (("R_", -1.0), ("L_", 1.0)):
        q[robot.joint_index(side + "SHOULDER_R")[0]] = sign * 0.2
        q[robot.joint_index(side + "ELBOW_P")[0]] = -0.6
    return q


def solve_pose(
    robot: Robot,
    contact: Contact,
    com: NDArray,
    heading: float,
    free_pose: tuple[NDArray, NDArray],
    tolerance: float = 1e-6,
    max_iterations: int = 400,
) -> IKTasks:
    """Whole-body pose with the stance sole on ``contact`` and the CoM at ``com`` [m], by IK.

    Starts from :func:`seed_configuration` and iterates the IK (position limits only) until the
    CoM and the stance sole are within ``tolerance`` [m] of their targets; the free sole aims at
    ``free_pose`` (position [m], rotation). The posture task then targets the solved pose.

    Returns:
        The IK tasks, their configuration at the solved pose.

    Raises:
        IKError: The pose did not converge (within 1e-4 m).
    """
    q = seed_configuration(robot, com, heading)
    tasks = IKTasks(robot, q, heading)
    tasks.set_targets(com, contact, free_pose)
    tasks.posture.set_target(q)
    posture_cost = tasks.posture.cost
    tasks.posture.cost = 1e-2 * posture_cost  # the seed is only a rough guess
    err = math.inf
    for _ in range(max_iterations):
        tasks.step(0.1, velocity_limits=False)
        p, R = robot.frame_pose(tasks.q, STANCE_SOLE)
        err = max(
            float(np.linalg.norm(robot.com(tasks.q) - com)),
            float(np.linalg.norm(p - contact.position)),
            float(np.linalg.norm(R - contact.rotation)),
        )
        if err < tolerance:
            break
    if err > 1e-4:
        raise IKError(f"initial pose not reached (error {err:.2e} m): target height too high?")
    tasks.posture.set_target(tasks.q.copy())
    tasks.posture.cost = posture_cost
    return tasks


def build_scenario(
    robot: Robot,
    target_height: float = TARGET_HEIGHT,
    free_foot_height: float = FREE_FOOT_HEIGHT,
    tolerance: float = 1e-6,
    max_iterations: int = 400,
) -> tuple[HumanoidScenario, IKTasks, NDArray]:
    """Push-recovery scenario for JVRC-1 and its initial whole-body pose.

    The contact, initial velocity and stiffness bounds come from
    :func:`vhip.scenarios.push_recovery` (with the JVRC sole polygon and
    ``target_height``); the initial pose is solved by IK (position limits
    only) until the stance sole is on the contact and the CoM at the
    scenario's start point, within ``tolerance`` [m]. The pendulum then
    starts from the robot's actual CoM.

    Returns:
        The scenario, the IK tasks (configuration at the initial pose) and
        the free foot's horizontal offset from the CoM [m].

    Raises:
        IKError: The initial pose did not converge.
    """
    base = scenarios.push_recovery(target_height=target_height, foot=SOLE_HALF_SIZES)
    contact = base.contact
    heading = float(math.atan2(contact.rotation[1, 0], contact.rotation[0, 0]))  # foot yaw
    com_start = base.com
    free_offset = np.array(FREE_FOOT_OFFSET)
    free_pose = free_sole_target(com_start, heading, free_offset, contact.position[2] + free_foot_height)
    tasks = solve_pose(robot, contact, com_start, heading, free_pose, tolerance, max_iterations)
    q0 = tasks.q.copy()
    com0 = robot.com(q0)
    frame = scenarios.sagittal_frame(com0, contact.position)
    comd0 = np.asarray(scenarios.VELOCITY, dtype=float) @ frame
    scenario = HumanoidScenario(
        contact=contact,
        com=com0,
        comd=comd0,
        target_height=float(target_height),
        lambda_bounds=base.lambda_bounds,
        gravity=base.gravity,
        heading=heading,
        q0=q0,
    )
    return scenario, tasks, free_offset


__all__ = [
    "FREE_FOOT_HEIGHT",
    "FREE_FOOT_OFFSET",
    "TARGET_HEIGHT",
    "HumanoidScenario",
    "build_scenario",
    "free_sole_target",
    "seed_configuration",
    "solve_pose",
]
