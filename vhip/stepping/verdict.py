r"""Exact one-step capturability verdicts, compiled and batched.

Three cases (:mod:`vhip.stepping.model` has the model):

* **Flat ground, no swing-time limit** (:math:`\Delta_h = 0`, :math:`T = 0`):
  the union over the switch ratio of the CoP condition is "the DCM lies in
  :math:`\operatorname{conv}(S \cup \{\mathbf{r}_f\})`" and :math:`h` does not
  depend on it, so the verdict is the zero-step verdict
  (:func:`vhip.problem.polytope.verdict`) with the :math:`\omega_i` bounds of
  Eq. (43) taken on that hull with k = 1: exact and O(N).
* **Height change** (:math:`\Delta_h \neq 0`, stairs): at a fixed switch
  ratio :math:`\alpha` the problem is a zero-step problem (right-hand sides
  :math:`(1 - \alpha)\mathbf{b}`, :math:`\bar{z}_\alpha = \bar{z}_s - \alpha
  \Delta_h`), decided exactly; the verdict searches :math:`\alpha \in [0,
  1]`: :data:`ALPHA_SCAN` samples, then a golden-section refinement of the
  distance to feasibility :math:`\max(h(\varphi^{\max}), -h(\varphi^{\min}))`
  around the best one (bracket 1 / (ALPHA_SCAN - 1) shrunk by
  :math:`0.618^{60}`, i.e. :math:`\alpha` to about 1e-14).
* **Minimum swing time** :math:`T > 0`: capturable iff the latest step time
  over every plan is at least :math:`T`; :func:`vhip.stepping.timing.latest_step`
  searches :math:`\omega_i` (the verdict at each :math:`\omega_i` is exact)
  and maximises the step time over two bang-bang profile families (exact
  roots; tolerance: :math:`\omega_i` to 1e-8 relative, step time to about 1e-9 s).
  With ``full_search=False`` a "no" is first tried as a proof:
  :func:`vhip.stepping.bound.rejects` bounds the step time of every plan
  from above (a relaxation and its Lagrangian dual) and decides in
  microseconds when the bound is below :math:`T`; the search runs only when
  it is not.

Kernels return a :class:`vhip.problem.status.Code` value
(``FEASIBLE_VERDICT`` when capturable) or :data:`SWING_TIME_TOO_LONG`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from .._jit import jit, warmup
from .._parallel import ParallelKernel, one_core
from ..model.frame import omega_bounds
from ..problem.boundedness import boundedness_residual_scaled, packed_grid
from ..problem.polytope import extreme_points, fill_rows, linear_status
from ..problem.status import Code
from ..solvers.dedicated.kernel import check_rows, workspace
from .bound import rejects
from .core import alpha_rows, prepare_rows, state_of
from .model import MAX_VERTICES, hull_rows
from .timing import latest_step

SWING_TIME_TOO_LONG = 40
"""Kernel code: one-step plans exist, but every one steps before the minimum swing time."""

FLAT_TOLERANCE = 1e-12
r"""Height change :math:`|\Delta_h|` [m] under which the landing point counts as on the stance plane."""

ALPHA_SCAN = 24
"""Samples of the switch ratio of the height-change verdict before its refinement."""

ALPHA_GOLDEN = 60
"""Golden-section iterations of the height-change verdict."""

_INV_PHI = (math.sqrt(5.0) - 1.0) / 2.0


@jit
def hull_omega_range(verts, nv, st, pair, cap):
    r"""Eq. (43) on :math:`\mathrm{conv}(S \cup \{\mathbf{r}_f\})`, k = 1: ``(omega_min, omega_max)``."""
    A = np.empty((nv + 2, 2))
    b = np.empty(nv + 2)
    k = hull_rows(verts, nv, pair.landing[0], pair.landing[1], A, b)
    return omega_bounds(A[:k], b[:k], 1.0, 0.0, st[0], st[1], st[2], st[3], 1.0, cap)


@jit
def _alpha_merit(rows, nv, st, alpha, limits, delta, lo, hi, phi_min, phi_max, ws):
    """(code, distance to feasibility) of the zero-step problem at the switch ratio ``alpha``."""
    _, _, zg, zdg = alpha_rows(rows, nv, st, alpha, limits, delta, lo, hi)
    code = check_rows(delta, lo, hi, zg, zdg, ws)
    if code == Code.FEASIBLE_VERDICT.value:
        return code, 0.0
    if linear_status(lo, hi) != Code.FEASIBLE_VERDICT.value:
        return code, math.inf
    extreme_points(lo, hi, phi_min, phi_max)
    stiff = boundedness_residual_scaled(phi_max, delta, zg, zdg)
    soft = boundedness_residual_scaled(phi_min, delta, zg, zdg)
    return code, max(stiff, -soft)


@jit
def alpha_search(rows, nv, st, limits, grid):
    """Height-change verdict: ``(code, alpha)``, the first feasible switch ratio found or the closest."""
    n = grid.shape[1] - 1
    delta = grid[1, :n]
    lo = np.empty(n + 1)
    hi = np.empty(n + 1)
    phi_min = np.empty(n + 1)
    phi_max = np.empty(n + 1)
    ws, _ = workspace(n)
    best_code = Code.FAILURE.value
    best_merit = math.inf
    best_k = -1
    for k in range(ALPHA_SCAN):
        alpha = k / (ALPHA_SCAN - 1)
        code, merit = _alpha_merit(rows, nv, st, alpha, limits, delta, lo, hi, phi_min, phi_max, ws)
        if code == Code.FEASIBLE_VERDICT.value:
            return code, alpha
        if merit < best_merit or best_k < 0:
            best_code, best_merit, best_k = code, merit, k
    if best_merit == math.inf:
        return best_code, best_k / (ALPHA_SCAN - 1)
    a = max(best_k - 1, 0) / (ALPHA_SCAN - 1)
    b = min(best_k + 1, ALPHA_SCAN - 1) / (ALPHA_SCAN - 1)
    x1 = b - _INV_PHI * (b - a)
    x2 = a + _INV_PHI * (b - a)
    c1, f1 = _alpha_merit(rows, nv, st, x1, limits, delta, lo, hi, phi_min, phi_max, ws)
    if c1 == Code.FEASIBLE_VERDICT.value:
        return c1, x1
    c2, f2 = _alpha_merit(rows, nv, st, x2, limits, delta, lo, hi, phi_min, phi_max, ws)
    if c2 == Code.FEASIBLE_VERDICT.value:
        return c2, x2
    for _ in range(ALPHA_GOLDEN):
        if f1 <= f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - _INV_PHI * (b - a)
            c1, f1 = _alpha_merit(rows, nv, st, x1, limits, delta, lo, hi, phi_min, phi_max, ws)
            if c1 == Code.FEASIBLE_VERDICT.value:
                return c1, x1
            best_code = c1
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + _INV_PHI * (b - a)
            c2, f2 = _alpha_merit(rows, nv, st, x2, limits, delta, lo, hi, phi_min, phi_max, ws)
            if c2 == Code.FEASIBLE_VERDICT.value:
                return c2, x2
            best_code = c2
    return best_code, 0.5 * (a + b)


@jit
def one_step_code(com, comd, verts, nv, pair, limits, grid, min_step_time, full_search, rows, best):
    r"""Verdict of one state and one (stance, landing) pair (called from compiled code).

    Args:
        com, comd: CoM position [m] and velocity [m/s], world frame.
        verts: Stance polygon's world-horizontal vertices (CCW), ``nv`` of them [m].
        pair: One :data:`~vhip.stepping.model.PAIR_DTYPE` element.
        limits: One :data:`~vhip.problem.capture_problem.LIMITS_DTYPE` element (a record).
        grid: Packed grid (:func:`vhip.problem.boundedness.packed_grid`).
        min_step_time: :math:`T \geq 0` [s].
        full_search: With a swing-time limit, search the latest step time to the end; False: stop at
            the first plan that steps at or after :math:`T`, or at a proof that none does (the same
            code, much faster; ``t_latest`` is then only a step time >= :math:`T`, or when not
            capturable the upper bound that proved it, or the search's latest step).
        rows: Scratch (:func:`vhip.stepping.core.scratch`).
        best: Output (N + 1): the latest-step profile when ``min_step_time > 0``.

    Returns:
        ``(code, t_latest)``: ``Code.FEASIBLE_VERDICT`` when capturable, else
        why not (:data:`SWING_TIME_TOO_LONG` included); ``t_latest`` [s] is
        the latest step time when ``min_step_time > 0`` (else -1).
    """
    for i in range(3):
        if not (math.isfinite(com[i]) and math.isfinite(comd[i])):
            return Code.STATE_NOT_FINITE.value, -1.0
    st = state_of(com, comd, pair)
    if not st[4] > 0.0:
        return Code.BELOW_SURFACE.value, -1.0
    n = grid.shape[1] - 1
    delta = grid[1, :n]
    cap = math.sqrt(limits.lambda_max)
    w_lo, w_hi = hull_omega_range(verts, nv, st, pair, cap)
    prepare_rows(verts, nv, pair, rows)
    if abs(st[6]) <= FLAT_TOLERANCE:
        lo = np.empty(n + 1)
        hi = np.empty(n + 1)
        fill_rows(
            delta,
            limits.lambda_min,
            limits.lambda_max,
            limits.gravity,
            limits.z_low,
            limits.z_high,
            w_lo,
            w_hi,
            lo,
            hi,
        )
        ws, _ = workspace(n)
        code = check_rows(delta, lo, hi, st[4] / limits.gravity, st[5] / limits.gravity, ws)
    else:
        code, _ = alpha_search(rows, nv, st, limits, grid)
    if code != Code.FEASIBLE_VERDICT.value or not min_step_time > 0.0:
        return code, -1.0
    range_lo, range_hi = max(w_lo, math.sqrt(limits.lambda_min)), min(w_hi, cap)
    if not full_search:
        rejected, bound = rejects(rows, nv, st, limits, range_lo, range_hi, min_step_time)
        if rejected:
            return SWING_TIME_TOO_LONG, bound
    stop_at = math.inf if full_search else min_step_time
    t_latest, _, _ = latest_step(rows, nv, st, limits, grid, range_lo, range_hi, best, stop_at)
    if t_latest >= min_step_time:
        return Code.FEASIBLE_VERDICT.value, t_latest
    return SWING_TIME_TOO_LONG, t_latest


CODES_CHUNK = 8
"""Verdicts per work item of :func:`parallel_codes` (items go to the first free thread)."""


@jit
def _codes_range(
    first, last, coms, comds, verts, nv, pairs, limits, grid, min_step_time, full_search, codes, latest
):
    """:func:`batch_codes` on the verdicts ``first`` to ``last - 1`` (states x pairs, row-major)."""
    n = grid.shape[1] - 1
    nb_pairs = pairs.shape[0]
    rows = np.zeros((4, MAX_VERTICES + 2))
    best = np.empty(n + 1)
    lim = limits[0]
    for w in range(first, last):
        i = w // nb_pairs
        k = w - i * nb_pairs
        code, t_latest = one_step_code(
            coms[i], comds[i], verts, nv, pairs[k], lim, grid, min_step_time, full_search, rows, best
        )
        codes[i, k] = code
        latest[i, k] = t_latest


@jit
def batch_codes(coms, comds, verts, nv, pairs, limits, grid, min_step_time, full_search, codes, latest):
    """:func:`one_step_code` over states (M x 3) x pairs (K): ``codes`` and ``latest`` are M x K outputs."""
    _codes_range(
        0, coms.shape[0] * pairs.shape[0], coms, comds, verts, nv, pairs, limits, grid, min_step_time,
        full_search, codes, latest,
    )  # fmt: skip


def _codes_over_cores(coms, comds, verts, nv, pairs, limits, grid, min_step_time, full_search, codes, latest):
    """:func:`batch_codes` over the cores, in items of :data:`CODES_CHUNK` verdicts.

    The items are handed out one at a time to the first free thread (numba's
    ``parallel_chunksize`` of 1, set by :class:`vhip._parallel.ParallelKernel`), because the
    slow verdicts (states near the swing-time limit) cluster: on a foothold map, along the
    edge of the capturable set.
    """
    total = coms.shape[0] * pairs.shape[0]
    for c in prange((total + CODES_CHUNK - 1) // CODES_CHUNK):
        first = c * CODES_CHUNK
        last = min(total, first + CODES_CHUNK)
        _codes_range(
            first,
            last,
            coms,
            comds,
            verts,
            nv,
            pairs,
            limits,
            grid,
            min_step_time,
            full_search,
            codes,
            latest,
        )


#: :func:`batch_codes` over the cores, one call at a time (:class:`vhip._parallel.ParallelKernel`).
parallel_codes = ParallelKernel(_codes_over_cores, chunksize=1)


@jit
def fixed_alpha_codes(com, comd, verts, nv, pairs, limits, grid, alphas, codes):
    """Exact zero-step verdicts at fixed switch ratios ``alphas`` (one state, ``pairs[0]``) into ``codes``.

    The union over ``alphas`` approximates the one-step verdict from inside
    (the tests check the flat-ground verdict against it).
    """
    n = grid.shape[1] - 1
    delta = grid[1, :n]
    lim = limits[0]
    pair = pairs[0]
    st = state_of(com, comd, pair)
    rows = np.zeros((4, MAX_VERTICES + 2))
    prepare_rows(verts, nv, pair, rows)
    lo = np.empty(n + 1)
    hi = np.empty(n + 1)
    phi_min = np.empty(n + 1)
    phi_max = np.empty(n + 1)
    ws, _ = workspace(n)
    for k in range(alphas.shape[0]):
        codes[k], _ = _alpha_merit(rows, nv, st, alphas[k], lim, delta, lo, hi, phi_min, phi_max, ws)


@warmup("one-step verdicts")
def _warmup() -> None:
    from ..problem.capture_problem import ProblemLimits
    from .model import PAIR_DTYPE

    verts = np.array([[0.12, 0.06], [-0.12, 0.06], [-0.12, -0.06], [0.12, -0.06]])
    pairs = np.zeros(2, PAIR_DTYPE)
    pairs["landing"] = [(0.45, 0.0, 0.0), (0.3, 0.0, 0.15)]
    pairs["stance_normal"] = (0.0, 0.0, 1.0)
    pairs["height_change"] = [0.0, 0.15]
    pairs.setflags(write=False)  # as landing_pairs keeps them
    verts.setflags(write=False)
    record = ProblemLimits(0.981, 19.62, 0.8).record
    grid = packed_grid(10)
    coms = np.array([[0.0, 0.0, 0.8]])
    comds = np.array([[1.0, 0.0, 0.0]])
    codes = np.empty((1, 2), np.int64)
    latest = np.empty((1, 2))
    for step in (0.0, 0.3):
        batch_codes(coms, comds, verts, 4, pairs, record, grid, step, step > 0.0, codes, latest)
    # batches over the cores run with a swing-time limit only (capturable.codes_for); both copies
    parallel_codes(coms, comds, verts, 4, pairs, record, grid, 0.3, False, codes, latest)
    with one_core():
        parallel_codes(coms, comds, verts, 4, pairs, record, grid, 0.3, False, codes, latest)
    alphas = np.linspace(0.0, 1.0, 3)
    fixed_alpha_codes(coms[0], comds[0], verts, 4, pairs, record, grid, alphas, np.empty(3, np.int64))


__all__ = [
    "ALPHA_GOLDEN",
    "ALPHA_SCAN",
    "FLAT_TOLERANCE",
    "SWING_TIME_TOO_LONG",
    "alpha_search",
    "batch_codes",
    "fixed_alpha_codes",
    "hull_omega_range",
    "one_step_code",
    "parallel_codes",
]
