"""What the peer controllers share: validated limits, the CoP clamp and the height loop."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ... import _validation as check
from ...exceptions import ProblemError, StateError
from ...model.constants import DEFAULT_GRAVITY
from ...model.contact import Contact
from ...model.frame import height_above_surface, horizontal_axis, lift_onto_plane
from ...problem.capture_problem import ProblemLimits
from ..base import Controller, ControllerLimits
from ..controls import Controls
from ..stabilizer import DEFAULT_COP_MARGIN, check_rest_height

HEIGHT_GAINS = (40.0, 12.0)
"""PD gains (stiffness [s^-2], damping [s^-1]) of the peers' height loops."""

FRAME_TOLERANCE = 1e-9
"""Horizontal distance [m] under which the peers take e_x along the velocity."""


def clamp(value: float, low: float, high: float) -> float:
    """``value`` clipped into ``[low, high]``."""
    return min(max(value, low), high)


class PeerController(Controller):
    """Contact, limits and helpers shared by the peer controllers.

    Args:
        contact: Stance contact.
        target_height: Stationary CoM height above the contact point [m].
        lambda_min: Minimum stiffness [s^-2].
        lambda_max: Maximum stiffness [s^-2].
        gravity: Gravity [m s^-2].
        cop_margin: Distance [m] kept between the CoP and the polygon's edges (default 5 mm).
        mass: Mass [kg] for the contact force (None: no force).
    """

    def __init__(
        self,
        contact: Contact,
        target_height: float | Sequence[float],
        lambda_min: float,
        lambda_max: float,
        gravity: float = DEFAULT_GRAVITY,
        cop_margin: float = DEFAULT_COP_MARGIN,
        mass: float | None = None,
    ) -> None:
        if not isinstance(contact, Contact):
            raise ProblemError("contact", contact, "must be a vhip.Contact")
        limits = ProblemLimits(lambda_min, lambda_max, target_height, 10, gravity)
        if limits.target_height_range[0] != limits.target_height_range[1]:
            raise ProblemError("target_height", target_height, "peer controllers take one height [m]")
        check_rest_height(limits)
        margin = contact.check_margin(cop_margin)
        if mass is not None:
            mass = check.real("mass", mass, low=0.0, high=1e5, strict_low=True, unit="kg")
        self.contact = contact
        self.gravity = limits.gravity
        self.limits = ControllerLimits(
            lambda_min=limits.lambda_min,
            lambda_max=limits.lambda_max,
            target_height_range=limits.target_height_range,
            cop_margin=margin,
            mass=mass,
        )
        self.omega = math.sqrt(self.gravity / self.target_height)

    def _state(self, com: ArrayLike, comd: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        c, v = check.vector3("com", com), check.vector3("comd", comd)
        rel = c - self.contact.position
        n = self.contact.normal
        if not height_above_surface(rel[0], rel[1], rel[2], n[0], n[1], n[2]) > 0.0:
            raise StateError("com", c.tolist(), "CoM must be above the contact surface")
        return c, v

    def _cop_from_horizontal(self, horizontal: NDArray[np.float64]) -> NDArray[np.float64]:
        """CoP on the plane above/below a horizontal offset from the contact point, clamped in the polygon."""
        n = self.contact.normal
        lift = lift_onto_plane(horizontal[0], horizontal[1], n[0], n[1], n[2])
        return self._clamp(self.contact.position + np.array([horizontal[0], horizontal[1], lift]))

    def _clamp(self, point: NDArray[np.float64]) -> NDArray[np.float64]:
        """Closest point of the polygon shrunk by the CoP margin (on the plane) to ``point``."""
        return self.contact.project_inside(point, self.cop_margin)

    @property
    def cop_margin(self) -> float:
        """Distance [m] kept between the CoP and the polygon's edges."""
        return self.limits.cop_margin

    def _e_x(self, c: NDArray[np.float64], v: NDArray[np.float64]) -> tuple[float, float]:
        rel = c - self.contact.position
        return horizontal_axis(rel[0], rel[1], v[0], v[1], FRAME_TOLERANCE)

    def _height_stiffness(self, c: NDArray, v: NDArray, cop: NDArray, kz: float, dz: float) -> float:
        """Stiffness giving the vertical acceleration of a height PD, clamped to the bounds."""
        height = c[2] - cop[2]
        target = self.contact.position[2] + self.target_height
        accel = -kz * (c[2] - target) - dz * v[2]
        return clamp((self.gravity + accel) / height, self.lambda_min, self.lambda_max)

    def _controls(self, cop: NDArray, lambda_i: float, omega_i: float, c: NDArray, v: NDArray) -> Controls:
        if not (np.all(np.isfinite(cop)) and math.isfinite(lambda_i) and math.isfinite(omega_i)):
            raise StateError("com", c.tolist(), "the controller has no finite output for this state")
        return Controls(
            cop=cop,
            lambda_i=lambda_i,
            omega_i=omega_i,
            com=c,
            contact=self.contact,
            gravity=self.gravity,
            mass=self.mass,
            e_x=self._e_x(c, v),
        )


__all__ = ["FRAME_TOLERANCE", "HEIGHT_GAINS", "PeerController", "clamp"]
