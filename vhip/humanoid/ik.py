"""Whole-body differential inverse kinematics of JVRC-1 with pink (the kinematic demo's tracker).

Tasks, by decreasing cost: CoM and stance sole, then upright pelvis and
chest, the free foot, and a weak posture regularisation; joint position and
velocity limits are inequality constraints of the QP (pink's
:class:`~pink.limits.ConfigurationLimit` and :class:`~pink.limits.VelocityLimit`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._optional import require
from ..exceptions import MissingDependency
from ..model import Contact
from .errors import IKError
from .robot import Robot

STANCE_SOLE = "r_sole"
FREE_SOLE = "l_sole"
#: Preferred qpsolvers backends, in order.
QP_SOLVERS = ("daqp", "quadprog", "proxqp", "osqp")


def qp_solver() -> str:
    """Name of the qpsolvers backend to use (daqp, else quadprog, proxqp, osqp, else any)."""
    qpsolvers = require("qpsolvers")
    for name in QP_SOLVERS:
        if name in qpsolvers.available_solvers:
            return name
    if not qpsolvers.available_solvers:
        raise MissingDependency("daqp", "humanoid", "qpsolvers has no QP solver backend")
    return qpsolvers.available_solvers[0]


def rotz(yaw: float) -> NDArray[np.float64]:
    """Rotation matrix about the vertical by ``yaw`` [rad]."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def posture_costs(model: Any) -> NDArray[np.float64]:
    """Posture-task cost of each actuated joint [cost]/[rad]: arms stiffer than legs, so that
    the legs, not the arms, move the CoM."""
    costs = []
    for joint in model.joints[2:]:  # after the universe and the free flyer
        name = model.names[joint.id]
        if any(part in name for part in ("SHOULDER", "ELBOW", "WRIST")):
            cost = 3.0
        elif any(part in name for part in ("WAIST", "NECK")):
            cost = 1.0
        else:
            cost = 0.3
        costs.extend([cost] * joint.nv)
    return np.array(costs)


class IKTasks:
    """The pink tasks, limits and configuration of the whole-body IK.

    Args:
        robot: The robot model.
        q: Initial configuration.
        heading: Yaw of the pelvis, chest and free foot [rad].
    """

    def __init__(self, robot: Robot, q: NDArray[np.float64], heading: float) -> None:
        pink = require("pink")
        limits = require("pink.limits")
        pin = require("pinocchio")

        self.robot = robot
        self.heading = heading
        self.configuration = pink.Configuration(robot.model, robot.data, q)
        # costs [cost]/[m] or [cost]/[rad]
        self.com = pink.tasks.ComTask(cost=1000.0)
        self.stance = pink.FrameTask(STANCE_SOLE, position_cost=1000.0, orientation_cost=300.0)
        self.free = pink.FrameTask(FREE_SOLE, position_cost=10.0, orientation_cost=5.0)
        self.pelvis = pink.FrameTask("PELVIS_S", position_cost=0.0, orientation_cost=[20.0, 20.0, 1.0])
        self.torso = pink.FrameTask("WAIST_R_S", position_cost=0.0, orientation_cost=[10.0, 10.0, 1.0])
        self.posture = pink.PostureTask(cost=1.0)
        self.posture.cost = posture_costs(robot.model)
        upright = rotz(heading)
        self.pelvis.set_target(pin.SE3(upright, np.zeros(3)))
        self.torso.set_target(pin.SE3(upright, np.zeros(3)))
        self.limits = [
            limits.ConfigurationLimit(robot.model, config_limit_gain=0.5),
            limits.VelocityLimit(robot.model),
        ]
        self.position_limit = [self.limits[0]]
        self.solver = qp_solver()

    @property
    def q(self) -> NDArray[np.float64]:
        """Current configuration."""
        return self.configuration.q

    def set_targets(self, com: NDArray, contact: Contact, free_pose: tuple[NDArray, NDArray]) -> None:
        """CoM target [m], stance sole on ``contact``, free sole pose (position [m], rotation)."""
        pin = require("pinocchio")
        self.com.set_target(np.asarray(com, dtype=float))
        self.stance.set_target(pin.SE3(contact.rotation, contact.position))
        self.free.set_target(pin.SE3(free_pose[1], free_pose[0]))

    def step(self, dt: float, velocity_limits: bool = True) -> NDArray[np.float64]:
        """One IK step of duration ``dt`` [s]; returns the joint velocity [rad/s, m/s].

        Raises:
            IKError: The IK's QP failed.
        """
        pink = require("pink")
        tasks = [self.com, self.stance, self.free, self.pelvis, self.torso, self.posture]
        limits = self.limits if velocity_limits else self.position_limit
        try:
            v = pink.solve_ik(self.configuration, tasks, dt, solver=self.solver, damping=1e-8, limits=limits)
        except Exception as exc:  # pink.exceptions.NoSolutionFound, NotWithinConfigurationLimits...
            raise IKError(f"whole-body IK failed: {type(exc).__name__}: {exc}") from exc
        self.configuration.integrate_inplace(v, dt)
        return v


__all__ = ["FREE_SOLE", "QP_SOLVERS", "STANCE_SOLE", "IKTasks", "posture_costs", "qp_solver", "rotz"]
