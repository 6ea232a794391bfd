"""What a robot needs: CoP margin, friction, contact force, CoM height limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import LMAX, LMIN, G

import vhip
from vhip.control import Stabilizer2D, Stabilizer3D
from vhip.control.plan import plan_trajectory
from vhip.model.frame import friction_omega_bounds, from_frame, lift_onto_plane, to_frame
from vhip.scenarios import push_recovery


def test_default_margin_is_kept_and_reported():
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX)
    assert ctrl.cop_margin == 0.005
    out = ctrl.compute([0, 0, 0.8], [1.2, 0.1, 0.0])
    assert out.cop_margin >= 0.005 - 1e-12
    wide = Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_margin=0.0).compute([0, 0, 0.8], [1.2, 0.1, 0.0])
    assert wide.cop_margin < out.cop_margin  # without a margin the plan uses the edge
    with pytest.raises(vhip.ProblemError, match=r"cop_margin.*must be < 60\.0 mm") as info:
        Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_margin=0.06)
    assert info.value.field == "cop_margin"


def _brute_force_omega_range(contact, com, comd, gain, mu, ex):
    """Omega values whose strategy CoP (48) keeps the initial force in the friction cone, on a grid."""
    rel = com - contact.position
    cx, cy = to_frame(*ex, rel[0], rel[1])
    vx, vy = to_frame(*ex, comd[0], comd[1])
    n = contact.normal
    ok = []
    omegas = np.linspace(0.05, 12.0, 4000)
    for w in omegas:
        hx, hy = from_frame(*ex, gain * (cx + vx / w), gain * (cy + vy / w))
        cop = contact.position + np.array([hx, hy, lift_onto_plane(hx, hy, *n)])
        f = com - cop
        normal = f @ n
        ok.append(np.sqrt(max(f @ f - normal**2, 0.0)) <= mu * normal)
    return omegas, np.array(ok)


def test_friction_bounds_match_a_brute_force_scan(rng):
    for _ in range(40):
        contact = vhip.Contact.from_rpy(
            rng.uniform(-0.3, 0.3, 3) * [1, 1, 0], rng.uniform(-0.4, 0.4, 3), half_sizes=(0.12, 0.06)
        )
        com = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(0.6, 1.0)])
        comd = rng.normal(0, 0.7, 3)
        rel = com - contact.position
        ex = (-rel[0] / math.hypot(*rel[:2]), -rel[1] / math.hypot(*rel[:2]))
        gain, mu = rng.uniform(1.05, 2.0), rng.uniform(0.2, 1.0)
        cx, cy = to_frame(*ex, rel[0], rel[1])
        vx, vy = to_frame(*ex, comd[0], comd[1])
        n = contact.normal
        hx, hy = from_frame(*ex, gain * cx, gain * cy)
        ux, uy = from_frame(*ex, gain * vx, gain * vy)
        a = rel - np.array([hx, hy, lift_onto_plane(hx, hy, *n)])
        b = -np.array([ux, uy, lift_onto_plane(ux, uy, *n)])
        zbar = contact.height_above(com)
        w_lo, w_hi = friction_omega_bounds(*a, *b, *n, n[2] * zbar, mu, 0.0, 1e9, 1e9)
        omegas, ok = _brute_force_omega_range(contact, com, comd, gain, mu, ex)
        inside = (omegas >= w_lo) & (omegas <= w_hi)
        step = omegas[1] - omegas[0]
        near = (np.abs(omegas - w_lo) < 2 * step) | (np.abs(omegas - w_hi) < 2 * step)
        assert np.all(inside[~near] == ok[~near])


def test_friction_is_kept_by_every_control():
    sc = push_recovery()
    lmin, lmax = sc.lambda_bounds
    free = Stabilizer3D(sc.contact, 0.8, lmin, lmax, cop_gain=2.0, cop_margin=0.0)
    rest = free.compute(sc.contact.position + np.array([0.0, 0.0, 0.8]), np.zeros(3))
    assert rest.at_rest and rest.friction_ratio == pytest.approx(
        0.447, abs=1e-3
    )  # standing needs tan(24 deg)
    with pytest.raises(vhip.ProblemError, match=r"friction.*must be >= 0\.44[78].*24\.1 deg"):
        Stabilizer3D(sc.contact, 0.8, lmin, lmax, friction=0.3)
    for mu in (0.5, 0.7):
        ctrl = Stabilizer3D(sc.contact, 0.8, lmin, lmax, friction=mu, mass=38.0)
        result = vhip.simulate(ctrl, sc.com, sc.comd, dt=0.03, duration=3.0)
        assert result.came_to_rest, result.failure
        assert np.max(result.friction_ratios) <= mu + 1e-9
        assert result.metrics["peak_friction"] <= mu + 1e-9
    flat = vhip.Contact([0.35, 0.0, 0.0], half_sizes=(0.12, 0.06))
    slippery = Stabilizer3D(flat, 0.8, lmin, lmax, friction=0.1)
    with pytest.raises(vhip.NoSolutionFound) as info:
        slippery.compute([0, 0, 0.8], [1.0, 0.0, 0.0])  # braking 1 m/s needs more than mu = 0.1
    assert info.value.solution.status is vhip.SolutionStatus.FRICTION_LIMIT
    assert "friction cone (mu = 0.1)" in str(info.value)
    assert Stabilizer3D(flat, 0.8, lmin, lmax).compute([0, 0, 0.8], [1.0, 0.0, 0.0]).friction_ratio > 0.1


def test_contact_force_and_acceleration():
    foot = vhip.Contact.from_rpy([0.3, -0.1, 0.0], [-0.2, -0.2, 0.5], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX, mass=40.0)
    com = np.array([0.0, 0.0, 0.8])
    out = ctrl.compute(com, [0.9, -0.3, 0.2])
    expected = out.lambda_i * (com - out.cop) + np.array([0, 0, -G])
    assert np.allclose(out.com_acceleration, expected, atol=1e-12)
    assert np.allclose(out.contact_force, 40.0 * out.lambda_i * (com - out.cop), atol=1e-9)
    assert Stabilizer3D(foot, 0.8, LMIN, LMAX).compute(com, [0.9, -0.3, 0.2]).contact_force is None


def test_plan_height_range_is_the_exact_plan_extremes():
    sc = push_recovery()
    ctrl = Stabilizer3D(sc.contact, 0.8, *sc.lambda_bounds, cop_gain=2.0, cop_margin=0.0)
    out = ctrl.compute(sc.com, sc.comd)
    times = np.linspace(0.0, out.solution.switch_times[-1] + 1.0, 2001)
    plan = plan_trajectory(out, sc.com, sc.comd, times, ctrl.gravity)
    zbar = np.array([sc.contact.height_above(c) for c in plan.com])
    low, high = out.height_range
    assert out.height_range == out.solution.height_range
    assert high == pytest.approx(zbar.max(), abs=1e-6) and low == pytest.approx(
        min(zbar.min(), 0.8), abs=1e-6
    )
    assert high > 0.9  # the paper's plan rises above 0.9 m


def test_max_height_holds_along_every_plan_and_the_closed_loop():
    flat = vhip.Contact([0.35, 0.0, 0.0], half_sizes=(0.12, 0.06))
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([1.6, 0.0, 0.0])
    free = vhip.simulate(Stabilizer3D(flat, 0.8, LMIN, LMAX), com, comd, duration=3.0)
    assert free.came_to_rest and free.height_range[1] > 0.83  # the free plan rises more than 3 cm
    ctrl = Stabilizer3D(flat, 0.8, LMIN, LMAX, max_height=0.83)
    plans = []

    class Recorder(vhip.Controller):
        contact, gravity, limits = ctrl.contact, ctrl.gravity, ctrl.limits

        def compute(self, com, comd):
            out = ctrl.compute(com, comd)
            plans.append(out.height_range)
            return out

    result = vhip.simulate(Recorder(), com, comd, dt=0.03, duration=3.0)
    assert result.came_to_rest, result.failure
    assert max(h[1] for h in plans if h is not None) <= 0.83 + 1e-9
    assert result.height_range[1] <= 0.83 + 1e-3


def test_height_limit_when_no_plan_fits():
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer2D(foot, 0.8, LMIN, LMAX, max_height=0.801)
    with pytest.raises(vhip.NoSolutionFound) as info:
        ctrl.compute([0, 0, 0.8], [1.1, 0, 0.3])
    assert info.value.solution.status is vhip.SolutionStatus.HEIGHT_LIMIT
    assert "height limits [-, 0.801] m" in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "field", "match"),
    [
        ({"friction": 0.0}, "friction", "> 0"),
        ({"friction": float("nan")}, "friction", "NaN"),
        ({"friction": float("inf")}, "friction", "finite"),
        ({"max_height": 0.7}, "max_height", "target height 0.8"),
        ({"min_height": 0.9}, "min_height", "target height 0.8"),
        ({"mass": -1.0}, "mass", "> 0"),
        ({"cop_margin": 0.2}, "cop_margin", "mm"),
    ],
)
def test_bad_limits_name_the_field_and_the_bound(kwargs, field, match):
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    with pytest.raises(vhip.ProblemError, match=match) as info:
        Stabilizer3D(foot, 0.8, LMIN, LMAX, **kwargs)
    assert info.value.field == field


def test_fallback_returns_the_best_available_action(caplog):
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX, fallback=True, cop_margin=0.01, mass=40.0)
    with caplog.at_level("WARNING", logger="vhip"):
        out = ctrl.compute([0, 0, 0.8], [3.0, 0.0, 0.0])  # not capturable
        again = ctrl.compute([0, 0, 0.8], [3.0, 0.0, 0.0])
    assert out.fallback and "no capture solution" in out.fallback and out.status == "fallback"
    assert again.fallback and len([r for r in caplog.records if "fallback" in r.message]) == 1
    assert out.cop_margin == pytest.approx(0.01)  # on the shrunk polygon's front edge, braking hardest
    local = foot.local_coordinates(out.cop)
    assert local[0] == pytest.approx(0.12 - 0.01)
    assert LMIN <= out.lambda_i <= LMAX and np.all(np.isfinite(out.contact_force))
    with pytest.raises(vhip.NoSolutionFound):
        Stabilizer3D(foot, 0.8, LMIN, LMAX).compute([0, 0, 0.8], [3.0, 0.0, 0.0])
