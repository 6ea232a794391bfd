r"""Compiled kernel of the dedicated capture-problem solver: exact verdict, then active-set Newton.

Notation (see :mod:`vhip.problem.capture_problem`): ``phi[0] = 0`` and
variables ``phi[1..N]``; the N + 1 linear rows and their bounds ``lo``/``hi``
are those of :mod:`vhip.problem.polytope`. Structure used:

* the cost (32) is :math:`\|J \varphi\|^2` with :math:`J` tridiagonal, so its
  Hessian is pentadiagonal;
* the boundedness function :math:`h` (44) is a sum of two-variable terms, so
  its Hessian is tridiagonal; it is convex and decreasing in every
  :math:`\varphi_j`, which gives the exact verdict of
  :func:`vhip.problem.polytope.verdict`.

Optimisation is a primal active-set Newton-Lagrange method (SQP with exact
Hessian) on the equality :math:`h = 0`. An active row fixes a difference (or
an end value), so the free variables are contiguous *blocks* of
:math:`\varphi` moving together; the reduced Hessian stays pentadiagonal and
each Newton step costs O(N) (banded LDL^T with bandwidth 2, bordered by
:math:`\nabla h`, with an inertia check). Globalisation: ratio test on the
inactive rows and an Armijo line search on the merit :math:`f + \rho |h|`.
If the iterations fail, the solver restarts from the feasible point of the
segment :math:`[\varphi^{\min}, \varphi^{\max}]` where :math:`h = 0`.
"""

from __future__ import annotations

import math

import numpy as np

from ..._jit import jit, jit_leaf, warmup
from ...model.roots import illinois_update, secant_point
from ...problem.boundedness import (
    boundedness_derivatives,
    boundedness_residual_scaled,
    packed_grid,
    stiffness_variation_cost,
)
from ...problem.polytope import TOL_H, fill_rows, max_row_violation, verdict
from ...problem.status import Code

MAX_ITERATIONS = 200
"""Default cap on the Newton iterations of each phase (outcome ``ITERATION_LIMIT`` past it)."""

OPTIMAL_TOLERANCE = 1e-12
"""Largest violation of an ``optimal`` point: rows (relative to max(1, phi_N bound)) and |h| [s]."""

CONVERGED_STEP = 1e-6
"""Relative size of a full Newton step after which the next one (about its square) is skipped."""

FEASIBLE_TOLERANCE = 1e-10
"""Largest |h| [s] of the ``feasible`` fallback point."""

# Workspace: one float array of _NB_WORK rows and one integer array of _NB_IWORK rows, N + 1 columns.
# Rows 0-23 are the Newton iterations' (active_set_newton names them); the others:
_W_PHI_MIN, _W_PHI_MAX, _W_FEAS, _W_LO, _W_HI, _W_SEG_A, _W_SEG_B = 24, 25, 26, 27, 28, 29, 30
_NB_WORK = 31
_NB_IWORK = 4  # blocks, reduced indices, entry order, working set


@jit(inline="always")
def _cost_grad(phi, inv_delta, grad, lam):
    """Cost (32) and its gradient in phi[1..N] (grad[i-1] is d/dphi_i); ``lam`` is scratch."""
    n = inv_delta.shape[0]
    for j in range(n):
        lam[j] = (phi[j + 1] - phi[j]) * inv_delta[j]
    total = 0.0
    # g_j = d f / d lambda_j = 2 (r_j - r_{j+1}) with r_j = lambda_j - lambda_{j-1} (r_0 = r_N = 0);
    # phi_i enters lambda_{i-1} with +1/delta_{i-1} and lambda_i with -1/delta_i
    prev_g = 0.0
    for j in range(n):
        r = lam[j] - lam[j - 1] if j >= 1 else 0.0
        r_next = lam[j + 1] - lam[j] if j + 1 <= n - 1 else 0.0
        g = 2.0 * (r - r_next)
        total += r * r
        if j >= 1:
            grad[j - 1] = prev_g * inv_delta[j - 1] - g * inv_delta[j]
        prev_g = g
    grad[n - 1] = prev_g * inv_delta[n - 1]
    return total


@jit(inline="always")
def _ldl_band(d, e1, e2, m, dd, l1, l2):
    negatives = 0
    for i in range(m):
        a2 = 0.0
        a1 = 0.0
        if i >= 2:
            a2 = e2[i] / dd[i - 2]
        if i >= 1:
            t = e1[i]
            if i >= 2:
                t -= a2 * dd[i - 2] * l1[i - 1]
            a1 = t / dd[i - 1]
        piv = d[i]
        if i >= 1:
            piv -= a1 * a1 * dd[i - 1]
        if i >= 2:
            piv -= a2 * a2 * dd[i - 2]
        if not abs(piv) > 1e-13 * (abs(d[i]) + 1e-300):
            return -1
        if piv < 0.0:
            negatives += 1
        dd[i] = piv
        l1[i] = a1
        l2[i] = a2
    return negatives


@jit(inline="always")
def _solve_band(dd, l1, l2, m, b, x):
    """Solve L D L^T x = b with the factors of :func:`_ldl_band` (``dd`` holds 1 / D)."""
    for i in range(m):
        t = b[i]
        if i >= 1:
            t -= l1[i] * x[i - 1]
        if i >= 2:
            t -= l2[i] * x[i - 2]
        x[i] = t
    for i in range(m):
        x[i] /= dd[i]
    for i in range(m - 1, -1, -1):
        t = x[i]
        if i + 1 < m:
            t -= l1[i + 1] * x[i + 1]
        if i + 2 < m:
            t -= l2[i + 2] * x[i + 2]
        x[i] = t


@jit
def _root_on_segment(phi_a, phi_b, delta, alpha, beta, out, tolerance, max_iter):
    """Point of [phi_a, phi_b] where h = 0 (to ``tolerance`` [s]), or the end closest to it.

    h decreases along the segment since phi_b >= phi_a componentwise:
    when h(phi_a) <= 0 the result is phi_a, when h(phi_b) >= 0 it is phi_b,
    otherwise at most ``max_iter`` safeguarded secant (Illinois) iterations.
    Returns h at the result.
    """
    n = delta.shape[0]
    t_lo, t_hi = 0.0, 1.0
    for i in range(n + 1):
        out[i] = phi_a[i]
    h_lo = boundedness_residual_scaled(out, delta, alpha, beta)
    for i in range(n + 1):
        out[i] = phi_b[i]
    h_hi = boundedness_residual_scaled(out, delta, alpha, beta)
    if h_lo <= 0.0:
        for i in range(n + 1):
            out[i] = phi_a[i]
        return h_lo
    if h_hi >= 0.0:
        return h_hi
    side = 0
    h = h_hi
    for _ in range(max_iter):
        t = secant_point(t_lo, h_lo, t_hi, h_hi)
        for i in range(n + 1):
            out[i] = phi_a[i] + t * (phi_b[i] - phi_a[i])
        h = boundedness_residual_scaled(out, delta, alpha, beta)
        if abs(h) <= tolerance or t_hi - t_lo < 1e-16:
            break
        t_lo, h_lo, t_hi, h_hi, side = illinois_update(t, h, t_lo, h_lo, t_hi, h_hi, side)
    return h


@jit(inline="always")
def _blocks(act, n, blk, red):
    """Group variables tied by active difference rows into blocks; number the free blocks.

    ``blk[i]`` is the block of phi_{i+1}; ``red[b]`` the reduced index of block
    b, or -1 when an active end row (phi_1 or phi_N) fixes it. Returns the
    number m of free blocks.
    """
    nb = 0
    blk[0] = 0
    for i in range(1, n):
        if act[i] == 0:
            nb += 1
        blk[i] = nb
    nb += 1
    for b in range(nb):
        red[b] = 0
    if act[0] != 0:
        red[blk[0]] = -1
    if act[n] != 0:
        red[blk[n - 1]] = -1
    m = 0
    for b in range(nb):
        if red[b] == 0:
            red[b] = m
            m += 1
    return m


@jit(inline="always")
def _reduced_system(n, m, blk, red, mu, gf, gh, fhd, fh1, fh2, hhd, hh1, rd, re1, re2, gr, hr):
    """Block-reduced Hessian of the Lagrangian (pentadiagonal bands), its gradient and grad h."""
    if blk[n - 1] == n - 1:
        # no active difference row: each variable is a block, the bands only shift past a fixed phi_1
        first = 1 if red[0] < 0 else 0
        for k in range(m):
            i = k + first
            rd[k] = fhd[i] + mu * hhd[i]
            gr[k] = gf[i] + mu * gh[i]
            hr[k] = gh[i]
            re1[k] = fh1[i - 1] + mu * hh1[i - 1] if k >= 1 else 0.0
            re2[k] = fh2[i - 2] if k >= 2 else 0.0
        return
    for k in range(m):
        rd[k] = 0.0
        re1[k] = 0.0
        re2[k] = 0.0
        gr[k] = 0.0
        hr[k] = 0.0
    for i in range(n):
        bi = red[blk[i]]
        if bi < 0:
            continue
        gr[bi] += gf[i] + mu * gh[i]
        hr[bi] += gh[i]
        for o in range(3):
            j = i + o
            if j >= n:
                break
            bj = red[blk[j]]
            if bj < 0:
                continue
            if o == 0:
                rd[bi] += fhd[i] + mu * hhd[i]
            else:
                w = fh1[i] + mu * hh1[i] if o == 1 else fh2[i]
                if bi == bj:
                    rd[bi] += 2.0 * w
                elif bj - bi == 1:
                    re1[bj] += w
                else:
                    re2[bj] += w


@jit(inline="always")
def _factor_with_inertia(rd, re1, re2, m, hr, l0, l1, l2, z):
    """Factor the reduced Hessian, shifted until the bordered KKT matrix has inertia (m, 1, 0).

    That is: positive definite, or a single negative pivot with hr^T H^-1 hr < 0,
    so that the Newton-Lagrange step is a descent on the tangent space of h.
    Returns ``hr^T H^-1 hr`` (z = H^-1 hr), or 0 when no shift works.
    """
    shift = 0.0
    diag_max = 0.0
    for k in range(m):
        diag_max = max(diag_max, abs(rd[k]))
    for _ in range(60):
        for k in range(m):
            rd[k] += shift
        neg = _ldl_band(rd, re1, re2, m, l0, l1, l2)
        for k in range(m):
            rd[k] -= shift
        if neg >= 0 and neg <= 1:
            _solve_band(l0, l1, l2, m, hr, z)
            hz = 0.0
            for k in range(m):
                hz += hr[k] * z[k]
            if (neg == 0 and hz > 0.0) or (neg == 1 and hz < 0.0):
                return hz
        shift = max(1e-10 * (1.0 + diag_max), 10.0 * shift)
    return 0.0


@jit(inline="always")
def _ratio_test(phi, d, act, lo, hi, rows, n):
    """Longest step t <= 1 along ``d`` keeping the inactive rows in bounds, and the blocking row.

    The row is returned as +(r + 1) for an upper bound, -(r + 1) for a lower one, 0 for none.
    """
    t_max = 1.0
    block_row = 0
    for r in range(n + 1):
        if act[r] != 0:
            continue
        if r == 0:
            rate = d[1]
        elif r < n:
            rate = d[r + 1] - d[r]
        else:
            rate = d[n]
        if r == 0:
            value = phi[1]
        elif r < n:
            value = phi[r + 1] - phi[r]
        else:
            value = phi[n]
        if rate < 0.0:
            t = (lo[r] - value) / rate
            if t < t_max:
                t_max = max(t, 0.0)
                block_row = -(r + 1)
        elif rate > 0.0:
            t = (hi[r] - value) / rate
            if t < t_max:
                t_max = max(t, 0.0)
                block_row = r + 1
    return t_max, block_row


@jit(inline="always")
def _line_search(phi, d, t_max, f, h, slope, rho, delta, alpha, beta, trial):
    """Armijo backtracking on the merit f + rho |h| from ``t_max``; returns the step, or -1 if none."""
    n = delta.shape[0]
    merit0 = f + rho * abs(h)
    dmerit = slope - rho * abs(h)
    t = t_max
    for _ in range(40):
        for i in range(n + 1):
            trial[i] = phi[i] + t * d[i]
        ft = stiffness_variation_cost(trial, delta)
        ht = boundedness_residual_scaled(trial, delta, alpha, beta)
        if ft + rho * abs(ht) <= merit0 + 1e-4 * t * min(dmerit, 0.0) + 1e-15 * (1.0 + abs(merit0)):
            return t
        t *= 0.5
    return -1.0


@jit(inline="always")
def _worst_multiplier(act, gf, gh, mu, n, work, gy):
    """Active row whose multiplier has the wrong sign (the most), or -1 if the point is a KKT point."""
    for i in range(n):
        work[i] = gf[i] + mu * gh[i]
    acc = 0.0
    for k in range(n - 1, -1, -1):
        acc += work[k]  # sum_{j >= k+1} G_j, phi_j index j-1 = k..n-1
        gy[k] = acc
    m_n = 0.0
    nfree = 0
    gscale = 1e-12
    for k in range(n):
        gscale = max(gscale, abs(gy[k]))
        if act[k] == 0:
            m_n += gy[k]
            nfree += 1
    if act[n] != 0 and nfree > 0:
        m_n /= nfree
    else:
        m_n = 0.0
    worst = -1
    worst_val = 1e-9 * gscale
    for k in range(n):
        if act[k] == -1:
            viol = -(gy[k] - m_n)
        elif act[k] == 1:
            viol = gy[k] - m_n
        else:
            continue
        if viol > worst_val:
            worst_val = viol
            worst = k
    if act[n] == -1 and -m_n > worst_val:
        worst = n
    elif act[n] == 1 and m_n > worst_val:
        worst = n
    return worst


@jit(inline="always")
def _kkt_direction(m, h, rd, re1, re2, gr, hr, l0, l1, l2, x, z, dv):
    """Newton-Lagrange direction ``dv`` on the free blocks and the multiplier change.

    Returns ``(ok, dmu, step_max)``; ``ok`` is False when no shift of the
    reduced Hessian gives the right inertia.
    """
    hz = _factor_with_inertia(rd, re1, re2, m, hr, l0, l1, l2, z)
    if hz == 0.0:
        return False, 0.0, 0.0
    _solve_band(l0, l1, l2, m, gr, x)
    hx = 0.0
    for k in range(m):
        hx += hr[k] * x[k]
    dmu = (h - hx) / hz
    step_max = 0.0
    for k in range(m):
        dv[k] = -x[k] - dmu * z[k]
        step_max = max(step_max, abs(dv[k]))
    return True, dmu, step_max


@jit(inline="always")
def _activate_row(phi, act, order, clock, block_row, lo, hi, n):
    """Add the row that blocked the step (+(r + 1) upper, -(r + 1) lower) to the working set, on its bound."""
    r = abs(block_row) - 1
    side = 1 if block_row > 0 else -1
    act[r] = side
    order[r] = clock
    bound = hi[r] if side > 0 else lo[r]
    if r == 0:
        phi[1] = bound
    elif r < n:
        phi[r + 1] = phi[r] + bound
    else:
        phi[n] = bound


@jit_leaf
def active_set_newton(phi, grid, lo, hi, alpha, beta, act, max_iter, ws, iws):
    """Active-set Newton-Lagrange iterations from ``phi`` (a point of the polytope), in place.

    ``act[r]`` is 0 (inactive), -1 / +1 (at lower / upper bound) or 2
    (equality row); it is updated. ``ws`` and ``iws`` are scratch (see
    :func:`workspace`). Returns ``(code, iterations)``: OPTIMAL, FAILURE, or
    ITERATION_LIMIT.
    """
    n = grid.shape[1] - 1
    delta, inv_delta = grid[1, :n], grid[2, :n]
    fhd, fh1, fh2 = grid[3], grid[4], grid[5]  # cost Hessian bands, fixed for the grid
    gf, gh, hhd, hh1, work = ws[3], ws[4], ws[5], ws[6], ws[7]
    rd, re1, re2, l0, l1, l2, gr, hr = ws[8], ws[9], ws[10], ws[11], ws[12], ws[13], ws[14], ws[15]
    x, z, dv, d, trial, gy = ws[16], ws[17], ws[18], ws[19], ws[20], ws[22]
    rows = ws[21]
    blk, red, order = iws[0], iws[1], iws[2]
    order[:] = 0
    clock = 1  # order in which rows entered the working set
    mu = 0.0
    rho = 1.0
    scale_phi = max(1.0, phi[n])
    for it in range(max_iter):
        m = _blocks(act, n, blk, red)
        f = _cost_grad(phi, inv_delta, gf, work)
        h = boundedness_derivatives(phi, delta, alpha, beta, gh, hhd, hh1)
        if m == 0:
            if abs(h) > TOL_H:
                # over-constrained working set: release the latest inequality
                best = -1
                for r in range(n + 1):
                    if (act[r] == 1 or act[r] == -1) and (best < 0 or order[r] > order[best]):
                        best = r
                if best < 0:
                    return Code.FAILURE.value, it
                act[best] = 0
                continue
        else:
            _reduced_system(n, m, blk, red, mu, gf, gh, fhd, fh1, fh2, hhd, hh1, rd, re1, re2, gr, hr)
            ok, dmu, step_max = _kkt_direction(m, h, rd, re1, re2, gr, hr, l0, l1, l2, x, z, dv)
            if not ok:
                return Code.FAILURE.value, it
            if step_max > 1e-11 * scale_phi or abs(h) > TOL_H:
                slope = 0.0
                for i in range(n):
                    bi = red[blk[i]]
                    d[i + 1] = dv[bi] if bi >= 0 else 0.0
                    slope += gf[i] * d[i + 1]
                d[0] = 0.0
                t_max, block_row = _ratio_test(phi, d, act, lo, hi, rows, n)
                rho = max(rho, 2.0 * abs(mu + dmu) + 1e-6)
                t = _line_search(phi, d, t_max, f, h, slope, rho, delta, alpha, beta, trial)
                if t < 0.0:
                    if t_max == 0.0 and block_row != 0:
                        t = 0.0
                    else:
                        return Code.FAILURE.value, it
                for i in range(n + 1):
                    phi[i] = phi[i] + t * d[i]
                mu += t * dmu
                if t == 1.0 and block_row == 0 and step_max <= CONVERGED_STEP * scale_phi:
                    # quadratic convergence: the next step would be ~ step^2; check KKT at the new point
                    _cost_grad(phi, inv_delta, gf, work)
                    h = boundedness_derivatives(phi, delta, alpha, beta, gh, hhd, hh1)
                    if abs(h) <= TOL_H:
                        worst = _worst_multiplier(act, gf, gh, mu, n, work, gy)
                        if worst < 0:
                            return Code.OPTIMAL.value, it + 1
                if block_row != 0 and t == t_max:
                    _activate_row(phi, act, order, clock, block_row, lo, hi, n)
                    clock += 1
                continue
        # converged on the working set: release an active row whose multiplier has the wrong sign
        worst = _worst_multiplier(act, gf, gh, mu, n, work, gy)
        if worst < 0:
            return Code.OPTIMAL.value, it
        act[worst] = 0
    return Code.ITERATION_LIMIT.value, max_iter


@jit_leaf
def _profile(p1, lam_rest, s, phi):
    r"""Profile with :math:`\varphi_1 = p_1` and the constant stiffness ``lam_rest`` on segments 1..N-1."""
    n = s.shape[0] - 1
    phi[0] = 0.0
    phi[1] = p1
    for j in range(2, n + 1):
        phi[j] = p1 + lam_rest * (s[j] * s[j] - s[1] * s[1])


@jit_leaf
def _initial_point(delta, s, lo, hi, alpha, beta, phi, act, ws):
    """Starting point of the iterations, and its working set (the equality rows).

    phi_1 mid-range, then a constant stiffness chosen so that h = 0 when the
    rows allow it (a 1-D root on that family of profiles, to 1e-6 s; the
    Newton steps polish it), else the constant profile clipped into the rows.
    """
    n = delta.shape[0]
    for r in range(n + 1):
        act[r] = 2 if lo[r] == hi[r] else 0
    p1 = 0.5 * (lo[0] + hi[0])
    rest = 1.0 - s[1] * s[1]
    lam_lo = max(lo[1] / delta[1], (lo[n] - p1) / rest)
    lam_hi = min(hi[1] / delta[1], (hi[n] - p1) / rest)
    if lam_lo <= lam_hi:
        _profile(p1, lam_lo, s, ws[_W_SEG_A])
        _profile(p1, lam_hi, s, ws[_W_SEG_B])
        _root_on_segment(ws[_W_SEG_A], ws[_W_SEG_B], delta, alpha, beta, phi, 1e-6, 4)
        return
    lam = p1 / delta[0]
    p_n = min(max(p1 + lam * rest, lo[n]), hi[n])
    lam_rest = (p_n - p1) / rest
    lam_lo = lo[1] / delta[1]
    lam_hi = hi[1] / delta[1]
    if lam_rest < lam_lo or lam_rest > lam_hi:
        lam_rest = min(max(lam_rest, lam_lo), lam_hi)
        p1 = min(max(p_n - lam_rest * rest, lo[0]), hi[0])
        # p1 was clipped: the profile ends at p1 + lam_rest * rest, keep it in row N
        p_end = min(max(p1 + lam_rest * rest, lo[n]), hi[n])
        lam_rest = min(max((p_end - p1) / rest, lam_lo), lam_hi)
    _profile(p1, lam_rest, s, phi)


@jit_leaf
def _warm_point(warm, lo, hi, phi):
    """Clip a warm start into the polytope row by row; False if its last row leaves the bounds."""
    n = lo.shape[0] - 1
    p = min(max(warm[1], lo[0]), hi[0])
    phi[1] = p
    for j in range(1, n):
        p = p + min(max(warm[j + 1] - warm[j], lo[j]), hi[j])
        phi[j + 1] = p
    return lo[n] <= phi[n] <= hi[n]


@jit_leaf
def _accept(phi, delta, lo, hi, alpha, beta, rows):
    """Whether ``phi`` satisfies every constraint to :data:`OPTIMAL_TOLERANCE`."""
    n = delta.shape[0]
    return (
        max_row_violation(phi, lo, hi, rows) <= OPTIMAL_TOLERANCE * max(1.0, hi[n])
        and abs(boundedness_residual_scaled(phi, delta, alpha, beta)) <= OPTIMAL_TOLERANCE
    )


@jit_leaf
def _finish(phi, delta, lambda_min, lambda_max, lambdas):
    r"""Fill the stiffnesses of ``phi``; return (cost (32), omega_i, lambda_i).

    Each :math:`\lambda_j = (\varphi_{j+1} - \varphi_j) / \Delta_j` is
    clamped to :math:`[\lambda_{\min}, \lambda_{\max}]`: an accepted ``phi``
    meets its rows to the solver tolerance, and the difference of two large
    phis can round outside the bounds by ~1e-12 relative at large N.
    """
    n = delta.shape[0]
    for j in range(n):
        lambdas[j] = min(max((phi[j + 1] - phi[j]) / delta[j], lambda_min), lambda_max)
    return stiffness_variation_cost(phi, delta), math.sqrt(phi[n]), lambdas[n - 1]


@jit
def workspace(n):
    """Scratch of one solve for N = ``n``: (float rows, integer rows)."""
    return np.empty((_NB_WORK, n + 1)), np.empty((_NB_IWORK, n + 1), np.int64)


@jit_leaf
def optimize_rows(grid, lo, hi, lambda_min, lambda_max, alpha, beta, warm, max_iter, phi, lambdas, ws, iws):
    """Optimise a problem whose exact verdict (:func:`check_rows`) said feasible.

    Args:
        grid: Packed grid (:func:`vhip.problem.boundedness.packed_grid`).
        lo, hi: Row bounds (:func:`vhip.problem.polytope.fill_rows`).
        lambda_min, lambda_max: Stiffness bounds [s^-2] (the profile is clamped to them).
        alpha, beta: :math:`\\bar{z}_i / g` [s^2] and :math:`\\dot{\\bar{z}}_i / g` [s].
        warm: Initial guess (N + 1 values) or an empty array.
        max_iter: Iteration cap of each phase.
        phi, lambdas: Outputs (zeros when not found).
        ws, iws: Workspace of :func:`workspace` (phi_min, phi_max filled by :func:`check_rows`).

    Returns:
        ``(code, iterations, cost, omega_i, lambda_i)`` (cost, omega_i and
        lambda_i are 0 when not found).
    """
    n = grid.shape[1] - 1
    delta, s = grid[1, :n], grid[0]
    phi_min, phi_max, feas = ws[_W_PHI_MIN], ws[_W_PHI_MAX], ws[_W_FEAS]
    rows = ws[21]
    act = iws[3]
    _initial_point(delta, s, lo, hi, alpha, beta, phi, act, ws)
    if warm.shape[0] == n + 1 and not _warm_point(warm, lo, hi, phi):
        _initial_point(delta, s, lo, hi, alpha, beta, phi, act, ws)
    code, iters = active_set_newton(phi, grid, lo, hi, alpha, beta, act, max_iter, ws, iws)
    if code == Code.OPTIMAL.value and _accept(phi, delta, lo, hi, alpha, beta, rows):
        cost, omega, lam = _finish(phi, delta, lambda_min, lambda_max, lambdas)
        return Code.OPTIMAL.value, iters, cost, omega, lam
    # fallback: restart from the feasible point of [phi_min, phi_max] where h = 0
    _root_on_segment(phi_min, phi_max, delta, alpha, beta, feas, 1e-15, 200)
    for i in range(n + 1):
        phi[i] = feas[i]
    for r in range(n + 1):
        act[r] = 2 if lo[r] == hi[r] else 0
    code2, iters2 = active_set_newton(phi, grid, lo, hi, alpha, beta, act, max_iter, ws, iws)
    iters += iters2
    if code2 == Code.OPTIMAL.value and _accept(phi, delta, lo, hi, alpha, beta, rows):
        cost, omega, lam = _finish(phi, delta, lambda_min, lambda_max, lambdas)
        return Code.OPTIMAL.value, iters, cost, omega, lam
    for i in range(n + 1):
        phi[i] = feas[i]
    if abs(boundedness_residual_scaled(phi, delta, alpha, beta)) <= FEASIBLE_TOLERANCE:
        cost, omega, lam = _finish(phi, delta, lambda_min, lambda_max, lambdas)
        return Code.FEASIBLE.value, iters, cost, omega, lam
    for i in range(n + 1):
        phi[i] = 0.0
    if code == Code.ITERATION_LIMIT.value and code2 == Code.ITERATION_LIMIT.value:
        return Code.ITERATION_LIMIT.value, iters, 0.0, 0.0, 0.0
    return Code.FAILURE.value, iters, 0.0, 0.0, 0.0


@jit(inline="always")
def check_rows(delta, lo, hi, alpha, beta, ws):
    """Exact verdict of the rows (filling phi_min, phi_max in the workspace for :func:`optimize_rows`)."""
    return verdict(delta, lo, hi, alpha, beta, ws[_W_PHI_MIN], ws[_W_PHI_MAX])


@jit
def solve_problem(grid, limits, zbar, zbar_deriv, omega_min, omega_max, warm, max_iter, out):
    """Solve one capture problem given as its limits record and initial state (the Python entry point).

    Args:
        grid: Packed grid, rows ``s`` and ``delta`` (:func:`vhip.problem.boundedness.packed_grid`).
        limits: One-element :data:`vhip.problem.capture_problem.LIMITS_DTYPE` record.
        zbar, zbar_deriv: :math:`\\bar{z}_i` [m] and :math:`\\dot{\\bar{z}}_i` [m/s].
        omega_min, omega_max: Range of :math:`\\omega_i` [s^-1].
        warm: Initial guess of ``phi`` (N + 1) or an empty array.
        max_iter: Iteration cap of each phase.
        out: Output of 2 N + 1 values: ``phi`` (N + 1) then ``lambdas`` (N).

    Returns:
        ``(code, iterations, cost, omega_i, lambda_i)``.
    """
    n = grid.shape[1] - 1
    lim = limits[0]
    delta = grid[1, :n]
    ws, iws = workspace(n)
    lo, hi = ws[_W_LO], ws[_W_HI]
    fill_rows(
        delta,
        lim.lambda_min,
        lim.lambda_max,
        lim.gravity,
        lim.z_low,
        lim.z_high,
        omega_min,
        omega_max,
        lo,
        hi,
    )
    g = lim.gravity
    alpha = zbar / g
    beta = zbar_deriv / g
    phi = out[: n + 1]
    lambdas = out[n + 1 :]
    for i in range(2 * n + 1):
        out[i] = 0.0
    code = check_rows(delta, lo, hi, alpha, beta, ws)
    if code != Code.FEASIBLE_VERDICT.value:
        return code, 0, 0.0, 0.0, 0.0
    return optimize_rows(
        grid, lo, hi, lim.lambda_min, lim.lambda_max, alpha, beta, warm, max_iter, phi, lambdas, ws, iws
    )


@warmup("dedicated solver")
def _warmup() -> None:
    from ...problem.capture_problem import LIMITS_DTYPE

    record = np.zeros(1, LIMITS_DTYPE)
    record[0] = (0.981, 19.62, 9.81, 0.8, 0.8)
    record.setflags(write=False)
    out = np.empty(21)
    solve_problem(packed_grid(10), record, 0.85, 0.1, 2.5, 4.4, np.empty(0), MAX_ITERATIONS, out)
    solve_problem(packed_grid(10), record, 0.85, 0.1, 2.5, 4.4, out[:11].copy(), MAX_ITERATIONS, out)


__all__ = [
    "MAX_ITERATIONS",
    "active_set_newton",
    "check_rows",
    "optimize_rows",
    "solve_problem",
    "workspace",
]
