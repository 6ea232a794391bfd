r"""LIPM capture-point feedback at constant height (Sugihara 2009; Morisawa et al. 2012).

CoP :math:`\mathbf{r} = \mathbf{r}_f + k (\boldsymbol{\xi} - \mathbf{r}_f)`
with the capture point :math:`\boldsymbol{\xi} = \mathbf{c} + \dot{\mathbf{c}}
/ \omega`, :math:`\omega = \sqrt{g / z_f}`, clamped to the polygon; the
stiffness holds the height with a PD.
"""

from __future__ import annotations

from collections.abc import Sequence

from numpy.typing import ArrayLike

from ... import _validation as check
from ...model.constants import DEFAULT_GRAVITY
from ...model.contact import Contact
from ..controls import Controls
from ..stabilizer import DEFAULT_COP_MARGIN
from .base import HEIGHT_GAINS, PeerController


class CapturePointController(PeerController):
    r"""LIPM capture-point feedback at constant height.

    Args:
        contact: Stance contact.
        target_height: CoM height :math:`z_f` kept above the contact point [m].
        lambda_min: Minimum stiffness [s^-2].
        lambda_max: Maximum stiffness [s^-2].
        gravity: Gravity [m s^-2].
        gain: Capture-point gain :math:`k > 1` (the paper's k of Eq. 48).
        height_gains: PD gains (stiffness [s^-2], damping [s^-1]) of the height loop.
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
        gain: float = 2.0,
        height_gains: tuple[float, float] = HEIGHT_GAINS,
        cop_margin: float = DEFAULT_COP_MARGIN,
        mass: float | None = None,
    ) -> None:
        super().__init__(contact, target_height, lambda_min, lambda_max, gravity, cop_margin, mass)
        self.gain = check.real("gain", gain, low=1.0, high=100.0, strict_low=True)
        self.height_gains = tuple(check.array("height_gains", height_gains, (2,)).tolist())

    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """CoP [m] and stiffness [s^-2] for the measured CoM position [m] and velocity [m/s]."""
        c, v = self._state(com, comd)
        xi = c[:2] + v[:2] / self.omega
        rf = self.contact.position[:2]
        cop = self._cop_from_horizontal(self.gain * (xi - rf))
        lam = self._height_stiffness(c, v, cop, *self.height_gains)
        return self._controls(cop, lam, self.omega, c, v)


__all__ = ["CapturePointController"]
