r"""Timeless boundedness condition and its discretisation (Sections II-III), each equation once.

With :math:`s = e^{-\Omega(t)}` and :math:`\varphi(s) = s^2 \omega(s)^2`
(Eq. (25)), a stiffness :math:`\lambda(s)` piecewise constant on the grid
:math:`0 = s_0 < s_1 < \dots < s_N = 1` gives

.. math::

    \varphi_j = \sum_{k<j} \lambda_k \Delta_k, \qquad
    \Delta_j = s_{j+1}^2 - s_j^2 \qquad (26)

and the integral of the boundedness condition (17) in closed form:

.. math::

    \int_0^1 \frac{ds}{\omega(s)} = \sum_{j=0}^{N-1}
    \frac{\Delta_j}{\sqrt{\varphi_{j+1}} + \sqrt{\varphi_j}} \qquad (30)

The 3D condition (44) is :math:`h(\varphi) = 0` with

.. math::

    h(\varphi) = \sum_{j=0}^{N-1} \frac{\Delta_j}{\sqrt{\varphi_{j+1}} +
    \sqrt{\varphi_j}} - \frac{\bar{z}_i}{g} \sqrt{\varphi_N}
    - \frac{\dot{\bar{z}}_i}{g}

convex in :math:`(\varphi_1, \dots, \varphi_N)` (Appendix A) and decreasing
in each of them. Arrays ``phi`` hold :math:`\varphi_0 = 0, \dots, \varphi_N`
(N + 1 values) [s^-2]; ``delta`` holds :math:`\Delta_0, \dots, \Delta_{N-1}`.

The functions are compiled (numba) and callable from Python and from the
solver kernels alike.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from .._jit import jit, jit_leaf, warmup

MAX_NB_STEPS = 1000
"""Largest grid size N accepted: solve time grows with N (about 40 us at N = 100 and
0.3 ms at N = 1000 here), while the discretisation error of the verdict is already
far below measurement noise at a few hundred steps."""


@lru_cache(maxsize=64)
def uniform_grid(nb_steps: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Grid :math:`s_j = j / N` and steps :math:`\Delta_j = s_{j+1}^2 - s_j^2` (Eq. 25).

    Returns:
        ``(s, delta)`` with N + 1 and N values; read-only arrays.
    """
    s = np.arange(nb_steps + 1, dtype=float) / nb_steps
    delta = s[1:] ** 2 - s[:-1] ** 2
    s.setflags(write=False)
    delta.setflags(write=False)
    return s, delta


GRID_ROWS = ("s", "delta", "inv_delta", "cost_hessian_diagonal", "cost_hessian_band1", "cost_hessian_band2")
"""Rows of :func:`packed_grid`, in order."""


@lru_cache(maxsize=64)
def packed_grid(nb_steps: int) -> NDArray[np.float64]:
    """The grid as the kernels take it: one read-only array of :data:`GRID_ROWS`, N + 1 columns.

    Row 0 is ``s`` (N + 1 values); rows 1 and 2 are ``delta`` and ``1 / delta``
    (N values, then 0); rows 3-5 the bands of the Hessian of the cost (32) in
    :math:`\\varphi_1..\\varphi_N` (:func:`stiffness_variation_hessian`),
    which depends on the grid only.
    """
    s, delta = uniform_grid(nb_steps)
    grid = np.zeros((len(GRID_ROWS), nb_steps + 1))
    grid[0] = s
    grid[1, :nb_steps] = delta
    grid[2, :nb_steps] = 1.0 / delta
    stiffness_variation_hessian(np.ascontiguousarray(delta), grid[3], grid[4], grid[5])
    grid.setflags(write=False)
    return grid


@jit(inline="always")
def boundedness_integral(phi: NDArray[np.float64], delta: NDArray[np.float64]) -> float:
    r"""Closed form (30) of :math:`\int_0^1 ds / \omega(s)` [s]."""
    total = 0.0
    prev = 0.0 if phi[0] == 0.0 else math.sqrt(phi[0])
    for j in range(delta.shape[0]):
        cur = math.sqrt(phi[j + 1])
        total += delta[j] / (cur + prev)
        prev = cur
    return total


@jit(inline="always")
def boundedness_residual_scaled(
    phi: NDArray[np.float64], delta: NDArray[np.float64], zbar_over_g: float, zbar_deriv_over_g: float
) -> float:
    r"""Eq. (44) residual [s] from :math:`\bar{z}_i / g` [s^2] and :math:`\dot{\bar{z}}_i / g` [s]."""
    return boundedness_integral(phi, delta) - zbar_over_g * math.sqrt(phi[delta.shape[0]]) - zbar_deriv_over_g


@jit_leaf
def boundedness_residual(
    phi: NDArray[np.float64], delta: NDArray[np.float64], zbar: float, zbar_deriv: float, gravity: float
) -> float:
    r"""Residual :math:`h(\varphi)` of the boundedness equality (44) [s]; zero when satisfied.

    Args:
        phi: :math:`\varphi_0 = 0, \dots, \varphi_N` [s^-2].
        delta: :math:`\Delta_0, \dots, \Delta_{N-1}`.
        zbar: :math:`\bar{z}_i` [m].
        zbar_deriv: :math:`\dot{\bar{z}}_i` [m/s].
        gravity: :math:`g` [m s^-2].
    """
    return boundedness_residual_scaled(phi, delta, zbar / gravity, zbar_deriv / gravity)


@jit(inline="always")
def boundedness_derivatives(phi, delta, alpha, beta, grad, hd, h1):
    """h(phi) of Eq. (44) [s], its gradient and its tridiagonal Hessian in phi[1..N] (``grad[j]`` is
    d/dphi_{j+1}; ``hd`` the diagonal, ``h1`` the first off-diagonal).

    With q = sqrt(phi) and S = q_a + q_b, the term T = delta / S has
    dT/dphi_a = -delta / (2 q_a S^2), d2T/dphi_a^2 = delta (S + 2 q_a) / (4 q_a^3 S^3)
    and d2T/dphi_a dphi_b = delta / (2 q_a q_b S^3). ``alpha = zbar / g``, ``beta = zbar_deriv / g``.
    """
    n = delta.shape[0]
    total = 0.0
    q_lo = 0.0
    inv_lo = 0.0
    for j in range(n):
        q_hi = math.sqrt(phi[j + 1])
        inv_hi = 1.0 / q_hi
        inv_s = 1.0 / (q_hi + q_lo)
        dt = delta[j] * inv_s
        total += dt
        c2 = 0.5 * dt * inv_s  # delta / (2 S^2)
        c3 = c2 * inv_s  # delta / (2 S^3)
        grad[j] = -c2 * inv_hi  # phi_{j+1} (index j) as the upper end of term j
        hd[j] = 0.5 * c3 * (q_hi + q_lo + 2.0 * q_hi) * inv_hi * inv_hi * inv_hi
        h1[j] = 0.0
        if j >= 1:  # phi_j (index j - 1) as the lower end of term j
            grad[j - 1] -= c2 * inv_lo
            hd[j - 1] += 0.5 * c3 * (q_hi + 3.0 * q_lo) * inv_lo * inv_lo * inv_lo
            h1[j - 1] = c3 * inv_lo * inv_hi
        q_lo = q_hi
        inv_lo = inv_hi
    total -= alpha * q_lo + beta
    grad[n - 1] -= 0.5 * alpha * inv_lo
    hd[n - 1] += 0.25 * alpha * inv_lo * inv_lo * inv_lo
    return total


@jit
def lambdas_from_phi(phi: NDArray[np.float64], delta: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""Piecewise-constant stiffnesses :math:`\lambda_j = (\varphi_{j+1} - \varphi_j) / \Delta_j` [s^-2]."""
    n = delta.shape[0]
    out = np.empty(n)
    for j in range(n):
        out[j] = (phi[j + 1] - phi[j]) / delta[j]
    return out


@jit(inline="always")
def phi_from_lambdas_into(
    lambdas: NDArray[np.float64], delta: NDArray[np.float64], out: NDArray[np.float64]
) -> None:
    r""":math:`\varphi_0 = 0, \dots, \varphi_N` from the stiffnesses into ``out``, Eq. (26) [s^-2]."""
    out[0] = 0.0
    for j in range(delta.shape[0]):
        out[j + 1] = out[j] + lambdas[j] * delta[j]


@jit
def phi_from_lambdas(lambdas: NDArray[np.float64], delta: NDArray[np.float64]) -> NDArray[np.float64]:
    r""":math:`\varphi_0 = 0, \dots, \varphi_N` from the stiffnesses, Eq. (26) [s^-2]."""
    out = np.empty(delta.shape[0] + 1)
    phi_from_lambdas_into(lambdas, delta, out)
    return out


@jit_leaf
def stiffness_variation_cost(phi: NDArray[np.float64], delta: NDArray[np.float64]) -> float:
    r"""Cost (32): :math:`\sum_{j=1}^{N-1} (\lambda_j - \lambda_{j-1})^2` [s^-4]."""
    total = 0.0
    prev = (phi[1] - phi[0]) / delta[0]
    for j in range(1, delta.shape[0]):
        lam = (phi[j + 1] - phi[j]) / delta[j]
        total += (lam - prev) ** 2
        prev = lam
    return total


__all__ = [
    "GRID_ROWS",
    "MAX_NB_STEPS",
    "boundedness_derivatives",
    "boundedness_integral",
    "boundedness_residual",
    "boundedness_residual_scaled",
    "lambdas_from_phi",
    "packed_grid",
    "phi_from_lambdas",
    "phi_from_lambdas_into",
    "stiffness_variation_cost",
    "stiffness_variation_hessian",
    "uniform_grid",
]


@jit
def stiffness_variation_hessian(delta, hd, h1, h2):
    r"""Pentadiagonal Hessian :math:`2 J^T J` of the cost (32) in :math:`\varphi_1..\varphi_N`.

    The cost is :math:`\|J \varphi\|^2`; row j of J is :math:`\varphi_{j-1} / \Delta_{j-1} -
    (1 / \Delta_j + 1 / \Delta_{j-1}) \varphi_j + \varphi_{j+1} / \Delta_j`. ``hd``, ``h1``,
    ``h2`` receive the diagonal and the first and second upper bands (0-based variable indices).
    """
    n = delta.shape[0]
    for i in range(n):
        hd[i] = 0.0
        h1[i] = 0.0
        h2[i] = 0.0
    for j in range(1, n):
        cm = 1.0 / delta[j - 1]
        c0 = -(1.0 / delta[j] + 1.0 / delta[j - 1])
        cp = 1.0 / delta[j]
        a = j - 2  # variable indices (0-based): phi_{j-1} -> j-2, phi_j -> j-1, phi_{j+1} -> j
        b = j - 1
        c = j
        if a >= 0:
            hd[a] += 2.0 * cm * cm
            h1[a] += 2.0 * cm * c0
            h2[a] += 2.0 * cm * cp
        hd[b] += 2.0 * c0 * c0
        h1[b] += 2.0 * c0 * cp
        hd[c] += 2.0 * cp * cp


@warmup("boundedness condition")
def _warmup() -> None:
    _, delta = uniform_grid(2)
    phi = np.array([0.0, 1.0, 4.0])
    boundedness_residual(phi, np.ascontiguousarray(delta), 0.8, 0.1, 9.81)
    stiffness_variation_cost(phi, np.ascontiguousarray(delta))
    phi_from_lambdas(lambdas_from_phi(phi, np.ascontiguousarray(delta)), np.ascontiguousarray(delta))
