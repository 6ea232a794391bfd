r"""Whole-body inverse-dynamics QP of JVRC-1 (Pinocchio dynamics, solved by daqp through qpsolvers).

Variables :math:`x = (\ddot{\mathbf{q}}, \mathbf{f}_1, \dots, \mathbf{f}_n, s)`:
joint-space accelerations, one 3D force per corner of each stance sole
(corners shrunk by :data:`CORNER_MARGIN`, so that each sole's CoP stays inside
it), and a slack :math:`s \geq 0` of the swing-leg clearance.

Constraints (always feasible: zero forces, zero torques and the free-fall
acceleration satisfy them):

* floating-base dynamics, the first six rows of
  :math:`M \ddot{\mathbf{q}} + \mathbf{h} = S^\top \boldsymbol{\tau} + \sum_k J_k^\top \mathbf{f}_k`;
* torque limits on
  :math:`\boldsymbol{\tau} = M_a \ddot{\mathbf{q}} + \mathbf{h}_a - \sum_k J_{k,a}^\top \mathbf{f}_k`
  (:math:`\mathbf{h}` includes the joint damping);
* a friction pyramid (:data:`FRICTION`) and a minimum normal force per corner;
* swing-sole clearance: its lateral distance to the stance sole, at
  acceleration level, softened by the slack.

Costs (weighted least squares, :class:`Weights`): the stance soles' zero
acceleration (the contact constraint, softened: a high weight instead of an
equality, so that it yields before the QP becomes infeasible), the CoM
acceleration :math:`\ddot{\mathbf{c}} = \lambda (\mathbf{c} - \mathbf{r}) + \mathbf{g}`
of the balance controller, angular-momentum damping, the swing sole, pelvis
and torso orientations, a posture, small regularisations.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..._optional import require
from ..robot import Robot

#: Friction coefficient of the QP's pyramids (below the simulator's 1.0).
FRICTION = 0.7
#: Smallest normal force per stance corner [N].
MIN_CORNER_FORCE = 1.0
#: Corners of the QP's contact forces: the sole rectangle shrunk by this [m].
CORNER_MARGIN = 0.005
#: Smallest lateral distance between the swing and stance soles' centres [m].
SWING_CLEARANCE = 0.16


@dataclass
class Weights:
    """Task weights (dimensionless, per squared task unit) and PD gains [s^-2], [s^-1]."""

    contact: float = 1e4
    com: float = 1e4
    angular_momentum: float = 1.0
    swing: float = 50.0
    pelvis: float = 20.0
    torso: float = 10.0
    posture: float = 0.5
    force: float = 1e-6
    acceleration: float = 1e-5
    clearance: float = 1e5
    contact_gains: tuple[float, float] = (0.0, 40.0)
    swing_gains: tuple[float, float] = (100.0, 20.0)
    orientation_gains: tuple[float, float] = (100.0, 20.0)
    posture_gains: tuple[float, float] = (30.0, 10.0)
    angular_momentum_gain: float = 10.0
    clearance_gains: tuple[float, float] = (100.0, 20.0)


class Targets(NamedTuple):
    """What the QP tracks at one tick.

    Attributes:
        com_acceleration: Desired CoM acceleration [m s^-2], world frame.
        stance: Names of the stance sole frames.
        swing: Swing sole frame -> (position [m], rotation), world frame.
        orientations: Target rotations of the pelvis (``PELVIS_S``) and chest (``WAIST_R_S``) frames.
        posture: Reference configuration (Pinocchio q).
    """

    com_acceleration: NDArray[np.float64]
    stance: tuple[str, ...]
    swing: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]
    orientations: dict[str, NDArray[np.float64]]
    posture: NDArray[np.float64]


class QPResult(NamedTuple):
    """Solution of one tick.

    Attributes:
        tau: Actuated joint torques [N m] (Pinocchio order).
        acceleration: Joint-space acceleration.
        forces: Corner forces (n x 3) [N], world frame.
        com_acceleration: CoM acceleration of the solution [m s^-2].
        solve_time: Assembly and solve wall time [s].
        solved: False when the solver failed (the torques are then the gravity compensation).
    """

    tau: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    forces: NDArray[np.float64]
    com_acceleration: NDArray[np.float64]
    solve_time: float
    solved: bool


@dataclass
class Measured:
    """Quantities Pinocchio computed at the current state (see :meth:`WholeBodyQP.update`)."""

    com: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    com_velocity: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    angular_momentum: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))


def skew(p: NDArray[np.float64]) -> NDArray[np.float64]:
    """Cross-product matrix: ``skew(p) @ x == np.cross(p, x)``."""
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def rotation_error(R: NDArray, R_target: NDArray) -> NDArray[np.float64]:
    """Rotation vector [rad] (world frame) from ``R`` to ``R_target``."""
    pin = require("pinocchio")
    return R @ pin.log3(R.T @ R_target)


def upright(heading: float) -> NDArray[np.float64]:
    """Rotation of yaw ``heading`` [rad] about the vertical."""
    c, s = np.cos(heading), np.sin(heading)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class WholeBodyQP:
    """The whole-body inverse-dynamics QP (module docstring).

    Args:
        robot: Pinocchio robot (with the simulator's armature).
        torque_limits: Limit of each actuated dof [N m] (Pinocchio order).
        damping: Viscous joint damping of the simulator [N m s/rad].
        weights: Task weights and gains.
        sole_half_sizes: Half-length and half-width of the soles [m].
    """

    def __init__(
        self,
        robot: Robot,
        torque_limits: NDArray[np.float64],
        damping: float,
        sole_half_sizes: tuple[float, float],
        weights: Weights | None = None,
    ) -> None:
        pin = require("pinocchio")
        require("qpsolvers")
        from ..ik import qp_solver

        self.pin = pin
        self.robot = robot
        self.model, self.data = robot.model, robot.data
        self.nv = self.model.nv
        self.tau_max = np.asarray(torque_limits, dtype=float)
        self.damping = float(damping)
        self.weights = weights or Weights()
        hx, hy = sole_half_sizes[0] - CORNER_MARGIN, sole_half_sizes[1] - CORNER_MARGIN
        self.corners = np.array([[hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0], [hx, -hy, 0.0]])
        self.frames = {
            name: self.model.getFrameId(name) for name in ("r_sole", "l_sole", "PELVIS_S", "WAIST_R_S")
        }
        self.solver = qp_solver()
        self.measured = Measured()
        self._q = self._v = None

    # Pinocchio quantities --------------------------------------------------------------------

    def update(self, q: NDArray[np.float64], v: NDArray[np.float64]) -> Measured:
        """Compute dynamics, Jacobians, drifts and centroidal momentum at (q, v); returns the CoM state."""
        pin, model, data = self.pin, self.model, self.data
        pin.computeAllTerms(model, data, q, v)  # M, nle, joint Jacobians, com; data.a = drift (zero accel.)
        pin.updateFramePlacements(model, data)
        pin.ccrba(model, data, q, v)  # Ag, hg
        pin.computeCentroidalMomentumTimeVariation(model, data)  # dhg = dAg v (zero acceleration)
        mass = self.robot.mass
        self._q, self._v = q, v
        self.measured = Measured(
            com=np.array(data.com[0]),
            com_velocity=np.array(data.hg.linear) / mass,
            angular_momentum=np.array(data.hg.angular),
        )
        return self.measured

    def frame(self, name: str) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """Position [m], rotation, Jacobian (6 x nv) and drift acceleration (6) of a frame, world-aligned."""
        pin, fid = self.pin, self.frames[name]
        pose = self.data.oMf[fid]
        J = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
        drift = pin.getFrameClassicalAcceleration(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
        return (
            np.array(pose.translation),
            np.array(pose.rotation),
            J,
            np.concatenate([drift.linear, drift.angular]),
        )

    # The QP ----------------------------------------------------------------------------------

    def solve(self, targets: Targets) -> QPResult:
        """Torques for the targets at the state of the last :meth:`update`."""
        start = time.perf_counter()
        w, nv = self.weights, self.nv
        v = self._v
        stance = targets.stance
        nc = 4 * len(stance)
        nx = nv + 3 * nc + 1
        rows: list[tuple[float, NDArray, NDArray]] = []  # (weight, A, b) on the acceleration part
        Jc = np.zeros((3 * nc, nv))  # corner point Jacobians (linear)
        friction_frames = []
        stance_poses = {}
        for i, name in enumerate(stance):
            p, R, J, drift = self.frame(name)
            stance_poses[name] = (p, R)
            kp, kd = w.contact_gains
            twist = J @ v
            rows.append((w.contact, J, -drift - kd * twist))
            for k, corner in enumerate(self.corners):
                offset = R @ corner
                Jc[3 * (4 * i + k) : 3 * (4 * i + k + 1)] = J[:3] - skew(offset) @ J[3:]
                friction_frames.append(R)
        data = self.data
        mass = self.robot.mass
        Ag = np.asarray(data.Ag)
        dhg = np.concatenate([data.dhg.linear, data.dhg.angular])
        rows.append((w.com, Ag[:3] / mass, targets.com_acceleration - dhg[:3] / mass))
        rows.append(
            (w.angular_momentum, Ag[3:], -w.angular_momentum_gain * self.measured.angular_momentum - dhg[3:])
        )
        for name, (p_target, R_target) in targets.swing.items():
            p, R, J, drift = self.frame(name)
            kp, kd = w.swing_gains
            twist = J @ v
            acc = np.concatenate(
                [kp * (p_target - p) - kd * twist[:3], kp * rotation_error(R, R_target) - kd * twist[3:]]
            )
            rows.append((w.swing, J, acc - drift))
        for name, weight in (("PELVIS_S", w.pelvis), ("WAIST_R_S", w.torso)):
            _p, R, J, drift = self.frame(name)
            kp, kd = w.orientation_gains
            error = rotation_error(R, targets.orientations[name])
            rows.append((weight, J[3:], kp * error - kd * (J[3:] @ v) - drift[3:]))
        P = np.zeros((nx, nx))
        c = np.zeros(nx)
        for weight, A, b in rows:
            P[:nv, :nv] += weight * (A.T @ A)
            c[:nv] -= weight * (A.T @ b)
        kp, kd = w.posture_gains  # posture: identity rows on the joints
        q_err = self.pin.difference(self.model, self._q, targets.posture)[6:]
        joints = np.arange(6, nv)
        P[joints, joints] += w.posture
        c[6:nv] -= w.posture * (kp * q_err - kd * v[6:])
        P[np.arange(nv), np.arange(nv)] += w.acceleration
        fi = np.arange(nv, nv + 3 * nc)
        P[fi, fi] += w.force
        P[-1, -1] += w.clearance
        # equality: floating-base dynamics
        M, h = np.asarray(data.M), np.asarray(data.nle).copy()
        M = np.triu(M) + np.triu(M, 1).T
        h[6:] += self.damping * v[6:]
        A_eq = np.hstack([M[:6], -Jc[:, :6].T, np.zeros((6, 1))])
        b_eq = -h[:6]
        # inequalities: torques, friction, clearance
        T = np.hstack([M[6:], -Jc[:, 6:].T, np.zeros((nv - 6, 1))])
        G = [T, -T]
        hvec = [self.tau_max - h[6:], self.tau_max + h[6:]]
        G.append(self._friction_rows(friction_frames, nv, nx))
        hvec.append(np.concatenate([np.zeros(4 * nc), -MIN_CORNER_FORCE * np.ones(nc)]))
        clearance = self._clearance_row(targets, stance_poses, nx)
        if clearance is not None:
            G.append(clearance[0])
            hvec.append(clearance[1])
        slack_row = np.zeros((1, nx))
        slack_row[0, -1] = -1.0
        G.append(slack_row)
        hvec.append(np.zeros(1))
        x = self._qp(P, c, np.vstack(G), np.concatenate(hvec), A_eq, b_eq)
        elapsed = time.perf_counter() - start
        if x is None:
            tau = np.clip(h[6:], -self.tau_max, self.tau_max)
            return QPResult(tau, np.zeros(nv), np.zeros((nc, 3)), np.zeros(3), elapsed, False)
        a, f = x[:nv], x[nv : nv + 3 * nc]
        tau = np.clip(T[:, :-1] @ x[:-1] + h[6:], -self.tau_max, self.tau_max)
        com_acc = (Ag[:3] @ a + dhg[:3]) / mass
        return QPResult(tau, a, f.reshape(nc, 3), com_acc, elapsed, True)

    def _qp(self, P, c, G, h, A, b) -> NDArray[np.float64] | None:
        qpsolvers = require("qpsolvers")
        try:
            return qpsolvers.solve_qp(P, c, G, h, A, b, solver=self.solver)
        except Exception:
            return None

    @staticmethod
    def _friction_rows(frames: list[NDArray], nv: int, nx: int) -> NDArray[np.float64]:
        """Friction pyramid (4 rows per corner) then minimum normal force (1 row per corner)."""
        nc = len(frames)
        G = np.zeros((5 * nc, nx))
        for k, R in enumerate(frames):
            t1, t2, n = R[:, 0], R[:, 1], R[:, 2]
            cols = slice(nv + 3 * k, nv + 3 * k + 3)
            G[4 * k + 0, cols] = t1 - FRICTION * n
            G[4 * k + 1, cols] = -t1 - FRICTION * n
            G[4 * k + 2, cols] = t2 - FRICTION * n
            G[4 * k + 3, cols] = -t2 - FRICTION * n
            G[4 * nc + k, cols] = -n
        return G

    def _clearance_row(
        self, targets: Targets, stance_poses: dict, nx: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
        """Swing sole at least :data:`SWING_CLEARANCE` from the stance sole sideways (acceleration level)."""
        if len(stance_poses) != 1 or not targets.swing:
            return None
        p_stance, R_stance = next(iter(stance_poses.values()))
        name = next(iter(targets.swing))
        p, _R, J, drift = self.frame(name)
        lateral = R_stance[:, 1] * (1.0 if name == "l_sole" else -1.0)  # towards the swing side
        distance = float(lateral @ (p - p_stance))
        speed = float(lateral @ (J[:3] @ self._v))
        kp, kd = self.weights.clearance_gains
        # lateral . (J a + drift) + s >= kp (clearance - distance) - kd speed
        row = np.zeros((1, nx))
        row[0, : self.nv] = -(lateral @ J[:3])
        row[0, -1] = -1.0
        rhs = -(kp * (SWING_CLEARANCE - distance) - kd * speed) + float(lateral @ drift[:3])
        return row, np.array([rhs])


__all__ = [
    "CORNER_MARGIN",
    "FRICTION",
    "MIN_CORNER_FORCE",
    "SWING_CLEARANCE",
    "QPResult",
    "Targets",
    "Weights",
    "WholeBodyQP",
    "rotation_error",
    "skew",
    "upright",
]
