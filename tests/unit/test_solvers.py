"""Dedicated solver against IPOPT, and extreme problems."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import vhip
from vhip import SolutionStatus

G = 9.81
needs_ipopt = pytest.mark.skipif("ipopt" not in vhip.available_solvers, reason="casadi not installed")


def check_feasible(problem: vhip.CaptureProblem, sol: vhip.CaptureSolution) -> None:
    assert sol.found
    assert sol.phi.shape == (problem.nb_steps + 1,) and sol.phi[0] == 0.0
    assert problem.constraint_violation(sol.phi) <= 1e-9
    assert abs(problem.boundedness(sol.phi)) <= 1e-9
    assert len(sol.lambdas) == problem.nb_steps
    assert np.isclose(sol.omega_i, math.sqrt(sol.phi[-1]))
    assert np.isclose(sol.cost, problem.cost(sol.phi), rtol=1e-12, atol=1e-14)


problems = st.builds(
    vhip.CaptureProblem,
    lambda_min=st.just(0.1 * G),
    lambda_max=st.just(2 * G),
    target_height=st.floats(0.6, 1.0),
    init_zbar=st.floats(0.5, 1.2),
    init_zbar_deriv=st.floats(-1.0, 1.0),
    init_omega_min=st.floats(0.5, 4.5),
    init_omega_max=st.floats(0.5, 6.0),
    nb_steps=st.sampled_from([2, 3, 5, 10, 20]),
    gravity=st.just(G),
)


@needs_ipopt
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problem=problems)
def test_dedicated_against_ipopt(problem):
    ded = vhip.solve_capture_problem(problem, solver="dedicated")
    ipo = vhip.solve_capture_problem(problem, solver="ipopt")
    assert ded.status != SolutionStatus.SOLVER_FAILURE
    if ded.found:
        check_feasible(problem, ded)
    if ipo.found:
        # IPOPT found a feasible point, so the exact verdict must be feasible
        assert ded.found, (problem, ded, ipo)
        assert ded.cost <= ipo.cost * (1 + 1e-6) + 1e-10, (problem, ded.cost, ipo.cost)
    elif ipo.status != SolutionStatus.SOLVER_FAILURE:
        assert not ded.found, (problem, ded, ipo)


def test_verdict_is_exact_on_a_boundary_family():
    """Sweep zbar_deriv across the feasibility boundary: verdict flips exactly once on each side."""
    verdicts = []
    for zd in np.linspace(-8.0, 8.0, 801):
        p = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, 0.8, zd, 2.0, 4.4, 10, G)
        verdicts.append(vhip.solve_capture_problem(p).found)
    flips = np.nonzero(np.diff(verdicts))[0]
    assert len(flips) == 2 and verdicts[400]


@pytest.mark.parametrize("nb_steps", [2, 3, 50, 200])
def test_grid_sizes(nb_steps, rng):
    found = 0
    for _ in range(20):
        p = vhip.CaptureProblem(
            0.1 * G, 2 * G, 0.8, rng.uniform(0.7, 0.95), rng.uniform(-0.3, 0.4), 2.8, 4.2, nb_steps, G
        )
        sol = vhip.solve_capture_problem(p)
        assert sol.status != SolutionStatus.SOLVER_FAILURE
        if sol.found:
            check_feasible(p, sol)
            found += 1
    assert found >= 10


def test_lambda_min_close_to_lambda_max():
    lam = G / 0.8
    p = vhip.CaptureProblem(lam * (1 - 1e-6), lam * (1 + 1e-6), 0.8, 0.8, 0.0, 0.0, 10.0, 10, G)
    sol = vhip.solve_capture_problem(p)
    check_feasible(p, sol)
    assert np.allclose(sol.lambdas, lam, rtol=2e-6)
    # moving upwards cannot be absorbed with a constant stiffness
    p2 = vhip.CaptureProblem(lam * (1 - 1e-6), lam * (1 + 1e-6), 0.8, 0.8, 0.2, 0.0, 10.0, 10, G)
    assert vhip.solve_capture_problem(p2).status == SolutionStatus.BOUNDEDNESS_INFEASIBLE


def test_single_point_omega_range_is_problem_1():
    """2D: omega_i fixed; the phi_N bound is active."""
    p = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, 0.85, 0.2, 3.3, 3.3, 10, G)
    sol = vhip.solve_capture_problem(p)
    check_feasible(p, sol)
    assert np.isclose(sol.omega_i, 3.3, rtol=1e-12)


def test_target_height_range():
    fixed = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, 0.9, 0.3, 2.0, 4.4, 10, G)
    ranged = vhip.CaptureProblem(0.1 * G, 2 * G, (0.7, 0.95), 0.9, 0.3, 2.0, 4.4, 10, G)
    a = vhip.solve_capture_problem(fixed)
    b = vhip.solve_capture_problem(ranged)
    check_feasible(ranged, b)
    z_f = G / b.lambdas[0]
    assert 0.7 - 1e-9 <= z_f <= 0.95 + 1e-9
    assert b.cost <= a.cost + 1e-12  # a larger feasible set cannot cost more


def test_warm_start_gives_the_same_optimum(rng):
    p = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, 0.88, 0.25, 2.5, 4.3, 10, G)
    cold = vhip.solve_capture_problem(p)
    warm = vhip.solve_capture_problem(p, warm_start=cold.phi * (1 + 0.01 * rng.standard_normal(11)))
    check_feasible(p, warm)
    assert np.isclose(warm.cost, cold.cost, rtol=1e-9)


def test_unknown_solver():
    p = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, 0.8, 0.0, 3.0, 4.0)
    with pytest.raises(vhip.SolverNotFound, match="known solvers"):
        vhip.solve_capture_problem(p, solver="nope")
    assert "dedicated" in vhip.available_solvers


def test_kernel_derivatives_match_finite_differences(rng):
    """Gradient and tridiagonal Hessian of h and gradient of the cost, used by the Newton steps."""
    from vhip.problem.boundedness import (
        boundedness_derivatives,
        boundedness_residual_scaled,
        phi_from_lambdas,
        stiffness_variation_cost,
        uniform_grid,
    )
    from vhip.solvers.dedicated import kernel

    n = 8
    _, delta = uniform_grid(n)
    delta = delta.copy()
    phi = phi_from_lambdas(rng.uniform(1.0, 15.0, n), delta)
    alpha, beta = 0.09, 0.02
    grad, hd, h1 = np.empty(n), np.empty(n), np.empty(n)
    boundedness_derivatives(phi, delta, alpha, beta, grad, hd, h1)
    gf, work = np.empty(n), np.empty(n)
    kernel._cost_grad(phi, 1.0 / delta, gf, work)
    eps = 1e-6
    hess = np.zeros((n, n))
    for i in range(n):
        e = np.zeros(n + 1)
        e[i + 1] = eps * max(phi[i + 1], 1e-3)
        hp = boundedness_residual_scaled(phi + e, delta, alpha, beta)
        hm = boundedness_residual_scaled(phi - e, delta, alpha, beta)
        assert np.isclose(grad[i], (hp - hm) / (2 * e[i + 1]), rtol=1e-6)
        fp, fm = stiffness_variation_cost(phi + e, delta), stiffness_variation_cost(phi - e, delta)
        assert np.isclose(gf[i], (fp - fm) / (2 * e[i + 1]), rtol=1e-5, atol=1e-6)
        gp, gm = np.empty(n), np.empty(n)
        boundedness_derivatives(phi + e, delta, alpha, beta, gp, np.empty(n), np.empty(n))
        boundedness_derivatives(phi - e, delta, alpha, beta, gm, np.empty(n), np.empty(n))
        hess[:, i] = (gp - gm) / (2 * e[i + 1])
    assert np.allclose(np.diag(hess), hd, rtol=1e-5)
    assert np.allclose(np.diag(hess, 1), h1[:-1], rtol=1e-5)
    assert np.allclose(np.triu(hess, 2), 0.0, atol=1e-8)
