"""plan_step: foothold choice, step time and its range, takeoff CoP, swing-time limit, statuses, bad input."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from helpers import FOOT, STEP_LIMITS, foot

import vhip
from vhip.stepping.plan import StepStatus, plan_step

KW = STEP_LIMITS


def test_plan_found_with_consistent_fields():
    stance, near, far = foot(0.0), foot(0.3), foot(0.45)
    plan = plan_step(stance, [near, far], [0, 0, 0.8], [1.0, 0, 0], **KW)
    assert plan.found and plan.status is StepStatus.OPTIMAL
    assert plan.contact in (near, far) and plan.index in (0, 1)
    lo, hi = plan.step_time_range
    assert lo - 1e-12 <= plan.step_time <= hi + 1e-12
    assert stance.margin(plan.cop_takeoff) >= -1e-9
    assert np.allclose(plan.cop_landing, plan.contact.position)
    assert KW["lambda_min"] - 1e-9 <= plan.lambda_i <= KW["lambda_max"] + 1e-9
    assert plan.solution.found and plan.cost == pytest.approx(plan.solution.cost)
    assert plan.solve_time > 0.0 and plan.statuses == ("optimal", "optimal")


def test_minimum_step_time_is_respected():
    stance, target = foot(0.0), foot(0.45)
    for v in (0.6, 0.8, 0.9, 0.95):
        plan = plan_step(stance, [target], [0, 0, 0.8], [v, 0, 0], min_step_time=0.3, **KW)
        assert plan.found, v
        assert plan.step_time >= 0.3 - 1e-9
        assert stance.margin(plan.cop_takeoff) >= -1e-9


def test_binding_swing_time_gives_a_feasible_plan():
    plan = plan_step(foot(0.0), [foot(0.45)], [0, 0, 0.8], [0.9, 0, 0], min_step_time=0.3, **KW)
    assert plan.status is StepStatus.FEASIBLE
    assert plan.step_time == pytest.approx(0.3, abs=1e-6)


def test_too_fast_and_swing_time_statuses():
    stance = foot(0.0)
    plan = plan_step(stance, [foot(0.45)], [0, 0, 0.8], [2.5, 0, 0], **KW)
    assert not plan.found and plan.status is StepStatus.TOO_FAST and "foothold" in plan.message
    plan = plan_step(stance, [foot(0.45)], [0, 0, 0.8], [1.5, 0, 0], min_step_time=0.3, **KW)
    assert not plan.found and plan.status is StepStatus.SWING_TIME_TOO_LONG
    assert 0.0 < plan.step_time_range[1] < 0.3 and "swing time" in plan.message


@pytest.mark.parametrize(
    ("target", "comd", "capture_point", "advice"),
    [
        (foot(0.45), [3.0, 0, 0], "(0.86, 0.00)", "nearer the capture point"),  # beyond the foothold
        (foot(0.45), [-1.2, 0, 0], "(-0.34, 0.00)", "nearer the capture point"),  # behind the stance
        (foot(0.45, z=50.0), [1.2, 0, 0], "(0.34, 0.00)", "a lower foothold"),  # above the CoM
    ],
)
def test_too_fast_message_points_to_the_capture_point(target, comd, capture_point, advice):
    """The hint names where to step (the linear pendulum's capture point, omega = sqrt(g / 0.8))."""
    plan = plan_step(foot(0.0), [target], [0, 0, 0.8], comd, **KW)
    assert plan.status is StepStatus.TOO_FAST
    assert f"capture point (linear pendulum) is at {capture_point} m" in plan.message
    assert advice in plan.message and "farther" not in plan.message


def test_criteria_choose_differently():
    stance, near, far = foot(0.0), foot(0.3), foot(0.6)
    com, comd = [0, 0, 0.8], [0.9, 0, 0]
    nearest = plan_step(stance, [far, near], com, comd, criterion="nearest", **KW)
    assert nearest.contact is near
    latest = plan_step(stance, [far, near], com, comd, criterion="latest", **KW)
    assert latest.step_time_range[1] >= nearest.step_time_range[1] - 1e-12


def test_stairs_plan():
    plan = plan_step(foot(0.0), [foot(0.3, z=0.15)], [0, 0, 0.8], [1.0, 0, 0], **KW)
    assert plan.found
    lo, hi = plan.step_time_range
    assert lo == pytest.approx(hi) and plan.step_time == pytest.approx(lo)


def test_trajectory_comes_to_rest_above_the_landing_point():
    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0, 0, 0.8]), np.array([1.2, 0, 0])
    plan = plan_step(stance, [target], com, comd, **KW)
    t_end = float(plan.solution.switch_times[-1]) + plan.step_time + 1.0
    traj = plan.trajectory(com, comd, np.linspace(0.0, t_end, 50))
    assert np.allclose(traj["com"][-1], target.position + np.array([0, 0, 0.8]), atol=2e-3)
    assert traj["support"][0] == 0.0 and traj["support"][-1] == 1.0


@pytest.mark.parametrize(("speed", "step_time"), [(1.2, 0.0), (0.9, 0.3), (1.8, 0.0)])
def test_trajectory_stays_at_rest_over_long_horizons(speed, step_time):
    """After the last switch the trajectory is the convergent closed form: at 40 s it is at rest, where
    the open-loop integration had amplified rounding to 2e6 m at 15 s (and raised at 20 s)."""
    from vhip.model.pendulum import integrate

    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0, 0, 0.8]), np.array([speed, 0, 0])
    plan = plan_step(stance, [target], com, comd, min_step_time=step_time, **KW)
    rest = target.position + np.array([0, 0, 0.8])
    times = np.linspace(0.0, 40.0, 4001)
    traj = plan.trajectory(com, comd, times)
    assert np.abs(traj["com"][-1] - rest).max() < 1e-12 and np.abs(traj["comd"][-1]).max() < 1e-12
    last = max(float(plan.solution.switch_times[-1]), plan.step_time)
    gap = np.linalg.norm(traj["com"] - rest, axis=1)
    assert np.all(np.diff(gap[times > last]) <= 1e-15) and np.all(gap[times > 10.0] < 1e-9)
    # before the tail it is the exact integration, and the tail continues it smoothly
    k = int(np.searchsorted(times, last)) + 10
    c, v = com.astype(float), comd.astype(float)
    for cop, lam, t0, t1 in _pieces(plan, times[k]):
        c, v = integrate(c, v, cop, lam, t1 - t0, plan.solution.problem.gravity)
    assert np.allclose(traj["com"][k], c, atol=1e-9) and np.allclose(traj["comd"][k], v, atol=1e-8)
    # a state the plan does not bring to rest is integrated as it is: it diverges
    off = plan.trajectory(com, comd + np.array([0.05, 0.0, 0.0]), np.linspace(0.0, 6.0, 61))
    assert np.linalg.norm(off["com"][-1] - rest) > 1.0
    with pytest.raises(vhip.PlanError, match="does not bring this state to rest"):
        plan.trajectory(com, comd + np.array([0.05, 0.0, 0.0]), [0.0, 10.0, 30.0])
    with pytest.raises(vhip.PlanError, match="does not bring this state to rest"):
        plan.trajectory(com, comd + np.array([0.05, 0.0, 0.0]), [0.0, 15.0])
    with pytest.raises(vhip.StateError, match="above the stance"):
        plan.leg_lengths([0.0, 0.0, -0.8], comd)


def _pieces(plan, t_end):
    """(CoP, stiffness, start, end) of the plan's constant pieces up to ``t_end`` [s]."""
    switches = list(plan.solution.switch_times)
    lambdas = plan.solution.lambdas
    n = len(lambdas)
    marks = sorted({0.0, plan.step_time, t_end, *[t for t in switches if t < t_end]})
    marks = [m for m in marks if m <= t_end]
    for t0, t1 in itertools.pairwise(marks):
        k = max(i for i, t in enumerate(switches) if t <= t0)
        cop = plan.cop_takeoff if t0 < plan.step_time else plan.cop_landing
        yield cop, float(lambdas[n - 1 - k]), t0, t1


def test_grid_of_candidates():
    from vhip.stepping.maps import FootholdGrid

    grid = FootholdGrid(x=np.linspace(0.3, 0.6, 4), y=np.linspace(-0.2, 0.2, 3), half_sizes=FOOT)
    plan = plan_step(foot(0.0), grid, [0, 0, 0.8], [1.0, 0, 0], **KW)
    assert plan.found and len(plan.statuses) == 12


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"candidates": []}, "candidates"),
        ({"candidates": ["foot"]}, "candidates"),
        ({"candidates": [foot(0.45), "foot"]}, "candidates[1]"),
        ({"candidates": "foot"}, "candidates"),
        ({"candidates": [foot(0.05)]}, "candidates"),
        ({"min_step_time": -1.0}, "min_step_time"),
        ({"min_step_time": math.inf}, "min_step_time"),
        ({"criterion": "best"}, "criterion"),
    ],
)
def test_bad_input(kwargs, field):
    args = {"stance": foot(0.0), "candidates": [foot(0.45)], "com": [0, 0, 0.8], "comd": [1, 0, 0], **KW}
    args.update(kwargs)
    with pytest.raises(vhip.ProblemError) as err:
        plan_step(**args)
    assert err.value.field == field


def test_a_state_that_needs_no_step_gets_a_plan_that_never_steps():
    """Slow enough to stop on the stance foot: the cheapest plan keeps the CoP there (alpha 0, step time
    inf), also where rounding left a switch value of 1e-16 (a step 10 s later, whose trajectory diverged
    before it), and its trajectory comes to rest on the stance foot."""
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    for target, com, comd in (
        (
            vhip.Contact([0.572, 0.105, 0.0], half_sizes=(0.12, 0.06)),
            [-0.019, -0.021, 0.777],
            [0.356, -0.154, 0.069],
        ),
        (
            vhip.Contact.from_rpy([0.539, 0.033, 0.0], (0.0, 0.0867, 0.0), half_sizes=(0.12, 0.06)),
            [-0.042, 0.009, 0.783],
            [0.566, 0.206, -0.204],
        ),
    ):
        plan = plan_step(stance, [target], com, comd, min_step_time=0.2, **KW)
        assert plan.found and plan.alpha == 0.0 and plan.step_time == math.inf
        assert plan.step_time_range == (math.inf, math.inf)
        end = plan.trajectory(com, comd, [0.0, 30.0])
        assert (
            np.linalg.norm(end["comd"][-1]) < 1e-9 and stance.margin(end["com"][-1]) >= -1e-9
        )  # (on its edge)
        assert end["support"].tolist() == [0.0, 0.0]
