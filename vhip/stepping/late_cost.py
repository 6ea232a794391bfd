r"""The cheapest profile that steps late enough: a compiled SQP for a binding swing-time limit.

On flat ground the one-step plan is the cost-optimal profile of the hull problem; when it would
step before the minimum swing time :math:`T`, the plan solves

.. math::

    \min_{\lambda} \sum_{j=1}^{N-1} (\lambda_j - \lambda_{j-1})^2 \quad \text{s.t.} \quad
    h(\varphi) = 0, \quad t_{sw}(\varphi, \beta_{lo}(\omega_i)) \geq T, \quad
    \lambda_j \in [\lambda_{\min}, \lambda_{\max}], \quad \omega_i^2 = \varphi_N \in
    [\omega_{lo}^2, \omega_{hi}^2],

over the stiffnesses :math:`\lambda_j` [s^-2] (so that :math:`\varphi_{j+1} = \sum_{r \leq j}
\lambda_r \Delta_r`), with the boundedness residual :math:`h` of Eq. (44) [s], the step time
:math:`t_{sw}` of Appendix B (:func:`vhip.stepping.timing.switch_time`) [s] at the latest switch
:math:`\beta_{lo}` the stance rows allow (:func:`vhip.stepping.core.beta_range`), and the hull
problem's range of :math:`\omega_i`. A non-convex problem (the step-time constraint): this is a
sequential quadratic programming method from the cost-optimal profile, so it finds a local optimum
(on the tests' problems, the optimum of a multi-start IPOPT, :mod:`vhip.stepping.reference`).

Each iteration solves the quadratic model (Powell-damped BFGS, started at the cost's exact
Hessian) with the two constraints linearised (:math:`\nabla h` and :math:`\nabla t_{sw}` exact,
:func:`vhip.stepping.timing.switch_time_gradient`) and the bounds, by the dual active-set method
with the bounds apart (:func:`vhip.solvers.box_qp.box_dual_qp`), or, when the bounds cannot meet
the linearised rows, as an elastic problem by the primal one
(:func:`vhip.solvers.dense_qp.primal_qp`); then it takes a backtracking step on an :math:`\ell_1`
merit function. The result is checked, not trusted: h is
restored exactly along the segment to an extreme profile at the same :math:`\omega_i`
(:func:`vhip.stepping.timing.root_between`), and the profile must step at or after :math:`T` and
keep every bound, or the caller falls back to the blend of :mod:`vhip.stepping.plan_kernel`.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit, jit_leaf
from ..problem.boundedness import (
    boundedness_derivatives,
    boundedness_residual_scaled,
    phi_from_lambdas_into,
    stiffness_variation_cost,
)
from ..solvers.box_qp import box_dual_qp
from ..solvers.dense_qp import dot, primal_qp
from .core import beta_range, beta_range_slope
from .timing import root_between, switch_range, switch_time, switch_time_gradient

SQP_ITERATIONS = 30
"""Most SQP iterations before giving up (the caller then falls back)."""

SQP_TOLERANCE = 1e-7
"""Stop when the step's largest stiffness change is below this [s^-2] and the constraints hold to
1e-12 s."""

TIME_SLACK = 1e-9
"""The SQP aims at :math:`t_{sw} \\geq T +` this [s], so that restoring h exactly keeps :math:`T`."""

MULTIPLIER_CAP = 1e9
"""A subproblem whose multipliers exceed this (nearly dependent active rows) is solved elastic instead."""

ELASTIC_PRICE = 10.0
"""A subproblem whose linearised constraints the bounds cannot meet is solved elastic: missing them
costs this times the merit function's penalty per unit, and at least 1e6 [s^-4 per s] (then a
shorter step towards feasibility; the penalty itself is then raised to at least 1e3)."""

SMOOTHING_STEP = 1e-5
"""Relative step of the central differences of :math:`t_{sw}` once the SQP stalls on one of its kinks
(the exact gradient is used until then)."""

SHORT_STEP = 1.0 / 16.0
"""A line search step this short or shorter counts as a stall..."""

SHORT_STEPS = 2
"""...and this many of them switch the SQP to the differences of :data:`SMOOTHING_STEP`."""

NEAR_FEASIBLE = 1e-7
"""An iterate whose constraints hold to this (h [s]; the swing time with half of :data:`TIME_SLACK`
to spare) is kept as the answer should the SQP not converge; h is then restored exactly and every
requirement checked (an SQP near a kink of :math:`t_{sw}` can end 1e-9 to 1e-7 s short of h = 0)."""


@jit_leaf
def _late_time(u, delta, s, rows, nv, st, phi) -> float:
    """Step time [s] of the stiffnesses ``u`` at the latest switch the stance rows allow (-inf: none)."""
    phi_from_lambdas_into(u, delta, phi)
    n = delta.shape[0]
    if not phi[n] > 0.0:
        return -math.inf
    b_lo, b_hi = beta_range(rows, nv, st[0], st[1], st[2], st[3], math.sqrt(phi[n]))
    if b_lo > b_hi:
        return -math.inf
    return switch_time(phi, s, b_lo)[0]


@jit
def _h_gradient(phi, delta, zg, zdg, grad) -> None:
    r""":math:`\partial h / \partial \lambda_r = \Delta_r \sum_{j > r} \partial h / \partial \varphi_j`, from
    :func:`vhip.problem.boundedness.boundedness_derivatives` (the gradient in :math:`\varphi`)."""
    n = delta.shape[0]
    dphi = np.empty(n)
    hd = np.empty(n)
    h1 = np.empty(n)
    boundedness_derivatives(phi, delta, zg, zdg, dphi, hd, h1)
    acc = 0.0
    for r in range(n - 1, -1, -1):
        acc += dphi[r]  # d h / d phi_{r+1}
        grad[r] = delta[r] * acc


@jit_leaf
def _cost_gradient(u, grad) -> None:
    n = u.shape[0]
    for r in range(n):
        grad[r] = 0.0
    for j in range(1, n):
        d = 2.0 * (u[j] - u[j - 1])
        grad[j] += d
        grad[j - 1] -= d


@jit
def _subproblem(B, gc, gh, gt, delta, u, low, high, h_rhs, t_rhs, om_lo, om_hi, price, d, mult) -> bool:
    """The SQP's quadratic subproblem in the step ``d`` of the free stiffnesses: h linearised
    (equality), the swing time and the omega_i range (inequalities), the stiffness bounds.

    ``price`` 0: as it is, by the dual method with the bounds apart
    (:func:`vhip.solvers.box_qp.box_dual_qp`), which fails when the bounds cannot meet the
    linearised rows. ``price`` > 0: elastic, the h and swing-time rows may be missed at that price
    per unit (three slack variables), so that the step 0 is feasible and the primal method
    (:func:`vhip.solvers.dense_qp.primal_qp`) always has a solution. ``mult`` gets the multipliers
    of the four rows.
    """
    n = u.shape[0]
    free = np.empty(n, np.int64)
    nf = 0
    for r in range(n):
        if low[r] < high[r]:
            free[nf] = r
            nf += 1
    ns = 3 if price > 0.0 else 0  # slacks: h above, h below, swing time
    nv = nf + ns
    m = 4 if ns == 0 else 4 + 2 * nf + ns  # the elastic form has its bounds as rows
    C = np.zeros((m, nv))
    b = np.zeros(m)
    Bf = np.empty((nv, nv))
    gf = np.zeros(nv)
    lower = np.empty(nf)
    upper = np.empty(nf)
    for a in range(nf):
        r = free[a]
        gf[a] = gc[r]
        for c in range(nf):
            Bf[a, c] = B[r, free[c]]
        C[0, a] = gh[r]
        C[1, a] = gt[r]
        C[2, a] = delta[r]
        C[3, a] = -delta[r]
        lower[a] = min(low[r] - u[r], 0.0)
        upper[a] = max(high[r] - u[r], 0.0)
    b[0] = h_rhs
    b[1] = t_rhs
    b[2] = min(om_lo, 0.0)
    b[3] = min(-om_hi, 0.0)
    x = np.zeros(nv)
    if ns == 0:
        mu = np.empty(4 + 2 * nf)
        if not box_dual_qp(Bf, gf, C, b, 1, lower, upper, x, mu) or np.max(np.abs(mu)) > MULTIPLIER_CAP:
            return False  # (multipliers that large: nearly dependent active rows)
    else:
        mu = np.empty(m)
        for a in range(nf):
            C[4 + 2 * a, a] = 1.0
            C[5 + 2 * a, a] = -1.0
            b[4 + 2 * a] = lower[a]
            b[5 + 2 * a] = -upper[a]
        C[0, nf] = 1.0
        C[0, nf + 1] = -1.0
        C[1, nf + 2] = 1.0
        for k in range(ns):
            for c in range(nv):
                Bf[nf + k, c] = 0.0
                Bf[c, nf + k] = 0.0
            Bf[nf + k, nf + k] = 1e-6 * price
            gf[nf + k] = price
            C[4 + 2 * nf + k, nf + k] = 1.0  # slack >= 0
        x[nf] = max(h_rhs, 0.0)  # the step 0, the slacks taking up the rows' misses: feasible
        x[nf + 1] = max(-h_rhs, 0.0)
        x[nf + 2] = max(t_rhs, 0.0)
        if not primal_qp(Bf, gf, C, b, 1, x, mu):
            return False
    for r in range(n):
        d[r] = 0.0
    for a in range(nf):
        d[free[a]] = x[a]
    for k in range(4):
        mult[k] = mu[k]
    return True


@jit
def _gradients(u, smooth, low, high, delta, s, rows, nv, st, zg, zdg, phi, gc, gh, gt) -> None:
    r"""Gradients in the stiffnesses of the cost and of h (exact) and of :math:`t_{sw}` at the latest
    switch; a fixed stiffness has none.

    :math:`t_{sw}`'s is exact (:func:`vhip.stepping.timing.switch_time_gradient`, with that switch's
    slope in :math:`\omega_i`) unless ``smooth``: then central differences of step
    :data:`SMOOTHING_STEP` (one-sided where the other side leaves the :math:`\omega_i` at which the
    stance rows allow a switch, 0 where both do). :math:`t_{sw}` has kinks (where the switch crosses
    a grid point, or the stance row that sets the latest switch changes), and an optimum can sit on
    one: there the differences average the two sides, on which the SQP settles, where the exact
    one-sided gradients make it zigzag.
    """
    n = delta.shape[0]
    if smooth:
        t0 = _late_time(u, delta, s, rows, nv, st, phi)
        for r in range(n):
            if low[r] >= high[r]:
                gt[r] = 0.0
                continue
            step = SMOOTHING_STEP * max(abs(u[r]), 1.0)
            keep = u[r]
            u[r] = keep + step
            t_plus = _late_time(u, delta, s, rows, nv, st, phi)
            u[r] = keep - step
            t_minus = _late_time(u, delta, s, rows, nv, st, phi)
            u[r] = keep
            if math.isfinite(t_plus) and math.isfinite(t_minus):
                gt[r] = (t_plus - t_minus) / (2.0 * step)
            elif math.isfinite(t_plus) and math.isfinite(t0):
                gt[r] = (t_plus - t0) / step
            elif math.isfinite(t_minus) and math.isfinite(t0):
                gt[r] = (t0 - t_minus) / step
            else:
                gt[r] = 0.0
    phi_from_lambdas_into(u, delta, phi)
    if not smooth:
        for r in range(n):
            gt[r] = 0.0
        if phi[n] > 0.0:
            omega = math.sqrt(phi[n])
            b_lo, b_hi, slope = beta_range_slope(rows, nv, st[0], st[1], st[2], st[3], omega)
            if b_lo <= b_hi:
                switch_time_gradient(phi, s, delta, b_lo, slope / (2.0 * omega), gt)
    _cost_gradient(u, gc)
    _h_gradient(phi, delta, zg, zdg, gh)
    for r in range(n):
        if low[r] >= high[r]:
            gh[r] = 0.0
            gc[r] = 0.0
            gt[r] = 0.0


@jit
def _newton_feasibility(u, low, high, delta, s, rows, nv, st, zg, zdg, target, om_lo, om_hi, phi) -> None:
    r"""Newton steps on :math:`h = 0` and :math:`t_{sw} = ` ``target`` (the smallest change of the free
    stiffnesses, clipped to their bounds), kept while they reduce the violation: a near-feasible
    iterate of a stalled SQP has h up to :data:`NEAR_FEASIBLE`, and restoring that alone along a
    segment to an extreme profile can cost a few 1e-9 s of swing time."""
    n = delta.shape[0]
    gc = np.empty(n)
    gh = np.empty(n)
    gt = np.empty(n)
    trial = np.empty(n)
    _, viol, h, t = _merit(u, delta, s, rows, nv, st, zg, zdg, target, om_lo, om_hi, phi)
    for _ in range(4):
        if viol <= 1e-13:
            return
        _gradients(u, False, low, high, delta, s, rows, nv, st, zg, zdg, phi, gc, gh, gt)
        a11 = dot(gh, gh)
        a12 = dot(gh, gt)
        a22 = dot(gt, gt)
        det = a11 * a22 - a12 * a12
        if not det > 1e-14 * a11 * a22:
            return
        rt = max(target - t, 0.0)  # (a swing time above the target needs no change)
        y1 = (a22 * -h - a12 * rt) / det
        y2 = (a11 * rt - a12 * -h) / det
        for r in range(n):
            trial[r] = min(max(u[r] + y1 * gh[r] + y2 * gt[r], low[r]), high[r])
        _, v2, h2, t2 = _merit(trial, delta, s, rows, nv, st, zg, zdg, target, om_lo, om_hi, phi)
        if not (math.isfinite(t2) and v2 < viol):
            return
        for r in range(n):
            u[r] = trial[r]
        viol, h, t = v2, h2, t2


@jit_leaf
def _merit(u, delta, s, rows, nv, st, zg, zdg, target, om_lo, om_hi, phi):
    """``(cost, violation, h, t_sw)`` of the stiffnesses ``u``: the parts of the l1 merit function."""
    n = delta.shape[0]
    t = _late_time(u, delta, s, rows, nv, st, phi)  # (leaves the profile in phi)
    h = boundedness_residual_scaled(phi, delta, zg, zdg)
    viol = abs(h) + max(0.0, target - t) + max(0.0, om_lo - phi[n]) + max(0.0, phi[n] - om_hi)
    return stiffness_variation_cost(phi, delta), viol, h, t


@jit
def cheapest_late_profile(
    phi_start, lo, hi, s, delta, zg, zdg, rows, nv, st, lim, grid, min_step_time, phi_out
):
    r"""The cheapest profile that steps at or after ``min_step_time`` from ``phi_start`` (module docstring).

    Args:
        phi_start: The cost-optimal profile (N + 1 values), which steps too early [s^-2].
        lo, hi: Rows of the hull problem (:func:`vhip.problem.polytope.fill_rows`); overwritten.
        s, delta: Grid points and steps.
        zg, zdg: :math:`\bar{z}_i / g` [s^2] and :math:`\dot{\bar{z}}_i / g` [s].
        rows, nv, st: Stance rows, their number and the kernels' state record.
        lim, grid: The limits record and the packed grid.
        min_step_time: :math:`T` [s].
        phi_out: Output profile (N + 1 values).

    Returns:
        ``(ok, beta, iterations)``: whether a checked profile was found, its switch value
        :math:`\beta` [s^-1], and the SQP iterations used.
    """
    n = delta.shape[0]
    low = np.empty(n)
    high = np.empty(n)
    for r in range(n):
        low[r] = lo[r] / delta[r]
        high[r] = hi[r] / delta[r]
    om_lo, om_hi = lo[n], hi[n]  # phi_N
    u = np.empty(n)
    for r in range(n):
        u[r] = min(max((phi_start[r + 1] - phi_start[r]) / delta[r], low[r]), high[r])
    phi = np.empty(n + 1)
    trial = np.empty(n)
    gc = np.empty(n)
    gh = np.empty(n)
    gt = np.empty(n)
    B = np.zeros((n, n))
    for j in range(1, n):  # the cost's exact Hessian (tridiagonal), regularised along constant profiles
        B[j, j] += 2.0
        B[j - 1, j - 1] += 2.0
        B[j, j - 1] -= 2.0
        B[j - 1, j] -= 2.0
    for r in range(n):
        B[r, r] += 1e-8
    H0 = B.copy()
    d = np.empty(n)
    mult = np.zeros(4)
    target = min_step_time + TIME_SLACK
    rho = 1.0

    cost, viol, h, t = _merit(u, delta, s, rows, nv, st, zg, zdg, target, om_lo, om_hi, phi)
    best = np.empty(n)
    best_cost = math.inf
    iterations = 0
    converged = False
    smooth = False  # exact gradients until the SQP stalls (a kink of t_sw), then differences
    short_steps = 0
    _gradients(u, smooth, low, high, delta, s, rows, nv, st, zg, zdg, phi, gc, gh, gt)
    for it in range(SQP_ITERATIONS):
        iterations = it + 1
        if not (math.isfinite(t) and np.all(np.isfinite(gt))):
            return False, 0.0, iterations
        phi_from_lambdas_into(u, delta, phi)
        solved = False
        elastic = False
        for attempt in range(2):  # then with the model's Hessian reset to the cost's
            if attempt:
                B[:, :] = H0
            solved = _subproblem(B, gc, gh, gt, delta, u, low, high, -h, target - t, om_lo - phi[n],
                                 om_hi - phi[n], 0.0, d, mult)  # fmt: skip
            if not solved:  # a linearisation the bounds cannot meet (or a degenerate one): elastic
                elastic = True
                solved = _subproblem(B, gc, gh, gt, delta, u, low, high, -h, target - t, om_lo - phi[n],
                                     om_hi - phi[n], ELASTIC_PRICE * max(rho, 1e5), d, mult)  # fmt: skip
            if solved:
                break
        if not solved:
            return False, 0.0, iterations
        step_size = 0.0
        for r in range(n):
            step_size = max(step_size, abs(d[r]))
        if step_size <= SQP_TOLERANCE and viol <= 1e-12:
            converged = True
            break
        if not elastic:  # (an elastic subproblem's multipliers are its price)
            rho = max(rho, 2.0 * max(abs(mult[0]), abs(mult[1]), abs(mult[2]), abs(mult[3])))
        else:
            rho = max(rho, 1e3)
        slope = dot(gc, d) - rho * viol
        phi_now = cost + rho * viol
        alpha = 1.0
        accepted = False
        for _ in range(30):
            for r in range(n):
                trial[r] = min(max(u[r] + alpha * d[r], low[r]), high[r])
            c2, v2, h2, t2 = _merit(trial, delta, s, rows, nv, st, zg, zdg, target, om_lo, om_hi, phi)
            if math.isfinite(t2) and c2 + rho * v2 <= phi_now + 1e-4 * alpha * min(slope, 0.0):
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            if smooth:
                break
            smooth = True  # the exact gradients lead nowhere: smooth them, and start the model again
            B[:, :] = H0
            _gradients(u, smooth, low, high, delta, s, rows, nv, st, zg, zdg, phi, gc, gh, gt)
            continue
        switch = False
        if alpha <= SHORT_STEP and not smooth:
            short_steps += 1
            switch = short_steps >= SHORT_STEPS  # zigzagging on a kink
        # damped BFGS update of the Lagrangian's Hessian (none where the gradients change kind)
        sv = trial - u
        old_gl = gc - mult[0] * gh - mult[1] * gt
        smooth = smooth or switch
        _gradients(trial, smooth, low, high, delta, s, rows, nv, st, zg, zdg, phi, gc, gh, gt)
        yv = gc - mult[0] * gh - mult[1] * gt - old_gl
        bs = B @ sv
        sbs = dot(sv, bs)
        sy = dot(sv, yv)
        if sbs > 1e-300 and not switch:
            theta = 1.0 if sy >= 0.2 * sbs else 0.8 * sbs / (sbs - sy)
            rv = theta * yv + (1.0 - theta) * bs
            sr = dot(sv, rv)
            if sr > 1e-300:
                for i in range(n):
                    for k in range(n):
                        B[i, k] += rv[i] * rv[k] / sr - bs[i] * bs[k] / sbs
        for r in range(n):
            u[r] = trial[r]
        cost, viol, h, t = c2, v2, h2, t2
        if t >= min_step_time + 0.5 * TIME_SLACK and viol <= NEAR_FEASIBLE and cost < best_cost:
            best_cost = cost
            for r in range(n):
                best[r] = u[r]
    if not converged:  # the cheapest iterate that met the constraints (to h, restored below), if any
        if best_cost == math.inf:
            return False, 0.0, iterations
        for r in range(n):
            u[r] = best[r]
        _newton_feasibility(u, low, high, delta, s, rows, nv, st, zg, zdg, target, om_lo, om_hi, phi)
    # restore h exactly at this omega_i, then check every requirement
    phi_from_lambdas_into(u, delta, phi)
    omega = math.sqrt(phi[n])
    work = np.empty((6, n + 1))
    ok, b_lo, _, _, _ = switch_range(omega, rows, nv, st, lim, grid, lo, hi, work)
    if not ok:
        return False, 0.0, iterations
    if boundedness_residual_scaled(phi, delta, zg, zdg) < 0.0:
        root_between(work[0], phi, delta, zg, zdg, 0.0, phi_out)
    else:
        root_between(phi, work[1], delta, zg, zdg, 0.0, phi_out)
    if abs(boundedness_residual_scaled(phi_out, delta, zg, zdg)) > 1e-10:
        return False, 0.0, iterations
    for r in range(n):
        inc = phi_out[r + 1] - phi_out[r]
        if inc < lo[r] - 1e-12 * (1.0 + lo[r]) or inc > hi[r] + 1e-12 * (1.0 + hi[r]):
            return False, 0.0, iterations
    if not (om_lo * (1.0 - 1e-12) <= phi_out[n] <= om_hi * (1.0 + 1e-12)):
        return False, 0.0, iterations
    if switch_time(phi_out, s, b_lo)[0] < min_step_time:
        return False, 0.0, iterations
    return True, b_lo, iterations


__all__ = [
    "SHORT_STEP",
    "SHORT_STEPS",
    "SMOOTHING_STEP",
    "SQP_ITERATIONS",
    "SQP_TOLERANCE",
    "TIME_SLACK",
    "cheapest_late_profile",
]
