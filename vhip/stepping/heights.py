r"""CoM height, leg lengths and friction along a one-step plan, and the plan limits checked on them (exact).

Before touchdown the height :math:`\bar{z}` is measured above the stance plane, after it above the
landing contact's plane, each as Eq. (7) (the vertical distance to the plane). On a segment of
constant stiffness it moves as the 1-D pendulum :math:`\ddot{\bar{z}} = \lambda \bar{z} - g`
whatever the CoP on that plane (:func:`vhip.model.pendulum.vertical_step`), so its extremes on the
segment are closed-form (:func:`vhip.problem.timing.segment_height_range`). The CoM state is
integrated exactly (Eq. 1, constant CoP and stiffness on each piece) to the touchdown, where the
reference plane changes. The distance from the CoM to the point of the contact in use (the
stance point until touchdown, the landing point from it on: the legs' lengths) has its closed-form
maximum on each piece too (:func:`vhip.problem.timing.segment_max_distance`), and the friction the
contact force needs (:func:`vhip.model.frame.friction_ratio`) is taken now, at touchdown and at rest.
:class:`vhip.stepping.StepPlan` ``.height_range`` / ``.leg_lengths`` and the planner's
``max_height`` / ``min_height`` / ``max_leg_length`` use it.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from .. import _validation as check
from .._jit import jit, warmup
from ..control.stabilizer import check_robot_limits
from ..exceptions import ProblemError
from ..model.contact import Contact
from ..model.frame import friction_ratio, height_above_surface
from ..model.pendulum import step_coefficients
from ..problem.timing import segment_duration, segment_height_range, segment_max_distance
from .capturable import StepSetup
from .plan_kernel import StepKernelResult


@jit(inline="always")
def _friction_ratio(c, p, nrm) -> float:
    """:func:`vhip.model.frame.friction_ratio` of the force lambda (c - p)."""
    return friction_ratio(c[0] - p[0], c[1] - p[1], c[2] - p[2], nrm[0], nrm[1], nrm[2])


@jit
def step_extents(
    com,
    comd,
    phi,
    lambdas,
    s,
    step_time,
    takeoff,
    stance_normal,
    stance_point,
    landing,
    landing_normal,
    gravity,
) -> tuple[float, float, float, float, float, float]:
    r"""CoM height range, leg lengths and friction needs of a one-step plan, for t >= 0 (exact).

    Args:
        com, comd: CoM position [m] and velocity [m/s] now, world frame.
        phi, lambdas: The plan's profile (N + 1 values) and stiffnesses (N) [s^-2].
        s: Grid points (N + 1).
        step_time: Touchdown time [s] from now.
        takeoff, stance_normal: CoP on the stance plane until touchdown [m] and the plane's normal.
        stance_point: The stance contact's point [m] (its leg's end).
        landing, landing_normal: CoP after touchdown (the landing contact point) [m] and its normal.
        gravity: :math:`g` [m s^-2].

    Returns:
        ``(low, high, stance_leg, landing_leg, takeoff_ratio, landing_ratio)``: the lowest and
        highest CoM height above the contact in use [m], the largest distance from the CoM to
        ``stance_point`` until touchdown and to ``landing`` from touchdown on [m]
        (:func:`vhip.problem.timing.segment_max_distance`; -1 for a leg not in contact: a step now
        has no stance phase), and the friction coefficient the contact force
        :math:`m \lambda (\mathbf{c} - \mathbf{r})` needs now (tangential over normal part, on
        the contact in use) and at touchdown on the landing contact (0 for a step now).
    """
    n = lambdas.shape[0]
    c = com.copy()
    v = comd.copy()
    now = 0.0
    landed = not step_time > 0.0
    low = math.inf
    high = -math.inf
    legs = np.array([-1.0, -1.0])  # stance, landing
    if landed:
        first = _friction_ratio(c, landing, landing_normal)
        touch = 0.0
    else:
        first = _friction_ratio(c, takeoff, stance_normal)
        touch = -1.0  # set at touchdown
    for k in range(n):
        j = n - 1 - k
        lam = lambdas[j]
        left = math.inf if j == 0 else segment_duration(phi, lambdas, s, j)  # the last segment never ends
        while True:
            piece = left
            if not landed and now + piece > step_time:
                piece = step_time - now
            p = landing if landed else takeoff
            nrm = landing_normal if landed else stance_normal
            leg = 1 if landed else 0
            reach = segment_max_distance(c, v, p, landing if landed else stance_point, lam, gravity, piece)
            legs[leg] = max(legs[leg], reach)
            zbar = height_above_surface(c[0] - p[0], c[1] - p[1], c[2] - p[2], nrm[0], nrm[1], nrm[2])
            if piece == math.inf:  # the rest tail converges monotonically to g / lambda_0
                low, high = min(low, zbar, gravity / lam), max(high, zbar, gravity / lam)
                return low, high, legs[0], legs[1], first, touch
            zd = height_above_surface(v[0], v[1], v[2], nrm[0], nrm[1], nrm[2])
            seg_low, seg_high, _, _ = segment_height_range(zbar, zd, lam, gravity, piece)
            low = min(low, seg_low)
            high = max(high, seg_high)
            cc, ss = step_coefficients(lam, piece)  # Eq. (1) over the piece, as vhip.model.pendulum.integrate
            for i in range(3):
                off = c[i] - p[i]
                c[i], v[i] = c[i] + lam * cc * off + ss * v[i], lam * ss * off + (1.0 + lam * cc) * v[i]
            c[2] -= cc * gravity
            v[2] -= ss * gravity
            now += piece
            left -= piece
            if not landed and now >= step_time:
                landed = True
                touch = _friction_ratio(c, landing, landing_normal)
            if left <= 0.0:
                break
    return low, high, legs[0], legs[1], first, touch


def kernel_arrays(*arrays: Any) -> tuple[NDArray[np.float64], ...]:
    """The arrays as writable contiguous floats (copies where they are not): numba compiles a kernel
    anew for each array type (a contact's read-only normal is a strided view), so the kernels get the
    one type their warm-up compiled."""
    return tuple(a if _kernel_ready(a) else np.array(a, dtype=np.float64) for a in arrays)


def _kernel_ready(a: Any) -> bool:
    return isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable


class PlanBounds(NamedTuple):
    """Validated limits every one-step plan is checked against (:func:`plan_bounds`) [m]."""

    min_height: float
    """Lowest CoM height above the contact in use (-inf: none)."""
    max_height: float
    """Highest CoM height above the contact in use (inf: none)."""
    max_leg_length: float
    """Largest distance from the CoM to the point of a contact in use (inf: none)."""
    friction: float = math.inf
    """Friction coefficient the contact force respects (inf: none) [-]."""


def plan_bounds(
    data: StepSetup,
    stance: Contact,
    min_height: Any,
    max_height: Any,
    max_leg_length: Any = None,
    friction: Any = None,
) -> PlanBounds | None:
    """Validated :class:`PlanBounds` (a missing limit is infinite), or None when none is given.

    Raises:
        ProblemError: Height limits that exclude the target height, a leg length shorter than it,
            a friction coefficient not > 0 or too small to rest on ``stance``, or values that are
            not real numbers (naming the field).
    """
    friction, low, high = check_robot_limits(data.limits, stance, friction, min_height, max_height)
    if max_leg_length is not None:
        top = data.limits.target_height_range[1]
        max_leg_length = check.real("max_leg_length", max_leg_length, high=100.0, unit="m")
        if max_leg_length < top:
            raise ProblemError(
                "max_leg_length", max_leg_length, f"must be >= the target height {top:g} m (the leg at rest)"
            )
    if low is None and high is None and max_leg_length is None and friction is None:
        return None
    return PlanBounds(
        -math.inf if low is None else low,
        math.inf if high is None else high,
        math.inf if max_leg_length is None else max_leg_length,
        math.inf if friction is None else friction,
    )


class Excess(NamedTuple):
    """How far a plan leaves its :class:`PlanBounds` [m] (<= 0: within), and the values that do."""

    height: float
    """Excess of the CoM height over its limits."""
    height_value: float
    """The end of the plan's height range nearer to breaking them [m]."""
    leg: float
    """Excess of the longer leg over ``max_leg_length``."""
    leg_value: float
    """That leg's largest length [m]."""
    landing_leg: bool
    """Whether the longer leg is the landing one (else the stance one)."""
    friction: float = -math.inf
    """Excess of the friction coefficient needed over ``friction``."""
    friction_value: float = 0.0
    """The friction coefficient needed: the largest of now, at touchdown and at rest [-]."""
    friction_when: str = "now"
    """Where it is needed most: ``"now"``, ``"at touchdown"`` or ``"at rest"``."""


def plan_excess(
    com: NDArray[np.float64],
    comd: NDArray[np.float64],
    out: NDArray[np.float64],
    res: StepKernelResult,
    stance: Contact,
    contact: Contact | Any,
    limits: Any,
    bounds: PlanBounds,
) -> Excess:
    """:class:`Excess` of a candidate's plan (one :func:`step_extents` for every limit).

    ``contact``: the landing contact, or anything with its ``position`` and ``normal`` (a map's
    footholds share one normal, so no :class:`vhip.Contact` is built per foothold).
    """
    n = limits.nb_steps
    low, high, stance_leg, landing_leg, first, touch = step_extents(
        *kernel_arrays(com, comd, out[: n + 1], out[n + 1 :], limits.grid[0]), res.step_time,
        *kernel_arrays((res.cop_x, res.cop_y, res.cop_z), stance.normal, stance.position, contact.position,
                       contact.normal), limits.gravity,
    )  # fmt: skip
    over, under = high - bounds.max_height, bounds.min_height - low
    height, height_value = (over, high) if over >= under else (under, low)
    leg_value = max(stance_leg, landing_leg)
    n = contact.normal
    needs = ((first, "now"), (touch, "at touchdown"), (math.hypot(n[0], n[1]) / n[2], "at rest"))
    need, when = max(needs)
    return Excess(
        height, height_value, leg_value - bounds.max_leg_length, leg_value, landing_leg >= stance_leg,
        need - bounds.friction, need, when,
    )  # fmt: skip


@warmup("one-step plan heights")
def _warmup() -> None:
    s = np.arange(4) / 3.0
    lambdas = np.array([9.81 / 0.8, 11.0, 13.0])
    phi = np.concatenate(([0.0], np.cumsum(lambdas * (s[1:] ** 2 - s[:-1] ** 2))))
    up = np.array([0.0, 0.0, 1.0])
    step_extents(
        np.array([0.0, 0.0, 0.8]), np.array([0.5, 0.0, 0.0]), phi, lambdas, s, 0.2,
        np.zeros(3), up, np.zeros(3), np.array([0.3, 0.0, 0.0]), up, 9.81,
    )  # fmt: skip


__all__ = [
    "Excess",
    "PlanBounds",
    "kernel_arrays",
    "plan_bounds",
    "plan_excess",
    "step_extents",
]
