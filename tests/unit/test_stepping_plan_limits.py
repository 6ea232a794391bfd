"""Leg length and friction of one-step plans: the exact largest distance from the CoM to each foot
(max_leg_length) and the friction the contact force needs (friction)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import STEP_LIMITS, foot
from test_stepping_heights import CASES

import vhip
from vhip.model.pendulum import integrate_unchecked
from vhip.problem.timing import segment_max_distance
from vhip.simulation import simulate
from vhip.stepping import NoStepFound, StepStabilizer
from vhip.stepping.plan import StepStatus, plan_step

KW = STEP_LIMITS
G = 9.81


def test_segment_max_distance_is_the_sampled_maximum():
    """Closed form (the quartic's roots) against a 4001-point sampling of the exact motion, 300 pieces."""
    rng = np.random.default_rng(0)
    for _ in range(300):
        c = rng.normal(size=3) * 0.3 + [0.0, 0.0, 0.8]
        v = rng.normal(size=3) * 0.8
        cop = np.array([rng.normal() * 0.1, rng.normal() * 0.1, 0.0])
        point = rng.normal(size=3) * [0.3, 0.2, 0.05]
        lam, duration = rng.uniform(0.1 * G, 2.0 * G), rng.uniform(0.01, 0.8)
        exact = segment_max_distance(c, v, cop, point, lam, G, duration)
        sampled = max(
            np.linalg.norm(integrate_unchecked(c, v, cop, lam, t, G)[0] - point)
            for t in np.linspace(0.0, duration, 4001)
        )
        assert sampled - 1e-12 <= exact <= sampled + 1e-6


def _sampled_legs(plan, com, comd):
    """Distances to the stance point until touchdown and to the landing point from it, 0.1 ms grid (4 s)."""
    times = np.union1d(np.linspace(0.0, 4.0, 40001), [plan.step_time])
    traj = plan.trajectory(com, comd, times)
    landed = traj["support"] > 0.0
    on_stance = ~landed | ((times == plan.step_time) & (plan.step_time > 0.0))  # touchdown: on both feet
    to_stance = np.linalg.norm(
        traj["com"][on_stance & (times <= plan.step_time)] - plan.stance.position, axis=1
    )
    to_landing = np.linalg.norm(traj["com"][landed] - plan.contact.position, axis=1)
    return (to_stance.max() if to_stance.size else -1.0), to_landing.max()


@pytest.mark.parametrize(("stance", "landing", "com", "comd", "step_time"), CASES)
def test_leg_lengths_are_the_trajectorys(stance, landing, com, comd, step_time):
    plan = plan_step(stance, [landing], com, comd, min_step_time=step_time, **KW)
    assert plan.found
    exact = plan.leg_lengths(com, comd)
    sampled = _sampled_legs(plan, com, comd)
    for e, s in zip(exact, sampled, strict=True):
        assert s - 1e-12 <= e <= s + 1e-6  # exact: never below the sampling, and within 1e-6 m of it


def test_max_leg_length_refuses_a_plan_and_names_the_leg():
    stance, landing, com, comd, step_time = CASES[0]
    kw = dict(min_step_time=step_time, **KW)
    plan = plan_step(stance, [landing], com, comd, **kw)
    legs = plan.leg_lengths(com, comd)
    assert legs[0] > legs[1] > KW["target_height"]  # the stance leg stretches more before touchdown
    assert plan_step(stance, [landing], com, comd, max_leg_length=legs[0] + 1e-6, **kw).found
    refused = plan_step(stance, [landing], com, comd, max_leg_length=legs[0] - 1e-3, **kw)
    assert refused.status is StepStatus.REACH_LIMIT and refused.statuses == ("reach_limit",)
    assert f"{legs[0]:.3f} m from the stance contact's point" in refused.message
    now = plan_step(stance, [landing], com, [1.8, 0, 0], **KW)  # a step now: only the landing leg
    stance_leg, landing_leg = now.leg_lengths(com, [1.8, 0, 0])
    assert now.step_time == 0.0 and stance_leg == -1.0 and landing_leg > 1.1


def test_max_leg_length_chooses_the_nearer_foothold():
    """The farther foothold would land later (criterion latest), but its plan stretches the leg more."""
    stance, com, comd = foot(0.0), [0, 0, 0.8], [1.0, 0, 0]
    near, far = foot(0.35), foot(0.60)
    free = plan_step(stance, [near, far], com, comd, criterion="latest", **KW)
    assert free.contact is far
    far_leg = max(free.leg_lengths(com, comd))
    near_leg = max(plan_step(stance, [near], com, comd, **KW).leg_lengths(com, comd))
    assert near_leg < far_leg
    bound = 0.5 * (near_leg + far_leg)
    plan = plan_step(stance, [near, far], com, comd, criterion="latest", max_leg_length=bound, **KW)
    assert plan.contact is near and plan.statuses[1] == "reach_limit"
    assert max(plan.leg_lengths(com, comd)) <= bound


@pytest.mark.parametrize("value", [0.7, "1", float("nan"), 1e3])
def test_bad_max_leg_length(value):
    for call in (
        lambda: plan_step(foot(0.0), [foot(0.45)], [0, 0, 0.8], [1.2, 0, 0], max_leg_length=value, **KW),
        lambda: StepStabilizer(foot(0.0), [foot(0.45)], max_leg_length=value, **KW),
    ):
        with pytest.raises(vhip.ProblemError) as info:
            call()
        assert info.value.field == "max_leg_length"


def test_step_stabilizer_keeps_the_legs_within_max_leg_length_or_says_why():
    """0.9 m/s, 0.3 s swing: the controller's latest-step plans stretch the stance leg to ~0.89 m and
    beyond; with 0.9 m it follows plan_step's profile where they break it, and steps; 0.86 m fits none."""
    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([0.9, 0.0, 0.0])
    controller = StepStabilizer(stance, [target], min_step_time=0.3, max_leg_length=0.9, **KW)
    result = simulate(controller, com, comd, duration=4.0, dt=0.03, stop_at_rest=True)
    assert result.came_to_rest and controller.steps == 1
    touchdown = result.support_switch_times[0]
    times = np.linspace(0.0, touchdown, 301)
    coms = result.states_at(times)[0][:, :3]
    assert np.linalg.norm(coms - stance.position, axis=1).max() <= 0.9  # the stance leg, as executed
    tight = StepStabilizer(stance, [target], min_step_time=0.3, max_leg_length=0.86, **KW)
    with pytest.raises(NoStepFound) as info:
        tight.compute(com, comd)
    assert info.value.plan.status is StepStatus.REACH_LIMIT and "max_leg_length 0.86 m" in str(info.value)


@pytest.mark.parametrize("limit", [{"max_leg_length": 0.87}, {"max_leg_length": 0.89}, {"max_height": 0.86}])
@pytest.mark.parametrize("hold", [True, False])
def test_step_stabilizer_finishes_a_step_near_a_limit(limit, hold):
    """0.9 m/s, 0.3 s swing, a limit just above the first plan's. Where the latest-step profile breaks it
    the controller follows plan_step's (the cheapest that lands late enough), which keeps it cycle after
    cycle: it lands and comes to rest within the limit as executed, with or without ``hold`` (before
    the cheapest profile, it committed to the step and gave it up a few cycles later)."""
    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([0.9, 0.0, 0.0])
    controller = StepStabilizer(stance, [target], min_step_time=0.3, hold=hold, **limit, **KW)
    result = simulate(controller, com, comd, duration=4.0, dt=0.03, stop_at_rest=True)
    assert result.came_to_rest and controller.steps == 1
    touchdown = result.support_switch_times[0]
    before = np.linspace(0.0, touchdown, 601)
    after = np.linspace(touchdown, result.final_time, 2001)
    coms = result.states_at(before)[0]
    landed = result.states_at(after)[0]
    if "max_leg_length" in limit:
        bound = limit["max_leg_length"]
        assert np.linalg.norm(coms - stance.position, axis=1).max() <= bound
        assert np.linalg.norm(landed - target.position, axis=1).max() <= bound
    else:
        assert max(coms[:, 2].max(), landed[:, 2].max()) <= limit["max_height"]


def test_swing_applies_the_plans_mean_stiffness_over_the_cycle():
    """The profile switches stiffness within a cycle: the swing's lambda is its mean over the cycle."""
    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([0.95, 0.0, 0.0])
    controller = StepStabilizer(stance, [target], min_step_time=0.3, **KW)
    c, v = com, comd
    checked = 0
    for _ in range(12):
        controls = controller.compute(c, v)
        plan = controller.last_plan
        if controller.steps or not plan.found:
            break
        mean = plan.solution.lambda_from_t((np.arange(30000) + 0.5) * 1e-6).mean()  # midpoints, 1 us
        assert controls.lambda_i == pytest.approx(mean, rel=1e-3)
        checked += plan.solution.lambda_from_t([0.0])[0] != plan.solution.lambda_from_t([0.03])[0]
        c, v = integrate_unchecked(c, v, np.asarray(controls.cop), controls.lambda_i, 0.03, G)
    assert checked > 0  # some cycles do switch stiffness within the cycle


@pytest.mark.parametrize("value", [1, "yes", None])
def test_bad_hold(value):
    with pytest.raises(vhip.ProblemError) as info:
        StepStabilizer(foot(0.0), [foot(0.45)], hold=value, **KW)
    assert info.value.field == "hold"


def _ratio(c, p, contact):
    """Tangential over normal part of lambda (c - p) on ``contact``."""
    d = np.asarray(c) - np.asarray(p)
    normal = d @ contact.normal
    return np.sqrt(max(d @ d - normal**2, 0.0)) / normal


@pytest.mark.parametrize(("speed", "step_time"), [(1.2, 0.0), (0.6, 0.3), (1.8, 0.0)])
def test_friction_needed_now_and_at_touchdown(speed, step_time):
    """The first force and the touchdown force against the plan's CoP and trajectory; mu between them."""
    from vhip.stepping.step_plan import _plan_extents

    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([speed, 0.0, 0.0])
    plan = plan_step(stance, [target], com, comd, min_step_time=step_time, **KW)
    *_, first, touch = _plan_extents(plan, com, comd)
    if plan.step_time > 0.0:
        assert first == pytest.approx(_ratio(com, plan.cop_takeoff, stance), abs=1e-12)
        at = plan.trajectory(com, comd, [plan.step_time])["com"][0]
        assert touch == pytest.approx(_ratio(at, target.position, target), abs=1e-9)
    else:  # a step now: the first force is on the landing contact
        assert first == pytest.approx(_ratio(com, target.position, target), abs=1e-12) and touch == 0.0
    need = max(first, touch)
    kw = dict(min_step_time=step_time, **KW)
    assert plan_step(stance, [target], com, comd, friction=need + 1e-6, **kw).found
    refused = plan_step(stance, [target], com, comd, friction=need - 1e-3, **kw)
    assert refused.status is StepStatus.FRICTION_LIMIT and refused.statuses == ("friction_limit",)
    where = "at touchdown" if touch > first else "now"
    assert f"needs {need:.3g} {where}" in refused.message


def test_friction_to_rest_on_a_tilted_foothold():
    stance, com, comd = foot(0.0), [0, 0, 0.8], [1.0, 0, 0]
    tilted = foot(0.45, z=0.05, rpy=(0.0, -0.3, 0.0))  # tan(0.3) = 0.309 to rest on it
    plan = plan_step(stance, [tilted], com, comd, friction=0.3, **KW)
    assert plan.status is StepStatus.FRICTION_LIMIT and "at rest" in plan.message
    with pytest.raises(vhip.ProblemError) as info:
        StepStabilizer(stance, [tilted], friction=0.3, **KW)
    assert info.value.field == "friction"


@pytest.mark.parametrize("value", [0.0, -0.5, "0.5", float("nan")])
def test_bad_friction(value):
    for call in (
        lambda: plan_step(foot(0.0), [foot(0.45)], [0, 0, 0.8], [1.2, 0, 0], friction=value, **KW),
        lambda: StepStabilizer(foot(0.0), [foot(0.45)], friction=value, **KW),
    ):
        with pytest.raises(vhip.ProblemError) as info:
            call()
        assert info.value.field == "friction"


def test_step_stabilizer_keeps_every_first_force_in_the_cone():
    """1.2 m/s, no swing limit: the landing needs mu = 0.47; with mu = 0.5 every cycle's first force,
    in place, at takeoff and on the landing foot, is within the cone; with 0.3 no step is planned."""
    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([1.2, 0.0, 0.0])
    controller = StepStabilizer(stance, [target], friction=0.5, **KW)
    controls = []
    compute = controller.compute

    def traced(c, v):
        out = compute(c, v)
        controls.append(out)
        return out

    controller.compute = traced
    result = simulate(controller, com, comd, duration=4.0, dt=0.03, stop_at_rest=True)
    assert result.came_to_rest and controller.steps == 1
    assert max(u.friction_ratio for u in controls) <= 0.5 + 1e-9
    assert controller.limits.friction == 0.5
    with pytest.raises(NoStepFound) as info:
        StepStabilizer(stance, [target], friction=0.3, **KW).compute(com, comd)
    assert info.value.plan.status is StepStatus.FRICTION_LIMIT


@pytest.mark.parametrize("step_time", [0.0, 0.3])
def test_foothold_map_within_limits_is_what_plan_step_finds(step_time):
    """Every foothold of a small grid: within_limits is plan_step's found with the same limits."""
    from vhip.stepping.maps import FootholdGrid, foothold_map

    stance, com, comd = foot(0.0), [0, 0, 0.8], [1.0, 0, 0]
    grid = FootholdGrid(x=np.linspace(0.25, 0.85, 7), y=np.linspace(-0.2, 0.2, 5))
    limits = {"max_leg_length": 0.9, "friction": 0.6, "max_height": 1.0, "cop_margin": 0.005}
    fmap = foothold_map(stance, grid, com, comd, min_step_time=step_time, **limits, **KW)
    found = [
        plan_step(stance, [c], com, comd, min_step_time=step_time, **limits, **KW).found
        for c in grid.contacts()
    ]
    assert np.array_equal(fmap.within_limits.ravel(), found)
    assert np.all(fmap.within_limits <= fmap.capturable)
    assert 0 < fmap.within_limits.sum() < fmap.capturable.sum()
