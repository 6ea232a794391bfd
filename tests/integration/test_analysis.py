"""Viability bounds, exact capturability and the peer controllers."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import vhip
from vhip.analysis import is_capturable, is_viable_2d, physical_limit_2d, viability_bounds, z_crit
from vhip.control import CapturePointController, DCMController, KoolenController, Stabilizer2D, Stabilizer3D
from vhip.simulation import simulate

pytestmark = pytest.mark.integration

G = 9.81
LMIN, LMAX = 0.1 * G, 2 * G


def test_z_crit_matches_eq22():
    omega = 3.0
    assert z_crit(0.8, 0.3, omega, G) == pytest.approx(0.8 + 0.1 - G / 18)


def test_viability_bounds_are_the_extreme_profiles():
    """Eq. (23): lambda_min then lambda_max; (24): lambda_max then lambda_min (continuous time)."""
    omega = 3.2
    low, high = viability_bounds(omega, LMIN, LMAX, G)
    s = np.linspace(0, 1, 200001)[1:]
    soft = np.maximum(LMIN * s**2, omega**2 - LMAX * (1 - s**2))  # pointwise smallest phi
    stiff = np.minimum(LMAX * s**2, omega**2 - LMIN * (1 - s**2))  # pointwise largest phi
    integral = lambda phi: np.trapezoid(s / np.sqrt(phi), s) + s[0] / np.sqrt(phi[0] / s[0] ** 2)  # noqa: E731
    assert G * integral(soft) == pytest.approx(high, rel=1e-4)
    assert G * integral(stiff) == pytest.approx(low, rel=1e-4)
    assert viability_bounds(5.0, LMIN, LMAX, G) == (math.inf, -math.inf)


def test_discretised_verdict_agrees_with_eqs_23_24_as_n_grows():
    """Problem 1 with a target-height range wide enough to leave the final height free.

    Near the bounds of Eqs. (23)-(24) the discretised verdict differs from the
    continuous one; the disagreements vanish as N grows (72, 20, 3 of 300 here).
    """
    counts = {}
    for nb_steps in (10, 40, 160):
        rng = np.random.default_rng(3)
        disagree = 0
        for _ in range(300):
            omega = rng.uniform(1.2, 4.3)
            z = 0.8
            low, high = viability_bounds(omega, LMIN, LMAX, G)
            zd = (low if rng.uniform() < 0.5 else high) - omega * z + rng.normal(0.0, 0.03)
            closed = is_viable_2d(-0.3, 0.3 * omega, z, zd, LMIN, LMAX, G)
            p = vhip.CaptureProblem(LMIN, LMAX, (G / LMAX, G / LMIN), z, zd, omega, omega, nb_steps, G)
            found = vhip.solve_capture_problem(p).found
            assert closed or not found  # piecewise-constant profiles are a subset
            disagree += closed != found
        counts[nb_steps] = disagree
    assert counts[10] > counts[40] > counts[160]
    assert counts[160] <= 6


def test_is_capturable_is_the_exact_verdict():
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX)
    assert is_capturable(ctrl, [0, 0, 0.8], [1.0, 0, 0])
    assert not is_capturable(ctrl, [0, 0, 0.8], [4.0, 0, 0])
    assert not is_capturable(Stabilizer2D(foot, 0.8, LMIN, LMAX), [0, 0, 0.8], [1.0, 0.3, 0])


def test_physical_limit_contains_what_controllers_capture():
    foot = vhip.Contact([0.35, 0.0, 0.0], half_sizes=(0.12, 0.06))
    best = Stabilizer3D(foot, (0.7, 0.9), LMIN, LMAX, cop_gain="adaptive")
    for v in (0.5, 0.8, 1.5, 1.9, 2.3):
        captured = simulate(best, [0, 0, 0.8], [v, 0, 0], duration=5.0, stop_at_rest=True).came_to_rest
        if captured:
            assert physical_limit_2d(v, 0.35, 0.12, 0.8, LMIN, LMAX, G)


@pytest.mark.parametrize("cls", [CapturePointController, DCMController, KoolenController])
def test_peer_controllers_stop_a_moderate_approach(cls):
    foot = vhip.Contact([0.25, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = cls(foot, 0.8, LMIN, LMAX)
    v = 0.8 if cls is not KoolenController else 0.85
    result = simulate(ctrl, [0, 0, 0.8], [v, 0, 0], duration=5.0, stop_at_rest=True)
    assert result.came_to_rest, result.failure
    assert result.cop_margin >= -1e-9
    assert np.all(result.lambda_i >= LMIN - 1e-12) and np.all(result.lambda_i <= LMAX + 1e-12)


def test_koolen_path_has_zero_orbital_energy():
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = KoolenController(foot, 0.8, LMIN, LMAX)
    x0, xd0, z0, zd0 = -0.3, 1.0, 0.85, 0.2
    a1, a2, a3 = ctrl.path_coefficients(x0, xd0, z0, zd0)
    f = lambda x: 0.8 + a1 * x + a2 * x**2 + a3 * x**3  # noqa: E731
    df = lambda x: a1 + 2 * a2 * x + 3 * a3 * x**2  # noqa: E731
    assert f(x0) == pytest.approx(z0) and df(x0) == pytest.approx(zd0 / xd0)
    xs = np.linspace(x0, 0, 20001)
    h = f(xs) - xs * df(xs)
    energy = 0.5 * (xd0 * h[0]) ** 2 - G * np.trapezoid(xs * h, xs) * -1  # integral from 0 to x0
    assert energy == pytest.approx(0.0, abs=1e-6)


def test_peers_reject_bad_input():
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    with pytest.raises(vhip.ProblemError):
        CapturePointController(foot, 0.8, LMIN, LMAX, gain=0.5)
    with pytest.raises(vhip.StateError):
        DCMController(foot, 0.8, LMIN, LMAX).compute([0, 0, np.nan], [0, 0, 0])


def test_compare_quick_writes_table_and_figure(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    from vhip.analysis import compare

    # a coarse run of the real comparison (grids shrunk further for the test)
    kept = [*list(compare.METHODS)[:3], compare.LIPM]
    monkeypatch.setattr(compare, "METHODS", {k: compare.METHODS[k] for k in kept})
    tables = [compare.stepping(0.35, np.array([0.6, 1.0, 1.4, 1.9]))]
    s = compare.shares(tables[0])
    best = s["vhip 3D, adaptive k, z_f in [0.7, 0.9]"]
    assert best["of_physical"] >= s[compare.LIPM]["of_physical"]
    assert s["physical limit"]["of_physical"] == 1.0
    # the figures, with the map panel (no robot limits) and without (robot limits)
    from vhip.viz.compare_plots import save_compare_figure

    sweep = compare.push_sweep(np.array([0.0, np.pi]), np.array([0.1, 0.3]), compare.ROBOT)
    assert sweep[compare.LIPM]["violations"] >= 0 and "grid" in sweep[kept[0]]
    speeds, heights = np.array([0.8, 1.4]), np.array([0.7, 0.9])
    cmap = compare.capture_map(0.35, speeds, heights, [kept[0], compare.LIPM])
    free = {"stepping": tables, "map": cmap, "sweep": sweep}
    written = save_compare_figure(free, str(tmp_path / "c.png"), title="free")
    assert [Path(p).name for p in written] == ["c.png", "c_stepping.png", "c_map.png", "c_pushes.png"]
    robot = save_compare_figure({"stepping": tables, "sweep": sweep}, str(tmp_path / "r.png"))
    assert [Path(p).name for p in robot] == ["r.png", "r_stepping.png", "r_pushes.png"]
    assert all(Path(p).stat().st_size > 5_000 for p in written + robot)


def test_batch_open_loop_map_matches_the_stabilizer_verdict():
    from vhip.analysis import compare

    speeds, heights = np.array([0.7, 1.0, 1.5, 1.8]), np.array([0.7, 0.8, 0.95])
    grid = np.array(compare.open_loop_map(0.35, speeds, heights))
    foot = vhip.Contact([0.35, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_gain=2.0, cop_margin=0.0)  # the map: the paper's k = 2
    for i, z in enumerate(heights):
        for j, v in enumerate(speeds):
            assert grid[i, j] == is_capturable(ctrl, [0, 0, z], [v, 0, 0])
    assert grid.any() and not grid.all()


def test_problem_is_feasible_agrees_with_the_solver(rng):
    from helpers import random_problem

    from vhip.analysis import problem_is_feasible

    verdicts = set()
    for _ in range(300):
        p = random_problem(rng)
        feasible = problem_is_feasible(p)
        assert feasible == vhip.solve_capture_problem(p).found
        verdicts.add(feasible)
    assert verdicts == {True, False}
    # a single-point omega range that rounding could cross: same verdict too
    lam = G / 0.8
    w = np.sqrt(lam)
    p = vhip.CaptureProblem(lam * (1 - 1e-12), lam * (1 + 1e-12), 0.8, 0.8, 0.0, w, w, 2, G)
    assert problem_is_feasible(p) == vhip.solve_capture_problem(p).found
