"""CoP margin of the stepping verdicts, plans and controller: the takeoff CoP keeps it to the stance edges."""

import numpy as np
import pytest

import vhip
from tests.helpers import FOOT, STEP_LIMITS, foot
from vhip.control.stabilizer import DEFAULT_COP_MARGIN
from vhip.stepping import StepStabilizer, foothold_map, one_step_capturable, one_step_codes, plan_step
from vhip.stepping.maps import FootholdGrid

KW = STEP_LIMITS
COM = np.array([0.0, 0.0, 0.8])


def test_shrunk_contact_moves_every_edge_inwards_in_its_plane():
    flat = foot(0.1, 0.2, 0.3)
    shrunk = flat.shrunk(0.01)
    assert np.allclose(np.sort(np.abs(shrunk.vertices), axis=0)[0], [0.11, 0.05])
    assert np.array_equal(shrunk.position, flat.position)
    tilted = foot(0.3, 0.0, 0.1, rpy=(0.1, 0.2, 0.3))
    inner = tilted.shrunk(0.02)
    assert np.allclose(inner.normal, tilted.normal)
    # every vertex of the shrunk polygon is 0.02 m inside the original one, in its plane
    for vertex in inner.world_vertices:
        assert tilted.margin(vertex) == pytest.approx(0.02, abs=1e-12)
    assert flat.shrunk(0.0) is flat


@pytest.mark.parametrize("margin", [-0.001, 0.06, float("nan"), "5 mm"])
def test_shrunk_contact_rejects_a_margin_that_empties_it(margin):
    with pytest.raises(vhip.ProblemError) as info:
        foot(0.0).shrunk(margin)
    assert info.value.field == "cop_margin"


@pytest.mark.parametrize(("rise", "step_time"), [(0.0, 0.0), (0.0, 0.3), (0.15, 0.0), (-0.15, 0.2)])
def test_verdict_with_a_margin_is_the_verdict_on_the_smaller_foot(rise, step_time):
    """cop_margin m on a 0.12 x 0.06 m foot decides as a 0.12 - m x 0.06 - m foot with no margin."""
    margin = 0.01
    stance = foot(0.0)
    smaller = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(FOOT[0] - margin, FOOT[1] - margin))
    target = foot(0.45, 0.05, rise)
    rng = np.random.default_rng(3)
    comds = np.column_stack(
        [rng.uniform(0.3, 2.0, 40), rng.uniform(-0.3, 0.3, 40), rng.uniform(-0.2, 0.2, 40)]
    )
    coms = np.tile(COM, (40, 1))
    with_margin, _ = one_step_codes(
        stance, [target], coms, comds, min_step_time=step_time, cop_margin=margin, full_search=False, **KW
    )
    on_smaller, _ = one_step_codes(
        smaller, [target], coms, comds, min_step_time=step_time, full_search=False, **KW
    )
    without, _ = one_step_codes(
        stance, [target], coms, comds, min_step_time=step_time, full_search=False, **KW
    )
    assert np.array_equal(with_margin == -1, on_smaller == -1)
    assert np.all((with_margin == -1) <= (without == -1))  # the margin only removes states


def test_margin_lowers_the_swing_time_limit_and_keeps_the_takeoff_cop_inside():
    """B, d = 0.45, T = 0.3 s: 0.96 m/s needs the CoP on the edge; 5 mm of margin gives it up."""
    stance, target = foot(0.0), foot(0.45)
    speed = [0.96, 0.0, 0.0]
    assert one_step_capturable(stance, target, COM, speed, min_step_time=0.3, **KW)
    assert not one_step_capturable(stance, target, COM, speed, min_step_time=0.3, cop_margin=0.005, **KW)
    for v in (0.6, 0.9, 1.2, 1.6):
        for step_time in (0.0, 0.3):
            bare = plan_step(stance, [target], COM, [v, 0, 0], min_step_time=step_time, **KW)
            plan = plan_step(
                stance, [target], COM, [v, 0, 0], min_step_time=step_time, cop_margin=0.005, **KW
            )
            if plan.found:  # (a step now, at 1.6 m/s, takes off from the landing point)
                on = stance if plan.step_time > 0.0 else target
                assert on.margin(plan.cop_takeoff) >= 0.005 - 1e-9
                assert bare.found
    edge = plan_step(stance, [target], COM, [1.2, 0, 0], **KW)
    assert stance.margin(edge.cop_takeoff) == pytest.approx(0.0, abs=1e-9)  # the T-RO plan: on the edge


def test_step_stabilizer_keeps_the_margin_in_place_at_takeoff_and_after_landing():
    stance, target = foot(0.0), foot(0.45)
    controller = StepStabilizer(stance, [target], min_step_time=0.3, **KW)
    assert controller.limits.cop_margin == DEFAULT_COP_MARGIN == 0.005
    result = vhip.simulate(controller, COM, [0.9, 0.0, 0.0], dt=0.03, duration=4.0, stop_at_rest=True)
    assert result.came_to_rest and controller.steps == 1
    margins = [
        result.contacts[i].margin(cop) for i, cop in zip(result.contact_index, result.cop, strict=True)
    ]
    assert min(margins) == pytest.approx(DEFAULT_COP_MARGIN, abs=1e-9)  # used, and kept
    bare = StepStabilizer(stance, [target], min_step_time=0.3, cop_margin=0.0, **KW)
    free = vhip.simulate(bare, COM, [0.9, 0.0, 0.0], dt=0.03, duration=4.0, stop_at_rest=True)
    assert free.cop_margin == pytest.approx(0.0, abs=1e-9)


def test_bad_margins_name_the_field():
    stance = foot(0.0)
    near_edge = vhip.Contact(
        [0.45, 0.0, 0.0], vertices=[[-0.1, -0.06], [0.003, -0.06], [0.003, 0.06], [-0.1, 0.06]]
    )
    calls = [
        lambda m, c: plan_step(stance, [c], COM, [1.0, 0, 0], cop_margin=m, **KW),
        lambda m, c: one_step_capturable(stance, c, COM, [1.0, 0, 0], cop_margin=m, **KW),
        lambda m, c: StepStabilizer(stance, [c], cop_margin=m, **KW),
    ]
    for call in calls:
        for margin in (-0.001, 0.07, float("inf")):
            with pytest.raises(vhip.ProblemError) as info:
                call(margin, foot(0.45))
            assert info.value.field == "cop_margin"
        with pytest.raises(vhip.ProblemError) as info:  # the landing CoP would be 3 mm from an edge
            call(0.005, near_edge)
        assert info.value.field == "cop_margin" and "3.0 mm" in str(info.value)
    grid = FootholdGrid(x=np.linspace(0.3, 0.6, 4), y=[0.0])
    with pytest.raises(vhip.ProblemError) as info:
        foothold_map(stance, grid, COM, [1.0, 0, 0], cop_margin=0.065, **KW)
    assert info.value.field == "cop_margin"


def test_foothold_map_with_a_margin_matches_the_verdicts():
    stance = foot(0.0)
    grid = FootholdGrid(x=np.linspace(0.3, 0.7, 9), y=np.linspace(-0.2, 0.2, 5))
    fmap = foothold_map(stance, grid, COM, [0.9, 0, 0], min_step_time=0.3, cop_margin=0.005, **KW)
    expected = [
        one_step_capturable(stance, c, COM, [0.9, 0, 0], min_step_time=0.3, cop_margin=0.005, **KW)
        for c in grid.contacts()
    ]
    assert np.array_equal(fmap.capturable.ravel(), expected)
    assert 0 < fmap.capturable.sum() < fmap.capturable.size
