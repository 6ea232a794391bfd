r"""The linear part of the capture problem: its N + 1 rows, their bounds, and the exact verdict.

Rows of the lower-bidiagonal map (see :mod:`vhip.problem.capture_problem`):
row 0 is :math:`\varphi_1`, row j (1 <= j < N) is :math:`\varphi_{j+1} -
\varphi_j`, row N is :math:`\varphi_N`. Their bounds:

.. math::

    \Delta_0 \max(g / z_{\max}, \lambda_{\min}) \leq \varphi_1 \leq
        \Delta_0 \min(g / z_{\min}, \lambda_{\max}) \qquad (36), (35)_{j=0} \\
    \lambda_{\min} \Delta_j \leq \varphi_{j+1} - \varphi_j \leq \lambda_{\max} \Delta_j
        \qquad (35) \\
    \max(\omega_{i,\min}^2, \lambda_{\min}) \leq \varphi_N \leq
        \min(\omega_{i,\max}^2, \lambda_{\max}) \qquad (45)

The polytope is closed under componentwise min and max, so it has a least
and a greatest element :math:`\varphi^{\min}, \varphi^{\max}`, computed in
O(N). Since :math:`h` (44) decreases in every :math:`\varphi_j`,

.. math:: \max h = h(\varphi^{\min}), \qquad \min h = h(\varphi^{\max}),

and the problem is feasible iff :math:`h(\varphi^{\max}) \leq 0 \leq
h(\varphi^{\min})`: an exact verdict, no iteration.
"""

from __future__ import annotations

import numpy as np

from .._jit import jit, warmup
from .boundedness import boundedness_residual_scaled, uniform_grid
from .status import Code

TOL_H = 1e-13
"""Boundedness residual [s] accepted by the verdict and the solver's iterations."""

SNAP = 4e-16
"""Relative crossing of a single-point range (computed two ways) snapped to a point."""


@jit(inline="always")
def rows_of(phi: np.ndarray, out: np.ndarray) -> None:
    r"""Values of the N + 1 rows at :math:`\varphi` (``out`` has N + 1 entries)."""
    n = out.shape[0] - 1
    out[0] = phi[1]
    for j in range(1, n):
        out[j] = phi[j + 1] - phi[j]
    out[n] = phi[n]


@jit(inline="always")
def fill_rows(
    delta: np.ndarray,
    lambda_min: float,
    lambda_max: float,
    gravity: float,
    z_low: float,
    z_high: float,
    omega_min: float,
    omega_max: float,
    lo: np.ndarray,
    hi: np.ndarray,
) -> None:
    """Bounds ``lo``, ``hi`` of the N + 1 rows from the problem data (module docstring).

    Args:
        delta: Grid steps (N values).
        lambda_min, lambda_max: Stiffness bounds [s^-2].
        gravity: :math:`g` [m s^-2].
        z_low, z_high: Target height range [m] (equal for a fixed height).
        omega_min, omega_max: Range of :math:`\\omega_i` [s^-1].
        lo, hi: Outputs (N + 1 values each).

    A single-point range computed two ways may cross by rounding: it is snapped.
    """
    n = delta.shape[0]
    d0 = delta[0]
    lo[0] = max(d0 * gravity / z_high, lambda_min * d0)
    hi[0] = min(d0 * gravity / z_low, lambda_max * d0)
    for j in range(1, n):
        lo[j] = lambda_min * delta[j]
        hi[j] = lambda_max * delta[j]
    lo[n] = max(omega_min * omega_min, lambda_min)
    hi[n] = min(omega_max * omega_max, lambda_max)
    for r in (0, n):
        if lo[r] > hi[r] and lo[r] - hi[r] <= SNAP * max(abs(lo[r]), 1.0):
            hi[r] = lo[r]


@jit(inline="always")
def linear_status(lo: np.ndarray, hi: np.ndarray) -> int:
    """Status of the rows alone: ``Code.FEASIBLE_VERDICT`` if they admit a point, else why not."""
    n = lo.shape[0] - 1
    if lo[0] > hi[0]:
        return Code.TARGET_HEIGHT_UNREACHABLE.value
    if lo[n] > hi[n]:
        return Code.EMPTY_OMEGA_RANGE.value
    reach_lo = lo[0]
    reach_hi = hi[0]
    for j in range(1, n):
        reach_lo += lo[j]
        reach_hi += hi[j]
    if max(reach_lo, lo[n]) > min(reach_hi, hi[n]):
        return Code.LINEAR_INFEASIBLE.value
    return Code.FEASIBLE_VERDICT.value


@jit(inline="always")
def extreme_points(lo: np.ndarray, hi: np.ndarray, phi_min: np.ndarray, phi_max: np.ndarray) -> None:
    r"""Least and greatest points :math:`\varphi^{\min}, \varphi^{\max}` (:math:`\varphi_0 = 0`)."""
    n = lo.shape[0] - 1
    phi_min[0] = 0.0
    phi_max[0] = 0.0
    fwd_lo = lo[0]
    fwd_hi = hi[0]
    for j in range(1, n + 1):
        phi_min[j] = fwd_lo
        phi_max[j] = fwd_hi
        if j < n:
            fwd_lo += lo[j]
            fwd_hi += hi[j]
    back_lo = lo[n]
    back_hi = hi[n]
    for j in range(n, 0, -1):
        if back_lo > phi_min[j]:
            phi_min[j] = back_lo
        if back_hi < phi_max[j]:
            phi_max[j] = back_hi
        if j > 1:
            back_lo -= hi[j - 1]
            back_hi -= lo[j - 1]


@jit(inline="always")
def verdict(
    delta: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    zbar_over_g: float,
    zbar_deriv_over_g: float,
    phi_min: np.ndarray,
    phi_max: np.ndarray,
) -> int:
    """Exact feasibility: ``Code.FEASIBLE_VERDICT`` if feasible, else the infeasibility code.

    Fills ``phi_min``/``phi_max`` with the polytope's least and greatest
    points; feasible iff h(phi_max) <= 0 <= h(phi_min) (to :data:`TOL_H`).
    """
    status = linear_status(lo, hi)
    if status != Code.FEASIBLE_VERDICT.value:
        return status
    extreme_points(lo, hi, phi_min, phi_max)
    if boundedness_residual_scaled(phi_max, delta, zbar_over_g, zbar_deriv_over_g) > TOL_H:
        return Code.NEEDS_MORE_STIFFNESS.value
    if boundedness_residual_scaled(phi_min, delta, zbar_over_g, zbar_deriv_over_g) < -TOL_H:
        return Code.NEEDS_LESS_STIFFNESS.value
    return Code.FEASIBLE_VERDICT.value


@jit(inline="always")
def max_row_violation(phi: np.ndarray, lo: np.ndarray, hi: np.ndarray, rows: np.ndarray) -> float:
    """Largest violation [s^-2] of a row bound at ``phi`` (``rows`` is scratch of N + 1 values)."""
    rows_of(phi, rows)
    worst = 0.0
    for r in range(rows.shape[0]):
        v = max(lo[r] - rows[r], rows[r] - hi[r])
        if v > worst:
            worst = v
    return worst


@warmup("polytope and exact verdict")
def _warmup() -> None:
    _, delta = uniform_grid(3)
    d = np.ascontiguousarray(delta)
    lo = np.empty(4)
    hi = np.empty(4)
    fill_rows(d, 0.98, 19.6, 9.81, 0.8, 0.8, 2.0, 4.0, lo, hi)
    verdict(d, lo, hi, 0.08, 0.0, np.empty(4), np.empty(4))
    max_row_violation(np.array([0.0, 1.0, 2.0, 4.0]), lo, hi, np.empty(4))


__all__ = [
    "SNAP",
    "TOL_H",
    "extreme_points",
    "fill_rows",
    "linear_status",
    "max_row_violation",
    "rows_of",
    "verdict",
]
