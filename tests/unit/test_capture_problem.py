"""Capture problem data: validation, infeasible families, peer problems."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import PEER_DIR, load_peer_problem, peer_capture_problem

import vhip
from vhip import SolutionStatus

G = 9.81
GOOD = dict(
    lambda_min=0.1 * G,
    lambda_max=2 * G,
    target_height=0.8,
    init_zbar=0.8,
    init_zbar_deriv=0.1,
    init_omega_min=3.0,
    init_omega_max=4.0,
)


@pytest.mark.parametrize(
    "field, value",
    [
        ("lambda_min", math.nan),
        ("lambda_max", math.inf),
        ("lambda_min", 0.0),
        ("lambda_min", -1.0),
        ("lambda_max", 0.1 * G),
        ("target_height", 0.0),
        ("target_height", -0.8),
        ("target_height", (0.9, 0.7)),
        ("init_zbar", math.nan),
        ("init_zbar", 0.0),
        ("init_zbar_deriv", math.inf),
        ("init_omega_min", -0.1),
        ("init_omega_max", -1.0),
        ("init_omega_max", math.inf),
        ("nb_steps", 1),
        ("nb_steps", 2.5),
        ("gravity", 0.0),
    ],
)
def test_ill_posed_data_raises_problem_error_naming_the_field(field, value):
    kwargs = dict(GOOD)
    kwargs[field] = value
    with pytest.raises(vhip.ProblemError) as info:
        vhip.CaptureProblem(**kwargs)
    assert info.value.field == field
    assert field in str(info.value)
    assert isinstance(info.value, vhip.VHIPError)


@pytest.mark.parametrize("solver", vhip.available_solvers)
def test_empty_omega_ranges_are_infeasible_not_errors(solver):
    inverted = vhip.CaptureProblem(**{**GOOD, "init_omega_min": 4.0, "init_omega_max": 3.0})
    above = vhip.CaptureProblem(**{**GOOD, "init_omega_min": 4.5, "init_omega_max": 5.0})
    below = vhip.CaptureProblem(**{**GOOD, "init_omega_min": 0.1, "init_omega_max": 0.5})
    for problem in (inverted, above, below):
        sol = vhip.solve_capture_problem(problem, solver=solver)
        assert not sol.found
        assert sol.status == SolutionStatus.EMPTY_OMEGA_RANGE
        assert sol.phi is None


@pytest.mark.parametrize("solver", vhip.available_solvers)
def test_unreachable_target_height(solver):
    problem = vhip.CaptureProblem(**{**GOOD, "target_height": 0.3})  # g / z_f > 2 g
    sol = vhip.solve_capture_problem(problem, solver=solver)
    assert sol.status == SolutionStatus.TARGET_HEIGHT_UNREACHABLE and not sol.found


@pytest.mark.parametrize("solver", vhip.available_solvers)
@pytest.mark.parametrize("zbar_deriv", [-3.0, 4.0])
def test_boundedness_infeasible_families(solver, zbar_deriv):
    """Falling too fast (needs lambda > lambda_max) or rising too fast (< lambda_min)."""
    problem = vhip.CaptureProblem(**{**GOOD, "init_zbar_deriv": zbar_deriv})
    sol = vhip.solve_capture_problem(problem, solver=solver)
    assert not sol.found
    assert sol.status == SolutionStatus.BOUNDEDNESS_INFEASIBLE


def _peer_files():
    if not PEER_DIR.is_dir():
        pytest.skip(f"peer problems not found at {PEER_DIR}")
    return sorted(PEER_DIR.glob("Problem*.txt"))


@pytest.mark.parametrize("solver", vhip.available_solvers)
def test_peer_problems(solver):
    files = _peer_files()
    assert [f.name for f in files] == [f"Problem0{i}.txt" for i in range(1, 5)]
    for path in files:
        data = load_peer_problem(path)
        problem = peer_capture_problem(data)
        sol = vhip.solve_capture_problem(problem, solver=solver)
        if path.name == "Problem03.txt":
            assert not sol.found, sol
            assert sol.status == SolutionStatus.BOUNDEDNESS_INFEASIBLE
            # the peer's penalty answer violates the boundedness equality by ~0.14
            assert abs(problem.boundedness(data["Phi"])) > 0.1
            continue
        assert sol.found, (path.name, sol)
        assert problem.constraint_violation(sol.phi) <= 1e-9
        ref = data["Phi"]
        if path.name == "Problem02.txt":
            # its data is rounded to 6 digits: Phi to 1e-6 relative here, and
            # absolute once the rounding is undone (test below)
            assert np.all(np.abs(sol.phi - ref) <= 1e-6 * np.maximum(1.0, np.abs(ref))), path.name
        else:
            assert np.max(np.abs(sol.phi - ref)) <= 1e-6, path.name
        assert sol.cost <= problem.cost(ref) * (1 + 1e-6) + 1e-12 or problem.constraint_violation(ref) > 1e-9


def test_peer_problem02_reference_precision():
    """Problem02's Phi ends 2e-6 below its (6-digit) omega_i_min**2: the data was rounded.

    With the bound moved to the reference's phi_N, the exact optimum matches
    the reference Phi to 1e-6 (5e-7 measured), which shows the 2.3e-6 gap
    on the file's data comes from its rounding, not from the solver.
    """
    data = load_peer_problem(_peer_files()[1])
    problem = peer_capture_problem(data)
    ref = data["Phi"]
    assert ref[-1] < problem.init_omega_min**2 - 1e-6
    shifted = vhip.CaptureProblem(
        problem.lambda_min,
        problem.lambda_max,
        problem.target_height,
        problem.init_zbar,
        problem.init_zbar_deriv,
        math.sqrt(ref[-1]),
        problem.init_omega_max,
        10,
        problem.gravity,
    )
    sol = vhip.solve_capture_problem(shifted)
    assert np.max(np.abs(sol.phi - ref)) < 1e-6


def test_constraint_violation_detects_each_kind():
    problem = vhip.CaptureProblem(**GOOD)
    sol = vhip.solve_capture_problem(problem)
    assert problem.constraint_violation(sol.phi) <= 1e-12
    bad = sol.phi.copy()
    bad[-1] *= 1.5
    assert problem.constraint_violation(bad) > 1e-3
    assert problem.constraint_violation(sol.phi[:-1]) == math.inf
