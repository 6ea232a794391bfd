"""Stabilizers: controls, rest, pushes from rest, and every bad state."""

from __future__ import annotations

import math

import numpy as np
import pytest

import vhip
from vhip.control import Stabilizer2D, Stabilizer3D
from vhip.model import rotation_from_rpy

G = 9.81
LMIN, LMAX = 0.1 * G, 2 * G


@pytest.fixture
def flat() -> vhip.Contact:
    return vhip.Contact([0.3, 0.0, 0.0], np.eye(3), half_sizes=(0.12, 0.06))


@pytest.fixture
def tilted() -> vhip.Contact:
    return vhip.Contact([0.25, -0.1, 0.02], rotation_from_rpy(-0.2, -0.25, 0.4), half_sizes=(0.12, 0.06))


def test_2d_controls(flat):
    ctrl = Stabilizer2D(flat, 0.8, LMIN, LMAX)
    out = ctrl.compute([0.0, 0.0, 0.8], [1.0, 0.0, 0.1])
    assert np.allclose(out.cop, flat.position)
    assert np.isclose(out.omega_i, 1.0 / 0.3)
    assert LMIN <= out.lambda_i <= LMAX
    assert out.problem.init_omega_min == out.problem.init_omega_max == out.omega_i
    assert np.isclose(out.lambda_i, out.solution.lambda_i)


def test_3d_controls_and_cop_on_surface_inside_polygon(tilted, rng):
    ctrl = Stabilizer3D(tilted, 0.8, LMIN, LMAX)
    for _ in range(30):
        comd = np.array([rng.uniform(0.3, 1.2), rng.uniform(-0.3, 0.1), rng.uniform(-0.2, 0.4)])
        try:
            out = ctrl.compute([0.0, 0.0, 0.8], comd)
        except vhip.NoSolutionFound:
            continue
        assert abs((out.cop - tilted.position) @ tilted.normal) < 1e-12
        assert tilted.margin(out.cop) >= -1e-9
        assert LMIN - 1e-9 <= out.lambda_i <= LMAX + 1e-9
        k = out.cop_gain  # the gain of this cycle (the default adaptive gain varies)
        # corrected Eq. (48): p = k (cbar + cbar_dot / omega) in the frame of Fig. 1
        ex, ey = out.frame[0], out.frame[1]
        rel = np.array([0.0, 0.0, 0.8]) - tilted.position
        p = k * (np.array([rel @ ex, rel @ ey]) + np.array([comd @ ex, comd @ ey]) / out.omega_i)
        horizontal = out.cop - tilted.position
        assert np.allclose([horizontal @ ex, horizontal @ ey], p, atol=1e-12)


def test_3d_frame_and_invariance_to_rotations_about_vertical(tilted):
    """Problem 2 is invariant by rotation about e_z: rotating the world rotates the controls."""
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([0.74, -0.3, 0.1])
    out = Stabilizer3D(tilted, 0.8, LMIN, LMAX).compute(com, comd)
    assert np.allclose(out.frame[0][:2], tilted.position[:2] / np.linalg.norm(tilted.position[:2]))
    assert np.isclose(out.frame[0] @ out.frame[1], 0.0) and np.allclose(out.frame[2], [0, 0, 1])
    yaw = rotation_from_rpy(0.0, 0.0, 1.1)
    turned = vhip.Contact(yaw @ tilted.position, yaw @ tilted.rotation, half_sizes=(0.12, 0.06))
    out2 = Stabilizer3D(turned, 0.8, LMIN, LMAX).compute(yaw @ com, yaw @ comd)
    assert np.allclose(out2.cop, yaw @ out.cop, atol=1e-12)
    assert np.isclose(out2.lambda_i, out.lambda_i, rtol=1e-10)


def test_rest_controls(flat, tilted):
    for ctrl in (Stabilizer2D(flat, 0.8, LMIN, LMAX), Stabilizer3D(tilted, 0.8, LMIN, LMAX)):
        c = ctrl.contact.position + np.array([0, 0, 0.8])
        out = ctrl.compute(c, np.zeros(3))
        assert out.at_rest and out.solution is None
        assert np.allclose(out.cop, ctrl.contact.position)
        assert np.isclose(out.lambda_i, G / 0.8)


def test_push_from_rest_in_3d(tilted):
    """CoM right above the contact point, moving: any horizontal e_x serves (NOTES)."""
    ctrl = Stabilizer3D(tilted, 0.8, LMIN, LMAX)
    c = tilted.position + np.array([0, 0, 0.8])
    for v in ([0.05, 0.02, 0.0], [0.0, 0.0, 0.2], [0.0, 0.0, -0.2]):
        out = ctrl.compute(c, v)
        assert not out.at_rest and out.solution.found
        assert all(math.isfinite(x) for x in (*out.cop, out.lambda_i, out.omega_i))
        assert tilted.margin(out.cop) >= -1e-9
    # at rest above the contact but below the target height: Problem 2 lifts the CoM
    out = ctrl.compute(tilted.position + np.array([0, 0, 0.75]), np.zeros(3))
    assert not out.at_rest and out.lambda_i > G / 0.75


def test_push_from_rest_in_2d_is_a_state_error(flat):
    ctrl = Stabilizer2D(flat, 0.8, LMIN, LMAX)
    with pytest.raises(vhip.StateError):
        ctrl.compute(flat.position + np.array([0, 0, 0.8]), [0.3, 0, 0])


@pytest.mark.parametrize("cls", [Stabilizer2D, Stabilizer3D])
def test_bad_states_raise_state_error(cls, flat):
    ctrl = cls(flat, 0.8, LMIN, LMAX)
    bad = [
        ([0, 0, np.nan], [1, 0, 0], "com"),
        ([0, 0, 0.8], [np.inf, 0, 0], "comd"),
        ([0, 0, 0.8, 1.0], [1, 0, 0], "com"),
        ([0, 0, 0.0], [1, 0, 0], "com"),  # on the surface
        ([0, 0, -0.1], [1, 0, 0], "com"),  # below it
        ("abc", [1, 0, 0], "com"),
    ]
    for com, comd, field in bad:
        with pytest.raises(vhip.StateError) as info:
            ctrl.compute(com, comd)
        assert info.value.field == field
        assert isinstance(info.value, vhip.VHIPError)


def test_2d_specific_state_errors(flat):
    ctrl = Stabilizer2D(flat, 0.8, LMIN, LMAX)
    with pytest.raises(vhip.StateError, match=r"lateral velocity 0\.2 m/s"):
        ctrl.compute([0, 0, 0.8], [1.0, 0.2, 0.0])
    with pytest.raises(vhip.StateError, match="not moving towards"):
        ctrl.compute([0, 0, 0.8], [-0.5, 0.0, 0.0])


@pytest.mark.parametrize("cls", [Stabilizer2D, Stabilizer3D])
def test_no_solution_found_carries_problem_and_solution(cls, flat):
    ctrl = cls(flat, 0.8, LMIN, LMAX)
    with pytest.raises(vhip.NoSolutionFound) as info:
        ctrl.compute([0, 0, 0.8], [4.0, 0.0, -2.0])  # far too fast
    err = info.value
    assert isinstance(err, vhip.VHIPError)
    assert isinstance(err.problem, vhip.CaptureProblem)
    assert not err.solution.found and err.solution.status.value in str(err)


def test_stabilizer_rejects_bad_parameters(flat):
    with pytest.raises(vhip.ProblemError, match="lambda_min"):
        Stabilizer3D(flat, 0.8, -1.0, LMAX)
    with pytest.raises(vhip.ProblemError, match="target_height"):
        Stabilizer2D(flat, 0.0, LMIN, LMAX)
    with pytest.raises(vhip.ProblemError, match="cop_gain"):
        Stabilizer3D(flat, 0.8, LMIN, LMAX, cop_gain=1.0)
    with pytest.raises(vhip.ProblemError, match="nb_steps"):
        Stabilizer3D(flat, 0.8, LMIN, LMAX, nb_steps=1)
    with pytest.raises(vhip.SolverNotFound):
        Stabilizer3D(flat, 0.8, LMIN, LMAX, solver="nope")
    off = vhip.Contact([0, 0, 0], vertices=[[0.1, 0.1], [0.2, 0.1], [0.2, 0.2], [0.1, 0.2]])
    with pytest.raises(vhip.ProblemError, match="contact point"):
        Stabilizer3D(off, 0.8, LMIN, LMAX)


@pytest.mark.skipif("ipopt" not in vhip.available_solvers, reason="casadi not installed")
def test_solvers_give_the_same_controls(tilted):
    outs = [
        Stabilizer3D(tilted, 0.8, LMIN, LMAX, solver=s).compute([0, 0, 0.8], [0.74, -0.3, 0.1])
        for s in ("dedicated", "ipopt")
    ]
    assert np.allclose(outs[0].cop, outs[1].cop, atol=1e-6)
    assert np.isclose(outs[0].lambda_i, outs[1].lambda_i, rtol=1e-6)


def test_fast_path_matches_reference_implementation(tilted, rng):
    ctrl = Stabilizer3D(tilted, 0.8, LMIN, LMAX)
    assert ctrl.backend.cycle3d() is not None  # the dedicated backend runs the fused cycle
    compared = 0
    for _ in range(200):
        com = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.7, 0.95)])
        towards = (tilted.position - com)[:2] / np.linalg.norm((tilted.position - com)[:2])
        horizontal = rng.uniform(0.2, 1.0) * towards + rng.uniform(-0.15, 0.15, 2)
        comd = np.array([*horizontal, rng.uniform(-0.3, 0.4)])
        try:
            ref = ctrl.compute_reference(com, comd)
        except vhip.NoSolutionFound as exc:
            with pytest.raises(vhip.NoSolutionFound) as info:
                ctrl.compute(com, comd)
            assert info.value.solution.status == exc.solution.status
            continue
        fast = ctrl.compute(com, comd)
        compared += 1
        assert np.allclose(fast.cop, ref.cop, atol=1e-12)
        assert np.isclose(fast.lambda_i, ref.lambda_i, rtol=1e-12)
        assert np.isclose(fast.omega_i, ref.omega_i, rtol=1e-12)
        assert np.allclose(fast.frame, ref.frame)
        assert np.isclose(fast.problem.init_omega_min, ref.problem.init_omega_min, rtol=1e-12, atol=1e-15)
        assert np.isclose(fast.problem.init_zbar_deriv, ref.problem.init_zbar_deriv, rtol=1e-12, atol=1e-15)
    assert compared > 20


def test_adaptive_cop_gain_recovers_more_and_matches_reference():
    foot = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    paper = Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_gain=2.0)
    adaptive = Stabilizer3D(foot, 0.8, LMIN, LMAX)  # the default
    assert adaptive.adaptive
    com = np.array([0.0, 0.0, 0.8])
    push = np.array([0.35, 0.0, 0.0])  # too strong for k = 2 from rest on a flat foot
    with pytest.raises(vhip.NoSolutionFound):
        paper.compute(com, push)
    out = adaptive.compute(com, push)
    assert 1.0 < out.cop_gain < 2.0
    assert foot.margin(out.cop) >= -1e-9
    ref = adaptive.compute_reference(com, push)
    assert ref.cop_gain == out.cop_gain and np.allclose(ref.cop, out.cop, atol=1e-12)
    # where k = 2 works the adaptive gain is the paper's
    small = np.array([0.04, 0.0, 0.0])
    assert adaptive.compute(com, small).cop_gain == 2.0
    with pytest.raises(vhip.ProblemError, match="cop_gain"):
        Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_gain="fancy")


def test_contract_names_at_top_level_and_column_inputs(tilted):
    for name in ("Stabilizer2D", "Stabilizer3D", "Controls", "simulate", "Push", "is_capturable"):
        assert hasattr(vhip, name)
    ctrl = vhip.Stabilizer3D(tilted, 0.8, LMIN, LMAX)
    flat = ctrl.compute([0.0, 0.0, 0.8], [0.74, -0.3, 0.1])
    column = ctrl.compute(np.array([[0.0], [0.0], [0.8]]), [[0.74, -0.3, 0.1]])
    assert np.allclose(flat.cop, column.cop)


def test_2d_still_above_the_contact_at_another_height_gets_rest_controls(flat):
    ctrl = Stabilizer2D(flat, 0.8, LMIN, LMAX)
    out = ctrl.compute(flat.position + np.array([0, 0, 0.7]), np.zeros(3))
    assert out.at_rest and np.isclose(out.lambda_i, G / 0.7)
    tilted_low = vhip.Contact(
        [0.3, 0.0, 0.0], vhip.rotation_from_rpy(0.0, -0.3, 0.0), half_sizes=(0.12, 0.06)
    )
    with pytest.raises(vhip.StateError, match="above the contact surface and the contact point"):
        Stabilizer2D(tilted_low, 0.8, LMIN, LMAX).compute([0.0, 0.0, -0.01], [1.0, 0, 0])


@pytest.mark.skipif("ipopt" not in vhip.available_solvers, reason="casadi not installed")
def test_ipopt_never_raises_on_degenerate_ranges():
    lam = G / 0.8
    w = np.sqrt(lam)
    p = vhip.CaptureProblem(lam * (1 - 1e-12), lam * (1 + 1e-12), 0.8, 0.8, 0.0, w, w, 2, G)
    for solver in vhip.available_solvers:
        sol = vhip.solve_capture_problem(p, solver=solver)
        assert sol.status in tuple(vhip.SolutionStatus)
