"""Failure messages carry the numbers and say what would help."""

from __future__ import annotations

import pytest
from helpers import LMAX, LMIN

import vhip
from vhip.control import Stabilizer2D, Stabilizer3D


@pytest.fixture
def foot() -> vhip.Contact:
    return vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))


def _failure(ctrl, com, comd) -> vhip.NoSolutionFound:
    with pytest.raises(vhip.NoSolutionFound) as info:
        ctrl.compute(com, comd)
    return info.value


def test_too_fast_for_the_foot_gives_the_omega_bounds_and_hints(foot):
    exc = _failure(Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_gain=2.0), [0, 0, 0.8], [3.0, 0, 0])
    text = str(exc)
    assert exc.diagnosis.status is vhip.SolutionStatus.EMPTY_OMEGA_RANGE
    p = exc.problem
    assert (
        f"omega_i >= {p.init_omega_min:.3g} s^-1" in text and f"at most {p.init_omega_max:.3g} s^-1" in text
    )
    assert p.init_omega_min > p.init_omega_max
    assert "cop_gain='adaptive'" in text and "lambda_max" in text and "step" in text
    adaptive = _failure(Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_gain="adaptive"), [0, 0, 0.8], [3.0, 0, 0])
    assert "cop_gain='adaptive'" not in str(adaptive)  # already adaptive: not suggested again


def test_moving_away_says_so(foot):
    exc = _failure(Stabilizer3D(foot, 0.8, LMIN, LMAX), [0, 0, 0.8], [-1.0, 0, 0])
    assert "moves away from the foothold" in str(exc) and "nan" not in str(exc).lower()


def test_boundedness_failures_say_which_side(foot):
    low = _failure(Stabilizer2D(foot, 0.8, LMIN, LMAX), [0, 0, 0.8], [1.0, 0, -2.5])
    assert "stiffest admissible profile" in str(low) and "larger lambda_max" in str(low)
    assert "h = " in str(low) and "z_bar = 0.800 m" in str(low)
    high = _failure(Stabilizer2D(foot, 0.8, LMIN, LMAX), [0, 0, 0.8], [1.0, 0, 3.0])
    assert "softest admissible profile" in str(high) and "smaller lambda_min" in str(high)


def test_a_solution_can_explain_itself():
    p = vhip.CaptureProblem(LMIN, LMAX, 0.8, 0.8, 0.0, 5.0, 6.0)
    sol = vhip.solve_capture_problem(p)
    assert not sol.found
    d = sol.diagnosis
    assert d.status is vhip.SolutionStatus.EMPTY_OMEGA_RANGE and "sqrt(lambda_max) = 4.43" in d.message
    unreachable = vhip.CaptureProblem(0.98, 5.0, 0.8, 0.8, 0.0, 1.0, 2.0)
    assert "target height in [1.962, 10.01] m" in vhip.solve_capture_problem(unreachable).diagnosis.message
