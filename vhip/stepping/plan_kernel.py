r"""Compiled one-step plan for one (stance, landing) pair: cost-optimal profile, step time, takeoff CoP.

1. **Cost-optimal profile** (no swing-time limit). Flat ground: the zero-step
   problem on :math:`\operatorname{conv}(S \cup \{\mathbf{r}_f\})` (k = 1),
   solved exactly by :func:`vhip.solvers.dedicated.kernel.optimize_rows`;
   any :math:`\beta` of :func:`vhip.stepping.core.beta_range` at its
   :math:`\omega_i` then gives a valid plan, so its step times form the range
   :math:`[t_{sw}(\beta_{hi}), t_{sw}(\beta_{lo})]`. Height change: the switch
   ratio fixes the profile. The plan takes the middle of the feasible ratios
   that step no earlier than :math:`T`: between the smallest feasible
   :math:`\alpha` and the largest (the earliest step) whose cost-optimal
   profile (the zero-step problem at that ratio) steps at or after :math:`T`
   (:data:`ALPHA_SCAN` samples, then bisections): both ends are edges of
   feasibility that replanning could not follow. The cost is optimal at that ratio.
2. **Step time.** The earliest time of that range not before the minimum
   swing time :math:`T` (the foot lands as soon as it may), found by
   bisection (:math:`t_{sw}` decreases in :math:`\beta`).
3. **Swing-time limit binding** (:math:`t_{sw}(\beta_{lo}) < T`): the
   latest-step profile (:func:`vhip.stepping.timing.latest_step`) steps at
   :math:`t_{\max} \geq T` or no plan exists (:data:`SWING_TIME_TOO_LONG`, decided in
   microseconds when :func:`vhip.stepping.bound.rejects` proves it, which then gives the bound as ``latest``);
   the controller follows that profile (the most time margin). :func:`vhip.stepping.plan.plan_step`
   wants the cheapest profile that steps at or after :math:`T`: on flat ground the SQP of
   :mod:`vhip.stepping.late_cost` from the cost-optimal profile (a local optimum; on the
   tests' problems IPOPT's, to 1e-6 relative), without the latest-step search; where it
   does not converge, the first blend between the two profiles (stiffnesses mixed linearly,
   then :math:`h = 0` restored along the polytope's extreme points at its
   :math:`\omega_i`) whose latest step reaches :math:`T` (bisection), which the SQP then
   starts from. On a stair, that blend (its cost is an upper bound of the optimum).
4. **Takeoff CoP** :math:`\mathbf{r}_i = \mathbf{r}_f + (\boldsymbol{\xi} -
   \mathbf{r}_f) / (1 - \alpha)`, lifted onto the stance plane.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .._jit import jit, warmup
from ..model.frame import lift_onto_plane
from ..problem.boundedness import boundedness_residual_scaled, packed_grid, stiffness_variation_cost
from ..problem.polytope import fill_rows
from ..problem.status import Code
from ..solvers.dedicated.kernel import check_rows, optimize_rows, workspace
from .bound import rejects
from .core import alpha_rows, beta_range, prepare_rows, state_of
from .late_cost import cheapest_late_profile
from .model import MAX_VERTICES
from .timing import latest_step, latest_step_from, root_between, switch_range, switch_time
from .verdict import FLAT_TOLERANCE, SWING_TIME_TOO_LONG, alpha_search, hull_omega_range

ALPHA_SCAN = 12
"""Samples of the switch ratio of the height-change plan (from 1 down) before its bisection."""

BETA_ROUNDING = 1e-12
"""A switch value :math:`\\beta` below this times :math:`\\omega_i` is rounding: the plan keeps the CoP on
the stance foot (no step, ``step_time`` infinite), where a step some 10 s later would follow a
trajectory that only exists in exact arithmetic."""

BISECTIONS = 50
"""Bisection steps of the step time (on beta) and of the blend (on its weight)."""


class StepKernelResult(NamedTuple):
    """What :func:`plan_pair` returns (the kernel's tuple, named)."""

    code: int
    """``Code.OPTIMAL`` / ``Code.FEASIBLE`` (swing-time limit binding), or why not."""
    iterations: int
    cost: float
    """Cost (32) of the profile [s^-4]."""
    omega_i: float
    lambda_i: float
    alpha: float
    """Switch ratio of the plan."""
    step_time: float
    """Planned step time [s] (0: step now)."""
    earliest: float
    """Earliest step time of the profile [s]."""
    latest: float
    """Latest step time of the profile [s] (with a binding limit: the latest over every plan)."""
    cop_x: float
    """Takeoff CoP r_i, world [m]."""
    cop_y: float
    cop_z: float
    zbar: float
    r"""Initial height of the zero-step problem solved: :math:`\bar{z}_\alpha` [m]."""
    zbar_deriv: float
    omega_min: float
    """Omega range of the zero-step problem solved [s^-1]."""
    omega_max: float


@jit(inline="always")
def _fail(code, latest):
    return (code, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, latest, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@jit
def _alpha_feasible(rows, nv, st, alpha, lim, grid, lo, hi, ws) -> bool:
    """Exact verdict of the zero-step problem at the switch ratio ``alpha`` (no solve)."""
    n = grid.shape[1] - 1
    delta = grid[1, :n]
    _, _, zg, zdg = alpha_rows(rows, nv, st, alpha, lim, delta, lo, hi)
    return check_rows(delta, lo, hi, zg, zdg, ws) == Code.FEASIBLE_VERDICT.value


@jit
def _feasible_end(ok, bad, rows, nv, st, lim, grid, lo, hi, ws, steps):
    """Bisect the switch ratio between ``ok`` and ``bad`` on feasibility (the exact verdict), ``steps`` times.

    Returns the end on the ``ok`` side (feasible whenever one of the midpoints was; ``ok`` itself is
    not re-checked). The verdict alone decides (about a sixth of a solve); the caller solves at the
    ratio it keeps.
    """
    for _ in range(steps):
        mid = 0.5 * (ok + bad)
        if _alpha_feasible(rows, nv, st, mid, lim, grid, lo, hi, ws):
            ok = mid
        else:
            bad = mid
    return ok


@jit
def _solve_alpha(rows, nv, st, alpha, lim, grid, lo, hi, ws, iws, phi, lambdas, max_iter):
    n = grid.shape[1] - 1
    delta = grid[1, :n]
    _, _, zg, zdg = alpha_rows(rows, nv, st, alpha, lim, delta, lo, hi)
    code = check_rows(delta, lo, hi, zg, zdg, ws)
    if code != Code.FEASIBLE_VERDICT.value:
        return code, 0, math.inf, 0.0
    empty = np.empty(0)
    code, it, cost, omega, _ = optimize_rows(
        grid, lo, hi, lim.lambda_min, lim.lambda_max, zg, zdg, empty, max_iter, phi, lambdas, ws, iws
    )
    if code != Code.OPTIMAL.value and code != Code.FEASIBLE.value:
        return code, it, math.inf, 0.0
    return code, it, cost, omega


@jit
def _solve_late(rows, nv, st, alpha, lim, grid, lo, hi, ws, iws, trial, max_iter, min_step_time):
    """:func:`_solve_alpha` into ``trial`` (profile, then stiffnesses); ``(late, code, iterations, omega)``,
    ``late`` when the cost-optimal profile at ``alpha`` exists and steps at or after ``min_step_time``."""
    n = grid.shape[1] - 1
    code, it, cost, omega = _solve_alpha(
        rows, nv, st, alpha, lim, grid, lo, hi, ws, iws, trial[: n + 1], trial[n + 1 :], max_iter
    )
    late = cost < math.inf and switch_time(trial[: n + 1], grid[0], alpha * omega)[0] >= min_step_time
    return late, code, it, omega


@jit
def _blend_time(tau, phi_a, phi_b, st, rows, nv, lim, grid, lo, hi, work):
    """Latest step time of the blend ``(1 - tau) phi_a + tau phi_b``, h restored (profile in ``work[2]``)."""
    n = grid.shape[1] - 1
    s = grid[0]
    delta = grid[1, :n]
    g = lim.gravity
    blend = work[0]
    for i in range(n + 1):
        blend[i] = (1.0 - tau) * phi_a[i] + tau * phi_b[i]
    omega = math.sqrt(blend[n])
    # the rows at omega, the lowest beta with a profile, and the extreme profiles in work[3], work[4]
    ok, b_lo, _, _, _ = switch_range(omega, rows, nv, st, lim, grid, lo, hi, work[3:5])
    if not ok:
        return -1.0, 0.0
    zg = st[4] / g
    zdg = st[5] / g
    target = -st[6] * b_lo / g
    if boundedness_residual_scaled(blend, delta, zg, zdg) < target:
        root_between(work[3], blend, delta, zg, zdg, target, work[2])
    else:
        root_between(blend, work[4], delta, zg, zdg, target, work[2])
    if abs(boundedness_residual_scaled(work[2], delta, zg, zdg) - target) > 1e-10:
        return -1.0, 0.0
    t, _ = switch_time(work[2], s, b_lo)
    return t, b_lo


@jit
def _late_blend(
    phi, cost, flat, rows, nv, st, lim, grid, lo, hi, w_lo, w_hi, cap, min_step_time, latest_when_binding,
    warm_omega, proved, final,
):  # fmt: skip
    """The latest-step profile (the controller's), or the first blend from ``phi`` towards it that steps at
    or after T (into ``final``): ``(found, beta, latest)``, ``latest`` the latest step when not found.
    ``proved``: :func:`vhip.stepping.bound.rejects` has already failed to prove that none lands late
    enough (it is not tried again)."""
    n = grid.shape[1] - 1
    best = np.empty(n + 1)
    range_lo, range_hi = max(w_lo, math.sqrt(lim.lambda_min)), min(w_hi, cap)
    t_max = -1.0
    beta_max = 0.0
    if warm_omega > 0.0:  # the previous cycle's latest step, refined: usually enough
        t_max, _, beta_max = latest_step_from(rows, nv, st, lim, grid, range_lo, range_hi, warm_omega, best)
    if t_max < min_step_time:
        if not proved:
            rejected, bound = rejects(rows, nv, st, lim, range_lo, range_hi, min_step_time)
            if rejected:
                return False, 0.0, bound
        t_max, _, beta_max = latest_step(rows, nv, st, lim, grid, range_lo, range_hi, best, math.inf)
    if t_max < min_step_time:
        return False, 0.0, t_max
    work = np.empty((5, n + 1))
    start = np.empty(n + 1)
    for i in range(n + 1):
        start[i] = phi[i]
    t_hi_blend, b_hi_blend = _blend_time(1.0, start, best, st, rows, nv, lim, grid, lo, hi, work)
    tau_lo, tau_hi = 0.0, 1.0
    if t_hi_blend >= min_step_time and not latest_when_binding and (flat or cost < math.inf):
        for i in range(n + 1):
            final[i] = work[2, i]
        beta = b_hi_blend
        for _ in range(BISECTIONS):
            mid = 0.5 * (tau_lo + tau_hi)
            t_mid, b_mid = _blend_time(mid, start, best, st, rows, nv, lim, grid, lo, hi, work)
            if t_mid >= min_step_time:
                tau_hi = mid
                beta = b_mid
                for i in range(n + 1):
                    final[i] = work[2, i]
            else:
                tau_lo = mid
    else:
        for i in range(n + 1):
            final[i] = best[i]
        # the search's beta (the lowest the stance rows allow, or higher on a step where h needs it)
        b_lo_t, b_hi_t = beta_range(rows, nv, st[0], st[1], st[2], st[3], math.sqrt(best[n]))
        beta = min(max(beta_max, b_lo_t), b_hi_t)
    return True, beta, t_max


@jit
def plan_pair(
    com, comd, verts, nv, pairs, limits, grid, min_step_time, max_iter, latest_when_binding, warm_omega, out
):
    """Plan one step from the stance polygon ``verts`` to ``pairs[0]`` (module docstring).

    Args:
        com, comd: CoM position [m] and velocity [m/s], world frame.
        verts, nv: Stance polygon's world-horizontal vertices (CCW) [m].
        pairs: :data:`~vhip.stepping.model.PAIR_DTYPE` array (element 0 is used).
        limits: :data:`~vhip.problem.capture_problem.LIMITS_DTYPE` array (element 0).
        grid: Packed grid.
        min_step_time: :math:`T \\geq 0` [s].
        max_iter: Newton iteration cap.
        latest_when_binding: With a binding swing-time limit, follow the latest-step profile itself
            (the most time margin: the controller's choice) rather than the cheapest blend that meets it.
        warm_omega: With a binding limit, first refine the latest step from this omega_i [s^-1]
            (the previous cycle's; 0: none) and run the full search only if that falls short.
        out: Output of 2 N + 1 values: ``phi`` then ``lambdas`` (zeros when not found).

    Returns:
        The fields of :class:`StepKernelResult`, in order.
    """
    pair = pairs[0]
    lim = limits[0]
    n = grid.shape[1] - 1
    s = grid[0]
    delta = grid[1, :n]
    g = lim.gravity
    for i in range(2 * n + 1):
        out[i] = 0.0
    phi = out[: n + 1]
    lambdas = out[n + 1 :]
    for i in range(3):
        if not (math.isfinite(com[i]) and math.isfinite(comd[i])):
            return _fail(Code.STATE_NOT_FINITE.value, -1.0)
    st = state_of(com, comd, pair)
    cx, cy, vx, vy, zbar, zbar_d, dh = st
    if not zbar > 0.0:
        return _fail(Code.BELOW_SURFACE.value, -1.0)
    cap = math.sqrt(lim.lambda_max)
    rows = np.zeros((4, MAX_VERTICES + 2))
    prepare_rows(verts, nv, pair, rows)
    w_lo, w_hi = hull_omega_range(verts, nv, st, pair, cap)
    lo = np.empty(n + 1)
    hi = np.empty(n + 1)
    ws, iws = workspace(n)
    flat = abs(dh) <= FLAT_TOLERANCE
    iters = 0
    alpha_best = 0.0
    zbar_solved = zbar
    w_min = w_lo
    w_max = w_hi
    if flat:
        fill_rows(delta, lim.lambda_min, lim.lambda_max, g, lim.z_low, lim.z_high, w_lo, w_hi, lo, hi)
        code = check_rows(delta, lo, hi, zbar / g, zbar_d / g, ws)
        if code != Code.FEASIBLE_VERDICT.value:
            return _fail(code, -1.0)
        empty = np.empty(0)
        code, iters, cost, omega, _ = optimize_rows(
            grid,
            lo,
            hi,
            lim.lambda_min,
            lim.lambda_max,
            zbar / g,
            zbar_d / g,
            empty,
            max_iter,
            phi,
            lambdas,
            ws,
            iws,
        )
        if code != Code.OPTIMAL.value and code != Code.FEASIBLE.value:
            return _fail(code, -1.0)
        b_lo, b_hi = beta_range(rows, nv, cx, cy, vx, vy, omega)
        b_lo = min(b_lo, b_hi)
        if b_lo < BETA_ROUNDING * omega:  # a rounding-level switch is no switch: no step needed
            b_lo = 0.0
        if b_hi < BETA_ROUNDING * omega:
            b_hi = 0.0
    else:
        code0, alpha_seed = alpha_search(rows, nv, st, lim, grid)
        if code0 != Code.FEASIBLE_VERDICT.value:
            return _fail(code0, -1.0)
        trial = np.empty(2 * n + 1)
        # the largest switch ratio (earliest step) whose cost-optimal profile steps at or after T
        ok_alpha = -1.0
        bad_alpha = 2.0
        omega = 0.0
        code = Code.FAILURE.value
        for k in range(ALPHA_SCAN - 1, 0, -1):
            a_k = k / (ALPHA_SCAN - 1)
            late, c_k, it, om_k = _solve_late(
                rows, nv, st, a_k, lim, grid, lo, hi, ws, iws, trial, max_iter, min_step_time
            )
            iters += it
            if late:
                ok_alpha, omega, code = a_k, om_k, c_k
                out[:] = trial
                break
            bad_alpha = a_k
        if ok_alpha < 0.0 and alpha_seed == 0.0 and ALPHA_SCAN > 1:
            # feasible only below the first sample: the largest feasible ratio there, by bisection
            alpha_seed = _feasible_end(
                0.0, 1.0 / (ALPHA_SCAN - 1), rows, nv, st, lim, grid, lo, hi, ws, BISECTIONS // 2
            )
        if ok_alpha < 0.0 and alpha_seed > 0.0:
            # feasible ratios between the samples: start from the verdict's
            late, c_k, _, om_k = _solve_late(
                rows, nv, st, alpha_seed, lim, grid, lo, hi, ws, iws, trial, max_iter, min_step_time
            )
            if late:
                ok_alpha, omega, code = alpha_seed, om_k, c_k
                bad_alpha = min(alpha_seed + 1.0 / (ALPHA_SCAN - 1), 1.0)
                out[:] = trial
        if ok_alpha < 0.0:
            # no sampled ratio steps late enough (or none is feasible): the latest-step path below
            b_lo = b_hi = 0.0
            cost = math.inf
        else:
            if bad_alpha <= 1.0 and min_step_time <= 0.0:
                # no swing-time limit: the largest feasible ratio, on the verdict, then one solve there
                lo_a = _feasible_end(ok_alpha, bad_alpha, rows, nv, st, lim, grid, lo, hi, ws, BISECTIONS)
                if lo_a > ok_alpha:
                    late, c_k, it, om_k = _solve_late(
                        rows, nv, st, lo_a, lim, grid, lo, hi, ws, iws, trial, max_iter, min_step_time
                    )
                    iters += it
                    if late:
                        ok_alpha, omega, code = lo_a, om_k, c_k
                        out[:] = trial
            elif bad_alpha <= 1.0:
                lo_a, hi_a = ok_alpha, bad_alpha
                for _ in range(BISECTIONS):
                    mid = 0.5 * (lo_a + hi_a)
                    late, c_k, it, om_k = _solve_late(
                        rows, nv, st, mid, lim, grid, lo, hi, ws, iws, trial, max_iter, min_step_time
                    )
                    iters += it
                    if late:
                        lo_a, omega, code = mid, om_k, c_k
                        out[:] = trial
                    else:
                        hi_a = mid
                ok_alpha = lo_a
            # the smallest feasible ratio (by bisection below the first feasible sample), then the middle
            low_ok = ok_alpha
            low_bad = 0.0
            for k in range(1, ALPHA_SCAN):
                a_k = k / (ALPHA_SCAN - 1)
                if a_k >= ok_alpha:
                    break
                if _alpha_feasible(rows, nv, st, a_k, lim, grid, lo, hi, ws):
                    low_ok = a_k
                    break
                low_bad = a_k
            low_ok = _feasible_end(low_ok, low_bad, rows, nv, st, lim, grid, lo, hi, ws, BISECTIONS // 2)
            middle = 0.5 * (low_ok + ok_alpha)
            late, c_k, it, om_k = _solve_late(
                rows, nv, st, middle, lim, grid, lo, hi, ws, iws, trial, max_iter, min_step_time
            )
            iters += it
            if late:
                ok_alpha, omega, code = middle, om_k, c_k
                out[:] = trial
            alpha_best = ok_alpha
            cost = stiffness_variation_cost(phi, delta)
            b_lo = b_hi = alpha_best * omega
            zbar_solved = zbar - alpha_best * dh
            w_min, w_max, _, _ = alpha_rows(rows, nv, st, alpha_best, lim, delta, lo, hi)
    if flat or cost < math.inf:
        latest, _ = switch_time(phi, s, b_lo)
        earliest, _ = switch_time(phi, s, b_hi)
    else:
        latest = earliest = -1.0
    beta = b_hi
    if latest >= min_step_time:
        if earliest < min_step_time:
            lo_b, hi_b = b_lo, b_hi  # t(lo_b) >= T > t(hi_b)
            for _ in range(BISECTIONS):
                mid = 0.5 * (lo_b + hi_b)
                t_mid, _ = switch_time(phi, s, mid)
                if t_mid >= min_step_time:
                    lo_b = mid
                else:
                    hi_b = mid
            beta = lo_b
    else:
        # swing-time limit binding: plan_step's cheapest profile late enough (SQP, flat ground), else the
        # latest-step profile, then the first blend towards it that reaches T
        final = np.empty(n + 1)
        sqp_ok = False
        tried = False  # whether rejects could not prove that no plan lands late enough
        if flat and not latest_when_binding:
            tried = True
            range_lo, range_hi = max(w_lo, math.sqrt(lim.lambda_min)), min(w_hi, cap)
            rejected, bound = rejects(rows, nv, st, lim, range_lo, range_hi, min_step_time)
            if rejected:
                return _fail(SWING_TIME_TOO_LONG, bound)
            sqp_ok, beta, sqp_iters = cheapest_late_profile(
                phi, lo.copy(), hi.copy(), s, delta, zbar / g, zbar_d / g, rows, nv, st, lim, grid,
                min_step_time, final,
            )  # fmt: skip
            iters += sqp_iters
        if not sqp_ok:
            found, beta, latest = _late_blend(
                phi, cost, flat, rows, nv, st, lim, grid, lo, hi, w_lo, w_hi, cap,
                min_step_time, latest_when_binding, warm_omega, tried, final,
            )  # fmt: skip
            if not found:
                return _fail(SWING_TIME_TOO_LONG, latest)
            if flat and not latest_when_binding:  # the SQP again, from the blend (it steps late enough)
                polished = np.empty(n + 1)
                ok2, beta2, sqp_iters = cheapest_late_profile(
                    final, lo.copy(), hi.copy(), s, delta, zbar / g, zbar_d / g, rows, nv, st, lim, grid,
                    min_step_time, polished,
                )  # fmt: skip
                iters += sqp_iters
                if ok2 and stiffness_variation_cost(polished, delta) < stiffness_variation_cost(final, delta):
                    beta = beta2
                    for i in range(n + 1):
                        final[i] = polished[i]
        for i in range(n + 1):
            phi[i] = final[i]
        for j in range(n):
            lambdas[j] = (phi[j + 1] - phi[j]) / delta[j]
        omega = math.sqrt(phi[n])
        cost = stiffness_variation_cost(phi, delta)
        code = Code.FEASIBLE.value
        latest, _ = switch_time(phi, s, beta)
        earliest = latest
        alpha_best = beta / omega
        zbar_solved = zbar - alpha_best * dh
        w_min = w_max = omega
    step_time, _ = switch_time(phi, s, beta)
    alpha = min(beta / omega, 1.0)
    if flat:
        alpha_best = alpha
    rf = pair.landing
    if alpha < 1.0:
        xi_x = cx + vx / omega
        xi_y = cy + vy / omega
        hx = rf[0] + xi_x / (1.0 - alpha)
        hy = rf[1] + xi_y / (1.0 - alpha)
        ps = pair.stance_point
        ns = pair.stance_normal
        hz = ps[2] + lift_onto_plane(hx - ps[0], hy - ps[1], ns[0], ns[1], ns[2])
    else:
        hx, hy, hz = rf[0], rf[1], rf[2]
        step_time = 0.0
    return (
        code,
        iters,
        cost,
        omega,
        lambdas[n - 1],
        alpha_best,
        step_time,
        earliest,
        latest,
        hx,
        hy,
        hz,
        zbar_solved,
        zbar_d,
        w_min,
        w_max,
    )


@warmup("one-step plan")
def _warmup() -> None:
    from ..problem.capture_problem import ProblemLimits
    from .model import PAIR_DTYPE

    verts = np.array([[0.12, 0.06], [-0.12, 0.06], [-0.12, -0.06], [0.12, -0.06]])
    record = ProblemLimits(0.981, 19.62, 0.8).record
    out = np.empty(21)
    for landing, dh, step in (
        ((0.45, 0.0, 0.0), 0.0, 0.0),
        ((0.45, 0.0, 0.0), 0.0, 0.3),
        ((0.3, 0.0, 0.15), 0.15, 0.2),
    ):
        pairs = np.zeros(1, PAIR_DTYPE)
        pairs["landing"] = landing
        pairs["stance_normal"] = (0.0, 0.0, 1.0)
        pairs["height_change"] = dh
        pairs.setflags(write=False)  # as landing_pairs and horizontal_vertices keep them
        verts.setflags(write=False)
        plan_pair(
            np.array([0.0, 0.0, 0.8]),
            np.array([1.0, 0.0, 0.0]),
            verts,
            4,
            pairs,
            record,
            packed_grid(10),
            step,
            200,
            False,
            3.5 if step > 0.0 else 0.0,
            out,
        )


__all__ = ["ALPHA_SCAN", "BISECTIONS", "StepKernelResult", "plan_pair"]
