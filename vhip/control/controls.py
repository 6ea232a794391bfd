r"""What a controller returns each cycle: :class:`Controls` (immutable, built by keyword).

The robot's lower-level controllers take the CoP :math:`\mathbf{r}` and the
stiffness :math:`\lambda_i`; a torque-controlled whole-body controller takes
the CoM acceleration of Eq. (1), :math:`\ddot{\mathbf{c}} = \lambda_i
(\mathbf{c} - \mathbf{r}) + \mathbf{g}`, and, given a mass :math:`m`, the
contact force :math:`\mathbf{f} = m \lambda_i (\mathbf{c} - \mathbf{r}) =
m (\ddot{\mathbf{c}} - \mathbf{g})`.
"""

from __future__ import annotations

import math
import numbers
import warnings
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ProblemError
from ..model.contact import Contact
from ..model.frame import friction_ratio
from ..problem.capture_problem import CaptureProblem
from ..problem.solution import CaptureSolution
from ..problem.status import STATUS_OF_CODE


class Touchdown(NamedTuple):
    r"""A support switch within a control cycle (a stepping controller's swing foot lands).

    From ``time`` after the start of the cycle until its end the CoP is ``cop``
    on ``contact``, with the same stiffness :math:`\lambda_i`; the next cycle
    starts on ``contact``.

    Attributes:
        time: Time of the touchdown after the start of the cycle [s], in (0, dt).
        contact: The landing contact.
        cop: The CoP after the touchdown [m], world frame, on ``contact``.
    """

    time: float
    contact: Contact
    cop: NDArray[np.float64]


#: How far [m] a touchdown's CoP may lie off its landing contact (surface or polygon).
TOUCHDOWN_TOLERANCE = 1e-6


def _checked_touchdown(touchdown: Any) -> Touchdown:
    """A :class:`Touchdown` with a finite positive time, a Contact and a CoP on it."""
    if not isinstance(touchdown, Touchdown):
        raise ProblemError("touchdown", touchdown, "must be a vhip.control.Touchdown or None")
    is_real = isinstance(touchdown.time, numbers.Real) and not isinstance(touchdown.time, bool)
    time = float(touchdown.time) if is_real else math.nan
    if not (math.isfinite(time) and time > 0.0):
        raise ProblemError("touchdown.time", touchdown.time, "must be a finite time > 0 [s]")
    if not isinstance(touchdown.contact, Contact):
        raise ProblemError("touchdown.contact", touchdown.contact, "must be a vhip.Contact")
    try:
        cop = np.array(touchdown.cop, dtype=float)
    except (TypeError, ValueError):
        cop = np.full(1, math.nan)
    if cop.shape != (3,) or not np.isfinite(cop).all():
        raise ProblemError("touchdown.cop", touchdown.cop, "must be a finite 3-vector [m]")
    contact = touchdown.contact
    if abs(contact.height_above(cop)) > TOUCHDOWN_TOLERANCE or contact.margin(cop) < -TOUCHDOWN_TOLERANCE:
        raise ProblemError(
            "touchdown.cop",
            cop.tolist(),
            f"must lie on the landing contact (within {TOUCHDOWN_TOLERANCE:g} m)",
        )
    cop.setflags(write=False)
    return Touchdown(time, touchdown.contact, cop)


def frame_rows(e_x0: float, e_x1: float) -> NDArray[np.float64]:
    r"""Rows :math:`\mathbf{e}_x, \mathbf{e}_y, \mathbf{e}_z` of Fig. 1 from :math:`\mathbf{e}_x`."""
    return np.array([[e_x0, e_x1, 0.0], [-e_x1, e_x0, 0.0], [0.0, 0.0, 1.0]])


def _frozen(values: Any) -> NDArray[np.float64]:
    arr = np.array(values, dtype=float)
    arr.setflags(write=False)
    return arr


class Controls:
    r"""Output of one control cycle (read-only; build it with keywords).

    Args:
        cop: CoP :math:`\mathbf{r}` in the world frame, on the contact surface [m].
        lambda_i: Leg stiffness :math:`\lambda_i` to apply [s^-2] (Eqs. 31, 47).
        omega_i: Initial damping :math:`\omega_i` of the plan [s^-1].
        com: CoM position [m] the controls were computed for.
        contact: The contact the CoP lies on.
        gravity: :math:`g` [m s^-2].
        mass: Mass [kg] for :attr:`contact_force` (None: no force).
        cop_gain: CoP gain k of a 3D plan (None otherwise).
        at_rest: True when these are the rest controls (no problem solved).
        problem: The capture problem that was solved, if any.
        solution: Its solution, if any.
        e_x: Horizontal components of :math:`\mathbf{e}_x` (frame of Fig. 1).
        fallback: Why these controls are a fallback action rather than a plan.
        touchdown: A support switch within this cycle (:class:`Touchdown`), or None.
    """

    __slots__ = (
        "_acc",
        "_at_rest",
        "_contact",
        "_cop",
        "_cop_gain",
        "_cycle",
        "_ex",
        "_fallback",
        "_gravity",
        "_lambda",
        "_mass",
        "_omega",
        "_owner",
        "_plan",
        "_problem",
        "_solution",
        "_solve_time",
        "_touchdown",
    )

    def __init__(
        self,
        *,
        cop: Any,
        lambda_i: float,
        omega_i: float,
        com: Any,
        contact: Contact,
        gravity: float,
        mass: float | None = None,
        cop_gain: float | None = None,
        at_rest: bool = False,
        problem: CaptureProblem | None = None,
        solution: CaptureSolution | None = None,
        e_x: tuple[float, float] = (1.0, 0.0),
        fallback: str | None = None,
        touchdown: Touchdown | None = None,
    ) -> None:
        self._cop = _frozen(cop)
        self._lambda = float(lambda_i)
        self._omega = float(omega_i)
        acc = self._lambda * (np.asarray(com, dtype=float) - self._cop)
        acc[2] -= float(gravity)
        self._acc = _frozen(acc)
        self._contact = contact
        self._mass = mass
        self._gravity = float(gravity)
        self._cop_gain = cop_gain
        self._at_rest = bool(at_rest)
        self._problem = problem
        self._solution = solution
        self._ex = (float(e_x[0]), float(e_x[1]))
        self._fallback = fallback
        self._owner = self._cycle = self._plan = None
        self._solve_time = solution.solve_time if solution is not None else 0.0
        if touchdown is not None:
            touchdown = _checked_touchdown(touchdown)
        self._touchdown = touchdown

    @classmethod
    def _from_cycle(
        cls, owner: Any, cycle: Any, plan: NDArray[np.float64] | None, at_rest: bool, solve_time: float = 0.0
    ) -> Controls:
        """Fast constructor for the control-loop hot path of a stabilizer.

        ``cycle`` is a :class:`vhip.solvers.dedicated.cycle3d.CycleResult`;
        ``owner`` (the stabilizer) has ``contact``, ``mass`` and builds the
        problem and solution on first access (``_cycle_problem``,
        ``_cycle_solution``).
        """
        self = cls.__new__(cls)
        cop = np.array((cycle.cop_x, cycle.cop_y, cycle.cop_z))
        cop.setflags(write=False)
        self._cop = cop
        self._lambda = cycle.lambda_i
        self._omega = cycle.omega_i
        self._cop_gain = None if at_rest else cycle.cop_gain
        self._at_rest = at_rest
        self._ex = (cycle.e_x0, cycle.e_x1)
        self._owner = owner
        self._cycle = cycle
        self._plan = plan
        self._contact = owner.contact
        self._mass = owner.mass
        self._gravity = owner.gravity
        self._acc = self._problem = self._solution = self._fallback = self._touchdown = None
        self._solve_time = solve_time
        return self

    # Read-only fields ---------------------------------------------------------

    @property
    def cop(self) -> NDArray[np.float64]:
        """CoP [m], world frame (read-only array)."""
        return self._cop

    @property
    def lambda_i(self) -> float:
        """Stiffness to apply [s^-2]."""
        return self._lambda

    @property
    def omega_i(self) -> float:
        """Initial damping of the plan [s^-1]."""
        return self._omega

    @property
    def cop_gain(self) -> float | None:
        """CoP gain k of a 3D plan."""
        return self._cop_gain

    @property
    def at_rest(self) -> bool:
        """Whether these are the rest controls."""
        return self._at_rest

    @property
    def fallback(self) -> str | None:
        """Why these controls are a fallback action (None for a plan)."""
        return self._fallback

    @property
    def contact(self) -> Contact:
        """The contact the CoP lies on."""
        return self._contact

    @property
    def touchdown(self) -> Touchdown | None:
        """A support switch within this cycle (None: the CoP stays on :attr:`contact`)."""
        return self._touchdown

    @property
    def mass(self) -> float | None:
        """Mass [kg] used for :attr:`contact_force`, or None."""
        return self._mass

    @property
    def com_acceleration(self) -> NDArray[np.float64]:
        r""":math:`\lambda_i (\mathbf{c} - \mathbf{r}) + \mathbf{g}` [m s^-2], world frame (read-only)."""
        if self._acc is None:
            c = self._cycle
            self._acc = _frozen((c.acc_x, c.acc_y, c.acc_z))
        return self._acc

    @property
    def contact_force(self) -> NDArray[np.float64] | None:
        r"""Contact force :math:`m (\ddot{\mathbf{c}} - \mathbf{g})` [N], world frame; None without a mass."""
        if self._mass is None:
            return None
        force = self._mass * self.com_acceleration
        force[2] += self._mass * self._gravity
        force.setflags(write=False)
        return force

    @property
    def problem(self) -> CaptureProblem | None:
        """The capture problem that was solved (None at rest and for peers)."""
        if self._problem is None and self._owner is not None and not self._at_rest:
            self._problem = self._owner._cycle_problem(self._cycle)
        return self._problem

    @property
    def solution(self) -> CaptureSolution | None:
        """The solution of :attr:`problem` (None at rest and for peers)."""
        if self._solution is None and self._owner is not None and not self._at_rest:
            self._solution = self._owner._cycle_solution(self.problem, self._cycle, self._plan)
        return self._solution

    @property
    def frame(self) -> NDArray[np.float64]:
        """Rows e_x, e_y, e_z of the frame of Fig. 1 in the world frame."""
        return frame_rows(*self._ex)

    @property
    def e_x(self) -> tuple[float, float]:
        r"""Horizontal components of :math:`\mathbf{e}_x`."""
        return self._ex

    @property
    def height_range(self) -> tuple[float, float] | None:
        r"""Lowest and highest CoM height :math:`\bar{z}` [m] along the plan (None: no plan)."""
        if self._cycle is not None:
            return None if self._at_rest else (self._cycle.height_min, self._cycle.height_max)
        solution = self._solution
        return None if solution is None else solution.height_range

    @property
    def friction_ratio(self) -> float:
        """Tangential over normal part of the contact force: the friction coefficient these controls need."""
        force = np.array(self.com_acceleration)
        force[2] += self._gravity  # lambda (c - r)
        n = self._contact.normal
        return float(friction_ratio(force[0], force[1], force[2], n[0], n[1], n[2]))

    @property
    def solve_time(self) -> float:
        """Wall time [s] of the cycle's solve (0 at rest and for peers)."""
        return self._solve_time

    @property
    def cop_margin(self) -> float:
        """Distance [m] from the CoP to the nearest edge of the contact polygon (negative if outside)."""
        return self._contact.margin(self._cop)

    @property
    def status(self) -> str:
        """``"rest"``, ``"fallback"``, the solution's status value, or ``"peer"``."""
        if self._at_rest:
            return "rest"
        if self._fallback is not None:
            return "fallback"
        if self._cycle is not None:
            return STATUS_OF_CODE[self._cycle.code][0].value
        solution = self._solution
        return solution.status.value if solution is not None else "peer"

    # Deprecated names ---------------------------------------------------------

    @property
    def lambda_(self) -> float:
        """Deprecated name of :attr:`lambda_i`."""
        warnings.warn("Controls.lambda_ is deprecated: use lambda_i", DeprecationWarning, stacklevel=2)
        return self._lambda

    @property
    def omega(self) -> float:
        """Deprecated name of :attr:`omega_i`."""
        warnings.warn("Controls.omega is deprecated: use omega_i", DeprecationWarning, stacklevel=2)
        return self._omega

    def __repr__(self) -> str:
        return (
            f"Controls(cop={self._cop.tolist()}, lambda_i={self._lambda!r}, omega_i={self._omega!r}, "
            f"at_rest={self._at_rest})"
        )


__all__ = ["Controls", "Touchdown", "frame_rows"]
