"""Exact integration of the pendulum against a fine RK4."""

from __future__ import annotations

import numpy as np
import pytest

import vhip
from vhip.model import integrate

G = 9.81


def rk4(com, comd, cop, lam, duration, steps=20000):
    h = duration / steps
    x = np.concatenate([com, comd])

    def f(x):
        return np.concatenate([x[3:], lam * (x[:3] - cop) + np.array([0, 0, -G])])

    for _ in range(steps):
        k1 = f(x)
        k2 = f(x + h / 2 * k1)
        k3 = f(x + h / 2 * k2)
        k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x[:3], x[3:]


@pytest.mark.parametrize("lam", [0.0, 1e-7, 0.5, 12.0, 19.6])
def test_exact_integration_matches_rk4(lam, rng):
    com = np.array([0.1, -0.2, 0.8]) + rng.normal(0, 0.05, 3)
    comd = rng.normal(0, 1, 3)
    cop = np.array([0.2, -0.1, 0.05])
    c1, v1 = integrate(com, comd, cop, lam, 0.3, G)
    c2, v2 = rk4(com, comd, cop, lam, 0.3)
    assert np.allclose(c1, c2, atol=1e-10)
    assert np.allclose(v1, v2, atol=1e-10)


def test_ballistic_closed_form():
    com, comd = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 2.0])
    c, v = integrate(com, comd, np.zeros(3), 0.0, 0.5, G)
    assert np.allclose(c, com + 0.5 * comd + 0.5 * np.array([0, 0, -G]) * 0.25, atol=1e-15)
    assert np.allclose(v, comd + np.array([0, 0, -G]) * 0.5, atol=1e-15)


def test_composition_of_steps():
    com, comd, cop = np.array([0.0, 0.1, 0.8]), np.array([0.5, 0.0, 0.1]), np.zeros(3)
    once = integrate(com, comd, cop, 10.0, 0.2, G)
    half = integrate(com, comd, cop, 10.0, 0.1, G)
    twice = integrate(*half, cop, 10.0, 0.1, G)
    assert np.allclose(once[0], twice[0], atol=1e-14) and np.allclose(once[1], twice[1], atol=1e-14)


def test_pendulum_state_rejects_bad_input():
    with pytest.raises(vhip.StateError, match="comd"):
        vhip.InvertedPendulum(np.zeros(3), [np.nan, 0, 0])
    with pytest.raises(vhip.StateError, match="com"):
        vhip.InvertedPendulum([0, 0], np.zeros(3))
    with pytest.raises(vhip.StateError, match="lambda_"):
        integrate(np.zeros(3), np.zeros(3), np.zeros(3), -1.0, 0.1, G)
    p = vhip.InvertedPendulum(np.array([0, 0, 0.8]), np.zeros(3), G)
    p.step(np.zeros(3), G / 0.8, 1.0)
    assert np.allclose(p.com, [0, 0, 0.8]) and np.allclose(p.comd, 0)


def test_lip_capture_point_stops_the_linear_pendulum():
    """Held at xi = c + cdot / omega, the constant-height pendulum (lambda = g / h) comes to rest above it."""
    from vhip.model import lip_capture_point

    com, comd, h = np.array([0.1, -0.2, 0.8]), np.array([1.2, 0.3, 0.0]), 0.8
    xi = lip_capture_point(com[:2], comd[:2], h)
    assert xi == pytest.approx(com[:2] + comd[:2] * np.sqrt(h / 9.81))
    cop = np.array([xi[0], xi[1], 0.0])
    c, cd = integrate(com, comd, cop, 9.81 / h, 8.0)
    assert np.linalg.norm(cd) < 1e-3 and c[:2] == pytest.approx(xi, abs=1e-3)
    assert lip_capture_point(com[:2], comd[:2], 0.0) == pytest.approx(com[:2])  # no height: the CoM
