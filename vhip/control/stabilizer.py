r"""What the 2D and 3D stabilizers share: validated limits, contact, backend and the rest controls.

At every control cycle a stabilizer builds the frame of Fig. 1 from the
measured CoM state (origin at the contact point :math:`\mathbf{r}_f`,
:math:`\mathbf{e}_z` vertical, :math:`\mathbf{e}_x` the horizontal direction
from the CoM towards :math:`\mathbf{r}_f`), sets up a capture problem,
solves it and extracts the controls (:mod:`vhip.model.frame` has the maths).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from .. import _validation as check
from ..exceptions import ProblemError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..problem.capture_problem import ProblemLimits
from ..solvers import get_backend
from .base import Controller, ControllerLimits

DEFAULT_REST_TOLERANCE = 1e-6
"""Distance [m] and speed [m/s] below which the CoM is at rest at its target (stabilizers)."""


def check_rest_height(limits: ProblemLimits) -> None:
    """Raise unless some target height can be held at rest within the stiffness bounds (lambda z_f = g).

    Raises:
        ProblemError: ``target_height`` whose rest stiffness g / z_f lies outside
            [lambda_min, lambda_max], with the heights that would work.
    """
    g = limits.gravity
    z_lo, z_hi = limits.target_height_range
    lo, hi = g / z_hi, g / z_lo
    if hi < limits.lambda_min or lo > limits.lambda_max:
        shown = f"{z_lo:g} m" if z_lo == z_hi else f"[{z_lo:g}, {z_hi:g}] m"
        raise ProblemError(
            "target_height",
            limits.target_height,
            f"resting at {shown} needs lambda = g / z_f in [{lo:.4g}, {hi:.4g}] s^-2, outside "
            f"[lambda_min, lambda_max] = [{limits.lambda_min:.4g}, {limits.lambda_max:.4g}]: choose z_f in "
            f"[{g / limits.lambda_max:.4g}, {g / limits.lambda_min:.4g}] m or widen the stiffness bounds",
        )


class StabilizerBase(Controller):
    """Validated set-up shared by :class:`Stabilizer2D` and :class:`Stabilizer3D`."""

    def __init__(
        self,
        contact: Contact,
        target_height: float | Sequence[float],
        lambda_min: float,
        lambda_max: float,
        nb_steps: int = 10,
        gravity: float = DEFAULT_GRAVITY,
        solver: str | None = None,
        rest_tolerance: float = DEFAULT_REST_TOLERANCE,
        cop_margin: float = 0.0,
        mass: float | None = None,
        **extra_limits: Any,
    ) -> None:
        if not isinstance(contact, Contact):
            raise ProblemError("contact", contact, "must be a vhip.Contact")
        limits = ProblemLimits(lambda_min, lambda_max, target_height, nb_steps, gravity)
        check_rest_height(limits)
        margin = contact.check_margin(cop_margin)
        self.rest_tolerance = check.real("rest_tolerance", rest_tolerance, low=0.0, unit="m")
        if mass is not None:
            mass = check.positive("mass", mass, unit="kg")
        if solver is not None and not isinstance(solver, str):
            raise ProblemError("solver", solver, "must be a solver name (see vhip.available_solvers) or None")
        self.backend = get_backend(solver)
        self.solver = solver
        self.contact = contact
        self.gravity = limits.gravity
        self.nb_steps = limits.nb_steps
        self.problem_limits = limits
        self.limits = ControllerLimits(
            lambda_min=limits.lambda_min,
            lambda_max=limits.lambda_max,
            target_height_range=limits.target_height_range,
            cop_margin=margin,
            mass=mass,
            **extra_limits,
        )

    @property
    def cop_margin(self) -> float:
        """Distance [m] kept between the CoP and the polygon's edges."""
        return self.limits.cop_margin

    def _rest_lambda(self, height: float) -> float:
        """Stiffness of static equilibrium at ``height`` [m] above the contact point: lambda z = g."""
        return self.gravity / height

    def _rest_omega(self, height: float) -> float:
        return math.sqrt(self.gravity / height)


__all__ = ["DEFAULT_REST_TOLERANCE", "StabilizerBase", "check_rest_height"]
