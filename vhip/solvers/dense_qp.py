r"""Small dense convex quadratic programs, compiled: two active-set methods.

Both solve :math:`\min_x \frac12 x^T B x + g^T x` subject to :math:`C_j x = b_j` for the first
``meq`` rows and :math:`C_j x \geq b_j` for the others, with :math:`B` positive definite, and
return the multipliers :math:`\mu` of :math:`B x + g = C^T \mu`:

* :func:`dual_qp` (Goldfarb and Idnani's dual method) starts from the unconstrained minimum and
  needs no feasible point; it can fail on degenerate problems;
* :func:`primal_qp` starts from a feasible point and keeps feasibility.

They are meant for a few tens of variables and constraints (the elastic subproblems of the SQP of
:mod:`vhip.stepping.late_cost`; its other subproblems have their bounds apart,
:mod:`vhip.solvers.box_qp`): the projections come from :math:`B^{-1} C^T` and
:math:`C B^{-1} C^T`, computed once, and a small Cholesky solve per iteration. At these sizes the
loops avoid what costs more than the arithmetic: calls into BLAS for short products (:func:`dot`,
:func:`row_dot`), a view per matrix row (two atomic reference-count updates each), and divisions
(the Cholesky factor keeps its diagonal's reciprocals).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit


@jit(inline="always")
def dot(a, b) -> float:
    """Dot product of two short vectors, as a loop: for a few tens of entries the call into BLAS
    that ``np.dot`` makes costs more than the products."""
    acc = 0.0
    for i in range(a.shape[0]):
        acc += a[i] * b[i]
    return acc


@jit(inline="always")
def row_dot(C, j, x) -> float:
    """``C[j] . x`` without the row's view: in the active-set loops a view per row costs two atomic
    reference-count updates, more than the products."""
    acc = 0.0
    for i in range(x.shape[0]):
        acc += C[j, i] * x[i]
    return acc


@jit(inline="always")
def _cholesky(M, q, L) -> bool:
    """Lower Cholesky factor of ``M[:q, :q]`` into ``L``, with the *reciprocals* of its diagonal on
    ``L``'s diagonal (the solves then multiply: divisions are what a small factor waits for); False
    when ``M`` is not positive definite."""
    for i in range(q):
        for k in range(i + 1):
            acc = M[i, k]
            for j in range(k):
                acc -= L[i, j] * L[k, j]
            if i == k:
                if not acc > 1e-14 * max(1.0, abs(M[i, i])):
                    return False
                L[i, i] = 1.0 / math.sqrt(acc)
            else:
                L[i, k] = acc * L[k, k]
    return True


@jit(inline="always")
def _substitute(L, q, v, out) -> None:
    """Solve ``L L^T out = v`` by forward and back substitution (``L`` from :func:`_cholesky`)."""
    for i in range(q):
        acc = v[i]
        for j in range(i):
            acc -= L[i, j] * out[j]
        out[i] = acc * L[i, i]
    for i in range(q - 1, -1, -1):
        acc = out[i]
        for j in range(i + 1, q):
            acc -= L[j, i] * out[j]
        out[i] = acc * L[i, i]


@jit
def cholesky_solve(M, q, v, out) -> bool:
    """Solve ``M[:q, :q] out = v`` for a positive definite ``M`` (Cholesky); False when it is not
    positive definite (dependent constraints)."""
    L = np.empty((q, q))
    if not _cholesky(M, q, L):
        return False
    _substitute(L, q, v, out)
    return True


@jit
def spd_inverse(B, out) -> bool:
    r"""Inverse of a symmetric positive definite matrix into ``out``: :math:`B^{-1} = L^{-T} L^{-1}`
    from its Cholesky factor's inverse; False when it is not positive definite."""
    n = B.shape[0]
    L = np.empty((n, n))
    if not _cholesky(B, n, L):
        return False
    inv = np.zeros((n, n))  # L^-1, lower triangular
    for j in range(n):
        inv[j, j] = L[j, j]
        for i in range(j + 1, n):
            acc = 0.0
            for k in range(j, i):
                acc -= L[i, k] * inv[k, j]
            inv[i, j] = acc * L[i, i]
    for i in range(n):
        for j in range(i + 1):
            acc = 0.0
            for k in range(i, n):
                acc += inv[k, i] * inv[k, j]
            out[i, j] = acc
            out[j, i] = acc
    return True


@jit
def _projections(B, C):
    """``(ok, B^-1, W = B^-1 C^T, G = C B^-1 C^T)``; ``ok`` False when ``B`` is not positive definite."""
    n = B.shape[0]
    Binv = np.empty((n, n))
    if not spd_inverse(B, Binv):
        return False, Binv, np.empty((n, C.shape[0])), np.empty((C.shape[0], C.shape[0]))
    W = Binv @ C.T
    return True, Binv, W, C @ W


@jit
def dual_qp(B, g, C, b, meq, x, mult) -> bool:
    r"""Goldfarb and Idnani's dual active-set method: :math:`\min \frac12 x^T B x + g^T x` subject to
    :math:`C_j x = b_j` for the first ``meq`` rows and :math:`C_j x \geq b_j` for the others.

    ``B`` must be positive definite. It starts from the unconstrained minimum and adds the most
    violated constraint in turn, dropping active inequalities whose multiplier would turn negative.
    The projections come from :math:`W = B^{-1} C^T` and :math:`G = C B^{-1} C^T`, computed once,
    and a small Cholesky solve per step (the problems here have a few tens of constraints).
    Returns False for an infeasible or degenerate problem; the solution into ``x`` and the rows'
    multipliers (:math:`B x + g = C^T \mu`) into ``mult``.
    """
    n = g.shape[0]
    m = b.shape[0]
    ok, Binv, W, G = _projections(B, C)
    if not ok:
        return False
    for i in range(n):
        x[i] = 0.0
        for k in range(n):
            x[i] -= Binv[i, k] * g[k]
    for j in range(m):
        mult[j] = 0.0
    active = np.empty(m, np.int64)
    is_active = np.zeros(m, np.bool_)
    sign = np.ones(m)  # an equality met from above is added as -C_j x >= -b_j
    u = np.zeros(m + 1)
    M = np.empty((m, m))
    v = np.empty(m)
    r = np.empty(m)
    z = np.empty(n)
    scale = 1.0
    for j in range(m):
        scale = max(scale, abs(b[j]))
    tol = 1e-12 * scale
    q = 0
    for _ in range(3 * m + 10):
        p = -1
        worst = tol
        for j in range(m):
            if is_active[j]:
                continue
            sj = row_dot(C, j, x) - b[j]
            viol = abs(sj) if j < meq else -sj
            if viol > worst:
                worst, p = viol, j
        if p < 0:
            for a in range(q):
                mult[active[a]] = sign[active[a]] * u[a]
            return True
        sign[p] = -1.0 if (p < meq and row_dot(C, p, x) - b[p] > 0.0) else 1.0
        sp = sign[p]
        u[q] = 0.0
        for _ in range(m + 2):  # steps until p is added
            for a in range(q):
                ja = active[a]
                v[a] = sign[ja] * sp * G[ja, p]
                for c in range(q):
                    M[a, c] = sign[ja] * sign[active[c]] * G[ja, active[c]]
            if q > 0 and not cholesky_solve(M, q, v, r):
                return False
            for i in range(n):
                acc = sp * W[i, p]
                for a in range(q):
                    acc -= sign[active[a]] * W[i, active[a]] * r[a]
                z[i] = acc
            t1 = math.inf
            k = -1
            for a in range(q):
                if active[a] >= meq and r[a] > 1e-15 and u[a] / r[a] < t1:
                    t1, k = u[a] / r[a], a
            zn = sp * row_dot(C, p, z)
            slack = sp * (b[p] - row_dot(C, p, x))
            # (with n constraints active, p depends on them: z is rounding, and only a dual step is right)
            t2 = slack / zn if q < n and zn > 1e-14 * max(1.0, G[p, p]) else math.inf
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
                active[q] = p
                is_active[p] = True
                q += 1
                break
            is_active[active[k]] = False
            for a in range(k, q - 1):
                active[a] = active[a + 1]
                u[a] = u[a + 1]
            u[q - 1] = u[q]
            q -= 1
    return False


@jit
def primal_qp(B, g, C, b, meq, x, mult) -> bool:
    r"""Primal active-set method: :math:`\min \frac12 x^T B x + g^T x` subject to :math:`C_j x = b_j`
    for the first ``meq`` rows and :math:`C_j x \geq b_j` for the others, from the feasible ``x``.

    ``B`` must be positive definite. Each iteration minimises over the working set's subspace
    (:math:`W = B^{-1} C^T` and :math:`G = C B^{-1} C^T` computed once, a small Cholesky solve
    per iteration), steps to the first blocking constraint and adds it, or drops the working
    inequality with the most negative multiplier. Returns False when it does not settle (or
    ``B`` is not positive definite); the solution into ``x`` and the rows' multipliers
    (:math:`B x + g = C^T \mu`) into ``mult``.
    """
    n = g.shape[0]
    m = b.shape[0]
    ok, Binv, W, G = _projections(B, C)
    if not ok:
        return False
    work = np.zeros(m, np.int64)
    in_work = np.zeros(m, np.bool_)
    q = 0
    for j in range(meq):
        work[q] = j
        in_work[j] = True
        q += 1
    M = np.empty((m, m))
    v = np.empty(m)
    lam = np.empty(m)
    grad = np.empty(n)
    p = np.empty(n)
    at_minimum = False
    for _ in range(4 * m + 20):
        # the minimiser over the working subspace: x + p with p = -B^-1 (grad - C_W' lam)
        for i in range(n):
            acc = g[i]
            for k in range(n):
                acc += B[i, k] * x[k]
            grad[i] = acc
        for a in range(q):
            ja = work[a]
            acc = 0.0
            for i in range(n):
                acc += W[i, ja] * grad[i]
            v[a] = acc
            for c in range(q):
                M[a, c] = G[ja, work[c]]
        if q > 0 and not cholesky_solve(M, q, v, lam):
            return False
        for i in range(n):
            acc = 0.0
            for k in range(n):
                acc -= Binv[i, k] * grad[k]
            for a in range(q):
                acc += W[i, work[a]] * lam[a]
            p[i] = acc
        size = 0.0
        for i in range(n):
            size = max(size, abs(p[i]))
        if at_minimum or size <= 1e-13 * (1.0 + np.max(np.abs(x))):  # (a full step lands on it)
            at_minimum = False
            worst, k = -1e-12, -1
            for a in range(q):
                if work[a] >= meq and lam[a] < worst:
                    worst, k = lam[a], a
            if k < 0:
                for j in range(m):
                    mult[j] = 0.0
                for a in range(q):
                    mult[work[a]] = lam[a]
                return True
            in_work[work[k]] = False
            for a in range(k, q - 1):
                work[a] = work[a + 1]
            q -= 1
            continue
        step, block = 1.0, -1
        for j in range(meq, m):
            if in_work[j]:
                continue
            cp = row_dot(C, j, p)
            if cp < -1e-15:
                room = (b[j] - row_dot(C, j, x)) / cp  # >= 0 at a feasible x
                if room < step:
                    step, block = max(room, 0.0), j
        for i in range(n):
            x[i] += step * p[i]
        if block >= 0:
            work[q] = block
            in_work[block] = True
            q += 1
        else:
            at_minimum = True
    return False


__all__ = ["cholesky_solve", "dot", "dual_qp", "primal_qp", "row_dot", "spd_inverse"]
