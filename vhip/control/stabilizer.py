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

from .. import _validation as check
from ..exceptions import ProblemError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..problem.capture_problem import ProblemLimits
from ..solvers import get_backend
from .base import Controller, ControllerLimits

DEFAULT_REST_TOLERANCE = 1e-6
"""Distance [m] and speed [m/s] below which the CoM is at rest at its target (stabilizers)."""

DEFAULT_COP_MARGIN = 0.005
"""Distance [m] the 3D stabilizer and the peers keep between the CoP and the polygon's edges by default."""


def check_robot_limits(
    limits: ProblemLimits,
    contact: Contact,
    friction: float | None,
    min_height: float | None,
    max_height: float | None,
) -> tuple[float | None, float | None, float | None]:
    """Validated friction coefficient and CoM height limits [m] (None: unconstrained).

    At rest the contact force is vertical, so resting on a contact tilted by
    :math:`\\theta` needs :math:`\\mu \\geq \\tan \\theta`.

    Raises:
        ProblemError: A friction coefficient that is not > 0 and finite or too
            small to rest on the contact, or height limits that exclude the
            target height (naming the field and the bound).
    """
    if friction is not None:
        friction = check.real("friction", friction, low=0.0, strict_low=True)
        n = contact.normal
        slope = math.hypot(n[0], n[1]) / n[2]
        if friction < slope:
            raise ProblemError(
                "friction",
                friction,
                f"must be >= {slope:.3g}: resting on this contact, tilted by "
                f"{math.degrees(math.atan(slope)):.1f} deg, needs a vertical force within the friction cone",
            )
    z_lo, z_hi = limits.target_height_range
    if max_height is not None:
        max_height = check.real("max_height", max_height, unit="m")  # heights: z_bar, like target_height
        if max_height < z_hi:
            raise ProblemError("max_height", max_height, f"must be >= the target height {z_hi:g} m")
    if min_height is not None:
        min_height = check.real("min_height", min_height, low=0.0, unit="m")
        if min_height > z_lo:
            raise ProblemError("min_height", min_height, f"must be <= the target height {z_lo:g} m")
    return friction, min_height, max_height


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
        friction: float | None = None,
        min_height: float | None = None,
        max_height: float | None = None,
    ) -> None:
        if not isinstance(contact, Contact):
            raise ProblemError("contact", contact, "must be a vhip.Contact")
        limits = ProblemLimits(lambda_min, lambda_max, target_height, nb_steps, gravity)
        check_rest_height(limits)
        friction, min_height, max_height = check_robot_limits(
            limits, contact, friction, min_height, max_height
        )
        margin = contact.check_margin(cop_margin)
        self.rest_tolerance = check.real("rest_tolerance", rest_tolerance, low=0.0, high=0.1, unit="m")
        if mass is not None:
            mass = check.real("mass", mass, low=0.0, high=1e5, strict_low=True, unit="kg")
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
            friction=friction,
            min_height=min_height,
            max_height=max_height,
            mass=mass,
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


__all__ = [
    "DEFAULT_COP_MARGIN",
    "DEFAULT_REST_TOLERANCE",
    "StabilizerBase",
    "check_rest_height",
    "check_robot_limits",
]
