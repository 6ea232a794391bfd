r"""A one-step plan, or why there is none: :class:`StepPlan` and :class:`StepStatus`.

:func:`vhip.stepping.plan.plan_step` returns it. The plan follows Appendix B in time
(:meth:`StepPlan.trajectory`) and knows its exact CoM height range and leg lengths from a state
(:meth:`StepPlan.height_range`, :meth:`StepPlan.leg_lengths`, :func:`vhip.stepping.heights.step_extents`).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..exceptions import PlanError, ProblemError, StateError
from ..model.contact import Contact
from ..model.pendulum import integrate
from ..problem.solution import CaptureSolution
from ..solvers.dedicated.cycle3d import HEIGHT_TOLERANCE
from .heights import Excess, kernel_arrays, step_extents


class StepStatus(str, enum.Enum):
    """Outcome of :func:`plan_step`."""

    OPTIMAL = "optimal"
    """Found: the cost-optimal one-step plan of the chosen foothold."""
    FEASIBLE = "feasible"
    """Found: a plan meeting a binding swing-time limit (its cost is an upper bound of the optimum)."""
    TOO_FAST = "too_fast"
    """No foothold: the state cannot be brought to rest on any candidate, even stepping at once."""
    SWING_TIME_TOO_LONG = "swing_time_too_long"
    """No foothold: plans exist, but every one lands before the minimum swing time."""
    BELOW_SURFACE = "below_surface"
    """No plan: the CoM is not above the stance surface."""
    HEIGHT_LIMIT = "height_limit"
    """No foothold: plans exist, but each takes the CoM above ``max_height`` (or below ``min_height``)."""
    REACH_LIMIT = "reach_limit"
    """No foothold: plans exist, but each takes the CoM further than ``max_leg_length`` from a foot."""
    FRICTION_LIMIT = "friction_limit"
    """No foothold: plans exist, but each needs a contact force outside the friction cone ``friction``."""

    @property
    def found(self) -> bool:
        """Whether the status comes with a plan."""
        return self in (StepStatus.OPTIMAL, StepStatus.FEASIBLE)


@dataclass(frozen=True)
class StepPlan:
    """A one-step plan (or why there is none).

    Attributes:
        found: Whether a foothold and a plan were found.
        status: A :class:`StepStatus`.
        message: One line saying why (with numbers when not found).
        contact: The chosen landing contact (None when not found).
        index: Its index among the candidates (None when not found).
        step_time: Planned step (touchdown) time [s] from now; 0 means now, ``inf`` never: the
            cheapest plan keeps the CoP on the stance foot (``alpha`` 0; the state can be brought
            to rest there, as :class:`vhip.control.Stabilizer3D` would, without a step).
        step_time_range: ``(earliest, latest)`` step times [s] of the plan's
            stiffness profile (equal when the switch ratio is fixed: height
            change or binding limit); when not found, ``latest`` is the latest
            step time over every plan of the best foothold, or an upper bound
            of it when :mod:`vhip.stepping.bound` proved the failure (-1 if none).
        cop_takeoff: CoP on the stance foot until the switch [m], world frame.
        cop_landing: CoP after the switch: the landing contact point [m].
        omega_i: Initial damping [s^-1].
        lambda_i: Stiffness to apply now [s^-2].
        alpha: Switch ratio :math:`\\alpha = \\beta / \\omega_i` (1: step now).
        solution: The capture solution of the profile (Appendix B in time:
            ``solution.switch_times``, ``lambda_from_t``...), a zero-step
            problem at the plan's switch ratio.
        cost: Cost (32) of the profile [s^-4].
        solve_time: Wall time of the whole plan, all candidates [s].
        criterion: How the foothold was chosen.
        statuses: Per candidate, the status of its own plan.
        stance: The stance contact.
    """

    found: bool
    status: StepStatus
    message: str
    contact: Contact | None
    index: int | None
    step_time: float
    step_time_range: tuple[float, float]
    cop_takeoff: NDArray[np.float64] | None
    cop_landing: NDArray[np.float64] | None
    omega_i: float | None
    lambda_i: float | None
    alpha: float | None
    solution: CaptureSolution | None
    cost: float | None
    solve_time: float
    criterion: str
    statuses: tuple[str, ...] = field(default=())
    stance: Contact | None = None

    def trajectory(self, com: ArrayLike, comd: ArrayLike, times: ArrayLike) -> dict[str, NDArray[np.float64]]:
        r"""Planned CoM, CoP and stiffness over ``times`` [s] (exact pendulum integration, Appendix B).

        The CoP is :attr:`cop_takeoff` before :attr:`step_time` and
        :attr:`cop_landing` after; the stiffness is the profile's, switching
        at ``solution.switch_times``. After the last switch the plan converges to
        rest (Eq. (44) leaves no divergent component): there the trajectory is its
        convergent closed form, so that rounding, which the open-loop pendulum
        amplifies as :math:`e^{\sqrt{\lambda_0} t}`, does not make long horizons diverge
        (:data:`TAIL_TOLERANCE`; a state the plan does not bring to rest is integrated as it is).

        Returns:
            ``{"t", "com", "comd", "cop", "lambda", "support"}`` (``support`` is
            0 before the switch, 1 after).

        Raises:
            PlanError: No plan, a bad time grid, or a state the plan does not bring to rest whose
                open-loop motion leaves +-1e9 m within ``times``.
        """
        if not self.found or self.solution is None:
            raise PlanError(f"no step plan to follow (status {self.status.value})")
        try:
            t = check.real_array("times", times).reshape(-1)
        except ProblemError as exc:
            raise PlanError(str(exc)) from None
        if t.size == 0 or not np.all(np.isfinite(t)) or np.any(t < 0.0) or np.any(np.diff(t) < 0.0):
            raise PlanError("times: need finite, non-negative, non-decreasing times [s]")
        c = check.vector3("com", com)
        v = check.vector3("comd", comd)
        assert self.cop_takeoff is not None and self.cop_landing is not None
        switches = self.solution.switch_times
        lambdas = self.solution.lambdas
        assert lambdas is not None
        n = len(lambdas)
        marks = np.union1d(np.union1d(t, switches[switches <= t[-1]]), [min(self.step_time, t[-1])])
        out_c = np.empty((len(t), 3))
        out_v = np.empty((len(t), 3))
        gravity = self.solution.problem.gravity
        k_out = 0
        now = 0.0
        tail: tuple[float, NDArray[np.float64], NDArray[np.float64]] | None = None
        for mark in marks:
            while now < mark:
                k = int(np.clip(np.searchsorted(switches, now, side="right") - 1, 0, n - 1))
                nxt = min(mark, switches[k + 1] if k + 1 < n else math.inf)
                if now < self.step_time < nxt:
                    nxt = self.step_time
                cop = self.cop_takeoff if now < self.step_time else self.cop_landing
                lam = float(lambdas[n - 1 - k])
                if k == n - 1 and (now >= self.step_time or self.step_time == math.inf) and tail is None:
                    tail = _rest_tail(c, v, cop, lam, gravity, now)
                if tail is not None:
                    c, v = _tail_state(tail, cop, lam, gravity, nxt)
                else:
                    try:
                        c, v = integrate(c, v, cop, lam, nxt - now, gravity)
                    except StateError:  # the open loop diverged past 1e9 m: not the plan's state
                        raise PlanError(
                            f"the CoM diverges under this plan (beyond 1e9 m before t = {nxt:.3g} s): it "
                            "does not bring this state to rest; plan from it instead (plan_step)"
                        ) from None
                now = nxt
            while k_out < len(t) and t[k_out] <= mark:
                out_c[k_out], out_v[k_out] = c, v
                k_out += 1
        if not (np.all(np.abs(out_c) < 1e9) and np.all(np.abs(out_v) < 1e9)):
            raise PlanError(
                f"the CoM diverges under this plan (beyond 1e9 m by t = {t[-1]:.3g} s): it does not bring "
                "this state to rest; plan from it instead (plan_step)"
            )
        support = (t >= self.step_time).astype(float)
        cop = np.where(support[:, None] > 0.0, self.cop_landing, self.cop_takeoff)
        return {
            "t": t,
            "com": out_c,
            "comd": out_v,
            "cop": cop,
            "lambda": self.solution.lambda_from_t(t),
            "support": support,
        }

    def height_range(self, com: ArrayLike, comd: ArrayLike) -> tuple[float, float]:
        """Lowest and highest CoM height [m] of the plan from this state: above the stance plane until
        touchdown, above the landing contact's plane after it, until rest (exact, Eq. (7)).

        Raises:
            PlanError: No plan.
            StateError: A CoM state that is not two finite 3-vectors, or a CoM not above the stance.
        """
        low, high, *_ = self._extents(com, comd)
        return low, high

    def leg_lengths(self, com: ArrayLike, comd: ArrayLike) -> tuple[float, float]:
        """Largest distance [m] from the CoM to the stance contact's point until touchdown, and to the
        landing contact's point from touchdown on, until rest (exact; -1 for the stance leg of a step
        taken now).

        Raises:
            PlanError: No plan.
            StateError: A CoM state that is not two finite 3-vectors, or a CoM not above the stance.
        """
        _, _, stance, landing, _, _ = self._extents(com, comd)
        return stance, landing

    def _extents(self, com: ArrayLike, comd: ArrayLike) -> tuple[float, ...]:
        if not self.found or self.solution is None:
            raise PlanError(f"no step plan to follow (status {self.status.value})")
        c = check.vector3("com", com)
        assert self.stance is not None
        if not self.stance.height_above(c) > 0.0:
            raise StateError("com", c.tolist(), "must be above the stance surface")
        return _plan_extents(self, c, check.vector3("comd", comd))


FRICTION_TOLERANCE = 1e-9
"""Friction coefficient [-] a plan may need above ``friction`` (rounding)."""


def limit_status(ex: Excess) -> StepStatus | None:
    """The limit a plan leaves (heights first, then leg length, then friction), or None: within them.

    Heights and leg lengths within ``HEIGHT_TOLERANCE`` [m] of a limit count as within it.
    """
    if ex.height > HEIGHT_TOLERANCE:
        return StepStatus.HEIGHT_LIMIT
    if ex.leg > HEIGHT_TOLERANCE:
        return StepStatus.REACH_LIMIT
    if ex.friction > FRICTION_TOLERANCE:
        return StepStatus.FRICTION_LIMIT
    return None


TAIL_TOLERANCE = 1e-6
"""[m] Largest divergent component of the state at the last switch that :meth:`StepPlan.trajectory`
takes for rounding (and drops): the plan's own state has about 1e-12 m there."""


def _rest_tail(
    com: NDArray[np.float64], comd: NDArray[np.float64], cop: Any, lam: float, gravity: float, start: float
) -> tuple[float, NDArray[np.float64], NDArray[np.float64]] | None:
    r"""``(start, rest point, convergent part)`` of the state at the last switch, or None when its
    divergent part :math:`\mathbf{c} - \mathbf{c}^* + \dot{\mathbf{c}} / \omega` exceeds
    :data:`TAIL_TOLERANCE` (with :math:`\mathbf{c}^* = \mathbf{r} + (g / \lambda) \mathbf{e}_z`)."""
    omega = math.sqrt(lam)
    rest = np.asarray(cop, float) + np.array([0.0, 0.0, gravity / lam])
    divergent = com - rest + comd / omega
    if float(np.max(np.abs(divergent))) > TAIL_TOLERANCE:
        return None
    return start, rest, com - rest - comd / omega


def _tail_state(
    tail: tuple[float, NDArray[np.float64], NDArray[np.float64]],
    cop: Any,
    lam: float,
    gravity: float,
    t: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r""":math:`\mathbf{c}(t) = \mathbf{c}^* + \tfrac{1}{2} \mathbf{C} e^{-\omega (t - t_0)}` on the tail."""
    start, rest, convergent = tail
    omega = math.sqrt(lam)
    decay = 0.5 * math.exp(-omega * (t - start))
    return rest + decay * convergent, -omega * decay * convergent


def _plan_extents(plan: StepPlan, com: NDArray[np.float64], comd: NDArray[np.float64]) -> tuple[float, ...]:
    """:func:`vhip.stepping.heights.step_extents` of a found plan from a state."""
    assert plan.solution is not None and plan.contact is not None and plan.stance is not None
    sol = plan.solution
    assert sol.phi is not None and sol.lambdas is not None
    return step_extents(
        *kernel_arrays(com, comd, sol.phi, sol.lambdas, sol.problem.s), plan.step_time,
        *kernel_arrays(plan.cop_takeoff, plan.stance.normal, plan.stance.position, plan.cop_landing,
                       plan.contact.normal), sol.problem.gravity,
    )  # fmt: skip


__all__ = ["FRICTION_TOLERANCE", "TAIL_TOLERANCE", "StepPlan", "StepStatus", "limit_status"]
