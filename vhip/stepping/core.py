r"""Compiled building blocks of the one-step problem: state, rows, the problem at a fixed switch ratio.

Everything is relative to the landing point :math:`\mathbf{r}_f` in
world-horizontal coordinates (the one-step problem has a constant CoP
before the switch, gain :math:`k = 1`, so it is invariant by rotation about
:math:`\mathbf{e}_z` and the frame of Fig. 1 can be the world's).

:func:`state_of` reads the state; :func:`beta_range` gives the switch
variables allowed by the stance rows at a given :math:`\omega_i`
(:mod:`vhip.stepping.model`); :func:`alpha_rows` fills the rows of the
zero-step problem of a fixed switch ratio :math:`\alpha` (Eq. (43) on the
right-hand sides :math:`(1 - \alpha)\mathbf{b}`, k = 1, and
:math:`\bar{z}_\alpha = \bar{z}_s - \alpha \Delta_h`), the problem that the
existing verdict (:func:`vhip.problem.polytope.verdict`) and solver
(:func:`vhip.solvers.dedicated.kernel.optimize_rows`) take as they are.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .._jit import jit, warmup
from ..model.frame import height_above_surface, omega_bounds
from ..problem.boundedness import packed_grid
from ..problem.polytope import fill_rows
from .model import MAX_VERTICES, stance_rows

#: Scratch rows of one one-step evaluation (float array of (_NB_SCRATCH, MAX_VERTICES + 2)).
ROW_A0, ROW_A1, ROW_B, ROW_BS = 0, 1, 2, 3
NB_SCRATCH = 4
ROW_WIDTH = MAX_VERTICES + 2


class OneStepState(NamedTuple):
    """A state relative to the landing point, as :func:`state_of` returns it (the kernel's tuple, named)."""

    cx: float
    """CoM minus r_f, world x [m]."""
    cy: float
    vx: float
    """CoM velocity [m/s]."""
    vy: float
    zbar: float
    """CoM height above the stance plane, Eq. (7) [m]."""
    zbar_deriv: float
    """Its rate [m/s]."""
    height_change: float
    """Delta_h [m]."""


@jit(inline="always")
def state_of(com, comd, pair):
    """Fields of :class:`OneStepState` for a CoM state and a :data:`~vhip.stepping.model.PAIR_DTYPE` item."""
    rf = pair.landing
    ps = pair.stance_point
    ns = pair.stance_normal
    zbar = height_above_surface(com[0] - ps[0], com[1] - ps[1], com[2] - ps[2], ns[0], ns[1], ns[2])
    zbar_d = height_above_surface(comd[0], comd[1], comd[2], ns[0], ns[1], ns[2])
    return com[0] - rf[0], com[1] - rf[1], comd[0], comd[1], zbar, zbar_d, pair.height_change


@jit
def prepare_rows(verts, nv, pair, rows) -> None:
    """Stance rows relative to r_f into ``rows`` (``ROW_A0``, ``ROW_A1``, ``ROW_BS``)."""
    A = np.empty((nv, 2))
    b = np.empty(nv)
    stance_rows(verts, nv, pair.landing[0], pair.landing[1], A, b)
    for i in range(nv):
        rows[ROW_A0, i] = A[i, 0]
        rows[ROW_A1, i] = A[i, 1]
        rows[ROW_BS, i] = b[i]


@jit(inline="always")
def stance_row(rows, r, cx, cy, vx, vy) -> tuple[float, float, float]:
    r"""Coefficients ``(b_r, u_r, w_r)`` of stance row r, :math:`u_r \omega_i - b_r \beta \geq w_r`."""
    a0 = rows[ROW_A0, r]
    a1 = rows[ROW_A1, r]
    br = rows[ROW_BS, r]
    return br, br - (a0 * cx + a1 * cy), a0 * vx + a1 * vy


@jit(inline="always")
def beta_range_slope(rows, nv, cx, cy, vx, vy, omega) -> tuple[float, float, float]:
    r"""Range of :math:`\beta = \alpha \omega_i` allowed by the stance rows at :math:`\omega_i` [s^-1],
    and the slope :math:`d\beta_{lo} / d\omega_i` of its lower end.

    Row r reads :math:`u_r \omega_i - b_r \beta \geq w_r` with :math:`u_r = b_r
    - \mathbf{a}_r \cdot \mathbf{c}` and :math:`w_r = \mathbf{a}_r \cdot
    \dot{\mathbf{c}}`; also :math:`0 \leq \beta \leq \omega_i`. Empty when
    ``lo > hi``. The rows are linear in :math:`\omega_i`, so the lower end is the largest of lines,
    and its slope that of the row attaining it (0 where it is :math:`\beta \geq 0`).

    Returns:
        ``(lo, hi, slope)``.
    """
    lo = 0.0
    slope = 0.0
    hi = omega
    for r in range(nv):
        br, u, w = stance_row(rows, r, cx, cy, vx, vy)
        if br > 0.0:
            hi = min(hi, (u * omega - w) / br)
        elif br < 0.0:
            value = (u * omega - w) / br
            if value > lo:
                lo = value
                slope = u / br
        elif u * omega < w:
            lo = max(lo, 2.0 * omega + 1.0)  # a row with no beta term, violated: empty
    return lo, hi, slope


@jit(inline="always")
def beta_range(rows, nv, cx, cy, vx, vy, omega) -> tuple[float, float]:
    r"""Range ``(lo, hi)`` of :math:`\beta = \alpha \omega_i` allowed by the stance rows at
    :math:`\omega_i` [s^-1] (:func:`beta_range_slope` without the slope); empty when ``lo > hi``."""
    lo, hi, _ = beta_range_slope(rows, nv, cx, cy, vx, vy, omega)
    return lo, hi


@jit
def alpha_rows(rows, nv, st, alpha, limits, delta, lo, hi) -> tuple[float, float, float, float]:
    r"""Rows of the zero-step problem at a fixed switch ratio :math:`\alpha` into ``lo``, ``hi``.

    Returns:
        ``(omega_min, omega_max, zbar_alpha / g, zbar_deriv / g)``: Eq. (43)
        with right-hand sides :math:`(1 - \alpha) \mathbf{b}`, k = 1, and the
        kernel's :math:`\bar{z}_\alpha / g`, :math:`\dot{\bar{z}} / g`.
    """
    cx, cy, vx, vy, zbar, zbar_d, dh = st
    scale = 1.0 - alpha
    for r in range(nv):
        rows[ROW_B, r] = scale * rows[ROW_BS, r]
    w_min, w_max = omega_bounds(
        rows[ROW_A0 : ROW_A1 + 1, :nv].T,
        rows[ROW_B, :nv],
        1.0,
        0.0,
        cx,
        cy,
        vx,
        vy,
        1.0,
        math.sqrt(limits.lambda_max),
    )
    fill_rows(
        delta,
        limits.lambda_min,
        limits.lambda_max,
        limits.gravity,
        limits.z_low,
        limits.z_high,
        w_min,
        w_max,
        lo,
        hi,
    )
    g = limits.gravity
    return w_min, w_max, (zbar - alpha * dh) / g, zbar_d / g


def scratch() -> np.ndarray:
    """Scratch rows for :func:`prepare_rows` and :func:`alpha_rows`."""
    return np.zeros((NB_SCRATCH, ROW_WIDTH))


@warmup("one-step rows")
def _warmup() -> None:
    from ..problem.capture_problem import ProblemLimits
    from .model import PAIR_DTYPE

    pair = np.zeros(1, PAIR_DTYPE)
    pair[0]["landing"] = (0.45, 0.0, 0.0)
    pair[0]["stance_normal"] = (0.0, 0.0, 1.0)
    verts = np.array([[0.12, 0.06], [-0.12, 0.06], [-0.12, -0.06], [0.12, -0.06]])
    rows = scratch()
    _warm(verts, pair, ProblemLimits(0.981, 19.62, 0.8).record, packed_grid(10), rows)


@jit
def _warm(verts, pair, limits, grid, rows):
    n = grid.shape[1] - 1
    st = state_of(np.array([0.0, 0.0, 0.8]), np.array([1.0, 0.0, 0.0]), pair[0])
    prepare_rows(verts, 4, pair[0], rows)
    beta_range(rows, 4, st[0], st[1], st[2], st[3], 3.0)
    lo = np.empty(n + 1)
    hi = np.empty(n + 1)
    return alpha_rows(rows, 4, st, 0.3, limits[0], grid[1, :n], lo, hi)


__all__ = [
    "NB_SCRATCH",
    "OneStepState",
    "alpha_rows",
    "beta_range",
    "beta_range_slope",
    "prepare_rows",
    "scratch",
    "stance_row",
    "state_of",
]
