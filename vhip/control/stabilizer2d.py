r"""Sagittal balance with the CoP fixed at the contact point (Problem 1, Section III-C).

:math:`\omega_i = -\dot{x}_i / x_i` (19), stiffness from (31). The frame of
Fig. 1 and z_bar come from :mod:`vhip.model.frame`.

Problem 1 brings the CoM to rest above the contact point, but a CoP fixed
there cannot hold it: rest is an unstable equilibrium of the pendulum, and
the closed loop diverges again a few seconds later (its height first). Stop
runs at rest (``simulate(..., stop_at_rest=True)``) or hand over to a
controller that moves the CoP (:class:`vhip.control.Stabilizer3D`).
Thread-safe: no state is kept between calls.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from .. import _validation as check
from ..exceptions import NoSolutionFound, StateError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..model.frame import height_above_surface, horizontal_axis, to_frame
from ..problem.diagnosis import Context, diagnose
from ..problem.solution import CaptureSolution
from ..problem.status import STATUS_OF_CODE, Code, SolutionStatus
from ..solvers.dedicated.cycle3d import HEIGHT_TOLERANCE
from .controls import Controls
from .stabilizer import DEFAULT_REST_TOLERANCE, StabilizerBase

DEFAULT_PLANAR_TOLERANCE = 1e-4
"""Largest lateral speed [m/s] of a sagittal state."""


class Stabilizer2D(StabilizerBase):
    r"""Sagittal balance with the CoP fixed at the contact point (Problem 1).

    Args:
        contact: Stance contact; its position is the CoP :math:`\mathbf{r}_f`.
        target_height: Stationary CoM height :math:`z_f` above it [m], or a range.
        lambda_min: Minimum stiffness [s^-2].
        lambda_max: Maximum stiffness [s^-2].
        nb_steps: Grid size N (2 to 1000).
        gravity: Gravity [m s^-2].
        solver: Capture-problem backend (default ``"dedicated"``).
        rest_tolerance: Horizontal distance [m] and speed [m/s] below which
            the CoM is at rest above the contact point.
        planar_tolerance: Largest lateral speed [m/s] of a sagittal state (>= 0).
        mass: Mass [kg]; with it the controls give the contact force.
        friction: Friction coefficient: with the CoP fixed at the contact
            point, the initial force direction :math:`\mathbf{c} - \mathbf{r}_f`
            is fixed too, so a state it cannot hold is rejected (``friction_limit``).
        max_height, min_height: CoM height limits [m] along the plan, checked
            on the exact plan (``height_limit``); None: no limit.
    """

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
        planar_tolerance: float = DEFAULT_PLANAR_TOLERANCE,
        mass: float | None = None,
        friction: float | None = None,
        max_height: float | None = None,
        min_height: float | None = None,
    ) -> None:
        super().__init__(
            contact, target_height, lambda_min, lambda_max, nb_steps, gravity, solver, rest_tolerance, 0.0,
            mass, friction=friction, max_height=max_height, min_height=min_height,
        )  # fmt: skip
        self.planar_tolerance = check.real("planar_tolerance", planar_tolerance, low=0.0, unit="m/s")

    def _limit_status(self, rel: np.ndarray, solution: CaptureSolution) -> SolutionStatus | None:
        """``friction_limit`` or ``height_limit`` when a found plan breaks a robot limit, else None."""
        lim = self.limits
        if lim.friction is not None:
            n = self.contact.normal
            normal = float(rel @ n)
            tangential = max(float(rel @ rel) - normal * normal, 0.0) ** 0.5
            if tangential > lim.friction * normal:
                return SolutionStatus.FRICTION_LIMIT
        if lim.max_height is not None or lim.min_height is not None:
            low, high = solution.height_range
            if (lim.max_height is not None and high > lim.max_height + HEIGHT_TOLERANCE) or (
                lim.min_height is not None and low < lim.min_height - HEIGHT_TOLERANCE
            ):
                return SolutionStatus.HEIGHT_LIMIT
        return None

    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """Controls for the measured CoM position [m] and velocity [m/s].

        Raises:
            StateError: Non-finite state, CoM not above the contact point, state
                not planar, or CoM not moving towards the contact.
            NoSolutionFound: The capture problem is infeasible.
        """
        c = check.vector3("com", com)
        v = check.vector3("comd", comd)
        o = self.contact.position
        n = self.contact.normal
        rx, ry, rz = (float(x) for x in c - o)
        vx, vy, vz = (float(x) for x in v)
        if not height_above_surface(rx, ry, rz, n[0], n[1], n[2]) > 0.0 or not rz > 0.0:
            raise StateError("com", c.tolist(), "CoM must be above the contact surface and the contact point")
        dist = math.hypot(rx, ry)
        tol = self.rest_tolerance
        if dist <= tol and math.sqrt(vx * vx + vy * vy + vz * vz) <= tol:
            lam = self._rest_lambda(rz)  # still, above the contact point: hold the height
            return Controls(
                cop=o,
                lambda_i=lam,
                omega_i=math.sqrt(lam),
                com=c,
                contact=self.contact,
                gravity=self.gravity,
                mass=self.mass,
                at_rest=True,
            )
        if dist <= 1e-12 * max(1.0, rz):
            raise StateError(
                "com",
                c.tolist(),
                "Problem 1 needs the CoM away from the contact point (omega_i = -xdot / x); "
                "Stabilizer3D (--controller 3d) handles a push from right above it",
            )
        ex0, ex1 = horizontal_axis(rx, ry, vx, vy, 0.0)
        xd, yd = to_frame(ex0, ex1, vx, vy)
        if abs(yd) > self.planar_tolerance:
            raise StateError(
                "comd",
                v.tolist(),
                f"lateral velocity {yd:.3g} m/s exceeds planar_tolerance {self.planar_tolerance:g}: "
                "Problem 1 is sagittal; use Stabilizer3D (on the command line: --controller 3d)",
            )
        omega_i = xd / dist  # (19) with x = -dist
        if not omega_i > 0.0:
            raise StateError(
                "comd", v.tolist(), "CoM is not moving towards the contact (Problem 1 needs xdot > 0)"
            )
        problem = self.problem_limits.problem(rz, vz, omega_i, omega_i)
        solution = self.backend.solve(problem)
        status = solution.status if not solution.found else self._limit_status(c - o, solution)
        if status is not None:
            if solution.found:
                message = STATUS_OF_CODE[
                    Code.HEIGHT_LIMIT if status is SolutionStatus.HEIGHT_LIMIT else Code.FRICTION_LIMIT
                ]
                solution = CaptureSolution(problem, status, message[1], self.backend.name)
            lim, (z_lo, z_hi) = self.limits, self.target_height_range
            context = Context(
                height_range=z_lo < z_hi, friction=lim.friction, min_height=lim.min_height,
                max_height=lim.max_height,
            )  # fmt: skip
            raise NoSolutionFound(problem, solution, diagnose(problem, context, status))
        return Controls(
            cop=o,
            lambda_i=solution.lambda_i,
            omega_i=omega_i,
            com=c,
            contact=self.contact,
            gravity=self.gravity,
            mass=self.mass,
            problem=problem,
            solution=solution,
            e_x=(ex0, ex1),
        )


__all__ = ["DEFAULT_PLANAR_TOLERANCE", "Stabilizer2D"]
