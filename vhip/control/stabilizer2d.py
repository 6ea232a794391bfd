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

from numpy.typing import ArrayLike

from .. import _validation as check
from ..exceptions import NoSolutionFound, StateError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..model.frame import height_above_surface, horizontal_axis, to_frame
from ..problem.diagnosis import Context, diagnose
from .controls import Controls
from .stabilizer import DEFAULT_REST_TOLERANCE, StabilizerBase

DEFAULT_PLANAR_TOLERANCE = 1e-6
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
    ) -> None:
        super().__init__(
            contact,
            target_height,
            lambda_min,
            lambda_max,
            nb_steps,
            gravity,
            solver,
            rest_tolerance,
            0.0,
            mass,
        )
        self.planar_tolerance = check.real("planar_tolerance", planar_tolerance, low=0.0, unit="m/s")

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
                "Stabilizer3D handles a push from right above it",
            )
        ex0, ex1 = horizontal_axis(rx, ry, vx, vy, 0.0)
        xd, yd = to_frame(ex0, ex1, vx, vy)
        if abs(yd) > self.planar_tolerance:
            raise StateError(
                "comd",
                v.tolist(),
                f"lateral velocity {yd:.3g} m/s exceeds planar_tolerance {self.planar_tolerance:g}: "
                "Problem 1 is sagittal; use Stabilizer3D",
            )
        omega_i = xd / dist  # (19) with x = -dist
        if not omega_i > 0.0:
            raise StateError(
                "comd", v.tolist(), "CoM is not moving towards the contact (Problem 1 needs xdot > 0)"
            )
        problem = self.problem_limits.problem(rz, vz, omega_i, omega_i)
        solution = self.backend.solve(problem)
        if not solution.found:
            z_lo, z_hi = self.target_height_range
            raise NoSolutionFound(problem, solution, diagnose(problem, Context(height_range=z_lo < z_hi)))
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
