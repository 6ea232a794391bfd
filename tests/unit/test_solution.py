"""Appendix B: time parameterisation of a solution, checked against the dynamics."""

from __future__ import annotations

import math

import numpy as np
import pytest

import vhip
from vhip.model import integrate

G = 9.81


@pytest.fixture
def solution() -> vhip.CaptureSolution:
    p = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, 0.86, 0.3, 3.4, 3.4, 10, G)
    sol = vhip.solve_capture_problem(p)
    assert sol.found
    return sol


def test_switch_times(solution):
    t = solution.switch_times
    assert len(t) == 10 and t[0] == 0.0 and np.all(np.diff(t) > 0)
    s = solution.problem.s
    assert np.allclose(solution.s_from_t(t), s[::-1][:-1], atol=1e-12)
    assert np.allclose(solution.t_from_s(s[1:]), t[::-1], atol=1e-12)


def test_s_and_t_are_inverse(solution):
    times = np.linspace(0.0, 3.0, 301)
    s = solution.s_from_t(times)
    assert np.all(np.diff(s) < 0) and s[0] == pytest.approx(1.0)
    assert np.allclose(solution.t_from_s(s), times, atol=1e-10)


def test_omega_satisfies_riccati_eq3(solution):
    """omega_dot = omega^2 - lambda (Eq. 3), by central differences away from switches."""
    eps = 1e-6
    times = np.linspace(0.01, 2.5, 200)
    times = times[np.min(np.abs(times[:, None] - solution.switch_times[None, :]), axis=1) > 1e-3]
    w = solution.omega_from_t(times)
    wdot = (solution.omega_from_t(times + eps) - solution.omega_from_t(times - eps)) / (2 * eps)
    lam = solution.lambda_from_t(times)
    assert np.allclose(wdot, w**2 - lam, atol=1e-5)
    # after the last switch: LIPM at the target height
    assert np.isclose(solution.omega_from_t(100.0), math.sqrt(G / 0.8))
    assert solution.lambda_from_s(1.0) == solution.lambda_i
    assert np.isclose(solution.omega_from_s(1.0), solution.omega_i)


def test_eq54_matches_omega_from_s(solution):
    t = solution.switch_times
    lam, phi, s = solution.lambdas, solution.phi, solution.problem.s
    for k in range(1, 9):
        j = 10 - k - 1  # segment [s_j, s_{j+1}] entered at t[k]
        tau = 0.5 * (t[k + 1] - t[k])
        # Eq. (54) with v = sqrt(lambda_j) / omega(s_{j+1}): the paper's
        # "v_j = lambda_j / omega(s_j)" lost a square root in the PDF
        r = math.sqrt(lam[j])
        v = r * s[j + 1] / math.sqrt(phi[j + 1])
        eq54 = r * (1 - v * math.tanh(r * tau)) / (v - math.tanh(r * tau))
        assert np.isclose(solution.omega_from_t(t[k] + tau), eq54, rtol=1e-10)


def test_2d_plan_played_open_loop_lands_on_the_lipm_manifold():
    """Play lambda(t) exactly between switch times: at s = s_1 the CoM is on the LIPM manifold."""
    x_i, z_i = -0.25, 0.84
    omega_i = 3.6
    xd_i, zd_i = -omega_i * x_i, 0.25
    p = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, z_i, zd_i, omega_i, omega_i, 10, G)
    sol = vhip.solve_capture_problem(p)
    assert sol.found
    com, comd = np.array([x_i, 0.0, z_i]), np.array([xd_i, 0.0, zd_i])
    times = np.append(sol.switch_times, math.inf)
    for k in range(len(sol.lambdas) - 1):  # up to s_1
        lam = sol.lambdas[len(sol.lambdas) - 1 - k]
        com, comd = integrate(com, comd, np.zeros(3), lam, times[k + 1] - times[k], G)
    w_f = math.sqrt(G / 0.8)
    s1 = p.s[1]
    assert abs(com[0] - s1 * x_i) < 1e-6
    assert abs(comd[0] + w_f * com[0]) < 1e-6
    assert abs(comd[2] + w_f * (com[2] - 0.8)) < 1e-6


def test_not_found_has_no_plan():
    p = vhip.CaptureProblem(0.1 * G, 2 * G, 0.8, 0.8, 0.0, 5.0, 6.0)
    sol = vhip.solve_capture_problem(p)
    assert not sol.found and sol.phi is None and sol.omega_i is None
    with pytest.raises(ValueError, match="no solution"):
        _ = sol.switch_times
