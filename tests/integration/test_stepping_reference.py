"""Agreement with the multi-start IPOPT reference of the one-step problem (vhip.stepping.reference)."""

from __future__ import annotations

import pytest

import vhip
from vhip.stepping.capturable import one_step_codes
from vhip.stepping.plan import plan_step

pytest.importorskip("casadi")
from vhip.stepping.reference import solve_reference

pytestmark = pytest.mark.integration

G = 9.81
KW = {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G}


def foot(x, z=0.0):
    return vhip.Contact([x, 0.0, z], half_sizes=(0.12, 0.06))


LATEST = [
    ("B d=0.45", foot(0.0), foot(0.45), [0, 0, 0.8], [0.9, 0, 0]),
    ("B d=0.30", foot(0.0), foot(0.30), [0, 0, 0.8], [0.8, 0, 0]),
    ("A d=0.45", foot(0.35), foot(0.80), [0, 0, 0.8], [2.4, 0, 0]),
    ("B up 0.15", foot(0.0), foot(0.30, 0.15), [0, 0, 0.8], [0.8, 0, 0]),
    # down a step the search was 3.4% and 2.1% short of IPOPT (no pattern refinement there): 0.1996 s
    # against 0.2065 s, 0.2986 s against 0.3050 s, which put the limits at 0.78 / 0.70 m/s instead of
    # 0.79 / 0.71
    ("B down 0.15, 0.79", foot(0.0), foot(0.30, -0.15), [0, 0, 0.8], [0.79, 0, 0]),
    ("B down 0.15, 0.71", foot(0.0), foot(0.30, -0.15), [0, 0, 0.8], [0.71, 0, 0]),
]


@pytest.mark.parametrize(("label", "stance", "target", "com", "comd"), LATEST, ids=[c[0] for c in LATEST])
def test_latest_step_time_within_one_percent(label, stance, target, com, comd):
    _, latest = one_step_codes(stance, [target], com, comd, min_step_time=1e-3, **KW)
    ref = solve_reference(stance, target, com, comd, objective="latest", starts=3, **KW)
    assert ref.found
    assert latest[0, 0] >= 0.99 * ref.value, (latest[0, 0], ref.value)


#: the three cells of the notes' table (T >= 0.2 / 0.3 s) one hundredth above the search's limit
NOTES_CELLS = [
    ("A d=0.30 T=0.2 at 2.23", foot(0.35), foot(0.65), [2.23, 0, 0], 0.2),
    ("A d=0.30 T=0.3 at 2.11", foot(0.35), foot(0.65), [2.11, 0, 0], 0.3),
    ("A d=0.45 T=0.2 at 2.48", foot(0.35), foot(0.80), [2.48, 0, 0], 0.2),
]


@pytest.mark.parametrize(
    ("label", "stance", "target", "comd", "step_time"), NOTES_CELLS, ids=[c[0] for c in NOTES_CELLS]
)
def test_notes_cells_above_the_limit_are_below_their_swing_time_for_ipopt_too(
    label, stance, target, comd, step_time
):
    """The notes' IPOPT (a probe, tolerances unknown) put these limits 0.01 m/s higher; a strict multi-start
    IPOPT (tolerances 1e-12) finds the search's latest step, within 1e-6 s, and it is short of T."""
    com = [0, 0, 0.8]
    _, latest = one_step_codes(stance, [target], com, comd, min_step_time=1e-3, **KW)
    ref = solve_reference(stance, target, com, comd, objective="latest", starts=3, **KW)
    assert ref.found
    assert latest[0, 0] == pytest.approx(ref.value, abs=1e-6)
    assert ref.value < step_time - 1e-4 and latest[0, 0] < step_time - 1e-4
    assert not vhip.one_step_capturable(stance, target, com, comd, min_step_time=step_time, **KW)


COST = [
    ("flat, falling", foot(0.0), foot(0.45), [0.0, 0, 0.9], [1.2, 0.1, -0.4]),
    ("flat, low", foot(0.0), foot(0.40), [0.02, 0, 0.7], [1.4, 0, 0.3]),
]


@pytest.mark.parametrize(("label", "stance", "target", "com", "comd"), COST, ids=[c[0] for c in COST])
def test_cost_matches_ipopt(label, stance, target, com, comd):
    plan = plan_step(stance, [target], com, comd, **KW)
    ref = solve_reference(stance, target, com, comd, objective="cost", starts=8, **KW)
    assert plan.found and ref.found
    assert plan.cost > 1.0  # a problem whose optimum is not the LIPM profile
    assert plan.cost == pytest.approx(ref.value, rel=1e-6)


def test_stairs_plan_cost_is_optimal_at_its_switch_ratio():
    """On a stair the plan takes the earliest switch ratio, not the cheapest: IPOPT's optimum is lower."""
    stance, target = foot(0.0), foot(0.30, 0.15)
    com, comd = [0, 0, 0.85], [1.0, 0, -0.3]
    plan = plan_step(stance, [target], com, comd, **KW)
    ref = solve_reference(stance, target, com, comd, objective="cost", starts=8, **KW)
    assert plan.found and ref.found
    assert ref.value <= plan.cost * (1 + 1e-6)
    assert plan.solution.cost == pytest.approx(plan.cost)


def lateral(x, y):
    return vhip.Contact([x, y, 0.0], half_sizes=(0.12, 0.06))


BINDING = [
    ("B d=0.45, 0.85 m/s", foot(0.0), foot(0.45), [0, 0, 0.8], [0.85, 0, 0], 0.3),
    ("B d=0.30, 0.75 m/s", foot(0.0), foot(0.30), [0, 0, 0.8], [0.75, 0, 0], 0.2),
    ("diagonal, 0.8 m/s", foot(0.0), lateral(0.40, 0.15), [0, 0, 0.8], [0.8, 0.2, 0], 0.3),
]


@pytest.mark.parametrize(
    ("label", "stance", "target", "com", "comd", "step_time"), BINDING, ids=[c[0] for c in BINDING]
)
def test_binding_plan_is_the_cheapest_that_lands_late_enough(label, stance, target, com, comd, step_time):
    """A binding swing-time limit: plan_step's profile (the SQP of vhip.stepping.late_cost) has the cost
    of IPOPT's minimum subject to the swing time, to 1e-6 relative, and lands at it. The blend towards
    the latest-step profile that it replaces cost 85.9, 123.6 and 232.8 on these three, against 17.1,
    26.4 and 43.5 now."""
    plan = plan_step(stance, [target], com, comd, min_step_time=step_time, **KW)
    ref = solve_reference(
        stance, target, com, comd, objective="cost", min_step_time=step_time, starts=3, **KW
    )
    assert plan.found and plan.status.value == "feasible" and ref.found
    assert plan.cost == pytest.approx(ref.value, rel=1e-6)
    assert step_time <= plan.step_time <= step_time + 1e-8
