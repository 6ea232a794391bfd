"""The small dense QP solvers of the SQP (vhip.solvers.dense_qp): optimality against the KKT conditions
and SciPy's SLSQP on random problems, and what they say of infeasible ones."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize

from vhip.solvers.box_qp import box_dual_qp
from vhip.solvers.dense_qp import cholesky_solve, dual_qp, primal_qp, spd_inverse


def _problem(rng):
    n = int(rng.integers(2, 9))
    m = int(rng.integers(1, 12))
    a = rng.normal(size=(n, n))
    B = a @ a.T + 0.1 * np.eye(n)
    g = rng.normal(size=n)
    C = rng.normal(size=(m, n))
    meq = int(rng.integers(0, min(2, m) + 1))
    x0 = rng.normal(size=n)
    b = C @ x0 - np.concatenate([np.zeros(meq), rng.uniform(0.0, 1.0, m - meq)])  # x0 is feasible
    return B, g, C, b, meq, x0


def _check_kkt(B, g, C, b, meq, x, mu):
    r = C @ x - b
    assert np.all(np.abs(r[:meq]) <= 1e-8) and np.all(r[meq:] >= -1e-8)  # feasible
    assert np.allclose(B @ x + g, C.T @ mu, atol=1e-7)  # stationary
    assert np.all(mu[meq:] >= -1e-8) and np.all(np.abs(mu[meq:] * r[meq:]) <= 1e-7)  # complementary


def _slsqp(B, g, C, b, meq, x0):
    cons = [
        {"type": "eq" if j < meq else "ineq", "fun": lambda y, j=j: C[j] @ y - b[j]} for j in range(len(b))
    ]
    return minimize(lambda y: 0.5 * y @ B @ y + g @ y, x0, jac=lambda y: B @ y + g, constraints=cons,
                    method="SLSQP", options={"ftol": 1e-14, "maxiter": 500})  # fmt: skip


@pytest.mark.parametrize("method", ["dual", "primal"])
def test_random_problems_meet_the_kkt_conditions_and_match_slsqp(method):
    rng = np.random.default_rng(3)
    for _ in range(150):
        B, g, C, b, meq, x0 = _problem(rng)
        x = np.zeros(len(g)) if method == "dual" else x0.copy()
        mu = np.empty(len(b))
        solve = dual_qp if method == "dual" else primal_qp
        assert solve(B, g, C, b, meq, x, mu)
        _check_kkt(B, g, C, b, meq, x, mu)
        ref = _slsqp(B, g, C, b, meq, x0)
        assert 0.5 * x @ B @ x + g @ x <= ref.fun + 1e-7 * (1.0 + abs(ref.fun))


def _box_problem(rng):
    B, g, C, b, meq, x0 = _problem(rng)
    n = len(g)
    lower = x0 - rng.uniform(0.0, 1.0, n)  # x0 within the bounds: feasible
    upper = x0 + rng.uniform(0.0, 1.0, n)
    lower[rng.random(n) < 0.2] = -np.inf
    upper[rng.random(n) < 0.2] = np.inf
    return B, g, C, b, meq, lower, upper, x0


def test_box_dual_qp_meets_the_kkt_conditions_and_matches_the_general_form():
    """Bounds apart (box_dual_qp) against the same problem with the bounds as rows (dual_qp, SLSQP)."""
    rng = np.random.default_rng(11)
    active_bounds = 0
    for _ in range(200):
        B, g, C, b, meq, lower, upper, x0 = _box_problem(rng)
        n, m = len(g), len(b)
        x, mu = np.empty(n), np.empty(m + 2 * n)
        assert box_dual_qp(B, g, C, b, meq, lower, upper, x, mu)
        finite_lo, finite_hi = np.isfinite(lower), np.isfinite(upper)
        Cf = np.vstack([C, np.eye(n)[finite_lo], -np.eye(n)[finite_hi]])
        bf = np.concatenate([b, lower[finite_lo], -upper[finite_hi]])
        muf = np.concatenate([mu[:m], mu[m : m + n][finite_lo], mu[m + n :][finite_hi]])
        assert not mu[m : m + n][~finite_lo].any() and not mu[m + n :][~finite_hi].any()
        _check_kkt(B, g, Cf, bf, meq, x, muf)
        x2, mu2 = np.zeros(n), np.empty(len(bf))
        assert dual_qp(B, g, Cf, bf, meq, x2, mu2)
        assert np.allclose(x, x2, atol=1e-9)
        ref = _slsqp(B, g, Cf, bf, meq, x0)
        assert 0.5 * x @ B @ x + g @ x <= ref.fun + 1e-7 * (1.0 + abs(ref.fun))
        active_bounds += int(np.count_nonzero(mu[m:] > 1e-9))
    assert active_bounds > 100  # the bounds do bind


def _max_violation_lp(C, b, meq):
    """The least largest violation of the rows over all x (0: feasible), by linear programming."""
    from scipy.optimize import linprog

    m, n = C.shape
    A_ub = np.c_[-C[meq:], -np.ones(m - meq)] if m > meq else None
    A_eq = np.c_[C[:meq], np.zeros((meq, 1))] if meq else None
    res = linprog(np.r_[np.zeros(n), 1.0], A_ub=A_ub, b_ub=-b[meq:] if m > meq else None, A_eq=A_eq,
                  b_eq=b[:meq] if meq else None, bounds=[(None, None)] * n + [(0.0, None)])  # fmt: skip
    return res.fun


def test_dual_methods_answer_infeasible_problems_with_false_never_a_wrong_point():
    """Random rows, feasible or not (more rows than variables): True only with a point that meets
    every row; False only where no point does (found by linear programming). The general method once
    returned True with an equality missed by 0.04 after adding an (n+1)-th active constraint."""
    rng = np.random.default_rng(5)
    refused = solved = 0
    for _ in range(300):
        n = int(rng.integers(2, 6))
        md = int(rng.integers(1, 4))
        a = rng.normal(size=(n, n))
        B, g = a @ a.T + 0.5 * np.eye(n), 3.0 * rng.normal(size=n)
        C, b = rng.normal(size=(md, n)), rng.normal(size=md)
        lower, upper = -rng.uniform(0.0, 1.0, n), rng.uniform(0.0, 1.0, n)
        Cf, bf = np.vstack([C, np.eye(n), -np.eye(n)]), np.concatenate([b, lower, -upper])
        least = _max_violation_lp(Cf, bf, 1)
        for solve in ("general", "box"):
            x, mu = np.zeros(n), np.empty(len(bf))
            if solve == "general":
                ok = dual_qp(B, g, Cf, bf, 1, x, mu)
            else:
                ok = box_dual_qp(B, g, C, b, 1, lower, upper, x, mu)
            if ok:
                _check_kkt(B, g, Cf, bf, 1, x, mu)
                solved += 1
            else:
                assert least > 1e-9  # refused only what no point meets
                refused += 1
    assert solved > 100 and refused > 100


def test_box_dual_qp_refuses_what_it_cannot_solve():
    x, mu = np.zeros(2), np.empty(1 + 4)
    C, b = np.array([[1.0, 1.0]]), np.array([3.0])  # x0 + x1 >= 3 with both at most 1
    assert not box_dual_qp(np.eye(2), np.zeros(2), C, b, 0, np.full(2, -1.0), np.ones(2), x, mu)
    assert not box_dual_qp(-np.eye(2), np.zeros(2), C, b, 0, np.full(2, -1.0), np.ones(2), x, mu)
    C2 = np.array([[1.0, 0.0]])  # x0 = 2 and x0 <= 1
    assert not box_dual_qp(
        np.eye(2), np.zeros(2), C2, np.array([2.0]), 1, np.full(2, -5.0), np.ones(2), x, mu
    )


def test_infeasible_problem_is_refused():
    B, g = np.eye(2), np.zeros(2)
    C = np.array([[1.0, 0.0], [-1.0, 0.0]])  # x0 >= 1 and x0 <= -1
    b = np.array([1.0, 1.0])
    x, mu = np.zeros(2), np.empty(2)
    assert not dual_qp(B, g, C, b, 0, x, mu)


def test_cholesky_helpers():
    rng = np.random.default_rng(0)
    a = rng.normal(size=(5, 5))
    M = a @ a.T + np.eye(5)
    out = np.empty(5)
    v = rng.normal(size=5)
    assert cholesky_solve(M, 5, v, out) and np.allclose(M @ out, v)
    inv = np.empty((5, 5))
    assert spd_inverse(M, inv) and np.allclose(inv @ M, np.eye(5))
    assert not spd_inverse(-M, inv)  # not positive definite
