r"""Upper bound of the latest step time: the Lagrangian dual of a continuous relaxation.

The minimum-swing-time verdict asks whether some one-step plan switches at
or after :math:`T`. :func:`vhip.stepping.timing.latest_step` searches for
such a plan; when none exists it has to search to the end. This module
proves the "no" instead, in a few microseconds when the answer is clear.

**Relaxation.** Write a profile as :math:`\varphi(s)` on :math:`s \in [0,
1]` with :math:`\varphi(0) = 0`, :math:`\varphi(1) = \omega_i^2` and
:math:`d\varphi / d(s^2) = \lambda(s) \in [\lambda_{\min}, \lambda_{\max}]`.
The discrete profiles of the problem (:math:`\lambda` constant on each of
the N segments, row 0 also bounded by the target height) are among these.
Every such profile lies between the envelopes

.. math::

    \varphi^{lo}(s) = \max(\lambda_{\min} s^2, \omega_i^2 - \lambda_{\max} (1 - s^2)),
    \quad
    \varphi^{hi}(s) = \min(\lambda_{\max} s^2, \omega_i^2 - \lambda_{\min} (1 - s^2)).

With :math:`y(s) = 1 / \sqrt{\varphi(s)}` [s], the step time (Appendix B,
the switch where :math:`\varphi = \beta^2`) and the boundedness condition
(44) read

.. math::

    t_{sw} = \int_0^1 y \, [y \leq 1 / \beta] \, ds, \qquad
    \int_0^1 s \, y \, ds = H = \frac{\bar{z}_i \omega_i + \dot{\bar{z}}_i - \Delta_h \beta}{g}.

Dropping every coupling but :math:`y \in [1 / \sqrt{\varphi^{hi}}, 1 /
\sqrt{\varphi^{lo}}]` pointwise only enlarges the set, so its largest step
time bounds the problem's. Its Lagrangian dual, for any multiplier
:math:`\mu \geq 0` (weak duality),

.. math::

    D(\mu) = \mu H + \int_0^1 \max_{y} \; y \left([y \leq 1 / \beta] - \mu s\right) ds,

is an upper bound of the latest step time. The inner maximum is in closed
form (:func:`dual`): the pieces of the envelopes are :math:`a + b s^2`,
whose integrals are logarithms and square roots. :math:`D` is convex in
:math:`\mu`; :func:`upper_bound` minimises it by bisection on its slope
:math:`H - \int s \, y^*` and stops as soon as the value is below the
threshold (the bound decides) or the tangents prove it cannot get there.

**Intervals of** :math:`\omega_i`. Over :math:`\omega_i \in [\omega_a,
\omega_b]` the envelopes widen to :math:`\varphi^{lo}(\omega_a)`,
:math:`\varphi^{hi}(\omega_b)`, :math:`\beta` is at least the least lower
bound of :func:`vhip.stepping.core.beta_range` there and :math:`H` at most
its largest value, so one bound covers the interval. :func:`rejects`
splits :math:`[\omega_{\min}, \omega_{\max}]` until every piece is proved
to step before :math:`T`, or gives up (:data:`MAX_DEPTH`).

The bound is 15-25% above the latest step that
:func:`~vhip.stepping.timing.latest_step` finds for footholds straight
ahead, and up to 70% for diagonal ones, where the N segments, which it
ignores, limit the latest step (measurements in docs/notes/stepping.md).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit, warmup
from .core import stance_row
from .timing import segment_time

MAX_DEPTH = 6
r"""Halvings of the :math:`\omega_i` range by :func:`rejects` (at most :math:`2^6` pieces)."""

DUAL_ITERATIONS = 60
r"""Bisection steps on the multiplier :math:`\mu` of :func:`upper_bound`."""

SWITCH_PIECES = 8
"""Intervals of the switch point of the tighter bound (:func:`interval_bound`)."""

MARGIN = 1e-9
"""[s] The bound must be this far below the threshold to decide (rounding of the closed forms)."""


@jit(inline="always")
def _piece(p: float, q: float, a: float, b: float) -> tuple[float, float]:
    r""":math:`\int_p^q ds / \sqrt{\varphi}` [s] (Eq. (53), :func:`~vhip.stepping.timing.segment_time`) and
    :math:`\int_p^q s \, ds / \sqrt{\varphi}` on :math:`\varphi = a + b s^2`, b > 0."""
    if not q > p:
        return 0.0, 0.0
    phi_p = max(a + b * p * p, 0.0)
    phi_q = max(a + b * q * q, 0.0)
    j1 = (math.sqrt(phi_q) - math.sqrt(phi_p)) / b
    if not math.sqrt(b) * p + math.sqrt(phi_p) > 0.0:
        return math.inf, j1  # 1 / sqrt(phi) is not integrable at s = 0 with phi(0) = 0
    return segment_time(phi_p, phi_q, p, q, b), j1


@jit(inline="always")
def _line_lo(u, la, lb) -> int:
    """Active line of the lower envelope max(L0, L1, min(L2, L3)) at u = s^2."""
    k = 2 if la[2] + lb[2] * u <= la[3] + lb[3] * u else 3
    best = 0
    if la[1] + lb[1] * u > la[best] + lb[best] * u:
        best = 1
    if la[k] + lb[k] * u > la[best] + lb[best] * u:
        best = k
    return best


@jit(inline="always")
def _line_hi(u, la, lb) -> int:
    """Active line of the upper envelope min(U0, U1, max(U2, U3)) at u = s^2."""
    k = 2 if la[2] + lb[2] * u >= la[3] + lb[3] * u else 3
    best = 0
    if la[1] + lb[1] * u < la[best] + lb[best] * u:
        best = 1
    if la[k] + lb[k] * u < la[best] + lb[best] * u:
        best = k
    return best


@jit
def _build(la, lb, upper, env) -> int:
    r"""Pieces of an envelope of four lines :math:`a + b s^2` into ``env`` (starts, a, b); their count."""
    cuts = np.empty(8)
    m = 0
    cuts[m] = 0.0
    m += 1
    cuts[m] = 1.0
    m += 1
    for i in range(4):
        for j in range(i + 1, 4):
            if lb[i] != lb[j]:
                u = (la[i] - la[j]) / (lb[j] - lb[i])
                if 0.0 < u < 1.0:
                    cuts[m] = u
                    m += 1
    cuts[:m].sort()
    count = 0
    last = -1
    for k in range(m - 1):
        if not cuts[k + 1] > cuts[k]:
            continue
        mid = 0.5 * (cuts[k] + cuts[k + 1])
        line = _line_hi(mid, la, lb) if upper else _line_lo(mid, la, lb)
        if line != last:
            env[0, count] = math.sqrt(cuts[k])
            env[1, count] = la[line]
            env[2, count] = lb[line]
            count += 1
            last = line
    env[0, count] = 1.0
    return count


@jit(inline="always")
def _integrals(p, q, env, count) -> tuple[float, float]:
    """Both integrals of :func:`_piece` over [p, q] of the envelope ``env``."""
    j0 = 0.0
    j1 = 0.0
    if not q > p:
        return j0, j1
    for k in range(count):
        lo = max(p, env[0, k])
        hi = min(q, env[0, k + 1])
        if hi > lo:
            a0, a1 = _piece(lo, hi, env[1, k], env[2, k])
            j0 += a0
            j1 += a1
    return j0, j1


@jit(inline="always")
def _crossing(level, env, count) -> float:
    """Where an increasing envelope reaches ``level`` (1 if it does not)."""
    for k in range(count):
        a, b, end = env[1, k], env[2, k], env[0, k + 1]
        if a + b * end * end >= level:
            return min(max(math.sqrt(max(level - a, 0.0) / b), env[0, k]), end)
    return 1.0


@jit(inline="always")
def _value(u, env, count) -> float:
    s = math.sqrt(u)
    for k in range(count):
        if s <= env[0, k + 1]:
            return env[1, k] + env[2, k] * u
    return env[1, count - 1] + env[2, count - 1] * u


@jit
def envelopes(lambda_min, lambda_max, omega_a, omega_b, beta, sigma_a, sigma_b, lo_env, hi_env):
    r"""Envelopes of the profiles with :math:`\omega_i \in [\omega_a, \omega_b]`, switch in
    :math:`[\sigma_a, \sigma_b]`.

    Lower: :math:`\max(\lambda_{\min} u, \omega_a^2 - \lambda_{\max} (1 - u),
    \min(\beta^2 - \lambda_{\max} (\sigma_b^2 - u), \beta^2 + \lambda_{\min} (u - \sigma_b^2)))`;
    upper: :math:`\min(\lambda_{\max} u, \omega_b^2 - \lambda_{\min} (1 - u),
    \max(\beta^2 - \lambda_{\min} (\sigma_a^2 - u), \beta^2 + \lambda_{\max} (u - \sigma_a^2)))`,
    :math:`u = s^2` (the last terms: the profile passes :math:`\beta^2` at the switch).

    Returns:
        ``(count_lo, count_hi, feasible)``; not feasible when the envelopes cross.
    """
    b2 = beta * beta
    la = np.empty(4)
    lb = np.empty(4)
    la[0], lb[0] = 0.0, lambda_min
    la[1], lb[1] = omega_a * omega_a - lambda_max, lambda_max
    la[2], lb[2] = b2 - lambda_max * sigma_b * sigma_b, lambda_max
    la[3], lb[3] = b2 - lambda_min * sigma_b * sigma_b, lambda_min
    count_lo = _build(la, lb, False, lo_env)
    la[0], lb[0] = 0.0, lambda_max
    la[1], lb[1] = omega_b * omega_b - lambda_min, lambda_min
    la[2], lb[2] = b2 - lambda_min * sigma_a * sigma_a, lambda_min
    la[3], lb[3] = b2 - lambda_max * sigma_a * sigma_a, lambda_max
    count_hi = _build(la, lb, True, hi_env)
    feasible = True
    for k in range(count_lo + 1):
        u = lo_env[0, k] ** 2
        if _value(u, lo_env, count_lo) > _value(u, hi_env, count_hi) + 1e-12:
            feasible = False
    for k in range(count_hi + 1):
        u = hi_env[0, k] ** 2
        if _value(u, lo_env, count_lo) > _value(u, hi_env, count_hi) + 1e-12:
            feasible = False
    return count_lo, count_hi, feasible


@jit
def dual(mu, beta, height, lo_env, count_lo, hi_env, count_hi) -> tuple[float, float]:
    r"""Dual function :math:`D(\mu)` [s] and its slope :math:`dD / d\mu` (module docstring).

    Args:
        mu: Multiplier :math:`\mu \geq 0` (of the constraint on :math:`H` [s], so unitless).
        beta: Least :math:`\beta` [s^-1] (> 0).
        height: Largest :math:`H` [s].
        lo_env, count_lo, hi_env, count_hi: The envelopes (:func:`envelopes`).
    """
    b2 = beta * beta
    c = 1.0 / beta
    s_a = _crossing(b2, hi_env, count_hi)  # below: phi < beta^2 for every profile
    s_b = max(_crossing(b2, lo_env, count_lo), s_a)  # above: phi > beta^2 for every profile
    s_mu = 1.0 / mu if mu > 1.0 else 1.0
    credit = 0.0
    used = 0.0  # integral of s y* ds
    # below s_a: no credit; y* = y_lo
    _, j1 = _integrals(0.0, s_a, hi_env, count_hi)
    used += j1
    # between: y* = 1 / beta while 1 - mu s >= 0, else y_lo
    m = min(s_b, s_mu)
    if m > s_a:
        credit += c * (m - s_a)
        used += 0.5 * c * (m * m - s_a * s_a)
    j0, j1 = _integrals(max(s_a, s_mu), s_b, hi_env, count_hi)
    credit += j0
    used += j1
    # above s_b: y* = y_hi while 1 - mu s >= 0, else y_lo
    j0, j1 = _integrals(s_b, max(s_b, s_mu), lo_env, count_lo)
    credit += j0
    used += j1
    j0, j1 = _integrals(max(s_b, s_mu), 1.0, hi_env, count_hi)
    credit += j0
    used += j1
    slope = height - used
    return credit + mu * slope, slope


@jit
def upper_bound(beta, height, lo_env, count_lo, hi_env, count_hi, threshold) -> float:
    r"""Upper bound [s] of the step time of every plan within the envelopes, minimised over :math:`\mu`.

    Stops early: returns a value below ``threshold`` as soon as one is
    found, or a value at least ``threshold`` once the tangents of the
    convex dual prove that no multiplier goes below it. ``inf`` when
    :math:`\beta \leq 0` (a plan may then never step); ``-inf`` when no
    profile meets :math:`H`.
    """
    if not beta > 0.0:
        return math.inf
    d0, g0 = dual(0.0, beta, height, lo_env, count_lo, hi_env, count_hi)
    if g0 >= 0.0 or d0 < threshold:
        return d0
    mu_lo, d_lo, g_lo = 0.0, d0, g0
    mu_hi = 1.0
    d_hi, g_hi = dual(mu_hi, beta, height, lo_env, count_lo, hi_env, count_hi)
    grow = 0
    while g_hi < 0.0:
        if d_hi < threshold:
            return d_hi
        mu_lo, d_lo, g_lo = mu_hi, d_hi, g_hi
        mu_hi *= 4.0
        grow += 1
        if grow > 40:
            return -math.inf  # the slope stays negative: H below every profile's
        d_hi, g_hi = dual(mu_hi, beta, height, lo_env, count_lo, hi_env, count_hi)
    best = min(d_lo, d_hi)
    for _ in range(DUAL_ITERATIONS):
        if best < threshold:
            return best
        if g_lo < g_hi:
            # tangents at both ends meet at the lowest value a convex function can take between them
            x = (d_hi - d_lo + g_lo * mu_lo - g_hi * mu_hi) / (g_lo - g_hi)
            if d_lo + g_lo * (x - mu_lo) >= threshold:
                return best
        mid = 0.5 * (mu_lo + mu_hi)
        d_m, g_m = dual(mid, beta, height, lo_env, count_lo, hi_env, count_hi)
        best = min(best, d_m)
        if g_m < 0.0:
            mu_lo, d_lo, g_lo = mid, d_m, g_m
        else:
            mu_hi, d_hi, g_hi = mid, d_m, g_m
    return best


@jit(inline="always")
def _least_beta(rows, nv, st, omega_a, omega_b) -> float:
    r"""A lower bound of :math:`\beta` over :math:`\omega_i \in [\omega_a, \omega_b]`."""
    least = 0.0
    for r in range(nv):
        br, u, w = stance_row(rows, r, st[0], st[1], st[2], st[3])
        if br < 0.0:  # beta >= (u omega - w) / br, affine in omega: least at an end of the range
            least = max(least, min((u * omega_a - w) / br, (u * omega_b - w) / br))
    return least


@jit
def interval_bound(rows, nv, st, limits, omega_a, omega_b, threshold, pieces, lo_env, hi_env) -> float:
    r"""Upper bound [s] of the step time of every plan with :math:`\omega_i \in [\omega_a, \omega_b]`.

    ``pieces`` > 1 also splits the switch point :math:`s_{sw}` into that
    many intervals (tighter envelopes, :func:`envelopes`) and takes the
    largest bound; stops at the first piece that reaches ``threshold``.
    ``lo_env``, ``hi_env``: scratch (3 x 8).
    """
    g = limits.gravity
    zbar, zbar_d, dh = st[4], st[5], st[6]
    lmin, lmax = limits.lambda_min, limits.lambda_max
    if not lmax > lmin:
        return math.inf
    beta = _least_beta(rows, nv, st, omega_a, omega_b)
    if not beta > 0.0:
        return math.inf
    # largest H: zbar > 0; -dh beta / g is largest at the least beta up a step, at beta = omega down one
    step_term = -dh * beta / g if dh >= 0.0 else -dh * omega_b / g
    height = (zbar * omega_b + zbar_d) / g + step_term
    count_lo, count_hi, feasible = envelopes(lmin, lmax, omega_a, omega_b, beta, 0.0, 1.0, lo_env, hi_env)
    if not feasible:
        return -math.inf
    bound = upper_bound(beta, height, lo_env, count_lo, hi_env, count_hi, threshold)
    if pieces <= 1 or bound < threshold:
        return bound
    b2 = beta * beta
    first = _crossing(b2, hi_env, count_hi)
    last = max(_crossing(b2, lo_env, count_lo), first)
    worst = -math.inf
    for k in range(pieces):
        sigma_a = first + (last - first) * k / pieces
        sigma_b = first + (last - first) * (k + 1) / pieces
        count_lo, count_hi, feasible = envelopes(
            lmin, lmax, omega_a, omega_b, beta, sigma_a, sigma_b, lo_env, hi_env
        )
        if not feasible:
            continue
        part = upper_bound(beta, height, lo_env, count_lo, hi_env, count_hi, threshold)
        worst = max(worst, part)
        if part >= threshold:
            return part
    return worst


@jit
def rejects(rows, nv, st, limits, w_lo, w_hi, min_step_time) -> tuple[bool, float]:
    r"""Whether every plan with :math:`\omega_i \in [w_{lo}, w_{hi}]` provably steps before ``min_step_time``.

    Depth-first halving of the range (:data:`MAX_DEPTH`), each piece bounded
    with :data:`SWITCH_PIECES` switch intervals; gives up at the first piece
    of the deepest level whose bound reaches the threshold, or as soon as the
    bound at the middle of a piece (a single :math:`\omega_i`, which no
    halving can lower) does.

    Returns:
        ``(rejected, bound)``: ``bound`` [s] is the largest bound of the
        pieces (below ``min_step_time - MARGIN`` when rejected; -1 when no
        piece has any plan).
    """
    threshold = min_step_time - MARGIN
    if not w_lo <= w_hi:
        return True, -1.0
    lo_env = np.empty((3, 9))
    hi_env = np.empty((3, 9))
    stack_a = np.empty(MAX_DEPTH + 2)
    stack_b = np.empty(MAX_DEPTH + 2)
    stack_d = np.empty(MAX_DEPTH + 2, np.int64)
    top = 0
    stack_a[0], stack_b[0], stack_d[0] = w_lo, w_hi, 0
    worst = -math.inf
    while top >= 0:
        a, b, depth = stack_a[top], stack_b[top], stack_d[top]
        top -= 1
        bound = interval_bound(rows, nv, st, limits, a, b, threshold, SWITCH_PIECES, lo_env, hi_env)
        if bound < threshold:
            worst = max(worst, bound)
            continue
        mid = 0.5 * (a + b)
        if depth >= MAX_DEPTH:
            return False, bound
        point = interval_bound(rows, nv, st, limits, mid, mid, threshold, SWITCH_PIECES, lo_env, hi_env)
        if point >= threshold:
            return False, point  # no piece around mid can be proved: give up now
        top += 1
        stack_a[top], stack_b[top], stack_d[top] = mid, b, depth + 1
        top += 1
        stack_a[top], stack_b[top], stack_d[top] = a, mid, depth + 1
    return True, max(worst, -1.0)  # -1: no plan at all (as the search says)


@warmup("latest-step bound")
def _warmup() -> None:
    lo_env = np.empty((3, 9))
    hi_env = np.empty((3, 9))
    count_lo, count_hi, _ = envelopes(0.981, 19.62, 3.0, 3.5, 1.0, 0.0, 1.0, lo_env, hi_env)
    upper_bound(1.0, 0.3, lo_env, count_lo, hi_env, count_hi, 0.3)
