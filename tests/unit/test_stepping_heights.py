"""CoM height limits of one-step plans: the exact height range, plan_step and StepStabilizer's max_height."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import STEP_LIMITS, foot

import vhip
from vhip.simulation import simulate
from vhip.stepping import NoStepFound, StepStabilizer
from vhip.stepping.plan import StepStatus, plan_step

KW = STEP_LIMITS

#: (stance, landing, com, comd, minimum swing time): flat, stairs up and down, a tilted landing
CASES = [
    (foot(0.0), foot(0.45), [0, 0, 0.8], [0.9, 0, 0], 0.3),
    (foot(0.0), foot(0.45), [0, 0, 0.9], [1.2, 0.1, -0.4], 0.0),
    (foot(0.0), foot(0.30, z=-0.15), [0, 0, 0.8], [0.71, 0, 0], 0.3),
    (foot(0.0), foot(0.30, z=0.15), [0, 0, 0.85], [1.0, 0, -0.3], 0.0),
    (foot(0.0), foot(0.40, z=0.05, rpy=(0.0, -0.2, 0.0)), [0, 0, 0.8], [1.1, 0.0, 0.1], 0.0),
]


def _sampled_heights(plan, com, comd):
    """Heights above the contact in use on a 0.1 ms grid of the plan's exact trajectory (4 s), with the
    touchdown instant (where the reference plane changes) and the rest height (reached as t -> inf)."""
    times = np.union1d(np.linspace(0.0, 4.0, 40001), [plan.step_time])
    traj = plan.trajectory(com, comd, times)
    heights = [
        (plan.contact if landed else plan.stance).height_above(c)
        for c, landed in zip(traj["com"], traj["support"] > 0.0, strict=True)
    ]
    return min(*heights, KW["target_height"]), max(*heights, KW["target_height"])


@pytest.mark.parametrize(("stance", "landing", "com", "comd", "step_time"), CASES)
def test_height_range_is_the_trajectorys(stance, landing, com, comd, step_time):
    plan = plan_step(stance, [landing], com, comd, min_step_time=step_time, **KW)
    assert plan.found
    low, high = plan.height_range(com, comd)
    s_low, s_high = _sampled_heights(plan, com, comd)
    # exact: never inside the sampled range, and the 0.1 ms grid comes within 1e-6 m of it
    assert low <= s_low + 1e-12 and high >= s_high - 1e-12
    assert s_low - low < 1e-6 and high - s_high < 1e-6
    assert low <= KW["target_height"] + 1e-9 <= high + 2e-9  # it comes to rest at z_f


def test_max_height_refuses_a_plan_above_it_and_names_the_height():
    stance, landing, com, comd, step_time = CASES[2]
    kw = dict(min_step_time=step_time, **KW)
    high = plan_step(stance, [landing], com, comd, **kw).height_range(com, comd)[1]
    assert high > 1.0  # the step down rises: a bound matters
    within = plan_step(stance, [landing], com, comd, max_height=high + 1e-6, **kw)
    assert within.found
    refused = plan_step(stance, [landing], com, comd, max_height=high - 1e-3, **kw)
    assert not refused.found and refused.status is StepStatus.HEIGHT_LIMIT
    assert refused.statuses == ("height_limit",)
    assert f"above max_height {high - 1e-3:g} m" in refused.message and f"{high:.3f} m" in refused.message
    stance, landing, com, comd, step_time = CASES[0]  # this one dips below the rest height
    low = plan_step(stance, [landing], com, comd, min_step_time=step_time, **KW).height_range(com, comd)[0]
    assert low < KW["target_height"] - 0.04  # (0.753 m: a bound above it matters)
    below = plan_step(stance, [landing], com, comd, min_step_time=step_time, min_height=low + 1e-3, **KW)
    assert below.status is StepStatus.HEIGHT_LIMIT and "below min_height" in below.message


def test_max_height_chooses_another_foothold():
    stance, com, comd = foot(0.0), [0, 0, 0.8], [0.71, 0, 0]
    down, flat = foot(0.30, z=-0.15), foot(0.45)
    free = plan_step(stance, [down, flat], com, comd, criterion="nearest", min_step_time=0.3, **KW)
    assert free.contact is down
    bound = free.height_range(com, comd)[1] - 1e-3
    plan = plan_step(
        stance, [down, flat], com, comd, criterion="nearest", min_step_time=0.3, max_height=bound, **KW
    )
    assert plan.contact is flat and plan.statuses[0] == "height_limit"
    assert plan.height_range(com, comd)[1] <= bound


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"max_height": 0.7}, "max_height"),
        ({"min_height": 0.9}, "min_height"),
        ({"max_height": "1"}, "max_height"),
    ],
)
def test_bad_height_limits(kwargs, field):
    with pytest.raises(vhip.ProblemError) as info:
        plan_step(foot(0.0), [foot(0.45)], [0, 0, 0.8], [1.2, 0, 0], **kwargs, **KW)
    assert info.value.field == field
    with pytest.raises(vhip.ProblemError) as info:
        StepStabilizer(foot(0.0), [foot(0.45)], **kwargs, **KW)
    assert info.value.field == field


def test_step_stabilizer_keeps_the_com_below_max_height_or_says_why():
    """At 0.9 m/s with a 0.3 s swing the controller's plan lifts the CoM to ~0.98 m, plan_step's to 0.848 m
    (which it then follows); with 0.84 m neither fits."""
    stance, target = foot(0.0), foot(0.45)
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([0.9, 0.0, 0.0])
    unbounded = StepStabilizer(stance, [target], min_step_time=0.3, **KW)
    free = simulate(unbounded, com, comd, duration=6.0, dt=0.03)
    assert free.metrics["height_max"] > 0.95 and unbounded.steps == 1 and free.came_to_rest
    within = StepStabilizer(stance, [target], min_step_time=0.3, max_height=0.85, **KW)
    first = within.compute(com, comd)
    assert within.swinging and within.last_plan.height_range(com, comd)[1] <= 0.85
    assert first.cop is not None
    controller = StepStabilizer(stance, [target], min_step_time=0.3, max_height=0.84, **KW)
    with pytest.raises(NoStepFound) as info:
        controller.compute(com, comd)
    assert info.value.plan.status is StepStatus.HEIGHT_LIMIT and "max_height 0.84 m" in str(info.value)
    assert controller.limits.max_height == 0.84
