r"""Step time from Appendix B: when :math:`\sqrt{\varphi(s)}` falls to :math:`\beta = \alpha \omega_i`.

On segment :math:`[s_j, s_{j+1}]`, :math:`\varphi(s) = \varphi_j + \lambda_j
(s^2 - s_j^2)` and :math:`\dot{s} = -\sqrt{\varphi(s)}`, so the time spent
from :math:`s_{j+1}` down to :math:`s` is (53)

.. math::

    \frac{1}{\sqrt{\lambda_j}} \log \frac{\sqrt{\varphi_{j+1}} + \sqrt{\lambda_j} s_{j+1}}
    {\sqrt{\varphi(s)} + \sqrt{\lambda_j} s}.

The switch happens in the segment :math:`m` with :math:`\varphi_m \leq
\beta^2 \leq \varphi_{m+1}`, at :math:`s_{sw} = \sqrt{s_m^2 + (\beta^2 -
\varphi_m) / \lambda_m}`, and the step time is

.. math::

    t_{sw} = \int_{s_{sw}}^1 \frac{ds}{\sqrt{\varphi(s)}} = \sum_{j > m} T_j + T_m(s_{sw}),

(infinite for :math:`\beta = 0`: no step). :class:`vhip.CaptureSolution`
evaluates the same formula (53) on NumPy arrays (``t_from_s``); this is its
compiled form for the kernels.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit, jit_leaf, warmup
from ..model.roots import illinois_update, secant_point
from ..problem.boundedness import boundedness_residual_scaled
from ..problem.polytope import extreme_points, fill_rows, linear_status
from ..problem.status import Code
from .core import beta_range


@jit(inline="always")
def segment_time(phi_lo: float, phi_hi: float, s_lo: float, s_hi: float, lam: float) -> float:
    r"""Time [s] from :math:`s_{hi}` down to :math:`s_{lo}` on a segment of stiffness ``lam``, Eq. (53)."""
    w = math.sqrt(lam)
    return math.log((math.sqrt(phi_hi) + w * s_hi) / (math.sqrt(phi_lo) + w * s_lo)) / w


@jit_leaf
def switch_time(phi, s, beta: float) -> tuple[float, float]:
    r"""Step time :math:`t_{sw}` [s] and switch parameter :math:`s_{sw}` of a profile (module docstring).

    Args:
        phi: :math:`\varphi_0 = 0, \dots, \varphi_N` [s^-2].
        s: Grid :math:`s_0, \dots, s_N`.
        beta: :math:`\beta = \alpha \omega_i \in [0, \sqrt{\varphi_N}]` [s^-1].

    Returns:
        ``(t_sw, s_sw)``; ``(inf, 0)`` for :math:`\beta \leq 0`.
    """
    n = phi.shape[0] - 1
    if not beta > 0.0:
        return math.inf, 0.0
    b2 = beta * beta
    if b2 >= phi[n]:
        return 0.0, 1.0
    total = 0.0
    m = n - 1
    while m > 0 and phi[m] > b2:
        lam = (phi[m + 1] - phi[m]) / (s[m + 1] * s[m + 1] - s[m] * s[m])
        total += segment_time(phi[m], phi[m + 1], s[m], s[m + 1], lam)
        m -= 1
    lam = (phi[m + 1] - phi[m]) / (s[m + 1] * s[m + 1] - s[m] * s[m])
    s_sw = math.sqrt(s[m] * s[m] + (b2 - phi[m]) / lam)
    total += segment_time(b2, phi[m + 1], s_sw, s[m + 1], lam)
    return total, s_sw


@jit_leaf
def switch_time_gradient(phi, s, delta, beta: float, dbeta_dphi_n: float, grad) -> float:
    r"""Step time :math:`t_{sw}` [s] (:func:`switch_time`) and its gradient in the stiffnesses into
    ``grad`` [s^3].

    With :math:`\varphi_j = \sum_{r < j} \lambda_r \Delta_r` (:math:`\Delta_r = s_{r+1}^2 - s_r^2`)
    and :math:`\beta` a function of :math:`\varphi_N = \omega_i^2` (slope ``dbeta_dphi_n``
    [s], as the latest switch the stance rows allow is), differentiating :math:`t_{sw} =
    \int_{s_{sw}}^1 \varphi^{-1/2} ds` with :math:`\varphi(s_{sw}) = \beta^2` gives

    .. math::

        \frac{\partial t_{sw}}{\partial \lambda_r} = -\frac12 \int_{s_{sw}}^1 \varphi^{-3/2}
        \frac{\partial \varphi}{\partial \lambda_r} ds + \frac{1}{2 \beta \lambda_m s_{sw}}
        \frac{\partial \varphi}{\partial \lambda_r}(s_{sw}) - \frac{\Delta_r}{\lambda_m s_{sw}}
        \frac{d\beta}{d\varphi_N},

    with :math:`\partial \varphi / \partial \lambda_r = \Delta_r` on the segments above r and
    :math:`s^2 - s_r^2` on segment r. On a piece :math:`[s_a, s_b]` of one segment (its constant
    :math:`c = \varphi - \lambda s^2`), :math:`A = -\frac12 \int \varphi^{-3/2} ds = -(s_b^2 -
    s_a^2) / (2 \sqrt{\varphi_a \varphi_b} (s_a \sqrt{\varphi_b} + s_b \sqrt{\varphi_a}))` and
    :math:`-\frac12 \int \varphi^{-3/2} (s^2 - s_j^2) ds = -(T + 2 \varphi_j A) / (2 \lambda)`,
    :math:`T` the piece's time (53). Zero gradient where there is no step (:math:`\beta \leq 0`) or
    an immediate one.
    """
    n = phi.shape[0] - 1
    for r in range(n):
        grad[r] = 0.0
    if not beta > 0.0:
        return math.inf
    b2 = beta * beta
    if b2 >= phi[n]:
        return 0.0
    total = 0.0
    above = 0.0  # sum of A over the segments above the current one
    m = n - 1
    while m > 0 and phi[m] > b2:
        lam = (phi[m + 1] - phi[m]) / delta[m]
        seg = segment_time(phi[m], phi[m + 1], s[m], s[m + 1], lam)
        total += seg
        top, bottom = math.sqrt(phi[m + 1]), math.sqrt(phi[m])
        a_m = -delta[m] / (2.0 * top * bottom * (s[m] * top + s[m + 1] * bottom))
        grad[m] = delta[m] * above - (seg + 2.0 * phi[m] * a_m) / (2.0 * lam)
        above += a_m
        m -= 1
    lam = (phi[m + 1] - phi[m]) / delta[m]
    s_sw = math.sqrt(s[m] * s[m] + (b2 - phi[m]) / lam)
    seg = segment_time(b2, phi[m + 1], s_sw, s[m + 1], lam)
    total += seg
    top = math.sqrt(phi[m + 1])
    a_m = -(s[m + 1] * s[m + 1] - s_sw * s_sw) / (2.0 * top * beta * (s_sw * top + s[m + 1] * beta))
    edge = 1.0 / (2.0 * beta * lam * s_sw)  # per unit of d phi(s_sw)
    grad[m] = delta[m] * above - (seg + 2.0 * phi[m] * a_m) / (2.0 * lam) + (s_sw * s_sw - s[m] * s[m]) * edge
    for r in range(m):
        grad[r] = delta[r] * (above + a_m + edge)
    through_beta = -dbeta_dphi_n / (lam * s_sw)
    for r in range(n):
        grad[r] += delta[r] * through_beta
    return total


# Latest step: the 1-D search of the minimum-swing-time verdict -------------------------------------

SCAN_POINTS = 24
"""Samples of omega_i of the latest-step search before its refinement (Brent's method)."""

OMEGA_TOLERANCE = 1e-8
"""Relative tolerance on omega_i of the latest-step search (Brent's method after the scan)."""

BRENT_ITERATIONS = 80
"""Most evaluations of Brent's method in the latest-step search (it stops at :data:`OMEGA_TOLERANCE`)."""

SOFTEN_ITERATIONS = 60
"""Illinois steps at most of the softening of the lowest segments (it stops at :data:`ROOT_TOLERANCE`)."""

ROOT_TOLERANCE = 1e-13
"""|h - h_target| [s] accepted by the root of each profile family."""

_CGOLD = (3.0 - math.sqrt(5.0)) / 2.0  # golden-section step of Brent's method


@jit_leaf
def _split_profile(lo, hi, a, b, p, top, stiff, phi):
    """Profile with phi_{a+1} = p, rows a+1..b-1 at their lower bounds, row b free up to phi_{b+1} = top.

    Rows above b are at their upper bounds; below, the stiffest (``stiff``) or the softest profile of the
    rows 0..a ending at p.
    """
    n = lo.shape[0] - 1
    phi[0] = 0.0
    fwd_lo = 0.0
    fwd_hi = 0.0
    for j in range(1, a + 2):
        fwd_lo += lo[j - 1]
        fwd_hi += hi[j - 1]
        phi[j] = fwd_hi if stiff else fwd_lo
    back_lo = p
    back_hi = p
    for j in range(a + 1, 0, -1):
        if stiff:
            phi[j] = min(phi[j], back_lo)
        else:
            phi[j] = max(phi[j], back_hi)
        back_lo -= lo[j - 1]
        back_hi -= hi[j - 1]
    phi[a + 1] = p
    for j in range(a + 1, b):
        phi[j + 1] = phi[j] + lo[j]
    phi[b + 1] = top
    for j in range(b + 1, n):
        phi[j + 1] = phi[j] + hi[j]


@jit(inline="always")
def _residual(phi, delta, zg, zdg, target):
    return boundedness_residual_scaled(phi, delta, zg, zdg) - target


@jit_leaf
def _family_profile(lo, hi, a, b, x, rest, family, phi):
    """Profile whose increments are at bounds except rows a (= x) and b (= rest - x), a < b.

    Family 0: upper bounds below a and above b, lower bounds between; family 1: the mirror.
    """
    n = lo.shape[0] - 1
    acc = 0.0
    phi[0] = 0.0
    for r in range(n):
        if r == a:
            d = x
        elif r == b:
            d = rest - x
        elif r < a or r > b:
            d = hi[r] if family == 0 else lo[r]
        else:
            d = lo[r] if family == 0 else hi[r]
        acc += d
        phi[r + 1] = acc


@jit_leaf
def _family_root(lo, hi, a, b, family, s, delta, zg, zdg, target, phi):
    """Profile of a family with h = ``target`` (exact root: h decreases along it); False if none."""
    n = lo.shape[0] - 1
    rest = hi[n]
    for r in range(n):
        if r != a and r != b:
            if r < a or r > b:
                rest -= hi[r] if family == 0 else lo[r]
            else:
                rest -= lo[r] if family == 0 else hi[r]
    x_lo = max(lo[a], rest - hi[b])
    x_hi = min(hi[a], rest - lo[b])
    if x_lo > x_hi:
        return False
    _family_profile(lo, hi, a, b, x_lo, rest, family, phi)
    f_lo = _residual(phi, delta, zg, zdg, target)
    _family_profile(lo, hi, a, b, x_hi, rest, family, phi)
    f_hi = _residual(phi, delta, zg, zdg, target)
    if f_lo < 0.0 or f_hi > 0.0:
        return False
    t_lo, t_hi = x_lo, x_hi
    x = x_hi if f_hi == 0.0 else x_lo
    side = 0
    if f_lo != 0.0 and f_hi != 0.0:
        for _ in range(80):
            x = secant_point(t_lo, f_lo, t_hi, f_hi)
            _family_profile(lo, hi, a, b, x, rest, family, phi)
            f = _residual(phi, delta, zg, zdg, target)
            if abs(f) <= ROOT_TOLERANCE or t_hi - t_lo <= 1e-15 * (1.0 + abs(t_hi)):
                break
            t_lo, f_lo, t_hi, f_hi, side = illinois_update(x, f, t_lo, f_lo, t_hi, f_hi, side)
    _family_profile(lo, hi, a, b, x, rest, family, phi)
    return True


@jit_leaf
def _bottom_profile(lo, hi, a, stiff, u, phi):
    """Rows 1..a: the lowest ``u`` (fractional) at their lower bounds, the others at their upper bounds,
    capped by the stiff profile ``stiff`` (which ends at phi_{a+1}); ``phi`` above a + 1 is ``stiff``."""
    n = lo.shape[0] - 1
    for i in range(n + 1):
        phi[i] = stiff[i]
    acc = stiff[1]
    for r in range(1, a + 1):
        w = min(max(u - (r - 1), 0.0), 1.0)  # share of row r at its lower bound
        acc += w * lo[r] + (1.0 - w) * hi[r]
        phi[r + 1] = min(acc, stiff[r + 1])
        acc = phi[r + 1]


@jit_leaf
def _soften_bottom(lo, hi, a, stiff, delta, zg, zdg, target, phi):
    """Soften the stiff profile from its lowest segments up until h = ``target``.

    h increases with the share ``u`` of softened rows: an Illinois root on ``u`` to
    :data:`ROOT_TOLERANCE` (at most :data:`SOFTEN_ITERATIONS` steps, then the end of the bracket
    where h >= target).
    """
    _bottom_profile(lo, hi, a, stiff, 0.0, phi)
    f_lo = -_residual(phi, delta, zg, zdg, target)  # decreasing in u
    if f_lo <= 0.0:
        return
    u_lo, u_hi = 0.0, float(a)
    _bottom_profile(lo, hi, a, stiff, u_hi, phi)
    f_hi = -_residual(phi, delta, zg, zdg, target)
    if f_hi > 0.0:
        return
    side = 0
    for _ in range(SOFTEN_ITERATIONS):
        if f_hi == 0.0 or u_hi - u_lo <= 1e-12:
            break
        u = secant_point(u_lo, f_lo, u_hi, f_hi)
        _bottom_profile(lo, hi, a, stiff, u, phi)
        f = -_residual(phi, delta, zg, zdg, target)
        if abs(f) <= ROOT_TOLERANCE:
            return
        u_lo, f_lo, u_hi, f_hi, side = illinois_update(u, f, u_lo, f_lo, u_hi, f_hi, side)
    _bottom_profile(lo, hi, a, stiff, u_hi, phi)


@jit_leaf
def latest_at(lo, hi, s, delta, zg, zdg, target, beta, phi, best, soft, stiff, stop_at):
    r"""Latest step time at a fixed :math:`\omega_i` (rows ``lo``/``hi`` with row N fixed) and :math:`\beta`.

    Maximises :math:`t_{sw}(\varphi, \beta)` over the profiles of the
    polytope with :math:`h(\varphi) = ` ``target`` of the family: for two
    segments :math:`a < b`, the stiffnesses of segments :math:`a + 1..b - 1`
    at :math:`\lambda_{\min}`, segment :math:`b` free, the segments above at
    :math:`\lambda_{\max}`, and below :math:`s_{a+1}` any profile of the
    polytope (it does not change :math:`t_{sw}` when the switch lies above
    :math:`s_{a+1}`, only :math:`h`). The smallest :math:`\varphi_{a+1}` that
    the stiffest lower profile allows is found by an exact root (h decreases
    in it), then the lower profile is softened until :math:`h = ` ``target``.
    This is the structure of the maximisers found by multi-start IPOPT
    (a plateau at :math:`\lambda_{\min}` around the switch, a fast drop before it).
    Two further families (:func:`_family_profile`: bounds except two segments) are tried too.

    ``stop_at`` [s]: return as soon as a profile steps at or after this time (``inf``: search all).

    Returns:
        The latest step time [s], or ``-1`` when no profile of the family
        satisfies :math:`h = ` ``target`` (``best`` then holds garbage).
    """
    n = lo.shape[0] - 1
    total = phi.shape[0]
    best_t = -1.0
    omega2 = hi[n]
    for b in range(1, n):
        top = omega2
        for r in range(b + 1, n):
            top -= hi[r]
        for a in range(b):
            low_sum = 0.0
            for r in range(a + 1, b):
                low_sum += lo[r]
            reach_lo = 0.0
            reach_hi = 0.0
            for r in range(a + 1):
                reach_lo += lo[r]
                reach_hi += hi[r]
            p_lo = max(reach_lo, top - hi[b] - low_sum)
            p_hi = min(reach_hi, top - lo[b] - low_sum)
            if p_lo > p_hi:
                continue
            _split_profile(lo, hi, a, b, p_lo, top, True, phi)
            f_lo = _residual(phi, delta, zg, zdg, target)
            p = p_lo
            if f_lo > 0.0:
                _split_profile(lo, hi, a, b, p_hi, top, True, phi)
                f_hi = _residual(phi, delta, zg, zdg, target)
                if f_hi > 0.0:
                    continue
                t_lo, t_hi = p_lo, p_hi
                p = p_hi
                side = 0
                for _ in range(80):
                    if f_hi == f_lo:
                        break
                    p = secant_point(t_lo, f_lo, t_hi, f_hi)
                    _split_profile(lo, hi, a, b, p, top, True, phi)
                    f = _residual(phi, delta, zg, zdg, target)
                    if abs(f) <= ROOT_TOLERANCE or t_hi - t_lo <= 1e-15 * (1.0 + abs(t_hi)):
                        break
                    t_lo, f_lo, t_hi, f_hi, side = illinois_update(p, f, t_lo, f_lo, t_hi, f_hi, side)
                if f > ROOT_TOLERANCE:
                    p = t_hi
            _split_profile(lo, hi, a, b, p, top, True, phi)
            _split_profile(lo, hi, a, b, p, top, False, soft)
            if _residual(soft, delta, zg, zdg, target) < -ROOT_TOLERANCE:
                continue
            for i in range(total):
                stiff[i] = phi[i]
            # soften the lowest segments first: they do not change the step time when the switch is above
            _soften_bottom(lo, hi, a, stiff, delta, zg, zdg, target, phi)
            t, _ = switch_time(phi, s, beta)
            if t > best_t:
                best_t = t
                for i in range(total):
                    best[i] = phi[i]
                if best_t >= stop_at:
                    return best_t
            root_between(soft, stiff, delta, zg, zdg, target, phi)
            t, _ = switch_time(phi, s, beta)
            if t > best_t:
                best_t = t
                for i in range(total):
                    best[i] = phi[i]
                if best_t >= stop_at:
                    return best_t
    for family in range(2):
        for a in range(n - 1):
            for b in range(a + 1, n):
                if _family_root(lo, hi, a, b, family, s, delta, zg, zdg, target, phi):
                    t, _ = switch_time(phi, s, beta)
                    if t > best_t:
                        best_t = t
                        for i in range(total):
                            best[i] = phi[i]
                        if best_t >= stop_at:
                            return best_t
    return best_t


@jit_leaf
def root_between(phi_a, phi_b, delta, zg, zdg, target, out) -> float:
    """Point of the segment [phi_a, phi_b] (phi_b >= phi_a) where h = ``target``, or the closer end.

    h decreases along the segment; Illinois iterations to :data:`ROOT_TOLERANCE`. Returns h - target there.
    """
    n = phi_a.shape[0]
    for i in range(n):
        out[i] = phi_a[i]
    f_lo = _residual(out, delta, zg, zdg, target)
    if f_lo <= 0.0:
        return f_lo
    for i in range(n):
        out[i] = phi_b[i]
    f_hi = _residual(out, delta, zg, zdg, target)
    if f_hi >= 0.0:
        return f_hi
    t_lo, t_hi = 0.0, 1.0
    side = 0
    f = f_hi
    for _ in range(100):
        t = secant_point(t_lo, f_lo, t_hi, f_hi)
        for i in range(n):
            out[i] = phi_a[i] + t * (phi_b[i] - phi_a[i])
        f = _residual(out, delta, zg, zdg, target)
        if abs(f) <= ROOT_TOLERANCE or t_hi - t_lo < 1e-16:
            break
        t_lo, f_lo, t_hi, f_hi, side = illinois_update(t, f, t_lo, f_lo, t_hi, f_hi, side)
    return f


@jit_leaf
def _at_beta(beta, dh, g, h_soft, h_stiff, lo, hi, s, delta, zg, zdg, phi_min, phi_max, work, stop_at):
    """Latest step at fixed omega_i and beta (profile in ``work[3]``), or -1 if h cannot reach its target.

    ``stop_at`` [s]: stop at the first profile that steps at or after it (see :func:`latest_at`). The
    blend of the extreme profiles is tried first, so that a verdict may stop there.
    """
    n = lo.shape[0] - 1
    target = -dh * beta / g
    if h_stiff > target + ROOT_TOLERANCE or h_soft < target - ROOT_TOLERANCE:
        return -1.0
    phi = work[2]
    # the blend of the extreme profiles first (one root): a verdict often stops there
    root_between(phi_min, phi_max, delta, zg, zdg, target, phi)
    t_seg, _ = switch_time(phi, s, beta)
    if t_seg >= stop_at:
        for i in range(n + 1):
            work[3, i] = phi[i]
        return t_seg
    t = latest_at(lo, hi, s, delta, zg, zdg, target, beta, phi, work[3], work[4], work[5], stop_at)
    if t >= stop_at or not t_seg > t:
        return t
    root_between(phi_min, phi_max, delta, zg, zdg, target, phi)  # latest_at has overwritten it
    for i in range(n + 1):
        work[3, i] = phi[i]
    return t_seg


@jit(inline="always")
def switch_interval(b_lo, b_hi, dh, g, h_soft, h_stiff) -> tuple[float, float]:
    r"""The switch values :math:`\beta` of ``[b_lo, b_hi]`` at which :math:`h` can meet its target [s^-1].

    At a fixed :math:`\omega_i` the profiles span :math:`h \in [h_{stiff}, h_{soft}]`
    (:func:`vhip.problem.polytope.verdict`), and the target :math:`-\Delta_h \beta / g` is linear
    in :math:`\beta`, so the :math:`\beta` with a profile form an interval, exactly (up to
    :data:`ROOT_TOLERANCE` on :math:`h`). Empty when ``lo > hi``.
    """
    if dh > 0.0:  # the target falls as beta grows
        b_lo = max(b_lo, -g * (h_soft + ROOT_TOLERANCE) / dh)
        b_hi = min(b_hi, -g * (h_stiff - ROOT_TOLERANCE) / dh)
    elif dh < 0.0:
        b_lo = max(b_lo, g * (h_stiff - ROOT_TOLERANCE) / -dh)
        b_hi = min(b_hi, g * (h_soft + ROOT_TOLERANCE) / -dh)
    elif h_stiff > ROOT_TOLERANCE or h_soft < -ROOT_TOLERANCE:
        b_lo = b_hi + 1.0
    return b_lo, b_hi


@jit_leaf
def stance_switch_range(omega, rows, nv, st, limits, grid, lo, hi) -> tuple[bool, float, float]:
    r"""The rows at a fixed :math:`\omega_i` (into ``lo``, ``hi``) and the range of :math:`\beta` the
    stance rows allow: ``(ok, b_lo, b_hi)``, ``ok`` False when the rows or the range are empty."""
    n = grid.shape[1] - 1
    fill_rows(
        grid[1, :n], limits.lambda_min, limits.lambda_max, limits.gravity, limits.z_low, limits.z_high,
        omega, omega, lo, hi,
    )  # fmt: skip
    if linear_status(lo, hi) != Code.FEASIBLE_VERDICT.value:
        return False, 0.0, 0.0
    b_lo, b_hi = beta_range(rows, nv, st[0], st[1], st[2], st[3], omega)
    return b_lo <= b_hi, b_lo, b_hi


@jit_leaf
def switch_range(omega, rows, nv, st, limits, grid, lo, hi, work) -> tuple[bool, float, float, float, float]:
    r"""The rows at a fixed :math:`\omega_i` (into ``lo``, ``hi``) and the switch values with a profile.

    Returns ``(ok, b_lo, b_hi, h_soft, h_stiff)``: :math:`\beta \in [b_{lo}, b_{hi}]` allowed by the
    stance rows with :math:`h = -\Delta_h \beta / g` reachable (:func:`switch_interval`), and the
    range of :math:`h`; the extreme profiles are in ``work[0]`` (softest) and ``work[1]`` (stiffest).
    ``ok`` is False when no profile exists at this :math:`\omega_i`.
    """
    ok, b_lo, b_hi = stance_switch_range(omega, rows, nv, st, limits, grid, lo, hi)
    if not ok:
        return False, 0.0, 0.0, 0.0, 0.0
    n = grid.shape[1] - 1
    delta = grid[1, :n]
    g = limits.gravity
    extreme_points(lo, hi, work[0], work[1])
    h_soft = boundedness_residual_scaled(work[0], delta, st[4] / g, st[5] / g)
    h_stiff = boundedness_residual_scaled(work[1], delta, st[4] / g, st[5] / g)
    b_lo, b_hi = switch_interval(b_lo, b_hi, st[6], g, h_soft, h_stiff)
    return b_lo <= b_hi, b_lo, b_hi, h_soft, h_stiff


@jit_leaf
def latest_at_omega(omega, rows, nv, st, limits, grid, lo, hi, work, best, stop_at):
    r"""Latest step time [s] at a fixed :math:`\omega_i`, its :math:`\beta`, and the profile in ``best``.

    :math:`\beta` is the smallest of :func:`switch_interval` (the latest
    switch; on flat ground or up a step also the softest target), and for a
    step down (:math:`\Delta_h < 0`, where a larger :math:`\beta` allows a
    softer profile) also its largest. (Brent's method over the interval, which
    this replaced, found the same latest steps within 4.2e-7 s on 94 random steps
    down; verdicts down a step are 7-18x faster without it, docs/notes/stepping.md.)
    Returns ``(-1, 0)`` when no profile exists at this :math:`\omega_i` (exact: the
    polytope with :math:`\varphi_N = \omega_i^2`, the range of :math:`h` over it and
    the stance rows).
    ``stop_at`` [s]: stop at the first profile that steps at or after it.
    """
    ok, b_lo, b_hi, h_soft, h_stiff = switch_range(omega, rows, nv, st, limits, grid, lo, hi, work)
    if not ok:
        return -1.0, 0.0
    dh = st[6]
    n = grid.shape[1] - 1
    s = grid[0]
    delta = grid[1, :n]
    g = limits.gravity
    zg = st[4] / g
    zdg = st[5] / g
    phi_min = work[0]
    phi_max = work[1]
    best_t = _at_beta(
        b_lo, dh, g, h_soft, h_stiff, lo, hi, s, delta, zg, zdg, phi_min, phi_max, work, stop_at
    )
    best_beta = b_lo
    for i in range(n + 1):
        best[i] = work[3, i]
    if dh < 0.0 and b_hi > b_lo and best_t < stop_at:
        t = _at_beta(b_hi, dh, g, h_soft, h_stiff, lo, hi, s, delta, zg, zdg, phi_min, phi_max, work, stop_at)
        if t > best_t:
            best_t, best_beta = t, b_hi
            for i in range(n + 1):
                best[i] = work[3, i]
    return best_t, best_beta


@jit(inline="always")
def _brent_propose(a, b, x, w, v, fx, fw, fv, d, e, tolerance):
    """Next point of Brent's maximisation on [a, b]: ``(u, d, e, done)``.

    ``x`` is the best point so far, ``w`` the second best, ``v`` the previous ``w``; ``d`` and ``e``
    the last two steps. A parabolic step through the three points when it falls inside the
    bracket and shrinks faster than half the step before last, else a golden-section step into
    the larger side; ``done`` when the bracket is within ``tolerance`` (relative) of ``x``.
    """
    xm = 0.5 * (a + b)
    tol1 = tolerance * abs(x) + 1e-300
    tol2 = 2.0 * tol1
    if abs(x - xm) <= tol2 - 0.5 * (b - a):
        return x, d, e, True
    golden = True
    if abs(e) > tol1:
        r = (x - w) * (fx - fv)
        q = (x - v) * (fx - fw)
        p = (x - v) * q - (x - w) * r
        q = 2.0 * (q - r)
        if q > 0.0:  # maximising: the vertex of the parabola through the points of -f
            p = -p
        q = abs(q)
        e_prev, e = e, d
        if abs(p) < abs(0.5 * q * e_prev) and q * (a - x) < p < q * (b - x):
            d = p / q
            golden = False
            if (x + d) - a < tol2 or b - (x + d) < tol2:
                d = tol1 if xm >= x else -tol1
    if golden:
        e = (a - x) if x >= xm else (b - x)
        d = _CGOLD * e
    u = x + (d if abs(d) >= tol1 else (tol1 if d >= 0.0 else -tol1))
    return u, d, e, False


@jit(inline="always")
def _brent_accept(u, fu, a, b, x, w, v, fx, fw, fv):
    """Brent's bookkeeping after evaluating ``fu`` at ``u``: the new ``(a, b, x, w, v, fx, fw, fv)``."""
    if fu >= fx:
        if u >= x:
            a = x
        else:
            b = x
        return a, b, u, x, w, fu, fx, fw
    if u < x:
        a = u
    else:
        b = u
    if fu >= fw or w == x:
        return a, b, x, u, w, fx, fu, fw
    if fu >= fv or v == x or v == w:
        return a, b, x, w, u, fx, fw, fu
    return a, b, x, w, v, fx, fw, fv


@jit_leaf
def _omega_value(pattern, u, rows, nv, st, limits, grid, lo, hi, work, cand, pat, ab, share, stop_at):
    r"""Latest step at :math:`\omega_i = u` (``pattern`` False), or the step time of the bound
    pattern ``pat`` / ``ab`` there with :math:`\beta` at ``share`` of its range (True);
    ``(t, beta)``, the profile in ``cand``, t = -1 when none."""
    if not pattern:
        return latest_at_omega(u, rows, nv, st, limits, grid, lo, hi, work, cand, stop_at)
    ok, beta, target = _omega_setup(u, rows, nv, st, limits, grid, lo, hi, work, share)
    if not ok:
        return -1.0, beta
    n = grid.shape[1] - 1
    g = limits.gravity
    t = _pattern_time(
        lo, hi, pat, ab[0], ab[1], grid[0], grid[1, :n], st[4] / g, st[5] / g, target, beta, cand
    )
    return t, beta


@jit_leaf
def _brent_omega(
    pattern, a, b, x, fx, rows, nv, st, limits, grid, lo, hi, work, cand, pat, ab, share, best, found, stop_at
):
    r"""Maximise :func:`_omega_value` over :math:`\omega_i \in [a, b]` from ``x`` (value ``fx``).

    Brent's method (:func:`_brent_propose`) to :data:`OMEGA_TOLERANCE` relative, at most
    :data:`BRENT_ITERATIONS` evaluations. ``found`` = (t, omega_i, beta) and ``best`` (the
    profile) are updated whenever a point steps later than ``found[0]``; it stops as soon as one
    steps at ``stop_at`` or later.
    """
    n = grid.shape[1] - 1
    w, v, fw, fv = x, x, fx, fx
    d = e = 0.0
    for _ in range(BRENT_ITERATIONS):
        if found[0] >= stop_at:
            return
        u, d, e, done = _brent_propose(a, b, x, w, v, fx, fw, fv, d, e, OMEGA_TOLERANCE)
        if done:
            return
        fu, beta = _omega_value(
            pattern, u, rows, nv, st, limits, grid, lo, hi, work, cand, pat, ab, share, stop_at
        )
        if fu > found[0]:
            found[0], found[1], found[2] = fu, u, beta
            for i in range(n + 1):
                best[i] = cand[i]
        a, b, x, w, v, fx, fw, fv = _brent_accept(u, fu, a, b, x, w, v, fx, fw, fv)


@jit
def latest_step(rows, nv, st, limits, grid, w_lo, w_hi, best, stop_at):
    r"""Latest step time over :math:`\omega_i \in [w_{lo}, w_{hi}]`: scan, then Brent's method.

    ``stop_at`` [s]: stop at the first plan that steps at or after this time (a verdict needs
    no more; ``inf``: the full search).

    Returns:
        ``(t_latest, omega_i, beta)`` [s, s^-1, s^-1] with the profile in
        ``best`` (N + 1 values); ``t_latest = -1`` when no one-step plan exists.
    """
    n = grid.shape[1] - 1
    lo = np.empty(n + 1)
    hi = np.empty(n + 1)
    work = np.empty((6, n + 1))
    cand = np.empty(n + 1)
    best_t, best_w, best_b = -1.0, 0.0, 0.0
    if not w_lo <= w_hi:
        return best_t, best_w, best_b
    ts = np.empty(SCAN_POINTS)
    ws = np.empty(SCAN_POINTS)
    k_best = -1
    for k in range(SCAN_POINTS):
        w = w_lo + (w_hi - w_lo) * k / (SCAN_POINTS - 1) if SCAN_POINTS > 1 else w_lo
        ws[k] = w
        t, beta = latest_at_omega(w, rows, nv, st, limits, grid, lo, hi, work, cand, stop_at)
        ts[k] = t
        if t > best_t:
            best_t, best_w, best_b, k_best = t, w, beta, k
            for i in range(n + 1):
                best[i] = cand[i]
            if best_t >= stop_at:
                return best_t, best_w, best_b
    if k_best < 0 or best_t == math.inf:
        return best_t, best_w, best_b
    found = np.array([best_t, best_w, best_b])
    no_pattern = np.zeros(1, np.int64)
    _brent_omega(
        False, ws[max(k_best - 1, 0)], ws[min(k_best + 1, SCAN_POINTS - 1)], best_w, best_t,
        rows, nv, st, limits, grid, lo, hi, work, cand, no_pattern, no_pattern, 0.0, best, found, stop_at,
    )  # fmt: skip
    best_t, best_w, best_b = found[0], found[1], found[2]
    if best_t < stop_at:
        share = beta_share(best_w, best_b, rows, nv, st, limits, grid, lo, hi, work)
        best_t, best_w, best_b = refine(rows, nv, st, limits, grid, w_lo, w_hi, best_w, best_t, best, share)
        # and from the other local maxima of the scan (the pattern that wins changes with omega_i), first
        # from the best sample itself when Brent's method left it (the families' time is rugged in omega_i)
        tmp = np.empty(n + 1)
        k_first = k_best if found[1] != ws[k_best] else -1
        for _ in range(EXTRA_STARTS + 1):
            if best_t >= stop_at:
                break
            k_next = k_first if k_first >= 0 else _best_other_maximum(ts, k_best)
            k_first = -1
            if k_next < 0:
                break
            t_k, b_k = latest_at_omega(ws[k_next], rows, nv, st, limits, grid, lo, hi, work, tmp, math.inf)
            if k_next != k_best:  # (the best sample stays, so that its neighbours are not local maxima)
                ts[k_next] = -1.0
            share = beta_share(ws[k_next], b_k, rows, nv, st, limits, grid, lo, hi, work)
            t_r, w_r, b_r = refine(rows, nv, st, limits, grid, w_lo, w_hi, ws[k_next], t_k, tmp, share)
            if t_r > best_t:
                best_t, best_w, best_b = t_r, w_r, b_r
                for i in range(n + 1):
                    best[i] = tmp[i]
    return best_t, best_w, best_b


@jit_leaf
def _best_other_maximum(ts, k_best) -> int:
    """Index of the highest local maximum of the scan ``ts`` other than ``k_best`` (-1: none left)."""
    k_next = -1
    for k in range(ts.shape[0]):
        if ts[k] < 0.0 or k == k_best:
            continue
        left = ts[k - 1] if k > 0 else -1.0
        right = ts[k + 1] if k + 1 < ts.shape[0] else -1.0
        if ts[k] >= left and ts[k] >= right and (k_next < 0 or ts[k] > ts[k_next]):
            k_next = k
    return k_next


# Local refinement: hill climbing over bound patterns ----------------------------------------------

REFINE_ROUNDS = 2
"""Rounds of (pattern hill climbing, Brent's method over omega_i with the pattern fixed)."""

REFINE_MOVES = 40
"""Largest number of accepted moves of one hill climb."""

EXTRA_STARTS = 3
"""Further local maxima of the omega_i scan refined besides the best one."""

WARM_INWARD = (0.05, 0.15, 0.3)
"""Shares of the way to the middle of the omega_i range tried by a warm start with no profile at its
omega_i (the previous cycle's, often at an end of the range that has moved)."""


@jit_leaf
def _pattern_time(lo, hi, pat, a, b, s, delta, zg, zdg, target, beta, phi):
    """Step time of the profile whose increments are ``pat`` (0 lower, 1 upper bound) except rows a < b,
    which share the rest so that h = ``target`` (exact root); -1 when no such profile exists."""
    n = lo.shape[0] - 1
    rest = hi[n]
    for r in range(n):
        if r != a and r != b:
            rest -= hi[r] if pat[r] == 1 else lo[r]
    x_lo = max(lo[a], rest - hi[b])
    x_hi = min(hi[a], rest - lo[b])
    if x_lo > x_hi:
        return -1.0
    f_lo = _pattern_residual(lo, hi, pat, a, b, x_lo, rest, delta, zg, zdg, target, phi)
    f_hi = _pattern_residual(lo, hi, pat, a, b, x_hi, rest, delta, zg, zdg, target, phi)
    if f_lo < 0.0 or f_hi > 0.0:
        return -1.0
    t_lo, t_hi = x_lo, x_hi
    x = x_hi if f_hi == 0.0 else x_lo
    side = 0
    if f_lo != 0.0 and f_hi != 0.0:
        for _ in range(80):
            x = secant_point(t_lo, f_lo, t_hi, f_hi)
            f = _pattern_residual(lo, hi, pat, a, b, x, rest, delta, zg, zdg, target, phi)
            if abs(f) <= ROOT_TOLERANCE or t_hi - t_lo <= 1e-15 * (1.0 + abs(t_hi)):
                break
            t_lo, f_lo, t_hi, f_hi, side = illinois_update(x, f, t_lo, f_lo, t_hi, f_hi, side)
    _pattern_residual(lo, hi, pat, a, b, x, rest, delta, zg, zdg, target, phi)
    t, _ = switch_time(phi, s, beta)
    return t


@jit_leaf
def _pattern_residual(lo, hi, pat, a, b, x, rest, delta, zg, zdg, target, phi):
    n = lo.shape[0] - 1
    acc = 0.0
    phi[0] = 0.0
    for r in range(n):
        if r == a:
            d = x
        elif r == b:
            d = rest - x
        else:
            d = hi[r] if pat[r] == 1 else lo[r]
        acc += d
        phi[r + 1] = acc
    return _residual(phi, delta, zg, zdg, target)


@jit_leaf
def _switch_bounds(omega, rows, nv, st, limits, grid, lo, hi, work) -> tuple[bool, float, float]:
    """:func:`switch_range`'s ``(ok, b_lo, b_hi)``; on flat ground the target of h is 0 for every beta,
    so the stance rows' range is enough (a pattern with no root of h says so itself), which saves the
    extreme profiles at each of the refinement's evaluations."""
    if st[6] == 0.0:
        return stance_switch_range(omega, rows, nv, st, limits, grid, lo, hi)
    ok, b_lo, b_hi, _, _ = switch_range(omega, rows, nv, st, limits, grid, lo, hi, work)
    return ok, b_lo, b_hi


@jit_leaf
def _omega_setup(omega, rows, nv, st, limits, grid, lo, hi, work, share):
    """Rows at a fixed omega_i, beta at ``share`` of :func:`_switch_bounds` (0: its lowest value) and the
    h target; ``(ok, beta, target)``."""
    ok, b_lo, b_hi = _switch_bounds(omega, rows, nv, st, limits, grid, lo, hi, work)
    if not ok:
        return False, 0.0, 0.0
    beta = b_lo + share * (b_hi - b_lo)
    return True, beta, -st[6] * beta / limits.gravity


@jit_leaf
def beta_share(omega, beta, rows, nv, st, limits, grid, lo, hi, work) -> float:
    r"""Where :math:`\beta` lies in :func:`_switch_bounds` at :math:`\omega_i`: 0 at its lowest, 1 at its
    highest (0 for a single point or no range)."""
    ok, b_lo, b_hi = _switch_bounds(omega, rows, nv, st, limits, grid, lo, hi, work)
    if not ok or not b_hi > b_lo:
        return 0.0
    return min(max((beta - b_lo) / (b_hi - b_lo), 0.0), 1.0)


@jit_leaf
def _hill_climb(lo, hi, pat, ab, s, delta, zg, zdg, target, beta, phi, best):
    """Improve a pattern (``pat``, free rows ``ab``) by single flips and free-row moves; returns its time."""
    n = lo.shape[0] - 1
    cur = _pattern_time(lo, hi, pat, ab[0], ab[1], s, delta, zg, zdg, target, beta, phi)
    if cur > -1.0:
        for i in range(n + 1):
            best[i] = phi[i]
    for _ in range(REFINE_MOVES):
        move_t = cur
        move_kind = -1
        move_r = -1
        move_bound = 0
        for r in range(1, n):
            if r == ab[0] or r == ab[1]:
                continue
            pat[r] = 1 - pat[r]
            t = _pattern_time(lo, hi, pat, ab[0], ab[1], s, delta, zg, zdg, target, beta, phi)
            pat[r] = 1 - pat[r]
            if t > move_t + 1e-12:
                move_t, move_kind, move_r = t, 0, r
            for which in range(2):
                for bound in range(2):
                    old = ab[which]
                    na = r if which == 0 else ab[0]
                    nb = r if which == 1 else ab[1]
                    if na == nb:
                        continue
                    keep = pat[old]
                    pat[old] = bound
                    lo_ab = min(na, nb)
                    hi_ab = max(na, nb)
                    t = _pattern_time(lo, hi, pat, lo_ab, hi_ab, s, delta, zg, zdg, target, beta, phi)
                    pat[old] = keep
                    if t > move_t + 1e-12:
                        move_t, move_kind, move_r, move_bound = t, 1 + which, r, bound
        if move_kind < 0:
            break
        if move_kind == 0:
            pat[move_r] = 1 - pat[move_r]
        else:
            which = move_kind - 1
            pat[ab[which]] = move_bound
            ab[which] = move_r
            if ab[0] > ab[1]:
                ab[0], ab[1] = ab[1], ab[0]
        cur = _pattern_time(lo, hi, pat, ab[0], ab[1], s, delta, zg, zdg, target, beta, phi)
        for i in range(n + 1):
            best[i] = phi[i]
    return cur


@jit_leaf
def _pattern_of(phi, lo, hi, pat, ab):
    """Bound pattern closest to a profile: its two most interior rows are the free ones."""
    n = lo.shape[0] - 1
    first, second = 1, 2
    score1, score2 = -1.0, -1.0
    for r in range(1, n):
        d = phi[r + 1] - phi[r]
        width = hi[r] - lo[r]
        inner = min(d - lo[r], hi[r] - d) / width if width > 0.0 else 0.0
        pat[r] = 1 if d - lo[r] > hi[r] - d else 0
        if inner > score1:
            second, score2 = first, score1
            first, score1 = r, inner
        elif inner > score2:
            second, score2 = r, inner
    pat[0] = 1
    ab[0] = min(first, second)
    ab[1] = max(first, second)


@jit
def refine(rows, nv, st, limits, grid, w_lo, w_hi, omega, t_best, best, share):
    r"""Local refinement of a latest step, :math:`\beta` at ``share`` of its range at each :math:`\omega_i`.

    Rounds of: hill climbing over the bound pattern of the profile at
    :math:`\omega_i`, then Brent's method over :math:`\omega_i` (within a
    tenth of the range) with that pattern. On flat ground or up a step the
    lowest :math:`\beta` is best (``share`` 0); down a step the search's
    :math:`\beta` may be higher, and its share is kept. Returns ``(t, omega_i,
    beta)``; ``best`` is updated only when the time improves.
    """
    n = grid.shape[1] - 1
    s = grid[0]
    delta = grid[1, :n]
    g = limits.gravity
    lo = np.empty(n + 1)
    hi = np.empty(n + 1)
    phi = np.empty(n + 1)
    cand = np.empty(n + 1)
    work = np.empty((6, n + 1))
    pat = np.zeros(n, np.int64)
    ab = np.zeros(2, np.int64)
    zg = st[4] / g
    zdg = st[5] / g
    ok, beta, target = _omega_setup(omega, rows, nv, st, limits, grid, lo, hi, work, share)
    if not ok or n < 3:
        return t_best, omega, beta
    _pattern_of(best, lo, hi, pat, ab)
    best_beta = beta
    span = 0.1 * (w_hi - w_lo)
    for _ in range(REFINE_ROUNDS):
        ok, beta, target = _omega_setup(omega, rows, nv, st, limits, grid, lo, hi, work, share)
        t = _hill_climb(lo, hi, pat, ab, s, delta, zg, zdg, target, beta, phi, cand)
        if t > t_best:
            t_best, best_beta = t, beta
            for i in range(n + 1):
                best[i] = cand[i]
        found = np.array([t, omega, beta])
        _brent_omega(
            True, max(w_lo, omega - span), min(w_hi, omega + span), omega, t,
            rows, nv, st, limits, grid, lo, hi, work, phi, pat, ab, share, cand, found, math.inf,
        )  # fmt: skip
        if found[0] > t_best:
            t_best, omega, best_beta = found[0], found[1], found[2]
            for i in range(n + 1):
                best[i] = cand[i]
    return t_best, omega, best_beta


@jit
def latest_step_from(rows, nv, st, limits, grid, w_lo, w_hi, omega0, best):
    """Latest step time by local refinement from ``omega0`` only (a warm start; no scan).

    A lower bound of :func:`latest_step` (same families and refinement, one start); the
    controller uses it from the previous cycle's :math:`\\omega_i` and falls back to the full
    search when it does not reach the swing time left. Returns ``(t_latest, omega_i, beta)``.
    """
    n = grid.shape[1] - 1
    lo = np.empty(n + 1)
    hi = np.empty(n + 1)
    work = np.empty((6, n + 1))
    clipped = min(max(omega0, w_lo), w_hi)
    start = clipped
    t0, beta0 = latest_at_omega(start, rows, nv, st, limits, grid, lo, hi, work, best, math.inf)
    # the range of omega_i moves between cycles: at (or beyond) one of its ends no profile may
    # exist, so step towards its middle before giving up
    for share in WARM_INWARD:
        if t0 >= 0.0:
            break
        start = clipped + share * (0.5 * (w_lo + w_hi) - clipped)
        t0, beta0 = latest_at_omega(start, rows, nv, st, limits, grid, lo, hi, work, best, math.inf)
    if t0 < 0.0:
        return t0, start, beta0
    share = beta_share(start, beta0, rows, nv, st, limits, grid, lo, hi, work)
    return refine(rows, nv, st, limits, grid, w_lo, w_hi, start, t0, best, share)


@warmup("step time (Appendix B)")
def _warmup() -> None:
    s = np.arange(11) / 10.0
    phi = 9.81 / 0.8 * s * s
    switch_time(phi, s, 1.0)
