"""Kinematic push recovery of JVRC-1 (vhip.humanoid.kinematic): tracking, limits, outputs, options.

Skipped, with the reason, when the optional ``humanoid`` dependencies are not
installed (``pip install "vhip[humanoid]"``).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from humanoid_support import KINEMATIC, assert_joint_limits, parsed_args, require_modules

from vhip import VHIPError
from vhip.exceptions import HumanoidError, MissingDependency, RenderError

pytestmark = pytest.mark.integration
require_modules(KINEMATIC)

from vhip.humanoid import command, kinematic, kinematic_run, robot, scenario  # noqa: E402
from vhip.humanoid.ik import STANCE_SOLE  # noqa: E402


@pytest.fixture(scope="module")
def short_run():
    """0.6 s of the push recovery (the fastest part of the motion)."""
    return kinematic.track(duration=0.6)


def test_robot_model_from_urdf():
    jvrc = robot.load_robot()
    assert jvrc.mass == pytest.approx(62.4, abs=0.5)  # JVRC-1 URDF inertias
    for frame in ("r_sole", "l_sole", "PELVIS_S"):
        assert jvrc.model.existFrame(frame)


def test_initial_pose_matches_scenario():
    jvrc = robot.load_robot()
    scene, _tasks, _offset = scenario.build_scenario(jvrc)
    assert np.allclose(jvrc.com(scene.q0), scene.com, atol=1e-6)
    p, R = jvrc.frame_pose(scene.q0, STANCE_SOLE)
    assert np.allclose(p, scene.contact.position, atol=1e-5)
    assert np.allclose(R, scene.contact.rotation, atol=1e-4)
    assert jvrc.limit_violation(scene.q0) <= 0.0
    assert 1.3 < np.linalg.norm(scene.comd) < 1.5  # the paper's ~1.4 m/s


def test_tracking_bounds(short_run):
    trajectory, metrics, _robot = short_run
    assert metrics["com_error_rms"] <= 1e-3
    assert metrics["com_error_max"] <= 5e-3
    assert metrics["sole_position_error_max"] <= 1e-3
    assert metrics["sole_orientation_error_max"] <= 5e-3
    # the pendulum moved: this is not a trivial run
    assert np.linalg.norm(trajectory.com_ref[-1] - trajectory.com_ref[0]) > 0.2


def test_paper_target_height_within_the_reach(short_run):
    _trajectory, metrics, _robot = short_run
    assert metrics["target_height"] == pytest.approx(0.8)  # the paper's, no longer lowered
    assert 0.85 < metrics["leg_reach"] < 0.9  # JVRC-1's straight-ish stance leg (knee 0.25 rad)
    low, high = metrics["com_height_range"]
    assert metrics["max_height"] > 0.8 and high > low


def test_joint_limits_hold(short_run):
    trajectory, metrics, jvrc = short_run
    assert metrics["joint_limits_ok"]
    assert_joint_limits(trajectory, jvrc)


def test_video_and_html_written(tmp_path):
    pytest.importorskip("mujoco", reason="video needs mujoco (pip install 'vhip[humanoid]')")
    pytest.importorskip("imageio_ffmpeg", reason="video needs imageio-ffmpeg")
    video, html, js, png = (tmp_path / n for n in ("push.mp4", "push.html", "m.json", "frame.png"))
    try:
        metrics = kinematic_run.run_humanoid_push(
            duration=0.3,
            video=str(video),
            html=str(html),
            json_path=str(js),
            frame_png=str(png),
            fps=10,
            width=160,
            height=120,
        )
    except RenderError as exc:
        if "offscreen rendering failed" in str(exc):
            pytest.skip(f"no offscreen OpenGL here: {exc}")
        raise
    assert video.stat().st_size > 1000
    assert video.read_bytes()[4:8] == b"ftyp"  # an mp4 container
    text = html.read_text(encoding="utf-8")
    assert "<canvas" in text and '"nframes":4' in text and "http" not in text.split("<script>")[1]
    assert "__DATA__" not in text
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    saved = json.loads(js.read_text(encoding="utf-8"))
    assert saved["com_error_max"] == metrics["com_error_max"] <= 5e-3


@pytest.mark.parametrize(
    "overrides, needle",
    [
        ({"duration": -1.0}, "duration"),
        ({"duration": float("nan")}, "duration"),
        ({"fps": 0.0}, "fps"),
        ({"width": 15}, "width"),
        ({"height": 121}, "height"),
        ({"video": "out.avi"}, "--video"),
        ({"html": "/nonexistent-dir/x.html"}, "does not exist"),
    ],
)
def test_bad_options_one_line_error(overrides, needle):
    with pytest.raises(VHIPError, match=needle) as info:
        command.run(parsed_args(no_progress=True, **overrides))
    assert isinstance(info.value, ValueError) and isinstance(info.value, HumanoidError)
    assert "\n" not in str(info.value)


def test_cli_options_parsed():
    args = parsed_args()
    assert args.video is None and args.html is None and not args.physics
    assert args.duration is None and args.fps == 30.0
    assert (args.width, args.height) == (960, 720) and not args.no_progress


def test_missing_dependency_message():
    from vhip._optional import require

    with pytest.raises(MissingDependency, match=r"pip install \"vhip\[humanoid\]\"") as info:
        require("pinocchio.vhip_no_such_module_for_test")
    assert isinstance(info.value, VHIPError) and isinstance(info.value, ImportError)
