r"""A dense solver for the small strictly convex QPs of the peer controllers.

.. math::

    \min_x \tfrac12 x^T P x + q^T x \quad \text{s.t.} \quad A x = b, \quad G x \leq h

with :math:`P` positive definite. The equalities are eliminated
(:math:`x = x_0 + Z u`, :math:`Z` a basis of the null space of :math:`A`), and
the reduced problem is solved by a dual active-set method (add the most
violated inequality, drop a negative multiplier); if that does not settle, the
active sets of at most dim(u) rows are enumerated, which decides the optimum
or infeasibility exactly. Meant for a few tens of variables.
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

TOLERANCE = 1e-9
"""Primal feasibility and multiplier sign tolerance (relative to the data's scale)."""


def _equality_qp(
    H: NDArray[np.float64], f: NDArray[np.float64], C: NDArray[np.float64], d: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """Minimiser of 1/2 u'Hu + f'u with C u = d, and the multipliers; None if the rows are dependent."""
    m, k = H.shape[0], C.shape[0]
    kkt = np.zeros((m + k, m + k))
    kkt[:m, :m] = H
    kkt[:m, m:] = C.T
    kkt[m:, :m] = C
    rhs = np.concatenate((-f, d))
    try:
        sol = np.linalg.solve(kkt, rhs)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(sol)):
        return None
    return sol[:m], sol[m:]


def _reduced(
    H: NDArray[np.float64], f: NDArray[np.float64], C: NDArray[np.float64], d: NDArray[np.float64]
) -> NDArray[np.float64] | None:
    m = H.shape[0]
    scale = max(1.0, float(np.max(np.abs(d))) if d.size else 1.0)
    tol = TOLERANCE * scale
    active: list[int] = []
    for _ in range(4 * (len(d) + 1)):
        found = _equality_qp(H, f, C[active], d[active])
        if found is None:
            break
        u, mult = found
        if active and mult.min() < -tol:
            active.pop(int(np.argmin(mult)))
            continue
        violation = C @ u - d
        if active:
            violation[active] = -np.inf
        j = int(np.argmax(violation)) if len(d) else -1
        if j < 0 or violation[j] <= tol:
            return u
        if len(active) >= m:
            break
        active.append(j)
    for size in range(min(m, len(d)) + 1):  # exact fallback: every small active set
        for rows in itertools.combinations(range(len(d)), size):
            found = _equality_qp(H, f, C[list(rows)], d[list(rows)])
            if found is None:
                continue
            u, mult = found
            if (size == 0 or mult.min() >= -tol) and np.all(C @ u - d <= tol):
                return u
    return None


def solve_qp(
    P: NDArray[np.float64],
    q: NDArray[np.float64],
    A: NDArray[np.float64],
    b: NDArray[np.float64],
    G: NDArray[np.float64],
    h: NDArray[np.float64],
) -> NDArray[np.float64] | None:
    """The minimiser, or None when the QP is infeasible."""
    x0, *_ = np.linalg.lstsq(A, b, rcond=None)
    if not np.allclose(A @ x0, b, atol=1e-9 * max(1.0, float(np.max(np.abs(b))))):
        return None
    _, sing, vt = np.linalg.svd(A)
    rank = int(np.sum(sing > 1e-12 * max(1.0, float(sing.max()))))
    Z = vt[rank:].T
    H = Z.T @ P @ Z
    f = Z.T @ (P @ x0 + q)
    u = _reduced(H, f, G @ Z, h - G @ x0)
    return None if u is None else x0 + Z @ u


__all__ = ["TOLERANCE", "solve_qp"]
