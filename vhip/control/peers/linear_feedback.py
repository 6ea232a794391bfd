r"""VHIP linear feedback (Caron, "Biped stabilization by linear feedback of the variable-height inverted
pendulum model", ICRA 2020): best-effort pole placement of the 4D DCM :math:`(\boldsymbol{\xi}, \omega)`.

Written from the equations of the paper's public implementation (vhip_light's ``VHIPQPBalancer``,
checked against its outputs in the tests). All vectors are in the world frame. The reference is the
static equilibrium at the target height above the contact point: :math:`\mathbf{c}_d`,
:math:`\lambda_d = g / \bar{z}_d`, :math:`\omega_d = \sqrt{\lambda_d}`, the CoP :math:`\mathbf{r}_d`
below :math:`\mathbf{c}_d` on the contact plane, :math:`\boldsymbol{\xi}_d = \boldsymbol{\nu}_d =
\mathbf{c}_d`. With :math:`\boldsymbol{\xi} = \mathbf{c} + \dot{\mathbf{c}} / \omega`,
:math:`\dot{\omega} = \omega^2 - \lambda` and the VRP :math:`\boldsymbol{\nu} = \mathbf{r} - \mathbf{g}
/ \lambda`, the linearised closed loop places both poles at :math:`\omega_d (1 - k)`:

.. math::

    \Delta \dot{\boldsymbol{\xi}} = \frac{\lambda_d}{\omega_d} ((1 - k) \Delta \boldsymbol{\xi} +
    \boldsymbol{\sigma}), \qquad \Delta \dot{\omega} = \omega_d (1 - k) \Delta \omega

with a slack :math:`\boldsymbol{\sigma}` ("best effort") in a QP over :math:`x = (\Delta
\boldsymbol{\xi}, \Delta \omega, \Delta \mathbf{r}, \Delta \lambda, \boldsymbol{\sigma})`:

* equalities: :math:`-k \Delta \boldsymbol{\xi} + T \Delta \mathbf{r} + (\mathbf{r}_d -
  \boldsymbol{\xi}_d) \Delta \lambda / \lambda_d + \boldsymbol{\sigma} = 0`; :math:`\Delta
  \boldsymbol{\xi} + \dot{\mathbf{c}} \Delta \omega / \omega_d^2 = \Delta \mathbf{c} + \Delta
  \dot{\mathbf{c}} / \omega_d`; :math:`\omega_d (1 + k) \Delta \omega = \Delta \lambda`
  (:math:`T` the contact's tangent axes, :math:`\Delta \mathbf{r}` in the contact frame);
* inequalities: the CoP in the polygon (shrunk by the margin), :math:`\lambda` and :math:`\omega =
  \omega_d + \Delta \omega` in their bounds, and the DCM height :math:`1.5\, dt` ahead,
  :math:`\xi_{d,z} + (1 + a (1 - k)) \Delta \xi_z + a \sigma_z` with :math:`a = 1.5 \lambda_d dt /
  \omega_d`, within bounds;
* cost :math:`\tfrac12 x^T P x`, :math:`P = \mathrm{diag}(10^{-6} \times 7, 1, 1, 10^{-3})`.

The controls are :math:`\mathbf{r} = \mathbf{r}_d + T \Delta \mathbf{r}`, :math:`\lambda = \lambda_d +
\Delta \lambda`, :math:`\omega = \omega_d + \Delta \omega`. A state whose QP is infeasible (the DCM
about to leave its height bounds) raises :class:`vhip.StateError`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ... import _validation as check
from ...exceptions import ProblemError, StateError
from ...model.constants import DEFAULT_GRAVITY
from ...model.contact import Contact
from ..controls import Controls
from ..stabilizer import DEFAULT_COP_MARGIN
from .base import PeerController
from .small_qp import solve_qp

#: Weights of the QP's cost on (Delta xi (3), Delta omega, Delta r (2), Delta lambda, sigma (3))
WEIGHTS = (1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1.0, 1.0, 1e-3)
#: Look-ahead of the DCM-height constraint, in control periods
LOOK_AHEAD = 1.5


class LinearFeedbackController(PeerController):
    r"""VHIP linear feedback of the 4D DCM (Caron, ICRA 2020), as a small QP.

    Args:
        contact: Stance contact.
        target_height: Height of the reference CoM above the contact point [m].
        lambda_min: Minimum stiffness [s^-2].
        lambda_max: Maximum stiffness [s^-2].
        gravity: Gravity [m s^-2].
        gain: Feedback gain :math:`k > 1` (closed-loop poles :math:`\omega_d (1 - k)`; the paper's 3).
        dcm_height_bounds: Bounds [m] on the DCM height above the contact point, 1.5 control
            periods ahead (default :math:`(0.625, 1.25) z_f`, the paper's 0.5 and 1.0 m for 0.8 m).
        dt: Control period [s] of the look-ahead (the paper's 0.03 s).
        cop_margin: Distance [m] kept between the CoP and the polygon's edges.
        mass: Mass [kg] for the contact force.
        reference: Reference CoM [m] (default: ``target_height`` above the contact point).
    """

    def __init__(
        self,
        contact: Contact,
        target_height: float | Sequence[float],
        lambda_min: float,
        lambda_max: float,
        gravity: float = DEFAULT_GRAVITY,
        gain: float = 3.0,
        dcm_height_bounds: Sequence[float] | None = None,
        dt: float = 0.03,
        cop_margin: float = DEFAULT_COP_MARGIN,
        mass: float | None = None,
        reference: ArrayLike | None = None,
    ) -> None:
        super().__init__(contact, target_height, lambda_min, lambda_max, gravity, cop_margin, mass)
        self.gain = check.real("gain", gain, low=1.0, high=100.0, strict_low=True)
        self.dt = check.positive("dt", dt, unit="s")
        z_f = self.target_height
        bounds = (0.625 * z_f, 1.25 * z_f) if dcm_height_bounds is None else dcm_height_bounds
        low, high = check.array("dcm_height_bounds", bounds, (2,))
        if not low < high:
            raise ProblemError("dcm_height_bounds", [low, high], "need low < high [m]")
        self.dcm_height_bounds = (float(low), float(high))
        p, n = contact.position, contact.normal
        c_d = (
            p + np.array([0.0, 0.0, z_f])
            if reference is None
            else check.vector3("reference", reference, error=ProblemError)
        )
        height = float((c_d - p) @ n) / n[2]  # z_bar of the reference (Eq. 7)
        if not height > 0.0:
            raise ProblemError("reference", c_d.tolist(), "must be above the contact surface")
        self.c_d = c_d
        self.lambda_d = self.gravity / height
        self.omega_d = math.sqrt(self.lambda_d)
        self.r_d = c_d - np.array([0.0, 0.0, height])  # vertical projection onto the plane
        self._T = contact.rotation[:, :2]
        self._q_d = self._T.T @ (self.r_d - p)

    def _qp(self, c: NDArray[np.float64], v: NDArray[np.float64]) -> tuple[list, list, list, list]:
        k, w_d, l_d = self.gain, self.omega_d, self.lambda_d
        A = np.zeros((7, 10))
        b = np.zeros(7)
        A[0:3, 0:3] = -k * np.eye(3)
        A[0:3, 4:6] = self._T
        A[0:3, 6] = (self.r_d - self.c_d) / l_d
        A[0:3, 7:10] = np.eye(3)
        A[3:6, 0:3] = np.eye(3)
        A[3:6, 3] = v / (w_d * w_d)
        b[3:6] = (c - self.c_d) + v / w_d
        A[6, 3] = w_d * (1.0 + k)
        A[6, 6] = -1.0
        poly, limit = self.contact.halfspace
        a = LOOK_AHEAD * l_d * self.dt / w_d
        xi_z = self.c_d[2] - self.contact.position[2]
        rows, rhs = [], []
        for row, bound in zip(poly, limit - self.cop_margin, strict=True):
            g = np.zeros(10)
            g[4:6] = row
            rows.append(g)
            rhs.append(bound - row @ self._q_d)
        for sign, (lam, w) in ((1.0, (self.lambda_max, math.sqrt(self.lambda_max))),
                               (-1.0, (self.lambda_min, math.sqrt(self.lambda_min)))):  # fmt: skip
            g = np.zeros(10)
            g[6] = sign
            rows.append(g)
            rhs.append(sign * (lam - l_d))
            g = np.zeros(10)
            g[3] = sign
            rows.append(g)
            rhs.append(sign * (w - w_d))
        for sign, bound in ((1.0, self.dcm_height_bounds[1]), (-1.0, self.dcm_height_bounds[0])):
            g = np.zeros(10)
            g[2] = sign * (1.0 + a * (1.0 - k))
            g[9] = sign * a
            rows.append(g)
            rhs.append(sign * (bound - xi_z))
        return A, b, np.array(rows), np.array(rhs)

    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """CoP [m] and stiffness [s^-2] for the measured CoM position [m] and velocity [m/s]."""
        c, v = self._state(com, comd)
        A, b, G, h = self._qp(c, v)
        x = solve_qp(np.diag(WEIGHTS), np.zeros(10), A, b, G, h)
        if x is None:
            raise StateError(
                "comd", v.tolist(), "the linear-feedback QP is infeasible (the DCM leaves its height bounds)"
            )
        cop = self.r_d + self._T @ x[4:6]
        return self._controls(cop, self.lambda_d + x[6], self.omega_d + x[3], c, v)


__all__ = ["LOOK_AHEAD", "WEIGHTS", "LinearFeedbackController"]
