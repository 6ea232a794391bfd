"""The controller contract: what every balance controller (stabilizers and peers) exposes.

A controller has a stance contact, gravity, the limits it plans within
(:class:`ControllerLimits`), and ``compute(com, comd) -> Controls``.
:func:`vhip.simulate` and the comparisons use nothing else.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model.contact import Contact
from .controls import Controls


class ControllerLimits(NamedTuple):
    """The bounds a controller's outputs respect.

    Attributes:
        lambda_min: Smallest stiffness returned [s^-2].
        lambda_max: Largest stiffness returned [s^-2].
        target_height_range: Stationary CoM heights above the contact point [m] (equal for a fixed one).
        cop_margin: Distance [m] kept between the CoP and the polygon's edges.
        friction: Friction coefficient the contact force respects (None: unconstrained).
        min_height: Lowest CoM height above the contact point along the plan [m] (None: unconstrained).
        max_height: Highest CoM height above the contact point along the plan [m] (None: unconstrained).
        mass: Mass [kg] for contact forces (None: no force).
    """

    lambda_min: float
    lambda_max: float
    target_height_range: tuple[float, float]
    cop_margin: float = 0.0
    friction: float | None = None
    min_height: float | None = None
    max_height: float | None = None
    mass: float | None = None


class Controller(ABC):
    """Base of every balance controller.

    Subclasses set ``contact``, ``gravity`` and ``limits`` and implement
    :meth:`compute`.
    """

    contact: Contact
    gravity: float
    limits: ControllerLimits

    @abstractmethod
    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """Controls for the measured CoM position [m] and velocity [m/s] (world frame).

        Raises:
            vhip.StateError: A state the controller cannot act on.
            vhip.NoSolutionFound: No plan exists (stabilizers).
        """

    @property
    def target_height_range(self) -> tuple[float, float]:
        """Stationary CoM heights above the contact point [m]."""
        return self.limits.target_height_range

    @property
    def target_height(self) -> float:
        """Nominal stationary CoM height above the contact point [m] (the middle of a range)."""
        z_lo, z_hi = self.limits.target_height_range
        return 0.5 * (z_lo + z_hi)

    @property
    def lambda_min(self) -> float:
        """Smallest stiffness [s^-2]."""
        return self.limits.lambda_min

    @property
    def lambda_max(self) -> float:
        """Largest stiffness [s^-2]."""
        return self.limits.lambda_max

    @property
    def mass(self) -> float | None:
        """Mass [kg], or None."""
        return self.limits.mass

    def rest_point(self) -> NDArray[np.float64]:
        """CoM rest point above the contact point at the nominal target height [m]."""
        return self.contact.position + np.array([0.0, 0.0, self.target_height])


__all__ = ["Controller", "ControllerLimits"]
