r"""CoM height along a one-step plan: its lowest and highest value above the contact in use (exact).

Before touchdown the height :math:`\bar{z}` is measured above the stance plane, after it above the
landing contact's plane, each as Eq. (7) (the vertical distance to the plane). On a segment of
constant stiffness it moves as the 1-D pendulum :math:`\ddot{\bar{z}} = \lambda \bar{z} - g`
whatever the CoP on that plane (:func:`vhip.model.pendulum.vertical_step`), so its extremes on the
segment are closed-form (:func:`vhip.problem.timing.segment_height_range`). The CoM state is
integrated exactly (Eq. 1, constant CoP and stiffness on each piece) to the touchdown, where the
reference plane changes. :class:`vhip.stepping.StepPlan` ``.height_range`` and the planner's
``max_height`` / ``min_height`` use it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._jit import jit, warmup
from ..control.stabilizer import check_robot_limits
from ..model.contact import Contact
from ..model.frame import height_above_surface
from ..model.pendulum import step_coefficients
from ..problem.timing import segment_duration, segment_height_range
from .capturable import StepSetup
from .plan_kernel import StepKernelResult


@jit
def step_height_range(
    com, comd, phi, lambdas, s, step_time, takeoff, stance_normal, landing, landing_normal, gravity
) -> tuple[float, float]:
    r"""Lowest and highest CoM height [m] above the contact in use along a one-step plan, for t >= 0.

    Args:
        com, comd: CoM position [m] and velocity [m/s] now, world frame.
        phi, lambdas: The plan's profile (N + 1 values) and stiffnesses (N) [s^-2].
        s: Grid points (N + 1).
        step_time: Touchdown time [s] from now.
        takeoff, stance_normal: CoP on the stance plane until touchdown [m] and the plane's normal.
        landing, landing_normal: CoP after touchdown (the landing contact point) [m] and its normal.
        gravity: :math:`g` [m s^-2].
    """
    n = lambdas.shape[0]
    c = com.copy()
    v = comd.copy()
    now = 0.0
    landed = not step_time > 0.0
    low = math.inf
    high = -math.inf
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
            zbar = height_above_surface(c[0] - p[0], c[1] - p[1], c[2] - p[2], nrm[0], nrm[1], nrm[2])
            if piece == math.inf:  # the rest tail converges monotonically to g / lambda_0
                return min(low, zbar, gravity / lam), max(high, zbar, gravity / lam)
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
            if left <= 0.0:
                break
    return low, high


def height_limits(
    data: StepSetup, stance: Contact, min_height: Any, max_height: Any
) -> tuple[float, float] | None:
    """Validated ``(min_height, max_height)`` [m] (-inf / inf for a missing one), or None for neither.

    Raises:
        ProblemError: Limits that exclude the target height, or not real numbers (naming the field).
    """
    _, low, high = check_robot_limits(data.limits, stance, None, min_height, max_height)
    if low is None and high is None:
        return None
    return (-math.inf if low is None else low, math.inf if high is None else high)


def height_excess(
    com: NDArray[np.float64],
    comd: NDArray[np.float64],
    out: NDArray[np.float64],
    res: StepKernelResult,
    stance: Contact,
    contact: Contact,
    limits: Any,
    heights: tuple[float, float],
) -> tuple[float, float]:
    """How far [m] a candidate's plan leaves the height limits (<= 0: within), and the end of its
    height range that does."""
    n = limits.nb_steps
    low, high = step_height_range(
        com, comd, out[: n + 1], out[n + 1 :], limits.grid[0], res.step_time,
        np.array((res.cop_x, res.cop_y, res.cop_z)), stance.normal, contact.position, contact.normal,
        limits.gravity,
    )  # fmt: skip
    over, under = high - heights[1], heights[0] - low
    return (over, high) if over >= under else (under, low)


@warmup("one-step plan heights")
def _warmup() -> None:
    s = np.arange(4) / 3.0
    lambdas = np.array([9.81 / 0.8, 11.0, 13.0])
    phi = np.concatenate(([0.0], np.cumsum(lambdas * (s[1:] ** 2 - s[:-1] ** 2))))
    up = np.array([0.0, 0.0, 1.0])
    step_height_range(
        np.array([0.0, 0.0, 0.8]), np.array([0.5, 0.0, 0.0]), phi, lambdas, s, 0.2,
        np.zeros(3), up, np.array([0.3, 0.0, 0.0]), up, 9.81,
    )  # fmt: skip


__all__ = ["height_excess", "height_limits", "step_height_range"]
