r"""A small dense convex QP with general rows and bounds on the variables, compiled: the dual method.

:func:`box_dual_qp` solves

.. math::

    \min_x \frac12 x^T B x + g^T x \quad \text{s.t.} \quad C_j x = b_j \ (j < m_{eq}), \quad
    C_j x \geq b_j \ (m_{eq} \leq j < m), \quad l \leq x \leq u,

with :math:`B` positive definite, by Goldfarb and Idnani's dual active-set method, as
:func:`vhip.solvers.dense_qp.dual_qp` does with every row general. Here the bounds are not rows of
a matrix: their projections are columns of :math:`B^{-1}` and their values entries of :math:`x`,
and the Cholesky factor of the active rows' Gram matrix :math:`C_A B^{-1} C_A^T` grows by one
row when a constraint is added (it is computed again only when one is dropped). On the SQP of
:mod:`vhip.stepping.late_cost` (10 stiffnesses, 4 general rows, 20 bounds) it takes about half the
time of the general form, which builds and multiplies the whole constraint matrix (1.4 against
2.7 us, ``docs/notes/experiments/dense_qp_bench.py``).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit
from .dense_qp import _cholesky, spd_inverse


@jit(inline="always")
def _row(j, md, n) -> tuple[int, float]:
    """``(index, sign)`` of constraint j: a general row (index < 0: row ``-1 - index``), a lower
    bound (sign 1) or an upper bound (sign -1: :math:`-x_r \\geq -u_r`) of variable ``index``.
    Scalars only: in the loops below, helpers that take arrays cost two atomic reference-count
    updates per array and call, more than their arithmetic."""
    if j < md:
        return -1 - j, 1.0
    if j < md + n:
        return j - md, 1.0
    return j - md - n, -1.0


@jit
def box_dual_qp(B, g, C, b, meq, lower, upper, x, mult) -> bool:
    r"""Goldfarb and Idnani's dual method for the problem of the module docstring.

    Args:
        B: Positive definite Hessian (n x n).
        g: Linear term (n).
        C, b: General rows (m x n) and right-hand sides (m); the first ``meq`` are equalities.
        meq: Number of equality rows.
        lower, upper: Bounds of the variables (n); infinite ones are never active.
        x: Output, the solution (n).
        mult: Output, the multipliers (m + 2 n): the general rows', then the lower and the upper
            bounds' (all of the inequalities' >= 0), with :math:`B x + g = C^T \mu_C + \mu_l - \mu_u`.

    Returns:
        False for an infeasible or degenerate problem (nearly dependent active constraints), or
        when ``B`` is not positive definite.
    """
    n = g.shape[0]
    md = b.shape[0]
    m = md + 2 * n
    Binv = np.empty((n, n))
    if not spd_inverse(B, Binv):
        return False
    Wd = np.empty((n, md))  # B^-1 C^T
    for r in range(n):
        for j in range(md):
            acc = 0.0
            for k in range(n):
                acc += Binv[r, k] * C[j, k]
            Wd[r, j] = acc
    Gd = np.empty((md, md))  # C B^-1 C^T
    for i in range(md):
        for j in range(md):
            acc = 0.0
            for k in range(n):
                acc += C[i, k] * Wd[k, j]
            Gd[i, j] = acc
    for i in range(n):
        acc = 0.0
        for k in range(n):
            acc -= Binv[i, k] * g[k]
        x[i] = acc
    for j in range(m):
        mult[j] = 0.0
    active = np.empty(n + 1, np.int64)
    is_active = np.zeros(m, np.bool_)
    sign = np.ones(m)  # an equality met from above is added as -C_j x >= -b_j
    u = np.zeros(n + 2)
    gram = np.empty((n + 1, n + 1))  # the active constraints' signed Gram matrix, c_a B^-1 c_c
    L = np.zeros((n + 1, n + 1))  # its Cholesky factor (diagonal reciprocals, as dense_qp's)
    v = np.empty(n + 1)
    r = np.empty(n + 1)
    z = np.empty(n)
    scale = 1.0
    for j in range(md):
        scale = max(scale, abs(b[j]))
    for i in range(n):
        if math.isfinite(lower[i]):
            scale = max(scale, abs(lower[i]))
        if math.isfinite(upper[i]):
            scale = max(scale, abs(upper[i]))
    tol = 1e-12 * scale
    q = 0
    for _ in range(3 * m + 10):
        # the most violated inactive constraint p, and its value c_p x - b_p
        p = -1
        worst = tol
        gap_p = 0.0
        for j in range(md):
            if is_active[j]:
                continue
            gap = -b[j]
            for k in range(n):
                gap += C[j, k] * x[k]
            viol = abs(gap) if j < meq else -gap
            if viol > worst:
                worst, p, gap_p = viol, j, gap
        for i in range(n):
            if not is_active[md + i] and lower[i] - x[i] > worst:
                worst, p, gap_p = lower[i] - x[i], md + i, x[i] - lower[i]
            if not is_active[md + n + i] and x[i] - upper[i] > worst:
                worst, p, gap_p = x[i] - upper[i], md + n + i, upper[i] - x[i]
        if p < 0:
            for a in range(q):
                mult[active[a]] = sign[active[a]] * u[a]
            return True
        sign[p] = -1.0 if (p < meq and gap_p > 0.0) else 1.0
        sp = sign[p]
        ip, cp = _row(p, md, n)
        u[q] = 0.0
        for _ in range(m + 2):  # steps until p is added
            # v: the signed Gram entries of p with the active constraints (and gpp with itself)
            for a in range(q + 1):
                ja = active[a] if a < q else p
                ia, ca = _row(ja, md, n)
                if ia < 0 and ip < 0:
                    value = Gd[-1 - ia, -1 - ip]
                elif ia < 0:
                    value = cp * Wd[ip, -1 - ia]
                elif ip < 0:
                    value = ca * Wd[ia, -1 - ip]
                else:
                    value = ca * cp * Binv[ia, ip]
                v[a] = sign[ja] * sp * value
            gpp = v[q]
            for a in range(q):  # r = M^-1 v with M = L L^T; the forward solve is L's next row
                acc = v[a]
                for c in range(a):
                    acc -= L[a, c] * r[c]
                r[a] = acc * L[a, a]
            fwd_norm = 0.0
            for a in range(q):
                fwd_norm += r[a] * r[a]
                L[q, a] = r[a]
            for a in range(q - 1, -1, -1):
                acc = r[a]
                for c in range(a + 1, q):
                    acc -= L[c, a] * r[c]
                r[a] = acc * L[a, a]
            # z = B^-1 (sp c_p - sum_a sign_a r_a c_a): the primal step direction
            for i in range(n):
                z[i] = 0.0
            for a in range(q + 1):
                ja = active[a] if a < q else p
                coef = sp if a == q else -sign[ja] * r[a]
                ia, ca = _row(ja, md, n)
                if ia < 0:
                    for i in range(n):
                        z[i] += coef * Wd[i, -1 - ia]
                else:
                    for i in range(n):
                        z[i] += coef * ca * Binv[i, ia]
            t1 = math.inf
            k = -1
            for a in range(q):
                if active[a] >= meq and r[a] > 1e-15 and u[a] / r[a] < t1:
                    t1, k = u[a] / r[a], a
            if ip < 0:
                zp = 0.0
                xp = -b[-1 - ip]
                for i in range(n):
                    zp += C[-1 - ip, i] * z[i]
                    xp += C[-1 - ip, i] * x[i]
            else:
                zp = cp * z[ip]
                xp = x[ip] - lower[ip] if cp > 0.0 else upper[ip] - x[ip]
            zn = sp * zp
            slack = -sp * xp
            # (with n constraints active, p depends on them: z is rounding, and only a dual step is right)
            t2 = slack / zn if q < n and zn > 1e-14 * max(1.0, gpp) else math.inf
            # (the step as in dense_qp.dual_qp, written out: a shared helper taking x, z, u and r cost
            # 15% of this function's time, docs/notes/stepping.md)
            step = min(t1, t2)
            if step == math.inf:
                return False  # the constraints cannot all hold
            if t2 < math.inf:
                for i in range(n):
                    x[i] += step * z[i]
            for a in range(q):
                u[a] -= step * r[a]
            u[q] += step
            if step == t2:
                diag = gpp - fwd_norm
                if not diag > 1e-14 * max(1.0, abs(gpp)):
                    return False  # nearly dependent on the active constraints
                L[q, q] = 1.0 / math.sqrt(diag)
                for a in range(q + 1):
                    gram[q, a] = v[a]
                    gram[a, q] = v[a]
                active[q] = p
                is_active[p] = True
                q += 1
                break
            # drop the active constraint k, then factor the remaining ones again
            is_active[active[k]] = False
            for a in range(k, q - 1):
                active[a] = active[a + 1]
                u[a] = u[a + 1]
                for c in range(q):
                    gram[a, c] = gram[a + 1, c]
            for c in range(k, q - 1):
                for a in range(q - 1):
                    gram[a, c] = gram[a, c + 1]
            u[q - 1] = u[q]
            q -= 1
            if q > 0 and not _cholesky(gram, q, L):
                return False
    return False


__all__ = ["box_dual_qp"]
