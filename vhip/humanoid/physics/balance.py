r"""The point-mass balance controller on the robot: actuation-aware limits, vhip or the DCM peer, fallback.

:func:`planning_limits` measures, on the Pinocchio model at the standing
pose, what :mod:`vhip.control.actuation` needs (ankle joint centres and axes
in the sole frames, leg joints' moment arms about the leg line, torque
limits) and returns the CoP region and stiffness bounds the plan may use.
:class:`BalanceController` runs :class:`vhip.control.Stabilizer3D` (adaptive
CoP gain) or :class:`vhip.control.DCMController` on them and never stops: when
the stabilizer finds no plan it applies
:func:`vhip.control.actuation.braking_fallback` and logs it.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..._optional import require
from ...control import Controls, DCMController, Stabilizer3D
from ...control.actuation import ActuationLimits, actuation_limits, ankle_in_sole, braking_fallback, lever_arm
from ...exceptions import NoSolutionFound
from ...model import Contact
from ..robot import SOLE_HALF_SIZES, Robot
from .options import CONTROLLERS

#: Point-mass stiffness bounds, as multiples of g (the paper's [0.1 g, 2 g]).
LAMBDA_BOUNDS = (0.1, 2.0)
#: CoP safety margin to the sole edges [m] (a CoP planned on the edge tips the foot).
COP_MARGIN = 0.015
#: Bound on the tangential / normal contact force the plan asks for [-].
TANGENTIAL_RATIO = 0.15
#: CoM height above the rest height that bounds the normal force [m].
HEIGHT_ALLOWANCE = 0.05
#: Extra moment arm [m] of the leg joints for the leg line's motion away from its rest direction.
ARM_ALLOWANCE = 0.02
#: Leg joints whose torque bounds the stiffness.
LEG_JOINTS = ("KNEE", "HIP_P", "HIP_R")
#: DCM feedback gain [s^-1] of the peer.
DCM_GAIN = 3.0


class PlanningLimits(NamedTuple):
    """What the balance controller plans within.

    Attributes:
        limits: CoP region, stiffness bounds and normal-force bound (:class:`ActuationLimits`).
        point_mass_region: The full support polygon (what a point mass could use).
        ankle_torque_limits: Ankle torque limits used [N m].
    """

    limits: ActuationLimits
    point_mass_region: Contact
    ankle_torque_limits: NDArray[np.float64]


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
    gravity: float,
    rest_cop: NDArray[np.float64] | None = None,
    cop_margin: float = COP_MARGIN,
) -> PlanningLimits:
    """CoP region and stiffness bounds from the robot's actuators at configuration ``q``.

    Args:
        robot: Pinocchio robot.
        q: Standing configuration.
        stance: Stance sole frames.
        torque_limits: Limit of each actuated dof [N m] (Pinocchio order).
        target_height: Rest CoM height above the soles [m].
        gravity: :math:`g` [m s^-2].
        rest_cop: Rest CoP (None: the region's Chebyshev centre).
        cop_margin: Margin to the sole edges [m].
    """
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
        foot = contact.position
        for joint in LEG_JOINTS:
            x, u = joint_world_axis(robot, side + joint)
            arms.append(lever_arm(x, u, np.array([foot[0], foot[1], foot[2]]), com) + ARM_ALLOWANCE)
            arm_limits.append(limit(side + joint) * (len(stance)))  # the legs share the load
    lo, hi = LAMBDA_BOUNDS
    height = target_height + HEIGHT_ALLOWANCE
    position = "centre" if rest_cop is None else rest_cop
    limits = actuation_limits(
        soles,
        ankles,
        robot.mass,
        lo * gravity,
        hi * gravity,
        target_height,
        height,
        gravity,
        leg_lever_arms=arms,
        leg_torque_limits=arm_limits,
        cop_margin=cop_margin,
        tangential_ratio=TANGENTIAL_RATIO,
        position=position,
    )
    from ...control.actuation import support_region

    full = support_region(soles, limits.cop_region.position)
    return PlanningLimits(limits, full, np.array(ankle_limits))


class FallbackEvent(NamedTuple):
    """One control cycle on the fallback action.

    Attributes:
        time: Time [s].
        reason: Why (the stabilizer's message).
    """

    time: float
    reason: str


class BalanceController:
    """vhip's Stabilizer3D or the DCM peer on the planning limits, with a braking fallback.

    Args:
        kind: ``"vhip"`` or ``"dcm"``.
        limits: The planning limits (:func:`planning_limits`).
        target_height: Rest CoM height above the rest CoP [m].
        gravity: :math:`g` [m s^-2].
        mass: Robot mass [kg].
    """

    def __init__(self, kind: str, limits: ActuationLimits, target_height: float, gravity: float, mass: float):
        self.kind = kind
        self.region = limits.cop_region
        self.lambda_min, self.lambda_max = limits.lambda_min, limits.lambda_max
        self.target_height = target_height
        self.gravity = gravity
        self.mass = mass
        if kind == "vhip":
            self.controller = Stabilizer3D(
                self.region,
                target_height,
                self.lambda_min,
                self.lambda_max,
                gravity=gravity,
                cop_gain="adaptive",
                mass=mass,
            )
        else:
            self.controller = DCMController(
                self.region,
                target_height,
                self.lambda_min,
                self.lambda_max,
                gravity=gravity,
                gain=DCM_GAIN,
                mass=mass,
            )
        self.fallbacks: list[FallbackEvent] = []

    def rest_point(self) -> NDArray[np.float64]:
        """CoM rest point [m]."""
        return self.region.position + np.array([0.0, 0.0, self.target_height])

    def compute(self, com: NDArray, comd: NDArray, t: float = math.nan) -> Controls:
        """Controls for the measured CoM state; the braking fallback when no plan exists (logged)."""
        try:
            return self.controller.compute(com, comd)
        except NoSolutionFound as exc:
            reason = str(exc).split(":")[0]
            self.fallbacks.append(FallbackEvent(t, reason))
            return braking_fallback(
                self.region,
                com,
                comd,
                self.lambda_min,
                self.lambda_max,
                self.target_height,
                self.gravity,
                reason,
                self.mass,
            )


__all__ = [
    "CONTROLLERS",
    "COP_MARGIN",
    "LAMBDA_BOUNDS",
    "BalanceController",
    "FallbackEvent",
    "PlanningLimits",
    "planning_limits",
    "sole_contact",
]
