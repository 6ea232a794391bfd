"""Closed-loop runs of the Section V sampler and of the default scenario."""

from __future__ import annotations

import numpy as np
import pytest

import vhip
from vhip.control import Stabilizer2D, Stabilizer3D
from vhip.scenarios import push_recovery, sample_state
from vhip.simulation import Push, simulate

pytestmark = pytest.mark.integration

G = 9.81
LMIN, LMAX = 0.1 * G, 2 * G


@pytest.mark.parametrize("cls", [Stabilizer2D, Stabilizer3D])
def test_section_v_sampler_runs_come_to_rest_within_bounds(cls):
    rng = np.random.default_rng(2018)
    for _ in range(12):
        state = sample_state(rng, gravity=G)
        ctrl = cls(state.contact, 0.8, LMIN, LMAX)
        # the paper's protocol: runs end within 2 mm of the rest point
        result = simulate(ctrl, state.com, state.comd, dt=0.03, duration=6.0, stop_at_rest=True)
        m = result.metrics
        assert m["came_to_rest"], m["failure"]
        assert m["lambda_within_bounds"]
        assert np.all(result.lambda_i >= LMIN - 1e-9) and np.all(result.lambda_i <= LMAX + 1e-9)
        assert m["cop_margin"] >= -1e-9
        assert np.all(np.isfinite(result.cop)) and np.all(np.isfinite(result.lambda_i))


def test_3d_stays_at_rest_after_converging():
    state = sample_state(np.random.default_rng(7), gravity=G)
    ctrl = Stabilizer3D(state.contact, 0.8, LMIN, LMAX)
    result = simulate(ctrl, state.com, state.comd, dt=0.03, duration=8.0)
    assert result.failure is None and result.came_to_rest
    assert result.distance_to_rest[-1] < 1e-4


def test_default_scenario_recovers_with_height_variation():
    sc = push_recovery(gravity=G)
    ctrl = Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds)
    result = simulate(ctrl, sc.com, sc.comd, dt=0.03, duration=4.0)
    m = result.metrics
    assert np.isclose(np.linalg.norm(sc.comd), 1.4, atol=0.02)
    assert m["came_to_rest"] and m["time_to_rest"] < 3.5
    assert 0.05 < m["height_variation"] < 0.2
    assert m["cop_margin"] >= -1e-9


def test_pushes_are_velocity_impulses():
    contact = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(contact, 0.8, LMIN, LMAX)
    com, comd = np.array([0.0, 0.0, 0.8]), np.zeros(3)
    quiet = simulate(ctrl, com, comd, dt=0.03, duration=1.0)
    assert quiet.came_to_rest and quiet.status.count("rest") == len(quiet.t)
    pushed = simulate(ctrl, com, comd, dt=0.03, duration=4.0, pushes=[Push(0.5, (0.06, 0.02, 0.0))])
    assert pushed.came_to_rest and pushed.time_to_rest > 0.5
    k = int(np.searchsorted(pushed.t, 0.5))
    assert np.linalg.norm(pushed.comd[k + 1]) > 0.03  # moving after the push
    # a push within a cycle is applied at its exact time
    mid = simulate(ctrl, com, comd, dt=0.1, duration=0.2, pushes=[Push(0.05, (0.2, 0.0, 0.0))])
    expected = vhip.integrate(com, np.array([0.2, 0.0, 0.0]), contact.position, G / 0.8, 0.05, G)
    assert np.allclose(mid.com[1], expected[0], atol=1e-14)
    assert np.allclose(mid.comd[1], expected[1], atol=1e-14)


def test_failure_is_recorded_not_raised():
    contact = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(contact, 0.8, LMIN, LMAX)
    result = simulate(ctrl, [0, 0, 0.8], [5.0, 0.0, -2.0], duration=1.0)
    assert result.failure and "no capture solution" in result.failure
    assert not result.came_to_rest and result.time_to_rest is None


def test_result_json_roundtrip(tmp_path):
    sc = push_recovery(gravity=G)
    ctrl = Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds)
    result = simulate(ctrl, sc.com, sc.comd, duration=0.3)
    path = tmp_path / "run.json"
    result.save_json(str(path))
    import json

    data = json.loads(path.read_text())
    assert len(data["t"]) == len(result.t) and data["metrics"]["cycles"] == len(result.t)


def test_simulate_rejects_bad_arguments():
    contact = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(contact, 0.8, LMIN, LMAX)
    with pytest.raises(ValueError, match="dt"):
        simulate(ctrl, [0, 0, 0.8], [1, 0, 0], dt=0.0)
    with pytest.raises(vhip.StateError):
        simulate(ctrl, [0, 0, np.nan], [1, 0, 0])


def test_pushes_as_pairs_and_bad_pushes():
    contact = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(contact, 0.8, LMIN, LMAX)
    com = np.array([0.0, 0.0, 0.8])
    a = simulate(ctrl, com, np.zeros(3), duration=1.0, pushes=[(0.3, (0.05, 0.0, 0.0))])
    b = simulate(ctrl, com, np.zeros(3), duration=1.0, pushes=[Push(0.3, (0.05, 0.0, 0.0))])
    assert np.allclose(a.com, b.com)
    with pytest.raises(vhip.ProblemError, match="pushes"):
        simulate(ctrl, com, np.zeros(3), pushes=[(0.3, (0.05,))])
    assert a.first_time_at_rest == 0.0  # at rest before the push
    assert a.time_to_rest is None or a.time_to_rest > 0.3


class _Lander(vhip.Controller):
    """Holds a CoP on ``stance``, and in cycle ``when`` lands on ``landing`` ``offset`` s into the cycle."""

    def __init__(self, stance, landing, when, offset, lam=12.0):
        self.contact, self.landing, self.when, self.offset, self.lam = stance, landing, when, offset, lam
        self.gravity = 9.81
        self.limits = vhip.ControllerLimits(lambda_min=1.0, lambda_max=20.0, target_height_range=(0.8, 0.8))
        self.cycle = 0

    def compute(self, com, comd):
        from vhip.control import Touchdown

        touchdown = None
        if self.cycle == self.when:
            touchdown = Touchdown(self.offset, self.landing, self.landing.position.copy())
        contact = self.contact
        self.cycle += 1
        controls = vhip.Controls(
            cop=contact.position, lambda_i=self.lam, omega_i=3.5, com=com, contact=contact,
            gravity=self.gravity, touchdown=touchdown,
        )  # fmt: skip
        if touchdown is not None:
            self.contact = self.landing
        return controls


def test_touchdown_within_a_cycle_splits_the_integration():
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    landing = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = _Lander(stance, landing, when=2, offset=0.01)
    result = vhip.simulate(ctrl, [0.0, 0.0, 0.8], [0.5, 0.0, 0.0], dt=0.03, duration=0.12)
    assert result.failure is None
    assert result.contact_index.tolist() == [0, 0, 0, 1]
    assert len(result.touchdowns) == 1 and result.touchdowns[0][:2] == pytest.approx((0.07, 1))
    assert result.support_switch_times == pytest.approx([0.07])
    c, v = vhip.integrate(result.com[2], result.comd[2], stance.position, 12.0, 0.01)
    c, v = vhip.integrate(c, v, landing.position, 12.0, 0.02)
    assert np.allclose(c, result.com[3], atol=1e-14) and np.allclose(v, result.comd[3], atol=1e-14)
    coms, cops, _ = result.states_at(np.array([0.065, 0.075, 0.09]))
    assert np.allclose(cops[0], stance.position) and np.allclose(cops[1], landing.position)
    assert np.allclose(coms[2], result.com[3], atol=1e-14)
    assert result.to_dict()["touchdowns"][0]["contact_index"] == 1
    assert result.to_dict()["support_switch_times"] == pytest.approx([0.07])


@pytest.mark.parametrize("offset", [0.0, 0.03, 0.5, float("nan")])
def test_touchdown_outside_the_cycle_ends_the_run(offset):
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    landing = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    result = vhip.simulate(_Lander(stance, landing, 1, offset), [0, 0, 0.8], [0.5, 0, 0], duration=0.12)
    assert result.failure is not None and "touchdown" in result.failure
    assert len(result.t) == 1  # the cycle before it


@pytest.mark.parametrize(
    ("touchdown", "field"),
    [
        (5, "touchdown"),
        (("t", None, None), "touchdown"),
        ("time", "touchdown.time"),
        ("contact", "touchdown.contact"),
        ("cop", "touchdown.cop"),
        ("off the foot", "touchdown.cop"),
        ("above the foot", "touchdown.cop"),
    ],
)
def test_controls_reject_a_bad_touchdown(touchdown, field):
    from vhip.control import Touchdown

    foot = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    bad = {
        "time": Touchdown(-0.01, foot, [0.0, 0.0, 0.0]),
        "contact": Touchdown(0.01, "foot", [0.0, 0.0, 0.0]),
        "cop": Touchdown(0.01, foot, [0.0, "x", 0.0]),
        "off the foot": Touchdown(0.01, foot, [0.5, 0.0, 0.0]),
        "above the foot": Touchdown(0.01, foot, [0.0, 0.0, 0.1]),
    }.get(touchdown, touchdown)
    with pytest.raises(vhip.ProblemError) as info:
        vhip.Controls(cop=[0, 0, 0], lambda_i=9.81, omega_i=3.5, com=[0, 0, 0.8], contact=foot, gravity=9.81,
                      touchdown=bad)  # fmt: skip
    assert info.value.field == field


def test_touchdown_in_the_last_cycle_moves_the_rest_point():
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    landing = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    result = vhip.simulate(_Lander(stance, landing, 3, 0.01), [0, 0, 0.8], [0.5, 0, 0], duration=0.12)
    assert result.contact_index.tolist() == [0, 0, 0, 0] and len(result.touchdowns) == 1
    assert result.final_contact is landing
    assert np.allclose(result.rest_point, [0.3, 0.0, 0.8])
    assert result.support_switch_times == pytest.approx([0.1])


def test_touchdown_just_before_a_cycle_boundary_counts_once():
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    landing = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    result = vhip.simulate(_Lander(stance, landing, 1, 0.03 - 1e-15), [0, 0, 0.8], [0.5, 0, 0], duration=0.12)
    assert result.support_switch_times.size == 1


def test_states_at_rejects_bad_times():
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    landing = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    result = vhip.simulate(_Lander(stance, landing, 1, 0.01), [0, 0, 0.8], [0.5, 0, 0], duration=0.12)
    for bad in ([np.nan], ["a"], None, "0.1"):
        with pytest.raises(vhip.ProblemError) as info:
            result.states_at(bad)
        assert info.value.field == "times"
    empty = vhip.simulate(_Lander(stance, landing, 1, 0.01), [0, 0, 0.8], [0.5, 0, 0], duration=0.0)
    with pytest.raises(vhip.ProblemError, match="no control cycle"):
        empty.states_at([0.0])


def test_overflow_in_a_touchdown_cycle_drops_its_landing():
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    landing = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = _Lander(stance, landing, 0, 10.0, lam=1e4)
    result = vhip.simulate(ctrl, [0, 0, 0.8], [0.5, 0, 0], dt=1000.0, duration=1000.0)
    assert result.failure is not None and "overflowed" in result.failure
    assert result.touchdowns == [] and result.contacts == [stance]
