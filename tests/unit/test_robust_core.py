"""Bad input found by adversarial testing: typed errors, exact values, copies that work."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import vhip
from vhip.control.peers import (
    CapturePointController,
    DCMController,
    KoolenController,
    LinearFeedbackController,
)

G = 9.81
LMIN, LMAX = 0.1 * G, 2 * G
FOOT = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
COM, COMD = [-0.1, 0.0, 0.8], [0.35, 0.0, 0.0]


@pytest.mark.parametrize("value", [10**400, -(10**400), np.timedelta64(1, "s"), np.datetime64("2026-01-01")])
def test_huge_integers_and_time_values_are_typed_errors(value):
    with pytest.raises(vhip.ProblemError, match="init_zbar"):
        vhip.CaptureProblem(LMIN, LMAX, 0.8, value, 0.0, 2.0, 4.0)
    with pytest.raises(vhip.ProblemError, match="mass"):
        vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX, mass=value)


@pytest.mark.parametrize(
    "make",
    [
        lambda: vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX),
        lambda: vhip.Stabilizer2D(FOOT, 0.8, LMIN, LMAX),
        lambda: CapturePointController(FOOT, 0.8, LMIN, LMAX),
        lambda: DCMController(FOOT, 0.8, LMIN, LMAX),
        lambda: KoolenController(FOOT, 0.8, LMIN, LMAX),
        lambda: LinearFeedbackController(FOOT, 0.8, LMIN, LMAX),
    ],
)
@pytest.mark.parametrize("com", [[1e155, 0.0, 0.8], [-1e100, 0.0, 0.8], [0.0, 0.0, 2e9]])
def test_absurdly_large_states_are_state_errors(make, com):
    with pytest.raises(vhip.StateError, match="within"):
        make().compute(com, COMD)
    with pytest.raises(vhip.StateError):
        vhip.is_capturable(make(), com, COMD)


def test_is_capturable_rejects_junk_instead_of_saying_no():
    ctrl = vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX)
    for junk in ("abc", [np.nan, 0, 0.8], [0, 0]):
        with pytest.raises(vhip.StateError):
            vhip.is_capturable(ctrl, junk, COMD)
    assert vhip.is_capturable(ctrl, COM, COMD) is True
    assert vhip.is_capturable(ctrl, COM, [4.0, 0.0, -2.0]) is False


@pytest.mark.parametrize("dt", [5e-324, 1e-310])
def test_subnormal_time_steps_are_refused_with_the_cycle_count(dt):
    with pytest.raises(vhip.ProblemError, match="max_cycles"):
        vhip.simulate(vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX), COM, COMD, dt=dt, duration=1.0)


def test_simulate_refuses_a_com_below_the_surface_and_absurd_tolerances():
    ctrl = vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX)
    with pytest.raises(vhip.StateError, match="above the contact surface"):
        vhip.simulate(ctrl, [-0.1, 0.0, -0.5], COMD)
    with pytest.raises(vhip.ProblemError, match="rest_tolerance"):
        vhip.simulate(ctrl, COM, COMD, rest_tolerance=1e300)
    with pytest.raises(vhip.ProblemError, match="rest_tolerance"):
        vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX, rest_tolerance=1e300)
    with pytest.raises(vhip.ProblemError, match="mass"):
        vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX, mass=1e308)


@pytest.mark.parametrize("bad", ["abc", np.nan, None, -1.0, 1.0])
def test_max_cop_gain_is_checked_with_a_fixed_gain_too(bad):
    with pytest.raises(vhip.ProblemError, match="max_cop_gain"):
        vhip.Stabilizer3D(FOOT, 0.8, LMIN, LMAX, cop_gain=2.0, max_cop_gain=bad)


def test_contact_margins_and_axes_are_checked():
    for bad in ("0.01", None, np.nan, np.inf, True, 1j):
        with pytest.raises(vhip.ProblemError, match="margin"):
            FOOT.contains([0, 0, 0], bad)
        with pytest.raises(vhip.ProblemError, match="margin"):
            FOOT.project_inside([0.5, 0, 0], bad)
    assert FOOT.contains([0.11, 0, 0], -0.05) and not FOOT.contains([0.11, 0, 0], 0.02)
    with pytest.raises(vhip.ProblemError, match="inradius"):
        FOOT.project_inside([0.5, 0, 0], 0.1)  # the 0.12 x 0.06 foot shrunk by 10 cm is empty
    np.testing.assert_allclose(FOOT.project_inside([0.5, 0, 0], 0.01), [0.11, 0, 0], atol=1e-12)
    for e_x, e_y in (
        ([0, 0, 0], [0, 1, 0]),
        ([0, 0, 1], [0, 1, 0]),
        ([2, 0, 0], [0, 1, 0]),
        ([1, 0, 0], [1, 0, 0]),
    ):
        with pytest.raises(vhip.ProblemError, match="e_"):
            FOOT.horizontal_halfspace(e_x, e_y)


def test_problem_evaluations_need_a_candidate_phi():
    p = vhip.CaptureProblem(LMIN, LMAX, 0.8, 0.8, 0.1, 2.0, 4.0)
    for bad in (np.zeros(11), np.full(11, np.nan), -np.ones(11)):
        for method in (p.boundedness, p.cost, p.lambdas):
            with pytest.raises(vhip.ProblemError, match="phi"):
                method(bad)
    assert p.constraint_violation(np.zeros(11)) == np.inf  # documented: not a candidate
    sol = vhip.solve_capture_problem(p)
    assert abs(p.boundedness(sol.phi)) < 1e-9


def test_batch_status_index_and_reasons_use_public_names():
    b = vhip.solve_capture_problems(LMIN, LMAX, [0.8, np.nan], 0.8, 0.0, 2.0, 4.0)
    assert b.status(0) is vhip.SolutionStatus.OPTIMAL and b.status(-1) is vhip.SolutionStatus.INVALID_INPUT
    assert "target_height" in b.invalid[1] and "z_low" not in b.invalid[1]
    for bad in (5, -3, 1.0, "0"):
        with pytest.raises(vhip.ProblemError, match="index"):
            b.status(bad)


def test_omega_stays_exact_long_after_the_last_switch():
    ctrl = vhip.Stabilizer3D(vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06)), 0.8, LMIN, LMAX)
    sol = ctrl.compute([0.0, 0.0, 0.8], [1.0, 0.0, 0.0]).solution
    w0 = np.sqrt(sol.lambdas[0])
    late = np.array([sol.switch_times[-1] + 1.0, 150.0, 245.0, 1e6])
    np.testing.assert_allclose(sol.omega_from_t(late), w0, rtol=1e-12)
    s1 = sol.problem.s[1]
    np.testing.assert_allclose(sol.omega_from_s([0.0, 1e-200, 1e-160, 0.5 * s1, s1]), w0, rtol=1e-12)
    # and still the same function before the last switch
    early = sol.switch_times[-1] * np.array([0.0, 0.3, 0.9])
    np.testing.assert_allclose(sol.omega_from_t(early), sol.omega_from_s(sol.s_from_t(early)), rtol=1e-12)
    assert sol.omega_from_t(0.0) == pytest.approx(sol.omega_i, rel=1e-12)


def test_large_grids_keep_every_stiffness_inside_its_bounds():
    rng = np.random.default_rng(7)
    for _ in range(200):
        n = int(rng.integers(400, 1000))
        p = vhip.CaptureProblem(LMIN, LMAX, 0.8, rng.uniform(0.6, 1.0), rng.uniform(-0.5, 0.5),
                                rng.uniform(0, 3), rng.uniform(3, 5), nb_steps=n)  # fmt: skip
        sol = vhip.solve_capture_problem(p)
        if sol.found:
            assert np.all(sol.lambdas >= LMIN) and np.all(sol.lambdas <= LMAX)


def _objects():
    foot = vhip.Contact.from_rpy([0.1, 0, 0], [0.1, -0.1, 0.2], half_sizes=(0.12, 0.06))
    s3 = vhip.Stabilizer3D(foot, 0.8, LMIN, LMAX, mass=38.0, friction=0.7, warm_start=True)
    u = s3.compute(COM, COMD)
    out = {
        "contact": foot,
        "problem": vhip.CaptureProblem(LMIN, LMAX, 0.8, 0.8, 0.1, 2.0, 4.0),
        "limits": vhip.ProblemLimits(LMIN, LMAX, (0.7, 0.9)),
        "stabilizer3d": s3,
        "stabilizer2d": vhip.Stabilizer2D(foot, 0.8, LMIN, LMAX),
        "controls": u,
        "solution": u.solution,
        "result": vhip.simulate(s3, COM, COMD, duration=0.3),
        "batch": vhip.solve_capture_problems(LMIN, LMAX, 0.8, [0.7, 0.8], 0.0, 2.0, 4.0),
    }
    for cls in (CapturePointController, DCMController, KoolenController, LinearFeedbackController):
        out[cls.__name__] = cls(foot, 0.8, LMIN, LMAX)
    if "ipopt" in vhip.available_solvers:
        out["stabilizer3d_ipopt"] = vhip.Stabilizer3D(foot, 0.8, LMIN, LMAX, solver="ipopt")
    return out


def _outcome(controller):
    try:
        u = controller.compute([0.0, 0.0, 0.8], [0.4, 0.0, 0.0])
    except vhip.NoSolutionFound as exc:
        return exc.solution.status
    return tuple(np.round(u.cop, 9)), round(u.lambda_i, 9)  # warm and cold starts agree to 1e-9


@pytest.mark.parametrize("how", ["pickle", "deepcopy", "copy"])
def test_everything_can_be_copied_and_pickled(how):
    clone = {"pickle": lambda o: pickle.loads(pickle.dumps(o)), "deepcopy": copy.deepcopy, "copy": copy.copy}[
        how
    ]
    for name, obj in _objects().items():
        twin = clone(obj)
        assert type(twin) is type(obj), name
        if hasattr(obj, "compute"):
            assert _outcome(obj) == _outcome(twin), name
    foot = _objects()["contact"]
    twin = pickle.loads(pickle.dumps(foot))
    assert np.array_equal(twin.world_vertices, foot.world_vertices) and twin.inradius == foot.inradius


def test_a_run_whose_state_overflows_ends_with_a_failure_not_nan():
    import warnings

    from vhip.scenarios import push_recovery

    sc = push_recovery()
    ctrl = vhip.Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy overflow warning leaks either
        result = vhip.simulate(ctrl, sc.com, sc.comd, dt=1000.0, duration=1000.0)
    assert "overflowed" in result.failure and "shorten dt" in result.failure
    assert np.isfinite(result.com).all() and np.isfinite(result.comd).all()
    assert len(result.t) == len(result.cop) == len(result.com) - 1 == 0
    assert not result.metrics["came_to_rest"]


def _paper_stabilizer():
    from vhip.scenarios import push_recovery

    sc = push_recovery()
    return sc, vhip.Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds)


def test_simulate_refuses_runs_shorter_than_a_cycle_and_late_pushes():
    sc, ctrl = _paper_stabilizer()
    with pytest.raises(vhip.ProblemError, match="shorter than one control cycle"):
        vhip.simulate(ctrl, sc.com, sc.comd, dt=0.5, duration=0.2)
    with pytest.raises(vhip.ProblemError, match="before the end of the run") as exc:
        vhip.simulate(
            ctrl, sc.com, sc.comd, dt=0.03, duration=1.0, pushes=[(0.5, [0.1, 0, 0]), (1.2, [0.1, 0, 0])]
        )
    assert exc.value.field == "pushes"
    assert len(vhip.simulate(ctrl, sc.com, sc.comd, dt=0.03, duration=0.0).t) == 0  # an empty run stays valid


def test_stop_at_rest_waits_for_pending_pushes():
    sc, ctrl = _paper_stabilizer()
    rest = sc.contact.position + np.array([0.0, 0.0, sc.target_height])
    push = (1.0, [0.2, 0.0, 0.0])
    result = vhip.simulate(ctrl, rest, np.zeros(3), dt=0.03, duration=4.0, pushes=[push], stop_at_rest=True)
    assert result.t[-1] > 1.0  # it did not stop at rest before the push
    assert np.linalg.norm(result.comd[-1]) < 0.05 and result.came_to_rest


def test_step_time_is_bounded():
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0.1, 0], half_sizes=(0.12, 0.06))
    with pytest.raises(vhip.ProblemError, match="min_step_time"):
        vhip.StepStabilizer(stance, [target], target_height=0.8, lambda_min=0.981, lambda_max=19.62,
                            min_step_time=1e308)  # fmt: skip


@pytest.mark.parametrize(
    ("value", "field"),
    [("2", "swing_refinements"), (5, "swing_refinements"), ([1], r"swing_refinements\[0\]"),
     ([2, 2.5], r"swing_refinements\[1\]"), ([4, 2], "swing_refinements"),
     ([True], r"swing_refinements\[0\]"), ([200], r"swing_refinements\[0\]")],
)  # fmt: skip
def test_step_stabilizer_rejects_bad_swing_refinements(value, field):
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0.1, 0], half_sizes=(0.12, 0.06))
    with pytest.raises(vhip.ProblemError, match=field):
        vhip.StepStabilizer(stance, [target], target_height=0.8, lambda_min=0.981, lambda_max=19.62,
                            swing_refinements=value)  # fmt: skip


def test_step_stabilizer_default_swing_refinements_fit_the_grid_limit():
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0.1, 0], half_sizes=(0.12, 0.06))
    kw = dict(target_height=0.8, lambda_min=0.981, lambda_max=19.62)
    assert vhip.StepStabilizer(stance, [target], **kw).swing_refinements == (2,)
    assert vhip.StepStabilizer(stance, [target], nb_steps=600, **kw).swing_refinements == ()  # 1200 > 1000


def test_a_state_the_controller_cannot_act_on_is_a_recorded_failure():
    """Sweeps (vhip compare) count such states as not recovered: simulate records, it does not raise."""
    contact = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = vhip.Stabilizer2D(contact, 0.8, 0.981, 19.62)
    result = vhip.simulate(ctrl, [0.0, 0.0, 0.8], [0.0, 0.0, 0.3], duration=1.0)  # above the contact point
    assert result.failure is not None and "StateError" in result.failure
    assert len(result.t) == 0 and not result.came_to_rest
