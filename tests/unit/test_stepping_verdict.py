"""One-step verdicts: the hull, the notes' facts (exact flat verdict = union of fixed switch ratios), the
numbers of the stepping notes, stairs, the minimum swing time, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import STEP_LIMITS, G, foot

import vhip
from vhip._parallel import one_core
from vhip.stepping.capturable import landing_pairs, one_step_capturable, one_step_codes, setup
from vhip.stepping.model import horizontal_vertices, hull_rows
from vhip.stepping.verdict import SWING_TIME_TOO_LONG, batch_codes, fixed_alpha_codes, parallel_codes

KW = STEP_LIMITS


def largest(stance, target, speeds, com=(0.0, 0.0, 0.8), min_step_time=0.0):
    coms = np.tile(com, (len(speeds), 1))
    comds = np.zeros((len(speeds), 3))
    comds[:, 0] = speeds
    codes, _ = one_step_codes(stance, [target], coms, comds, min_step_time=min_step_time, **KW)
    ok = np.asarray(speeds)[codes[:, 0] == -1]
    return (float(ok.min()), float(ok.max())) if len(ok) else None


def test_hull_rows_contain_exactly_the_hull():
    rng = np.random.default_rng(1)
    for _ in range(20):
        stance = foot(0.0, rpy=(0.0, 0.0, rng.uniform(-3, 3)))
        verts = np.ascontiguousarray(horizontal_vertices(stance))
        rf = rng.uniform(-0.6, 0.6, 2)
        A = np.empty((6, 2))
        b = np.empty(6)
        k = hull_rows(verts, 4, rf[0], rf[1], A, b)
        pts = np.vstack([verts, rf])
        for q in rng.uniform(-0.7, 0.7, (200, 2)):
            inside_rows = bool(np.all(A[:k] @ (q - rf) <= b[:k] + 1e-12))
            # q in conv(pts) iff q is a convex combination: check with the rows of each triangle fan
            from scipy.spatial import Delaunay

            inside_hull = bool(Delaunay(pts).find_simplex(q) >= 0)
            assert inside_rows == inside_hull


def test_flat_verdict_is_the_union_of_fixed_switch_ratios():
    """The notes' fact: on flat ground, capturable iff some fixed alpha is (checked there on 300 states)."""
    rng = np.random.default_rng(7)
    stance = foot(0.0)
    data = setup(0.8, 0.1 * G, 2.0 * G, 0.0, 10, G)
    alphas = np.linspace(0.0, 1.0, 4001)
    disagreements = 0
    agree_true = 0
    for _ in range(80):
        target = foot(rng.uniform(0.3, 0.6), rng.uniform(-0.25, 0.25), rpy=(0, 0, rng.uniform(-0.5, 0.5)))
        pairs = landing_pairs(stance, [target])
        com = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.05, 0.05), rng.uniform(0.7, 0.9)])
        comd = np.array([rng.uniform(0.3, 2.2), rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3)])
        exact = one_step_capturable(stance, target, com, comd, **KW)
        codes = np.empty(len(alphas), np.int64)
        verts = horizontal_vertices(stance)
        fixed_alpha_codes(com, comd, verts, 4, pairs, data.limits.record, data.limits.grid, alphas, codes)
        union = bool(np.any(codes == -1))
        disagreements += exact != union
        agree_true += exact and union
    # a grid of 401 alphas misses one of these states, whose feasible alphas form an interval under 1/400
    assert disagreements == 0
    assert agree_true > 10


@pytest.mark.parametrize(("d", "limit"), [(0.30, 1.25), (0.45, 1.87), (0.60, 2.50)])
def test_notes_immediate_step_limits(d, limit):
    """Scenario B (CoM above the stance foot), no swing-time limit: the notes' exact numbers."""
    _, hi = largest(foot(0.0), foot(d), np.round(np.arange(0.5, 3.0, 0.01), 2))
    assert hi == pytest.approx(limit, abs=1e-9)


@pytest.mark.parametrize(("step_time", "limit"), [(0.2, 1.13), (0.3, 0.96), (0.4, 0.85)])
def test_issue_swing_time_limits(step_time, limit):
    """Issue 13's numbers (B, d = 0.45): largest speed brought to rest with a minimum swing time."""
    stance, target = foot(0.0), foot(0.45)
    assert one_step_capturable(stance, target, [0, 0, 0.8], [limit, 0, 0], min_step_time=step_time, **KW)
    assert not one_step_capturable(
        stance, target, [0, 0, 0.8], [limit + 0.01, 0, 0], min_step_time=step_time, **KW
    )


def test_scenario_a_range():
    """Scenario A (stance foot 0.35 m ahead of the CoM), d = 0.30, no swing-time limit: 0.72-2.71 m/s."""
    speeds = np.round(np.arange(0.6, 2.9, 0.01), 2)
    assert largest(foot(0.35), foot(0.65), speeds) == pytest.approx((0.72, 2.71), abs=1e-9)


@pytest.mark.parametrize(("rise", "limit"), [(0.15, 1.29), (0.0, 1.25), (-0.15, 1.21)])
def test_stairs_immediate(rise, limit):
    """Foothold 0.3 m ahead, 0.15 m up / flat / 0.15 m down (notes: 1.28 / 1.24 / 1.21 from 99 alphas)."""
    stance, target = foot(0.0), foot(0.3, z=rise)
    assert one_step_capturable(stance, target, [0, 0, 0.8], [limit, 0, 0], **KW)
    assert not one_step_capturable(stance, target, [0, 0, 0.8], [limit + 0.01, 0, 0], **KW)


def test_height_change_search_agrees_with_flat_exact_verdict():
    """A tiny height change goes through the switch-ratio search; it agrees with the exact flat verdict."""
    rng = np.random.default_rng(3)
    stance = foot(0.0)
    for _ in range(40):
        x = rng.uniform(0.3, 0.6)
        com = [0.0, 0.0, rng.uniform(0.7, 0.9)]
        comd = [rng.uniform(0.5, 2.6), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)]
        flat = one_step_capturable(stance, foot(x), com, comd, **KW)
        near = one_step_capturable(stance, foot(x, z=1e-9), com, comd, **KW)
        assert flat == near


def test_swing_time_code_and_latest_time():
    stance, target = foot(0.0), foot(0.45)
    codes, latest = one_step_codes(stance, [target], [0, 0, 0.8], [1.5, 0, 0], min_step_time=0.3, **KW)
    assert codes[0, 0] == SWING_TIME_TOO_LONG
    assert 0.0 < latest[0, 0] < 0.3
    codes, latest = one_step_codes(stance, [target], [0, 0, 0.8], [0.9, 0, 0], min_step_time=0.3, **KW)
    assert codes[0, 0] == -1 and latest[0, 0] >= 0.3


@pytest.mark.parametrize("step_time", [0.2, 0.3])
def test_stopping_at_the_swing_time_decides_the_same_codes(step_time):
    """full_search=False stops at the first plan stepping late enough: same codes, on random states."""
    rng = np.random.default_rng(3)
    stance = foot(0.0)
    targets = [foot(0.3), foot(0.45, 0.1), foot(0.4, -0.15, 0.1), foot(0.35, 0.0, -0.1)]
    coms = np.column_stack(
        [rng.uniform(-0.3, 0.1, 60), rng.uniform(-0.1, 0.1, 60), rng.uniform(0.7, 0.9, 60)]
    )
    comds = np.column_stack(
        [rng.uniform(0.2, 2.0, 60), rng.uniform(-0.3, 0.3, 60), rng.uniform(-0.3, 0.3, 60)]
    )
    full, latest = one_step_codes(stance, targets, coms, comds, min_step_time=step_time, **KW)
    quick, found = one_step_codes(
        stance, targets, coms, comds, min_step_time=step_time, full_search=False, **KW
    )
    assert np.array_equal(full, quick)
    assert 0 < (full == -1).sum() < full.size  # both verdicts occur
    ok = full == -1
    assert np.all(found[ok] >= step_time) and np.all(found[ok] <= latest[ok] + 1e-12)
    # no plan late enough: the bound that proved it, or the same full search; above the latest step
    assert np.all(found[~ok] >= latest[~ok] - 1e-9) and np.all(found[~ok] < step_time)


@pytest.mark.parametrize("full_search", [True, False])
def test_batches_over_the_cores_give_the_serial_results(full_search):
    """parallel_codes (items to the first free thread; its one-core copy too) = batch_codes, bit for bit."""
    rng = np.random.default_rng(5)
    stance = foot(0.0)
    pairs = landing_pairs(stance, [foot(0.3), foot(0.45, 0.1), foot(0.4, -0.15, 0.1), foot(0.35, 0.0, -0.1)])
    m = 23  # 92 verdicts: 12 items of CODES_CHUNK = 8, the last one short
    coms = np.column_stack([rng.uniform(-0.3, 0.1, m), rng.uniform(-0.1, 0.1, m), rng.uniform(0.7, 0.9, m)])
    comds = np.column_stack([rng.uniform(0.2, 2.0, m), rng.uniform(-0.3, 0.3, m), rng.uniform(-0.3, 0.3, m)])
    data = setup(0.8, KW["lambda_min"], KW["lambda_max"], 0.3, 10, G)
    verts = horizontal_vertices(stance)
    args = (coms, comds, verts, len(verts), pairs, data.limits.record, data.limits.grid, 0.3, full_search)
    results = []
    for run in (batch_codes, parallel_codes, lambda *a: one_core_codes(*a)):
        codes, latest = np.full((m, 4), 99, np.int64), np.full((m, 4), np.nan)
        run(*args, codes, latest)
        results.append((codes, latest))
    for codes, latest in results[1:]:
        assert np.array_equal(codes, results[0][0]) and np.array_equal(latest, results[0][1])
    assert 0 < (results[0][0] == -1).sum() < results[0][0].size
    public, _ = one_step_codes(
        stance, [foot(0.3)], coms, comds, min_step_time=0.3, full_search=full_search, **KW
    )
    assert np.array_equal(public[:, 0], results[0][0][:, 0])  # 23 verdicts: the public call goes parallel


def one_core_codes(*args):
    with one_core():
        parallel_codes(*args)


def test_in_place_capturable_states_need_no_step_time():
    """A state at rest is one-step capturable whatever the swing time (the step can wait)."""
    stance, target = foot(0.0), foot(0.3)
    assert one_step_capturable(stance, target, [0, 0, 0.8], [0, 0, 0], min_step_time=5.0, **KW)


def test_tilted_landing_on_the_stance_plane_is_flat():
    stance, target = foot(0.0), foot(0.45, rpy=(0.2, -0.15, 0.3))
    assert one_step_capturable(stance, target, [0, 0, 0.8], [1.87, 0, 0], **KW)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"target": "foot"}, "target"),
        ({"target": foot(0.1)}, "target"),
        ({"min_step_time": -0.1}, "min_step_time"),
        ({"min_step_time": math.inf}, "min_step_time"),
        ({"min_step_time": math.nan}, "min_step_time"),
        ({"min_step_time": True}, "min_step_time"),
        ({"lambda_min": -1.0}, "lambda_min"),
        ({"target_height": "high"}, "target_height"),
    ],
)
def test_bad_input_names_the_field(kwargs, field):
    args = {"stance": foot(0.0), "target": foot(0.45), "com": [0, 0, 0.8], "comd": [1, 0, 0], **KW}
    args.update(kwargs)
    with pytest.raises(vhip.ProblemError) as err:
        one_step_capturable(**args)
    assert err.value.field == field


def test_bad_states_raise_state_errors():
    with pytest.raises(vhip.StateError):
        one_step_capturable(foot(0.0), foot(0.45), [0, 0, math.nan], [1, 0, 0], **KW)
    with pytest.raises(vhip.StateError):
        one_step_capturable(foot(0.0), foot(0.45), "com", [1, 0, 0], **KW)


def test_empty_candidate_list():
    with pytest.raises(vhip.ProblemError) as err:
        one_step_codes(foot(0.0), [], [0, 0, 0.8], [1, 0, 0], **KW)
    assert err.value.field == "targets"
