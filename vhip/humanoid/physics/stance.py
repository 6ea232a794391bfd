"""Supports and the initial standing pose: which soles are on the floor, the CoM above the rest CoP.

* ``one``: the right sole on the floor, the left one lifted :data:`LIFT_HEIGHT`
  under the left hip;
* ``two``: both soles on the floor, :data:`FEET_SEPARATION` apart.

:func:`standing_pose` solves the initial configuration by IK (pink): stance
soles flat on the floor, CoM right above the rest CoP at the target height,
pelvis and chest upright.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..._optional import require
from ..errors import IKError
from ..robot import Robot
from .options import SUPPORTS

#: Lateral distance between the sole centres [m] (two feet; and the lifted foot's target).
FEET_SEPARATION = 0.19
#: Height of the lifted sole above the floor [m].
LIFT_HEIGHT = 0.05
#: Stance knee angle [rad] counted as "nearly straight" for the legs' reach (0: fully straight, singular).
KNEE_NEARLY_STRAIGHT = 0.25
#: Margin [m] between the legs' reach and the highest CoM the plan may use.
REACH_MARGIN = 0.01


class Support(NamedTuple):
    """Stance and swing soles and their target poses.

    Attributes:
        name: ``"one"`` or ``"two"``.
        stance: Stance sole frames.
        swing: Lifted sole frames.
        poses: Sole frame -> (position [m], rotation), the stance ones on the floor.
    """

    name: str
    stance: tuple[str, ...]
    swing: tuple[str, ...]
    poses: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]


def make_support(name: str) -> Support:
    """The soles' poses of a support (``"one"``: right foot, left lifted; ``"two"``: both feet)."""
    half = 0.5 * FEET_SEPARATION
    right = (np.array([0.0, -half, 0.0]), np.eye(3))
    left = (np.array([0.0, half, LIFT_HEIGHT if name == "one" else 0.0]), np.eye(3))
    poses = {"r_sole": right, "l_sole": left}
    if name == "one":
        return Support(name, ("r_sole",), ("l_sole",), poses)
    return Support(name, ("r_sole", "l_sole"), (), poses)


def roll(angle: float) -> NDArray[np.float64]:
    """Rotation about the x-axis by ``angle`` [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def pitch(angle: float) -> NDArray[np.float64]:
    """Rotation about the y-axis by ``angle`` [rad] (positive: leaning forward)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def standing_pose(
    robot: Robot,
    support: Support,
    com_target: NDArray[np.float64],
    tolerance: float = 1e-7,
    iterations: int = 300,
    pelvis_roll: float = 0.0,
    torso_roll: float = 0.0,
    pelvis_pitch: float = 0.0,
    torso_pitch: float = 0.0,
) -> NDArray[np.float64]:
    """Configuration with the soles at their poses and the CoM at ``com_target`` [m] (pink IK).

    ``pelvis_roll`` and ``torso_roll`` [rad] lean the pelvis and the chest
    sideways, ``pelvis_pitch`` and ``torso_pitch`` [rad] forward
    (positive: towards the left); on one foot, leaning the body over the
    stance leg unloads its hip-roll joint.

    Raises:
        IKError: The pose was not reached within ``tolerance`` [m].
    """
    pin = require("pinocchio")
    pink = require("pink")
    from ..ik import posture_costs, qp_solver
    from ..scenario import seed_configuration

    q = seed_configuration(robot, com_target, 0.0)
    configuration = pink.Configuration(robot.model, robot.data, q)
    com = pink.tasks.ComTask(cost=100.0)
    com.set_target(np.asarray(com_target, dtype=float))
    tasks = [com]
    for frame, (p, R) in support.poses.items():
        task = pink.FrameTask(frame, position_cost=100.0, orientation_cost=100.0)
        task.set_target(pin.SE3(R, p))
        tasks.append(task)
    for frame, angle, tip in (
        ("PELVIS_S", pelvis_roll, pelvis_pitch),
        ("WAIST_R_S", torso_roll, torso_pitch),
    ):
        task = pink.FrameTask(frame, position_cost=0.0, orientation_cost=[10.0, 10.0, 1.0])
        task.set_target(pin.SE3(pitch(tip) @ roll(angle), np.zeros(3)))
        tasks.append(task)
    posture = pink.PostureTask(cost=1.0)
    posture.cost = 1e-2 * posture_costs(robot.model)
    posture.set_target(q)
    tasks.append(posture)
    limits = [require("pink.limits").ConfigurationLimit(robot.model, config_limit_gain=0.5)]
    solver = qp_solver()
    error = np.inf
    for _ in range(iterations):
        v = pink.solve_ik(configuration, tasks, 0.1, solver=solver, damping=1e-8, limits=limits)
        configuration.integrate_inplace(v, 0.1)
        q = configuration.q
        error = float(np.linalg.norm(robot.com(q) - com_target))
        for frame, (p, _R) in support.poses.items():
            error = max(error, float(np.linalg.norm(robot.frame_pose(q, frame)[0] - p)))
        if error < tolerance:
            break
    if error > 1e-5:
        raise IKError(f"standing pose not reached (error {error:.2e} m): target height too high?")
    return np.array(q)


def stance_knee_angle(robot: Robot, support: Support, q: NDArray[np.float64]) -> float:
    """Smallest knee angle [rad] of the stance legs at ``q`` (0: straight)."""
    model = robot.model
    return min(
        float(q[model.joints[model.getJointId(sole[0].upper() + "_KNEE")].idx_q]) for sole in support.stance
    )


def reach_height(
    robot: Robot,
    support: Support,
    com_xy: NDArray[np.float64],
    lean: dict[str, float] | None = None,
    knee: float = KNEE_NEARLY_STRAIGHT,
    bounds: tuple[float, float] = (0.6, 1.0),
    tolerance: float = 5e-4,
) -> float:
    """The legs' reach: CoM height [m] above the stance soles when the stance knee is bent ``knee``.

    Bisection on the CoM height of :func:`standing_pose` (same soles, same ``lean``: its keyword arguments,
    CoM above ``com_xy``): the highest height whose pose exists with every
    stance knee bent at least ``knee`` [rad]. The knee straightens as the CoM
    rises, so the test is monotone.
    """
    base = float(np.mean([support.poses[s][0][2] for s in support.stance]))

    def reachable(height: float) -> bool:
        target = np.array([com_xy[0], com_xy[1], base + height])
        try:
            q = standing_pose(robot, support, target, **(lean or {}))
        except IKError:
            return False
        return stance_knee_angle(robot, support, q) >= knee

    lo, hi = bounds
    if not reachable(lo):
        raise IKError(f"no standing pose with the knee bent {knee:g} rad at {lo:g} m")
    while hi - lo > tolerance:
        mid = 0.5 * (lo + hi)
        if reachable(mid):
            lo = mid
        else:
            hi = mid
    return lo


def one_foot_reach(robot: Robot, lean: dict[str, float] | None = None) -> float:
    """JVRC-1's reach on one foot [m]: :func:`reach_height` of the right sole on flat ground, minus
    :data:`REACH_MARGIN` (the ``max_height`` the plans use)."""
    support = make_support("one")
    return reach_height(robot, support, support.poses["r_sole"][0][:2], lean) - REACH_MARGIN


__all__ = [
    "FEET_SEPARATION",
    "KNEE_NEARLY_STRAIGHT",
    "LIFT_HEIGHT",
    "REACH_MARGIN",
    "SUPPORTS",
    "Support",
    "make_support",
    "one_foot_reach",
    "reach_height",
    "stance_knee_angle",
    "standing_pose",
]
