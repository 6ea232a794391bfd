r"""The 2D CoM-height-variation controller of Koolen, Posa and Tedrake (Humanoids 2016).

With the CoP fixed at the contact point and the CoM on a path :math:`z = f(x)`,
the quantity :math:`E = \tfrac12 (\dot{x} h)^2 - g \int_0^x \xi h(\xi) d\xi`,
:math:`h = f - x f'`, is conserved; the CoM stops above the CoP at
:math:`z_f = f(0)` iff :math:`E = 0`. A cubic :math:`f(x) = z_f + a_1 x +
a_2 x^2 + a_3 x^3` through the current state (:math:`f(x_0) = z_0`,
:math:`f'(x_0) = \dot{z}_0 / \dot{x}_0`) with :math:`E = 0` is a linear
system; the stiffness then follows from the path: :math:`\lambda = (g +
f''(x_0) \dot{x}_0^2) / h(x_0)`, clamped to the bounds. The motion is taken
in the sagittal plane of Fig. 1 (lateral motion ignored).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ... import _validation as check
from ...exceptions import StateError
from ...model.constants import DEFAULT_GRAVITY
from ...model.contact import Contact
from ...model.frame import to_frame
from ..controls import Controls
from .base import HEIGHT_GAINS, PeerController, clamp


class KoolenController(PeerController):
    r"""2D CoM-height-variation controller of Koolen, Posa and Tedrake (Humanoids 2016).

    Args:
        contact: Stance contact; its position is the fixed CoP.
        target_height: :math:`z_f` [m].
        lambda_min: Minimum stiffness [s^-2].
        lambda_max: Maximum stiffness [s^-2].
        gravity: Gravity [m s^-2].
        rest_distance: Horizontal distance [m] below which a height PD takes over.
        mass: Mass [kg] for the contact force.
    """

    def __init__(
        self,
        contact: Contact,
        target_height: float | Sequence[float],
        lambda_min: float,
        lambda_max: float,
        gravity: float = DEFAULT_GRAVITY,
        rest_distance: float = 1e-4,
        mass: float | None = None,
    ) -> None:
        super().__init__(contact, target_height, lambda_min, lambda_max, gravity, 0.0, mass)
        self.rest_distance = check.nonnegative("rest_distance", rest_distance, unit="m")

    def path_coefficients(self, x0: float, xd0: float, z0: float, zd0: float) -> NDArray[np.float64]:
        """Coefficients (a1, a2, a3) of the cubic path through the state with zero orbital energy.

        Args:
            x0: CoM position along :math:`\\mathbf{e}_x` relative to the contact point [m], non-zero.
            xd0: CoM velocity along :math:`\\mathbf{e}_x` [m/s], non-zero (the path slope is
                :math:`\\dot{z}_0 / \\dot{x}_0`).
            z0: CoM height above the contact point [m].
            zd0: Vertical CoM velocity [m/s].

        Returns:
            The three coefficients, finite.

        Raises:
            StateError: An input that is not a finite real number (booleans and
                strings included), ``xd0 = 0``, ``x0 = 0``, or a state so far out
                that the coefficients leave the float range.
        """
        x0 = check.real("x0", x0, error=StateError, unit="m")
        xd0 = check.real("xd0", xd0, error=StateError, unit="m/s")
        z0 = check.real("z0", z0, error=StateError, unit="m")
        zd0 = check.real("zd0", zd0, error=StateError, unit="m/s")
        if xd0 == 0.0:
            raise StateError("xd0", xd0, "must be non-zero: the path slope at the CoM is zd0 / xd0")
        if x0 == 0.0:
            raise StateError("com", [x0, z0], "no cubic path through this state (CoM at the contact point)")
        g, zf = self.gravity, self.target_height
        # NumPy floats: an overflow gives inf (checked below), not Python's OverflowError
        x, xd, z, zd = (np.float64(v) for v in (x0, xd0, z0, zd0))
        with np.errstate(all="ignore"):
            slope = zd / xd
            h0 = z - x * slope
            # f(x0) = z0;  f'(x0) = slope;  E = 0:
            # 0.5 xd0^2 h0^2 = g (zf x0^2 / 2 - a2 x0^4 / 4 - 2 a3 x0^5 / 5)
            M = np.array(
                [
                    [x, x**2, x**3],
                    [1.0, 2 * x, 3 * x**2],
                    [0.0, g * x**4 / 4, 2 * g * x**5 / 5],
                ]
            )
            rhs = np.array([z - zf, slope, g * zf * x**2 / 2 - 0.5 * xd**2 * h0**2])
            if not (np.all(np.isfinite(M)) and np.all(np.isfinite(rhs))):
                raise StateError(
                    "state", [x0, xd0, z0, zd0], "no cubic path through it (values beyond the float range)"
                )
            try:
                coefficients = np.linalg.solve(M, rhs)
            except np.linalg.LinAlgError:
                raise StateError(
                    "com", [x0, z0], "no cubic path through this state (CoM at the contact point)"
                ) from None
        if not np.all(np.isfinite(coefficients)):
            raise StateError(
                "state",
                [x0, xd0, z0, zd0],
                "no finite cubic path through it (ill-conditioned: the CoM is too near the contact point)",
            )
        return coefficients

    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """CoP [m] (the contact point) and stiffness [s^-2] for the measured CoM state."""
        c, v = self._state(com, comd)
        rel = c - self.contact.position
        ex0, ex1 = self._e_x(c, v)
        x0, _ = to_frame(ex0, ex1, rel[0], rel[1])  # CoM behind the CoP: x0 < 0
        xd0, _ = to_frame(ex0, ex1, v[0], v[1])
        cop = self.contact.position.copy()
        if abs(x0) < self.rest_distance or xd0 <= 0.0:
            lam = self._height_stiffness(c, v, cop, *HEIGHT_GAINS)
            return self._controls(cop, lam, self.omega, c, v)
        z0, zd0 = rel[2], v[2]
        _, a2, a3 = self.path_coefficients(x0, xd0, z0, zd0)
        slope = zd0 / xd0
        h0 = z0 - x0 * slope
        curvature = 2 * a2 + 6 * a3 * x0
        lam = (self.gravity + curvature * xd0**2) / h0 if h0 > 0 else self.lambda_max
        lam = clamp(lam, self.lambda_min, self.lambda_max)
        return self._controls(cop, lam, math.sqrt(lam), c, v)


__all__ = ["KoolenController"]
