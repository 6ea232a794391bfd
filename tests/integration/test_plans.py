"""Plans in time (Appendix B): convergent manifold at s_1 and open-loop playback."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import vhip
from vhip.control import Controller, Controls, Stabilizer2D, Stabilizer3D
from vhip.control.plan import (
    Plan,
    convergent_manifold_residuals,
    cop_fraction,
    plan_from_solution,
    plan_stabilizer,
    plan_trajectory,
)
from vhip.scenarios import push_recovery, sample_state
from vhip.simulation import simulate

pytestmark = pytest.mark.integration

G = 9.81
LMIN, LMAX = 0.1 * G, 2 * G


def _grid(solution: vhip.CaptureSolution, tail: float = 1.0, count: int = 121) -> np.ndarray:
    t1 = solution.switch_times[-1]
    return np.union1d(np.linspace(0.0, t1 + tail, count), solution.switch_times)


def _states_2d() -> list[tuple[Stabilizer2D, np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(3)
    cases = []
    for _ in range(4):
        state = sample_state(rng, gravity=G)
        cases.append((Stabilizer2D(state.contact, 0.8, LMIN, LMAX), state.com, state.comd))
    return cases


def _states_3d() -> list[tuple[Stabilizer3D, np.ndarray, np.ndarray]]:
    sc = push_recovery(gravity=G)
    cases = [(Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds), sc.com, sc.comd)]
    rng = np.random.default_rng(5)
    for k in (1.5, 2.0, 3.0):
        state = sample_state(rng, gravity=G)
        e_x = state.comd[:2] / np.linalg.norm(state.comd[:2])
        lateral = 0.05 * np.array([-e_x[1], e_x[0], 0.0])
        ctrl = Stabilizer3D(state.contact, 0.8, LMIN, LMAX, cop_gain=k)
        cases.append((ctrl, state.com, state.comd + lateral))
    return cases


def test_plan_from_solution_follows_appendix_b():
    sc = push_recovery(gravity=G)
    ctrl = Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds)
    sol = ctrl.compute(sc.com, sc.comd).solution
    plan = plan_from_solution(sol, _grid(sol))
    assert isinstance(plan, Plan) and plan.com is None
    assert plan.s[0] == pytest.approx(1.0)
    assert plan.omega[0] == pytest.approx(sol.omega_i)
    assert plan.lambda_[0] == pytest.approx(sol.lambda_i)
    # s reaches s_j at the switch times, then decays like the LIPM
    at_switch = np.searchsorted(plan.t, sol.switch_times)
    assert np.allclose(plan.s[at_switch], sol.problem.s[::-1][:-1], atol=1e-12)
    assert np.all(np.diff(plan.s) <= 0.0)
    assert np.allclose(plan.omega[plan.t >= sol.switch_times[-1]], np.sqrt(G / 0.8), atol=1e-9)
    # s_dot = -omega s, checked by finite differences away from switches
    h = 1e-6
    t = np.array([0.1, 0.5, 0.95])
    sdot = (sol.s_from_t(t + h) - sol.s_from_t(t - h)) / (2 * h)
    assert np.allclose(sdot, -sol.omega_from_t(t) * sol.s_from_t(t), rtol=1e-6)
    with pytest.raises(ValueError):
        plan_from_solution(sol, [-1.0, 0.0])


@pytest.mark.parametrize("case", range(4))
def test_2d_plan_lands_on_convergent_manifold(case):
    ctrl, com, comd = _states_2d()[case]
    controls, plan = plan_stabilizer(ctrl, com, comd, np.zeros(1))
    sol = controls.solution
    controls, plan = plan_stabilizer(ctrl, com, comd, _grid(sol))
    res = convergent_manifold_residuals(plan, sol, ctrl.contact)
    for value in res.values():
        assert np.max(np.abs(value)) < 1e-6, res
    # fixed CoP: x(t) = s(t) x_i exactly, y = 0, CoP at the contact point
    local = plan.local(plan.com)
    assert np.allclose(local[:, 0], plan.s * local[0, 0], atol=1e-9)
    assert np.allclose(local[:, 1], 0.0, atol=1e-9)
    assert np.allclose(plan.cop, ctrl.contact.position)


@pytest.mark.parametrize("case", range(4))
def test_3d_plan_lands_on_convergent_manifold(case):
    ctrl, com, comd = _states_3d()[case]
    sol = ctrl.compute(com, comd).solution
    controls, plan = plan_stabilizer(ctrl, com, comd, _grid(sol))
    res = convergent_manifold_residuals(plan, sol, ctrl.contact)
    for value in res.values():
        assert np.max(np.abs(value)) < 1e-6, res
    # the CoP path starts at the controls, stays in the polygon, on the surface
    assert np.allclose(plan.cop[0], controls.cop)
    assert all(ctrl.contact.margin(r) >= -1e-9 for r in plan.cop)
    assert np.allclose((plan.cop - ctrl.contact.position) @ ctrl.contact.normal, 0.0, atol=1e-12)
    # capture-point law p = k (cbar + cbar_dot / omega) all along the plan
    horizontal = plan.frame[:2]
    cbar = (plan.com - ctrl.contact.position) @ horizontal.T
    cbar_d = plan.comd @ horizontal.T
    p = (plan.cop - ctrl.contact.position) @ horizontal.T
    assert np.allclose(p, ctrl.cop_gain * (cbar + cbar_d / plan.omega[:, None]), atol=1e-6)


def test_3d_plan_matches_fine_zero_order_hold_substeps():
    """Independent check of the quadrature: midpoint-CoP substeps of vhip.integrate converge to it."""
    ctrl, com, comd = _states_3d()[0]
    sol = ctrl.compute(com, comd).solution
    controls, plan = plan_stabilizer(ctrl, com, comd, _grid(sol))
    switches = sol.switch_times
    offset = controls.cop - ctrl.contact.position
    c, v = com.copy(), comd.copy()
    for a, b in itertools.pairwise(switches):
        steps = int(np.ceil((b - a) / 2.5e-4))
        h = (b - a) / steps
        lam = float(sol.lambda_from_t(0.5 * (a + b)))
        mids = a + h * (np.arange(steps) + 0.5)
        cops = ctrl.contact.position + cop_fraction(sol, mids, ctrl.cop_gain)[:, None] * offset
        for r in cops:
            c, v = vhip.integrate(c, v, r, lam, h, G)
    i = np.searchsorted(plan.t, switches[-1])
    assert np.max(np.abs(c - plan.com[i])) < 1e-6
    assert np.max(np.abs(v - plan.comd[i])) < 1e-6


class _Replay(Controller):
    """Open-loop controller: replays a plan's lambda(t) and CoP(t), averaged over each cycle."""

    def __init__(self, ctrl: Stabilizer2D | Stabilizer3D, controls, dt: float) -> None:
        self.contact = ctrl.contact
        self.gravity = ctrl.gravity
        self.limits = ctrl.limits
        self.sol = controls.solution
        self.cop_i = controls.cop
        self.k = getattr(ctrl, "cop_gain", None)
        self.dt = dt
        self.cycle = 0

    def compute(self, com, comd) -> Controls:
        a = self.cycle * self.dt
        b = a + self.dt
        self.cycle += 1
        sw = self.sol.switch_times
        pts = np.union1d([a, b], sw[(sw > a) & (sw < b)])
        lam = float(np.sum(self.sol.lambda_from_t(0.5 * (pts[1:] + pts[:-1])) * np.diff(pts)) / self.dt)
        if self.k is None:
            cop = self.cop_i
        else:
            u = a + self.dt * (np.arange(32) + 0.5) / 32
            f = cop_fraction(self.sol, u, self.k).mean()
            cop = self.contact.position + f * (self.cop_i - self.contact.position)
        return Controls(
            cop=cop,
            lambda_i=lam,
            omega_i=float(self.sol.omega_from_t(a)),
            com=com,
            contact=self.contact,
            gravity=self.gravity,
        )


@pytest.mark.parametrize("dim", ["2d", "3d"])
def test_plan_matches_simulator_open_loop_playback(dim):
    ctrl, com, comd = (_states_2d() if dim == "2d" else _states_3d())[0]
    errors = []
    for dt in (0.004, 0.002):
        controls = ctrl.compute(com, comd)
        duration = controls.solution.switch_times[-1] + 0.5
        result = simulate(_Replay(ctrl, controls, dt), com, comd, dt=dt, duration=duration)
        assert result.failure is None
        times = np.append(result.t, result.final_time)
        plan = plan_trajectory(controls, com, comd, times, G, getattr(ctrl, "cop_gain", None), ctrl.contact)
        assert np.allclose(plan.lambda_[:-1], result.lambda_i, atol=LMAX)  # same sequence, sanity
        errors.append(np.max(np.abs(plan.com - result.com)))
    # cycle-averaged playback is second order in dt: error / 4 when dt / 2, within 0.1 mm at 2 ms
    assert errors[1] < 1e-4 and errors[1] < 0.35 * errors[0] + 1e-12, errors


def test_rest_controls_give_a_static_plan():
    contact = vhip.Contact([0.1, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(contact, 0.8, LMIN, LMAX)
    com = contact.position + np.array([0.0, 0.0, 0.8])
    controls, plan = plan_stabilizer(ctrl, com, np.zeros(3), np.linspace(0.0, 2.0, 11))
    assert controls.at_rest
    assert np.allclose(plan.com, com, atol=1e-12) and np.allclose(plan.comd, 0.0, atol=1e-12)
    assert np.allclose(plan.lambda_, G / 0.8)


def test_bad_arguments_raise_plan_errors():
    ctrl, com, comd = _states_3d()[0]
    controls = ctrl.compute(com, comd)
    with pytest.raises(vhip.PlanError, match="cop_gain"):
        plan_trajectory(controls, com, comd, [0.0, 1.0], G, cop_gain=0.5, contact=ctrl.contact)
    with pytest.raises(vhip.PlanError, match="times"):
        plan_trajectory(controls, com, comd, [1.0, 0.5], G, cop_gain=2.0, contact=ctrl.contact)
    with pytest.raises(vhip.PlanError, match="times"):
        plan_trajectory(controls, com, comd, [np.nan], G, cop_gain=2.0, contact=ctrl.contact)
