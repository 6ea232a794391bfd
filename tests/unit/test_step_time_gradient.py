"""The exact gradient of the step time (vhip.stepping.timing.switch_time_gradient) and the slope of the
latest switch (vhip.stepping.core.beta_range_slope), against central differences."""

from __future__ import annotations

import math

import numpy as np
from helpers import foot

from vhip.stepping.capturable import landing_pairs
from vhip.stepping.core import beta_range, beta_range_slope, prepare_rows, scratch
from vhip.stepping.model import horizontal_vertices
from vhip.stepping.timing import switch_time, switch_time_gradient


def _profile(lambdas, delta):
    return np.concatenate([[0.0], np.cumsum(lambdas * delta)])


def test_step_time_gradient_matches_central_differences():
    """beta = k omega_i + c (the latest switch is such a line of omega_i), so the gradient includes
    the switch's motion with phi_N; random profiles, switches in every segment."""
    rng = np.random.default_rng(7)
    n = 10
    s = np.linspace(0.0, 1.0, n + 1)
    delta = np.diff(s**2)
    checked = 0
    segments = set()
    for _ in range(600):
        lambdas = rng.uniform(1.0, 20.0, n)
        phi = _profile(lambdas, delta)
        omega = math.sqrt(phi[-1])
        k, c = rng.uniform(0.05, 0.95), rng.uniform(-0.2, 0.2) * omega
        beta = k * omega + c
        if not 0.0 < beta < omega:
            continue
        grad = np.empty(n)
        t = switch_time_gradient(phi, s, delta, beta, k / (2.0 * omega), grad)
        assert t == switch_time(phi, s, beta)[0]
        fd = np.empty(n)
        for r in range(n):
            step = 1e-6 * lambdas[r]
            values = []
            for sign in (1.0, -1.0):
                trial = lambdas.copy()
                trial[r] += sign * step
                p = _profile(trial, delta)
                values.append(switch_time(p, s, k * math.sqrt(p[-1]) + c)[0])
            fd[r] = (values[0] - values[1]) / (2.0 * step)
        assert np.allclose(grad, fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(fd)))
        segments.add(int(np.searchsorted(phi, beta**2)))
        checked += 1
    assert checked > 300 and segments >= set(range(1, n + 1))  # a switch in every segment


def test_no_step_and_immediate_step_have_zero_gradient():
    n = 10
    s = np.linspace(0.0, 1.0, n + 1)
    delta = np.diff(s**2)
    phi = _profile(np.full(n, 9.81), delta)
    grad = np.ones(n)
    assert switch_time_gradient(phi, s, delta, 0.0, 0.0, grad) == math.inf and not grad.any()
    grad[:] = 1.0
    assert switch_time_gradient(phi, s, delta, 2.0 * math.sqrt(phi[-1]), 0.0, grad) == 0.0 and not grad.any()


def test_latest_switch_slope_matches_differences():
    stance = foot(0.0)
    verts = horizontal_vertices(stance)
    rng = np.random.default_rng(3)
    seen_rows = 0
    for _ in range(200):
        pair = landing_pairs(stance, [foot(rng.uniform(0.3, 0.6), rng.uniform(-0.2, 0.2))])[0]
        rows = scratch()
        prepare_rows(verts, len(verts), pair, rows)
        cx, cy = rng.uniform(-0.6, 0.0), rng.uniform(-0.2, 0.2)
        vx, vy = rng.uniform(0.0, 1.5), rng.uniform(-0.3, 0.3)
        omega = rng.uniform(1.0, 4.4)
        lo, hi, slope = beta_range_slope(rows, len(verts), cx, cy, vx, vy, omega)
        assert (lo, hi) == beta_range(rows, len(verts), cx, cy, vx, vy, omega)
        eps = 1e-7
        up = beta_range(rows, len(verts), cx, cy, vx, vy, omega + eps)[0]
        down = beta_range(rows, len(verts), cx, cy, vx, vy, omega - eps)[0]
        if abs((up - lo) / eps - (lo - down) / eps) > 1e-5:
            continue  # a kink between two rows (or with beta >= 0): no single slope
        assert abs(slope - (up - down) / (2.0 * eps)) <= 1e-6 * max(1.0, abs(slope))
        seen_rows += slope != 0.0
    assert seen_rows > 50
