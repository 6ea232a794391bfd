r"""3D DCM / VRP proportional feedback (Englsberger, Ott and Albu-Schaeffer, T-RO 2015).

:math:`\mathbf{v} = \boldsymbol{\xi} + (k / \omega)(\boldsymbol{\xi} -
\boldsymbol{\xi}_d)`, force :math:`\omega^2 (\mathbf{c} - \mathbf{v})`,
realised by the stiffness and CoP whose line of action meets the contact
plane (lambda from the contact normal), then clamped.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ... import _validation as check
from ...model.constants import DEFAULT_GRAVITY
from ...model.contact import Contact
from ..controls import Controls
from ..stabilizer import DEFAULT_COP_MARGIN
from .base import PeerController, clamp

MAX_GAIN = 1000.0
"""Largest DCM feedback gain accepted [s^-1] (a time constant of 1 ms)."""


class DCMController(PeerController):
    r"""3D DCM / VRP proportional feedback (Englsberger et al., T-RO 2015).

    Args:
        contact: Stance contact.
        target_height: Height :math:`\Delta z = z_f` of the VRP above the CoP [m].
        lambda_min: Minimum stiffness [s^-2].
        lambda_max: Maximum stiffness [s^-2].
        gravity: Gravity [m s^-2].
        gain: DCM feedback gain :math:`k > 0` [s^-1]: :math:`\dot{\boldsymbol{\xi}} =
            -k (\boldsymbol{\xi} - \boldsymbol{\xi}_d)` when nothing saturates.
        cop_margin: Distance [m] kept between the CoP and the polygon's edges.
        mass: Mass [kg] for the contact force.
    """

    def __init__(
        self,
        contact: Contact,
        target_height: float | Sequence[float],
        lambda_min: float,
        lambda_max: float,
        gravity: float = DEFAULT_GRAVITY,
        gain: float = 3.0,
        cop_margin: float = DEFAULT_COP_MARGIN,
        mass: float | None = None,
    ) -> None:
        super().__init__(contact, target_height, lambda_min, lambda_max, gravity, cop_margin, mass)
        self.gain = check.real("gain", gain, low=0.0, high=MAX_GAIN, strict_low=True, unit="s^-1")

    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """CoP [m] and stiffness [s^-2] for the measured CoM position [m] and velocity [m/s]."""
        c, v = self._state(com, comd)
        w = self.omega
        xi = c + v / w
        xi_d = self.rest_point()
        vrp = xi + (self.gain / w) * (xi - xi_d)
        force = w * w * (c - vrp) + np.array([0.0, 0.0, self.gravity])  # lambda (c - r)
        n = self.contact.normal
        rel = c - self.contact.position
        lam = clamp(float(force @ n) / float(rel @ n), self.lambda_min, self.lambda_max)
        offset = rel - force / lam  # on the contact plane by construction (before clamping)
        offset -= (offset @ n) * n
        cop = self._clamp(self.contact.position + offset)
        return self._controls(cop, lam, w, c, v)


__all__ = ["MAX_GAIN", "DCMController"]
