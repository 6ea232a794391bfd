r"""The point-mass balance controller on the robot: actuation-aware limits, vhip or the DCM peer, fallback.

:func:`planning_limits` measures, on the Pinocchio model at the standing
pose, what :mod:`vhip.control.actuation` needs (ankle joint centres and axes
in the sole frames, leg joints' moment arms about the leg line, torque
limits) and returns the CoP region and stiffness bounds the plan may use,
with the highest CoM height the legs reach (:func:`~.stance.reach_height`).
:class:`BalanceController` runs :class:`vhip.control.Stabilizer3D` (adaptive
CoP gain, ``max_height`` = that reach, ``cop_margin``, ``friction``,
``fallback=True``: the braking action when no plan exists) or
:class:`vhip.control.DCMController` on them, and counts the fallback cycles.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..._optional import require
from ...control import Controls, DCMController, Stabilizer3D
from ...control.actuation import (
    ActuationLimits,
    actuation_limits,
    ankle_in_sole,
    lever_arm,
    support_region,
)
from ...exceptions import ProblemError
from ...model import Contact
from ..robot import SOLE_HALF_SIZES, Robot
from .options import CONTROLLERS, PLAN_LIMITS

#: Point-mass stiffness bounds, as multiples of g (the paper's [0.1 g, 2 g]).
LAMBDA_BOUNDS = (0.1, 2.0)
#: CoP margin to the edges of the actuation-derived region [m] (``Stabilizer3D(cop_margin=...)``).
COP_MARGIN = 0.005
#: Bound on the tangential / normal contact force the ankle region allows for [-].
TANGENTIAL_RATIO = 0.15
#: Friction coefficient given to the stabilizer: the circular cone inside the QP's 4-edge pyramid (0.7).
PLAN_FRICTION = 0.7 / math.sqrt(2.0)
#: Extra moment arm [m] of the leg joints for the leg line's motion away from its rest direction.
ARM_ALLOWANCE = 0.02
#: Leg joints whose torque bounds the stiffness.
LEG_JOINTS = ("KNEE", "HIP_P", "HIP_R")
#: DCM feedback gain [s^-1] of the peer.
DCM_GAIN = 3.0


class PlanningLimits(NamedTuple):
    """What the balance controller plans within.

    Attributes:
        limits: CoP region (before the margin), stiffness bounds and normal-force bound
            (:class:`ActuationLimits`).
        point_mass_region: The full support polygon (what a point mass could use).
        ankle_torque_limits: Ankle torque limits used [N m].
        max_height: Highest CoM height above the rest CoP the plan may use [m] (the legs' reach).
        cop_margin: Margin the stabilizer keeps to the region's edges [m].
    """

    limits: ActuationLimits
    point_mass_region: Contact
    ankle_torque_limits: NDArray[np.float64]
    max_height: float
    cop_margin: float


def joint_world_axis(robot: Robot, name: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """World position [m] and unit axis of a revolute joint (kinematics already computed)."""
    pin = require("pinocchio")
    model, data = robot.model, robot.data
    jid = model.getJointId(name)
    J = pin.getJointJacobian(model, data, jid, pin.LOCAL_WORLD_ALIGNED)
    axis = np.array(J[3:, model.joints[jid].idx_v])
    return np.array(data.oMi[jid].translation), axis / np.linalg.norm(axis)


def sole_contact(robot: Robot, q: NDArray, sole: str) -> Contact:
    """The sole's rectangle as a contact at its frame (pose at ``q``)."""
    p, R = robot.frame_pose(q, sole)
    return Contact(p, R, half_sizes=SOLE_HALF_SIZES)


def planning_limits(
    robot: Robot,
    q: NDArray[np.float64],
    stance: tuple[str, ...],
    torque_limits: NDArray[np.float64],
    target_height: float,
    max_height: float,
    gravity: float,
    rest_cop: NDArray[np.float64] | None = None,
    cop_margin: float = COP_MARGIN,
    source: str = "actuation",
) -> PlanningLimits:
    """CoP region and stiffness bounds from the robot's actuators at configuration ``q``.

    The normal-force bound :math:`m \\lambda_{\\max} z_{\\max}` and the leg length of
    the stiffness bound use ``max_height``, the highest CoM the plan may reach.
    With ``source="sole"`` the limits are the paper's point mass's instead: the
    whole support polygon and :data:`LAMBDA_BOUNDS`, the whole-body QP then finds
    what the torques allow (the reach and the margin are kept).

    Args:
        robot: Pinocchio robot.
        q: Standing configuration.
        stance: Stance sole frames.
        torque_limits: Limit of each actuated dof [N m] (Pinocchio order).
        target_height: Rest CoM height above the soles [m].
        max_height: Highest CoM height above the soles [m] (the legs' reach).
        gravity: :math:`g` [m s^-2].
        rest_cop: Rest CoP (None: the region's Chebyshev centre).
        cop_margin: Margin the stabilizer keeps to the region's edges [m].
        source: ``"actuation"`` or ``"sole"`` (above).
    """
    if source not in PLAN_LIMITS:
        raise ProblemError("plan_limits", source, f"must be one of {', '.join(PLAN_LIMITS)}")
    pin = require("pinocchio")
    model, data = robot.model, robot.data
    pin.forwardKinematics(model, data, q)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    com = robot.com(q)

    def limit(name: str) -> float:
        return float(torque_limits[model.joints[model.getJointId(name)].idx_v - 6])

    soles, ankles, ankle_limits, arms, arm_limits = [], [], [], [], []
    for sole in stance:
        side = sole[0].upper() + "_"
        contact = sole_contact(robot, q, sole)
        centre, _ = joint_world_axis(robot, side + "ANKLE_P")
        axes = [joint_world_axis(robot, side + j)[1] for j in ("ANKLE_R", "ANKLE_P")]
        lims = [limit(side + j) for j in ("ANKLE_R", "ANKLE_P")]
        soles.append(contact)
        ankles.append(ankle_in_sole(contact.position, contact.rotation, centre, axes, lims))
        ankle_limits.extend(lims)
        for joint in LEG_JOINTS:
            x, u = joint_world_axis(robot, side + joint)
            arms.append(lever_arm(x, u, contact.position, com) + ARM_ALLOWANCE)
            arm_limits.append(limit(side + joint) * len(stance))  # the legs share the load
    lo, hi = LAMBDA_BOUNDS
    if source == "sole":
        full = support_region(soles, "centre" if rest_cop is None else rest_cop)
        paper = ActuationLimits(full, lo * gravity, hi * gravity, math.inf, 0.0)
        return PlanningLimits(paper, full, np.array(ankle_limits), float(max_height), float(cop_margin))
    limits = actuation_limits(
        soles,
        ankles,
        robot.mass,
        lo * gravity,
        hi * gravity,
        target_height,
        max_height,
        gravity,
        leg_lever_arms=arms,
        leg_torque_limits=arm_limits,
        tangential_ratio=TANGENTIAL_RATIO,
        position="centre" if rest_cop is None else rest_cop,
        shared=True,  # two feet: a CoP under one sole loads that sole's ankle with the whole force
    )  # no margin here: the stabilizer keeps cop_margin to every edge of the region
    full = support_region(soles, limits.cop_region.position)
    return PlanningLimits(limits, full, np.array(ankle_limits), float(max_height), float(cop_margin))


class BalanceController:
    """vhip's Stabilizer3D or the DCM peer on the planning limits (module docstring).

    Args:
        kind: ``"vhip"`` or ``"dcm"``.
        planning: The planning limits (:func:`planning_limits`).
        target_height: Rest CoM height above the rest CoP [m].
        gravity: :math:`g` [m s^-2].
        mass: Robot mass [kg].

    Attributes:
        fallback_times: Times [s] of the cycles on the braking fallback (no capture plan).
        fallback_reason: Why the first of them had no plan (None: none).
    """

    def __init__(
        self, kind: str, planning: PlanningLimits, target_height: float, gravity: float, mass: float
    ):
        limits = planning.limits
        self.kind = kind
        self.region = limits.cop_region
        self.target_height = target_height
        if kind == "vhip":
            self.controller: Stabilizer3D | DCMController = Stabilizer3D(
                self.region,
                target_height,
                limits.lambda_min,
                limits.lambda_max,
                gravity=gravity,
                cop_margin=planning.cop_margin,
                friction=PLAN_FRICTION,
                mass=mass,
                max_height=planning.max_height,
                fallback=True,
            )
        else:
            self.controller = DCMController(
                self.region,
                target_height,
                limits.lambda_min,
                limits.lambda_max,
                gravity=gravity,
                gain=DCM_GAIN,
                cop_margin=planning.cop_margin,
                mass=mass,
            )
        self.fallback_times: list[float] = []
        self.fallback_reason: str | None = None

    def rest_point(self) -> NDArray[np.float64]:
        """CoM rest point [m]."""
        return self.region.position + np.array([0.0, 0.0, self.target_height])

    def compute(self, com: NDArray, comd: NDArray, t: float = math.nan) -> Controls:
        """Controls for the measured CoM state (the stabilizer's braking fallback when no plan exists)."""
        controls = self.controller.compute(com, comd)
        if controls.fallback is not None:
            self.fallback_times.append(t)
            if self.fallback_reason is None:
                self.fallback_reason = str(controls.fallback).split(":")[0]
        return controls


__all__ = [
    "CONTROLLERS",
    "COP_MARGIN",
    "LAMBDA_BOUNDS",
    "PLAN_FRICTION",
    "BalanceController",
    "PlanningLimits",
    "planning_limits",
    "sole_contact",
]
