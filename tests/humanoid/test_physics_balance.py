"""JVRC-1 under real dynamics: standing, a recovered push, a fall reported as a result, bad options."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from humanoid_support import PHYSICS, parsed_args, require_modules

pytestmark = pytest.mark.integration
require_modules(PHYSICS)

from vhip.humanoid.physics import simulate  # noqa: E402
from vhip.humanoid.physics.model import build_model  # noqa: E402


@pytest.fixture(scope="module")
def physics():
    return build_model()


@pytest.fixture(scope="module")
def one_foot(physics):
    return simulate.setup(simulate.RunOptions(support="one"), physics)


def _run(prepared, **options):
    opts = simulate.RunOptions(support=prepared.options.support, **options)
    return simulate.run(opts, progress=False, prepared=prepared).metrics


def test_stands_on_one_foot(one_foot):
    m = _run(one_foot, duration=2.0)
    assert not m["fell"] and m["came_to_rest"]
    assert m["com_deviation_max"] <= 1e-3  # drift from the rest CoM
    assert m["sole_slip_max"] < 1e-3 and m["sole_tilt_max"] < 0.01
    assert m["peak_torque_ratio"] < 1.0 and not m["self_collision"] and m["fallback_cycles"] == 0


def test_stands_on_two_feet(physics):
    prepared = simulate.setup(simulate.RunOptions(support="two"), physics)
    m = _run(prepared, duration=1.5)
    assert not m["fell"] and m["came_to_rest"]
    assert m["com_deviation_max"] <= 1e-3
    assert m["sole_slip_max"] < 1e-3 and m["sole_tilt_max"] < 0.01


def test_plan_bounded_by_the_legs_reach(one_foot):
    from vhip.humanoid.physics.stance import (
        KNEE_NEARLY_STRAIGHT,
        REACH_MARGIN,
        stance_knee_angle,
        standing_pose,
    )

    limits = one_foot.limits
    assert 0.87 < limits.max_height < 0.89  # one foot: 0.894 m (knee 0.25 rad) minus 1 cm
    reach = limits.max_height + REACH_MARGIN
    rest = limits.limits.cop_region.position
    q = standing_pose(
        one_foot.physics.robot,
        one_foot.support,
        rest + np.array([0.0, 0.0, reach - 2e-3]),
        pelvis_roll=simulate.ONE_FOOT_ROLLS[0],
        torso_roll=simulate.ONE_FOOT_ROLLS[1],
    )
    assert KNEE_NEARLY_STRAIGHT <= stance_knee_angle(one_foot.physics.robot, one_foot.support, q) < 0.45
    stabilizer = simulate.BalanceController("vhip", limits, 0.83, 9.81, 62.4).controller
    assert stabilizer.limits.max_height == limits.max_height and stabilizer.fallback


def test_recovered_push_tracks_the_point_mass_plan(one_foot):
    m = _run(one_foot, push=(0.25, 0.0), push_time=0.2, duration=1.2)
    assert not m["fell"] and m["fallback_cycles"] == 0
    assert m["com_deviation_max"] < 0.01  # the plan stays within the reach, the QP tracks it


def test_recovers_a_push(one_foot):
    m = _run(one_foot, push=(0.15, 0.0), push_time=0.2, duration=1.6)
    assert not m["fell"] and m["came_to_rest"] and m["time_to_rest"] > 0.0
    assert m["sole_slip_max"] < 5e-3 and m["sole_tilt_max"] < 0.035  # 2 deg
    assert 0.0 < m["peak_torque_ratio"] <= 1.0 + 1e-9
    assert m["qp_solve_time_mean"] > 0.0 and m["stabilizer_solve_time_mean"] > 0.0


def test_too_large_a_push_is_a_fall_not_an_exception(one_foot):
    m = _run(one_foot, push=(1.2, 0.0), push_time=0.1, duration=3.0)
    assert m["fell"] is True and 0.1 < m["fall_time"] < 3.0
    assert m["came_to_rest"] is False and m["time_to_rest"] is None
    # Stabilizer3D(fallback=True): no capture plan -> the braking action, counted with its reason
    assert m["fallback_cycles"] > 0 and "no capture solution" in m["fallback_reason"]
    json.dumps(m)  # JSON-ready


@pytest.mark.parametrize(
    "argv",
    [
        ["--physics", "--support", "three"],
        ["--physics", "--controller", "lqr"],
        ["--physics", "--push", "nan", "0"],
        ["--physics", "--push", "40", "0"],
        ["--physics", "--torque-limit", "0"],
        ["--physics", "--torque-limit", "-5"],
        ["--physics", "--push", "0.1", "0", "--push-time", "9", "--duration", "2"],
        ["--physics", "--json", "out.txt"],
        ["--physics", "--scenario", "tilted", "--push", "0.1", "0"],
        ["--physics", "--scenario", "tilted", "--push", "0.1", "0", "--duration", "0.05"],
        ["--physics", "--scenario", "tilted", "--support", "two"],
        ["--physics", "--frame-png", "frame.jpg"],
        ["--physics", "--plan-limits", "robot"],
        ["--study", "study", "--plan-limits", "robot"],  # before the folder is made
        ["--plan-limits", "sole"],
        ["--push", "0.3", "0"],  # physics options without --physics
        ["--controller", "dcm"],
        ["--torque-limit", "150"],
        ["--quick"],
        ["--study", "/proc/no-such-folder"],  # checked before the study's minutes of work
    ],
)
def test_bad_options_exit_2_before_simulating(argv, tmp_path):
    before = set(tmp_path.iterdir())
    proc = subprocess.run(
        [sys.executable, "-m", "vhip.humanoid", *argv],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=60,
    )
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vhip: error:"), proc.stderr
    assert set(tmp_path.iterdir()) == before  # nothing written


def test_physics_options_parsed():
    from vhip.humanoid.physics.command import physics_options

    options = physics_options(
        parsed_args(
            "--physics",
            "--support",
            "two",
            "--push",
            "0.3",
            "0.1",
            "--torque-limit",
            "150",
            "--controller",
            "dcm",
        )
    )
    assert options.support == "two" and options.push == (0.3, 0.1) and options.torque_limit == 150.0
    assert options.controller == "dcm" and not options.record
    assert options.plan_limits is None and options.plan_source == "actuation"
    sole = physics_options(parsed_args("--physics", "--plan-limits", "sole"))
    assert sole.plan_limits == "sole" and sole.plan_source == "sole"
