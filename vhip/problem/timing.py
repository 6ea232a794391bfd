r"""A solution in time (Appendix B), compiled: switch times (53) and the exact height range of the plan.

With :math:`\lambda` constant on :math:`[s_j, s_{j+1}]`, the time spent
there follows (53):

.. math::

    t_j - t_{j+1} = \frac{1}{\sqrt{\lambda_j}} \log \frac{\sqrt{\varphi_{j+1}}
    + \sqrt{\lambda_j} s_{j+1}}{\sqrt{\varphi_j} + \sqrt{\lambda_j} s_j}

from :math:`t_N = 0`; the last switch (to :math:`s_1`) happens at a finite
time, after which :math:`\lambda = \lambda_0 = g / z_f` forever.

The height :math:`\bar{z}` of the CoM above the contact surface (Eq. 7)
obeys :math:`\ddot{\bar{z}} = \lambda \bar{z} - g` whatever the CoP on the
surface (Eq. 1 along the normal), so the planned height is known exactly:
piecewise closed form between switch times, converging to :math:`z_f` after
the last one. :func:`plan_height_range` returns its extremes over
:math:`t \geq 0` (the interior extremum of a segment where
:math:`\dot{\bar{z}} = 0`, :math:`\tanh(\sqrt{\lambda} \tau) = -\dot{\bar{z}} /
(\sqrt{\lambda} (\bar{z} - g / \lambda))`).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit, jit_leaf, warmup
from ..model.pendulum import vertical_step


@jit(inline="always")
def segment_duration(phi: np.ndarray, lambdas: np.ndarray, s: np.ndarray, j: int) -> float:
    """Time [s] the plan spends on segment ``j`` (from :math:`s_{j+1}` down to :math:`s_j`), Eq. (53)."""
    root = math.sqrt(lambdas[j])
    ratio = (math.sqrt(phi[j + 1]) + root * s[j + 1]) / (math.sqrt(phi[j]) + root * s[j])
    return math.log(ratio) / root


@jit_leaf
def switch_times_into(phi: np.ndarray, lambdas: np.ndarray, s: np.ndarray, out: np.ndarray) -> None:
    """``out[k]`` = time [s] of :math:`s = s_{N-k}` (N values, ``out[0] = 0``), Eq. (53)."""
    n = lambdas.shape[0]
    out[0] = 0.0
    for k in range(1, n):
        out[k] = out[k - 1] + segment_duration(phi, lambdas, s, n - k)


@jit_leaf
def mean_stiffness(phi: np.ndarray, lambdas: np.ndarray, s: np.ndarray, start: float, end: float) -> float:
    r"""Mean stiffness [s^-2] of a plan over the times ``[start, end]`` [s] from its start.

    The stiffness is :math:`\lambda_j` on segment ``j``, which lasts :func:`segment_duration`
    (Eq. (53); the last one, ``j = 0``, without end): the mean is
    :math:`\frac{1}{t_1 - t_0} \sum_j \lambda_j |[t_0, t_1] \cap \text{segment } j|`, and the
    stiffness at ``start`` when ``end <= start``.
    """
    n = lambdas.shape[0]
    entry = 0.0
    total = 0.0
    for k in range(n):
        j = n - 1 - k
        leave = math.inf if j == 0 else entry + segment_duration(phi, lambdas, s, j)
        if not end > start:
            if start < leave:
                return lambdas[j]
        else:
            overlap = min(leave, end) - max(entry, start)
            if overlap > 0.0:
                total += lambdas[j] * overlap
            if leave >= end:
                return total / (end - start)
        entry = leave
    return lambdas[0]


@jit_leaf
def segment_height_range(
    zbar: float, zbar_deriv: float, lambda_: float, gravity: float, duration: float
) -> tuple[float, float, float, float]:
    r"""Lowest and highest :math:`\bar{z}` [m] over ``duration`` [s] of constant stiffness, and the end state.

    :math:`\ddot{\bar{z}} = \lambda \bar{z} - g` (:func:`vhip.model.pendulum.vertical_step`): with
    :math:`u = \bar{z} - g / \lambda` and :math:`\omega = \sqrt{\lambda}`,
    :math:`u(t) = u_0 \cosh(\omega t) + (\dot{u}_0 / \omega) \sinh(\omega t)`, whose only
    extremum is at :math:`\tanh(\omega \tau) = -\dot{u}_0 / (\omega u_0)`.

    Returns:
        ``(low, high, zbar_end, zbar_deriv_end)`` [m, m, m, m/s].
    """
    root = math.sqrt(lambda_)
    low = high = zbar
    offset = zbar - gravity / lambda_
    if offset != 0.0:
        ratio = -zbar_deriv / (offset * root)
        if -1.0 < ratio < 1.0:
            tau = math.atanh(ratio) / root
            if 0.0 < tau < duration:
                peak, _ = vertical_step(zbar, zbar_deriv, lambda_, gravity, tau)
                low = min(low, peak)
                high = max(high, peak)
    z_end, v_end = vertical_step(zbar, zbar_deriv, lambda_, gravity, duration)
    return min(low, z_end), max(high, z_end), z_end, v_end


@jit(inline="always")
def _distance(P, Q, E, x) -> float:
    """:math:`|P x + Q / x + E|` [m]."""
    total = 0.0
    for i in range(3):
        d = P[i] * x + Q[i] / x + E[i]
        total += d * d
    return math.sqrt(total)


@jit(inline="always")
def _quartic(a, b, c, d, x) -> tuple[float, float]:
    """:math:`a x^4 + b x^3 + c x - d` and its derivative."""
    return ((a * x + b) * x * x + c) * x - d, (4.0 * a * x + 3.0 * b) * x * x + c


@jit_leaf
def _bisect_root(a, b, c, d, lo, hi, derivative) -> float:
    """Root in [lo, hi] of the quartic (or of its derivative), which changes sign there (bisection)."""
    f_lo = _quartic(a, b, c, d, lo)[1 if derivative else 0]
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            break
        f_mid = _quartic(a, b, c, d, mid)[1 if derivative else 0]
        if (f_mid < 0.0) == (f_lo < 0.0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@jit
def segment_max_distance(com, comd, cop, point, lambda_, gravity, duration) -> float:
    r"""Largest distance [m] from ``point`` to the CoM over ``duration`` [s], constant CoP and stiffness.

    Eq. (1), :math:`\ddot{\mathbf{c}} = \lambda (\mathbf{c} - \mathbf{r}) + \mathbf{g}`:
    with :math:`\omega = \sqrt{\lambda}`, :math:`X = e^{\omega t}` and
    :math:`\mathbf{u} = \mathbf{c} - \mathbf{r} - (g / \lambda) \mathbf{e}_z
    = \mathbf{P} X + \mathbf{Q} / X`, where :math:`\mathbf{P}, \mathbf{Q} =
    (\mathbf{u}_0 \pm \dot{\mathbf{c}}_0 / \omega) / 2`, the distance to
    :math:`\mathbf{q}` is :math:`d = |\mathbf{P} X + \mathbf{Q} / X + \mathbf{E}|`
    with :math:`\mathbf{E} = \mathbf{r} - \mathbf{q} + (g / \lambda)
    \mathbf{e}_z`. Its stationary points are the roots of the quartic

    .. math::

        \frac{X^3}{2} \frac{d (d^2)}{dX} = |\mathbf{P}|^2 X^4 + (\mathbf{P} \cdot \mathbf{E}) X^3
        - (\mathbf{Q} \cdot \mathbf{E}) X - |\mathbf{Q}|^2,

    whose second derivative :math:`6 X (2 |\mathbf{P}|^2 X + \mathbf{P} \cdot \mathbf{E})` has at
    most one positive root: the quartic is monotone on at most three pieces of
    :math:`[1, e^{\omega \tau}]`, where bisection finds its roots (exact to rounding).
    ``duration = inf``: the bounded tail of a plan at rest (:math:`\mathbf{P} = 0`), the largest of
    the start and the limit :math:`|\mathbf{E}|` (:math:`d^2` is convex in :math:`1 / X`).

    Args:
        com, comd: CoM position [m] and velocity [m/s] at the start (world frame).
        cop: CoP :math:`\mathbf{r}` [m]; point: :math:`\mathbf{q}` [m].
        lambda_: Stiffness [s^-2] (> 0); gravity: :math:`g` [m s^-2]; duration: [s] (may be inf).
    """
    w = math.sqrt(lambda_)
    P = np.empty(3)
    Q = np.empty(3)
    E = np.empty(3)
    for i in range(3):
        rest = gravity / lambda_ if i == 2 else 0.0
        u = com[i] - cop[i] - rest
        P[i] = 0.5 * (u + comd[i] / w)
        Q[i] = 0.5 * (u - comd[i] / w)
        E[i] = cop[i] - point[i] + rest
    start = _distance(P, Q, E, 1.0)
    if duration == math.inf:
        limit = math.sqrt(E[0] * E[0] + E[1] * E[1] + E[2] * E[2])
        tail = math.sqrt((Q[0] + E[0]) ** 2 + (Q[1] + E[1]) ** 2 + (Q[2] + E[2]) ** 2)
        return max(tail, limit)
    end = math.exp(w * duration)
    best = max(start, _distance(P, Q, E, end))
    a = P[0] * P[0] + P[1] * P[1] + P[2] * P[2]
    b = P[0] * E[0] + P[1] * E[1] + P[2] * E[2]
    c = -(Q[0] * E[0] + Q[1] * E[1] + Q[2] * E[2])
    d = Q[0] * Q[0] + Q[1] * Q[1] + Q[2] * Q[2]
    cuts = np.empty(5)
    count = 0
    cuts[count] = 1.0
    count += 1
    if a > 0.0 and b < 0.0 and 1.0 < -b / (2.0 * a) < end:
        cuts[count] = -b / (2.0 * a)  # where the quartic's derivative turns
        count += 1
    cuts[count] = end
    count += 1
    pieces = np.empty(7)
    m = 0
    for k in range(count - 1):  # split further where the derivative vanishes: the quartic is monotone between
        pieces[m] = cuts[k]
        m += 1
        lo, hi = cuts[k], cuts[k + 1]
        if (_quartic(a, b, c, d, lo)[1] < 0.0) != (_quartic(a, b, c, d, hi)[1] < 0.0):
            pieces[m] = _bisect_root(a, b, c, d, lo, hi, True)
            m += 1
    pieces[m] = end
    for k in range(m):
        lo, hi = pieces[k], pieces[k + 1]
        if (_quartic(a, b, c, d, lo)[0] < 0.0) != (_quartic(a, b, c, d, hi)[0] < 0.0):
            best = max(best, _distance(P, Q, E, _bisect_root(a, b, c, d, lo, hi, False)))
    return best


@jit
def plan_height_range(
    phi: np.ndarray, lambdas: np.ndarray, s: np.ndarray, zbar: float, zbar_deriv: float, gravity: float
) -> tuple[float, float]:
    r"""Lowest and highest :math:`\bar{z}` [m] of the plan over :math:`t \geq 0` (exact).

    Args:
        phi, lambdas: The solution (N + 1 and N values).
        s: Grid points (N + 1).
        zbar, zbar_deriv: Initial :math:`\bar{z}_i` [m] and :math:`\dot{\bar{z}}_i` [m/s].
        gravity: :math:`g` [m s^-2].
    """
    n = lambdas.shape[0]
    z, v = zbar, zbar_deriv
    low = high = z
    for k in range(1, n):
        j = n - k
        seg_low, seg_high, z, v = segment_height_range(
            z, v, lambdas[j], gravity, segment_duration(phi, lambdas, s, j)
        )
        low = min(low, seg_low)
        high = max(high, seg_high)
    final = gravity / lambdas[0]  # the LIPM tail converges monotonically to z_f
    return min(low, final), max(high, final)


@warmup("plans in time")
def _warmup() -> None:
    from .boundedness import phi_from_lambdas, uniform_grid

    s, delta = uniform_grid(3)
    lambdas = np.array([12.0, 11.0, 13.0])
    phi = phi_from_lambdas(lambdas, np.ascontiguousarray(delta))
    out = np.empty(3)
    switch_times_into(phi, lambdas, np.ascontiguousarray(s), out)
    mean_stiffness(phi, lambdas, np.ascontiguousarray(s), 0.0, 0.03)  # as a plan's solution holds them
    state = np.array([0.0, 0.0, 0.8])
    segment_max_distance(state, state, np.zeros(3), np.zeros(3), 12.0, 9.81, 0.1)
    plan_height_range(phi, lambdas, np.ascontiguousarray(s), 0.8, 0.1, 9.81)


__all__ = [
    "mean_stiffness",
    "plan_height_range",
    "segment_duration",
    "segment_height_range",
    "segment_max_distance",
    "switch_times_into",
]
