"""The boundedness condition: closed form, LIPM special case, convexity (Appendix A)."""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad

from vhip.problem.boundedness import (
    boundedness_integral,
    boundedness_residual,
    lambdas_from_phi,
    phi_from_lambdas,
    uniform_grid,
)

G = 9.81


def test_lipm_special_case_eq11():
    """Constant lambda = g / z: the integral is 1 / omega and h = 0 at rest (Eq. 11)."""
    for z in (0.5, 0.8, 1.2):
        _, delta = uniform_grid(10)
        omega = np.sqrt(G / z)
        phi = phi_from_lambdas(np.full(10, omega**2), delta)
        assert np.isclose(boundedness_integral(phi, delta), 1.0 / omega, rtol=1e-14)
        # at rest: zdot = 0, zbar = z, boundedness holds exactly
        assert abs(boundedness_residual(phi, delta, z, 0.0, G)) < 1e-15
        # a vertical velocity breaks it
        assert boundedness_residual(phi, delta, z, 0.1, G) < -1e-3


def test_closed_form_matches_quadrature_of_eq27(rng):
    for _ in range(20):
        n = int(rng.integers(2, 30))
        s, delta = uniform_grid(n)
        lambdas = rng.uniform(1.0, 20.0, n)
        phi = phi_from_lambdas(lambdas, delta)

        numeric = sum(
            quad(
                lambda x, j=j, s=s, phi=phi, lam=lambdas: x / np.sqrt(phi[j] + lam[j] * (x * x - s[j] ** 2)),
                s[j],
                s[j + 1],
                epsabs=1e-14,
                epsrel=1e-13,
            )[0]
            for j in range(n)
        )
        assert np.isclose(boundedness_integral(phi, delta), numeric, rtol=1e-10)


def test_convexity_appendix_a(rng):
    """h is convex in (phi_1..phi_N): midpoint inequality at random pairs of points."""
    _, delta = uniform_grid(10)
    for _ in range(500):
        a = phi_from_lambdas(rng.uniform(0.5, 20.0, 10), delta)
        b = phi_from_lambdas(rng.uniform(0.5, 20.0, 10), delta)
        t = rng.uniform()
        mid = t * a + (1 - t) * b
        for zbar in (0.5, 1.0):
            h = lambda p, zb=zbar: boundedness_residual(p, delta, zb, 0.1, G)  # noqa: E731
            assert h(mid) <= t * h(a) + (1 - t) * h(b) + 1e-14


def test_hessian_of_g_is_positive_definite(rng):
    """Eqs. (49)-(50): trace and determinant of the Hessian of 1 / (sqrt x + sqrt y)."""
    for _ in range(200):
        x, y = rng.uniform(0.01, 10.0, 2)
        eps = 1e-4 * min(x, y)

        def g(u: float, v: float) -> float:
            return 1.0 / (np.sqrt(u) + np.sqrt(v))

        hxx = (g(x + eps, y) - 2 * g(x, y) + g(x - eps, y)) / eps**2
        hyy = (g(x, y + eps) - 2 * g(x, y) + g(x, y - eps)) / eps**2
        hxy = (g(x + eps, y + eps) - g(x + eps, y - eps) - g(x - eps, y + eps) + g(x - eps, y - eps)) / (
            4 * eps**2
        )
        rt = np.sqrt(x * y)
        trace = (x**2 + 3 * (x + y) * rt + y**2) / (4 * (x * y) ** 1.5 * (np.sqrt(x) + np.sqrt(y)) ** 3)
        det = 3 / (16 * (x * y) ** 1.5 * (np.sqrt(x) + np.sqrt(y)) ** 4)
        assert np.isclose(hxx + hyy, trace, rtol=1e-4)
        assert np.isclose(hxx * hyy - hxy**2, det, rtol=1e-3)
        assert trace > 0 and det > 0


def test_phi_lambda_roundtrip(rng):
    _, delta = uniform_grid(7)
    lambdas = rng.uniform(1, 10, 7)
    assert np.allclose(lambdas_from_phi(phi_from_lambdas(lambdas, delta), delta), lambdas, rtol=1e-13)
