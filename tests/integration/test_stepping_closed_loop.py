"""StepStabilizer in closed loop: rest exactly when the verdict says so, the swing-time limits, support
switches, CoP on the foot in contact and stiffness in bounds, walking a contact sequence."""

from __future__ import annotations

import numpy as np
import pytest

import vhip
from vhip.analysis import stepping as study

pytestmark = pytest.mark.integration

G = 9.81
KW = {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G}


def check_controls(result):
    """Every control keeps the CoP on the contact it names and lambda in bounds."""
    for k, cop in enumerate(result.cop):
        contact = result.contacts[result.contact_index[k]]
        assert contact.margin(cop) >= -1e-9
    assert np.all(result.lambda_i >= KW["lambda_min"] * (1 - 1e-12))
    assert np.all(result.lambda_i <= KW["lambda_max"] * (1 + 1e-12))


@pytest.mark.parametrize(
    ("name", "step_time", "low", "high"),
    [("B", 0.0, 0.40, 1.95), ("A", 0.0, 0.60, 2.80), ("B", 0.3, 0.30, 2.00)],
)
def test_sweep_rest_exactly_when_the_verdict_says_so(name, step_time, low, high):
    """The notes' two scenarios at 0.01 m/s, d = 0.30 (A) / 0.45 (B): 0 mismatches (B also with T = 0.3 s)."""
    distance = 0.45 if name == "B" else 0.30
    result = study.sweep(name, distance, step_time, study.speeds(low, high))
    assert result.mismatches.size == 0, result.mismatches
    assert result.verdict.any() and not result.verdict.all()
    assert result.cop_margin >= -1e-9


def touchdown_time(result):
    """Time [s] the support first switched: within a cycle (a Touchdown) or at a cycle's start."""
    if result.touchdowns:
        return result.touchdowns[0][0]
    return result.t[np.argmax(result.contact_index > 0)]


@pytest.mark.parametrize("step_time", [0.2, 0.3, 0.4])
def test_swing_time_limit_in_closed_loop(step_time):
    """B, d = 0.45: the closed-loop limit is the first-cycle limit, the touchdown not before the swing time.

    The foot lands within a cycle at the planned time (``Controls.touchdown``), so the comparison
    is the first-cycle verdict of the swing time itself (0.2 s is not a multiple of dt = 0.03 s).
    """
    first_cycle = study.verdict_range("B", 0.45, step_time, study.speeds(0.5, 1.5))[1]
    limit = study.closed_loop_limit("B", 0.45, step_time, first_cycle)
    assert limit == first_cycle
    result = study.run("B", 0.45, step_time, limit)
    assert study.came_to_rest(result)
    assert touchdown_time(result) >= step_time - 1e-9
    check_controls(result)


@pytest.mark.parametrize(("name", "distance", "step_time"), [("B", 0.60, 0.2), ("A", 0.45, 0.4)])
def test_finer_swing_grid_reaches_the_first_cycle_limit(name, distance, step_time):
    """Replanning on the grid of N alone loses swing time; the 2N grid brings the limit state to rest.

    At the first-cycle limit the swing replans at N = 10 fall short of the swing time left (the
    grid in s moves along the trajectory), the default ``swing_refinements`` finds a plan at N = 20;
    without it, holding the last plan found (``hold``) through those cycles lands too.
    """
    stance, target, com = study.scenario(name, distance)
    first_cycle = study.verdict_range(name, distance, step_time, study.speeds(1.3, 2.4))[1]

    def run(refinements, speed, hold=True):
        controller = vhip.StepStabilizer(
            stance, [target], min_step_time=step_time, dt=study.DT, swing_refinements=refinements,
            cop_margin=study.NOTES_COP_MARGIN, hold=hold, **KW,
        )  # fmt: skip
        grids = set()
        compute = controller.compute

        def traced(c, v):
            try:
                return compute(c, v)
            finally:
                grids.add(controller.swing_nb_steps)

        controller.compute = traced
        result = vhip.simulate(controller, com, [speed, 0, 0], dt=study.DT, duration=6.0, stop_at_rest=True)
        return result, grids, controller

    refined, grids, controller = run((2,), first_cycle)
    assert study.came_to_rest(refined) and grids == {10, 20} and controller.held_cycles == 0
    assert touchdown_time(refined) >= step_time - 1e-9
    check_controls(refined)
    # the cycle that moved to 2N planned twice: one entry per cycle, the sum of its plans
    cycles, plans = controller.cycle_plan_times, controller.plan_times
    assert 0 < len(cycles) < len(plans)
    assert sum(cycles) == pytest.approx(sum(plans), rel=1e-12)
    coarse, grids, controller = run((), first_cycle, hold=False)
    assert not study.came_to_rest(coarse) and grids == {10}
    # the failing cycle tried the committed foothold, then the other footholds
    assert len(controller.cycle_plan_times) == len(controller.plan_times) - 1
    # without the finer grid, holding the last plan found through the cycles with none also lands
    held, grids, controller = run((), first_cycle)
    assert study.came_to_rest(held) and grids == {10} and controller.held_cycles > 0
    assert touchdown_time(held) >= step_time - 1e-9
    check_controls(held)
    too_fast, _, _ = run((2,), round(first_cycle + 0.01, 2))  # the step is decided on the grid of N
    assert not study.came_to_rest(too_fast)


@pytest.mark.parametrize(("distance", "step_time"), [(0.45, 0.3), (0.60, 0.2)])
def test_cheapest_binding_profile_reaches_the_same_limit(distance, step_time):
    """binding_profile="cheapest" (plan_step's SQP profile, no time in hand) brings to rest the same
    largest speed as the default latest-step profile, the touchdown not before the swing time, and
    the first cycle above it fails (docs/notes/experiments/binding_profile_probe.py has all seven cells)."""
    first_cycle = study.verdict_range("B", distance, step_time, study.speeds(0.5, 1.6))[1]
    result = study.run("B", distance, step_time, first_cycle, binding_profile="cheapest")
    assert study.came_to_rest(result)
    assert touchdown_time(result) >= step_time - 1e-9
    check_controls(result)
    assert not study.came_to_rest(study.run("B", distance, step_time, round(first_cycle + 0.01, 2),
                                            binding_profile="cheapest"))  # fmt: skip


def test_binding_profile_is_checked():
    stance, target, _ = study.scenario("B", 0.45)
    with pytest.raises(vhip.ProblemError, match="binding_profile"):
        vhip.StepStabilizer(stance, [target], min_step_time=0.3, binding_profile="fastest", **study.LIMITS)


def test_touchdown_within_a_cycle():
    """T = 0.2 s with dt = 0.03 s: the foot lands between two cycles, at or after 0.2 s, once."""
    result = study.run("B", 0.45, 0.2, 0.8)
    assert study.came_to_rest(result) and len(result.touchdowns) == 1
    time, index, cop = result.touchdowns[0]
    k = int(np.floor(time / study.DT))
    assert 0.2 - 1e-9 <= time < 0.24 and time % study.DT > 1e-6  # not on a cycle boundary
    assert result.contact_index[k] == 0 and result.contact_index[k + 1] == index == 1
    landing = result.contacts[index]
    assert np.allclose(cop, landing.position) and landing.margin(cop) >= -1e-9
    # the CoM of the next cycle is the exact pendulum under the two CoPs of cycle k
    stance_cop, lam = result.cop[k], result.lambda_i[k]
    c, v = vhip.integrate(result.com[k], result.comd[k], stance_cop, lam, time - result.t[k])
    c, v = vhip.integrate(c, v, landing.position, lam, result.t[k] + study.DT - time)
    assert np.allclose(c, result.com[k + 1], atol=1e-12) and np.allclose(v, result.comd[k + 1], atol=1e-12)


def test_in_place_when_possible_then_step():
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0, 0], half_sizes=(0.12, 0.06))
    controller = vhip.StepStabilizer(stance, [target], min_step_time=0.2, **KW)
    slow = vhip.simulate(controller, [0, 0, 0.8], [0.3, 0, 0], duration=4.0)
    assert slow.came_to_rest and set(slow.contact_index) == {0}
    controller.reset()
    fast = vhip.simulate(controller, [0, 0, 0.8], [1.0, 0, 0], duration=4.0)
    assert fast.came_to_rest and fast.contact_index[-1] == 1 and controller.steps == 1
    check_controls(fast)


def test_push_then_step_to_the_best_candidate():
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    candidates = [
        vhip.Contact([x, y, 0], half_sizes=(0.12, 0.06)) for x in (0.3, 0.45) for y in (-0.15, 0.15)
    ]
    controller = vhip.StepStabilizer(stance, candidates, min_step_time=0.2, **KW)
    result = vhip.simulate(controller, [0, 0, 0.8], [0, 0, 0], duration=5.0, pushes=[(0.5, [1.0, 0.3, 0])])
    assert result.came_to_rest and result.failure is None
    assert result.final_contact in candidates and result.final_contact.position[1] > 0
    check_controls(result)


def test_walk_a_contact_sequence():
    feet = [vhip.Contact([0.3 * k, 0.1 * (-1) ** k, 0], half_sizes=(0.12, 0.06)) for k in range(5)]
    controller = vhip.StepStabilizer(feet[0], feet[1:], sequence=True, min_step_time=0.3, **KW)
    result = vhip.simulate(controller, [0, 0.1, 0.8], [0, 0, 0], duration=8.0)
    assert result.failure is None and result.came_to_rest
    assert controller.steps == 4 and result.final_contact is feet[-1]
    check_controls(result)


def test_no_step_found_is_a_failure_not_a_crash():
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.3, 0, 0], half_sizes=(0.12, 0.06))
    controller = vhip.StepStabilizer(stance, [target], **KW)
    result = vhip.simulate(controller, [0, 0, 0.8], [3.0, 0, 0], duration=1.0)
    assert result.failure is not None and "too_fast" in result.failure


@pytest.mark.parametrize("name", ["regular", "elliptic"])
def test_walk_the_capture_walkgen_staircases(name):
    row = study.walk_staircase(name, min_step_time=0.3)
    assert row["success"], row["failure"]
    assert row["steps"] == row["contacts"] - 1
    assert row["cop_margin"] >= -1e-9
    assert (
        KW["lambda_min"] * (1 - 1e-12)
        <= row["lambda_min"]
        <= row["lambda_max"]
        <= KW["lambda_max"] * (1 + 1e-12)
    )
    check_controls(row["result"])
    # a touchdown at a cycle's start plans the next step within the same cycle: counted once
    cycles, plans = row["controller"].cycle_plan_times, row["controller"].plan_times
    assert 0 < len(cycles) <= len(plans)
    assert sum(cycles) == pytest.approx(sum(plans), rel=1e-12)


def test_plan_time_histories_keep_the_latest(monkeypatch):
    """A controller that runs for hours keeps the latest TIMES_KEPT plan times, not all of them."""
    from vhip.stepping import controller as module

    monkeypatch.setattr(module, "TIMES_KEPT", 3)
    stance, target, com = study.scenario("B", 0.45)
    controller = vhip.StepStabilizer(stance, [target], min_step_time=0.3, dt=study.DT, **KW)
    vhip.simulate(controller, com, [0.9, 0, 0], dt=study.DT, duration=6.0, stop_at_rest=True)
    assert controller.steps == 1
    assert len(controller.plan_times) == len(controller.cycle_plan_times) == 3  # of 11 plans
    assert controller.cycle_plan_times[-1] == controller.plan_times[-1]  # one plan per cycle here
