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

from .._jit import jit, warmup
from ..model.pendulum import vertical_step


@jit(inline="always")
def segment_duration(phi: np.ndarray, lambdas: np.ndarray, s: np.ndarray, j: int) -> float:
    """Time [s] the plan spends on segment ``j`` (from :math:`s_{j+1}` down to :math:`s_j`), Eq. (53)."""
    root = math.sqrt(lambdas[j])
    ratio = (math.sqrt(phi[j + 1]) + root * s[j + 1]) / (math.sqrt(phi[j]) + root * s[j])
    return math.log(ratio) / root


@jit
def switch_times_into(phi: np.ndarray, lambdas: np.ndarray, s: np.ndarray, out: np.ndarray) -> None:
    """``out[k]`` = time [s] of :math:`s = s_{N-k}` (N values, ``out[0] = 0``), Eq. (53)."""
    n = lambdas.shape[0]
    out[0] = 0.0
    for k in range(1, n):
        out[k] = out[k - 1] + segment_duration(phi, lambdas, s, n - k)


@jit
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
    plan_height_range(phi, lambdas, np.ascontiguousarray(s), 0.8, 0.1, 9.81)


__all__ = ["plan_height_range", "segment_duration", "segment_height_range", "switch_times_into"]
