"""Kinematic stepping of JVRC-1 (vhip.humanoid.stepping_demo, ``vhip humanoid --step``).

The point-mass StepStabilizer takes one step; the whole-body IK tracks the CoM, the stance sole,
the swing sole to the landing contact at the touchdown time, then the rear sole lifting off.
Skipped, with the reason, when the optional ``humanoid`` dependencies are not installed.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from humanoid_support import KINEMATIC, assert_joint_limits, parsed_args, require_modules

from vhip import VHIPError
from vhip.exceptions import HumanoidError, RenderError

pytestmark = pytest.mark.integration
require_modules(KINEMATIC)

from vhip.humanoid import command, stepping_demo  # noqa: E402
from vhip.humanoid.ik import FREE_SOLE, STANCE_SOLE  # noqa: E402

#: Simulated time of the short run [s]: the touchdown (0.255 s) and the rear foot's lift-off after it.
SHORT = 0.66


@pytest.fixture(scope="module")
def short_run():
    """The first 0.66 s of the stepping demo (the whole swing and the lift-off of the rear foot)."""
    return stepping_demo.track_step(duration=SHORT)


def test_one_step_onto_the_landing_contact(short_run):
    trajectory, metrics, _robot = short_run
    assert metrics["steps"] == 1
    assert metrics["liftoff_time"] == pytest.approx(0.0)  # too fast to stop in place: steps at once
    # after the min step time, within the cycle that follows it (the plans keep the 5 mm CoP margin)
    first = stepping_demo.MIN_STEP_TIME
    assert first <= metrics["touchdown_time"] < first + stepping_demo.CONTROL_PERIOD
    switches = np.flatnonzero(np.diff(trajectory.support))
    assert len(switches) == 1  # the support swaps at the first row after the touchdown
    assert trajectory.t[switches[0]] <= metrics["touchdown_time"] + 1e-9 < trajectory.t[switches[0] + 1]
    assert 0.9 < metrics["initial_speed"] < 1.2
    # every plan keeps the CoM within the legs' reach (the contacts are at z = 0)
    assert 0.85 < metrics["max_height"] < 0.92
    assert trajectory.com_ref[:, 2].max() <= metrics["max_height"]


def test_landing_sole_ends_on_the_landing_contact(short_run):
    trajectory, metrics, robot = short_run
    landing = trajectory.contacts[1]
    assert metrics["landing_error_at_touchdown"] < 1e-3  # measured 0.09 mm
    assert metrics["landing_sole_error_after_touchdown_max"] < 1e-3
    p, R = robot.frame_pose(trajectory.q[-1], FREE_SOLE)
    assert np.linalg.norm(p - landing.position) < 1e-3
    assert np.allclose(R, landing.rotation, atol=1e-3)


def test_com_and_stance_tracking(short_run):
    _trajectory, metrics, _robot = short_run
    assert metrics["com_error_rms"] < 1e-4  # measured 0.01 mm
    assert metrics["com_error_max"] < 5e-4
    assert metrics["stance_sole_position_error_max"] < 1e-3  # measured 0.14 mm
    assert metrics["stance_sole_orientation_error_max"] < 2e-3
    assert metrics["swing_sole_error_max"] < 2e-3


def test_swing_foot_in_the_air_and_no_foot_under_the_ground(short_run):
    trajectory, metrics, robot = short_run
    mid = int(np.argmin(np.abs(trajectory.t - 0.5 * metrics["touchdown_time"])))
    assert robot.frame_pose(trajectory.q[mid], FREE_SOLE)[0][2] > 0.05  # mid-swing
    assert robot.frame_pose(trajectory.q[-1], STANCE_SOLE)[0][2] > 0.05  # the rear foot lifted
    assert metrics["lowest_sole_height"] > -1e-4
    assert metrics["swing_height_max"] < 0.15


def test_joint_limits_hold(short_run):
    trajectory, metrics, robot = short_run
    assert metrics["joint_limits_ok"]
    assert_joint_limits(trajectory, robot)


def test_swing_profile_reaches_its_ends():
    start, end = np.array([0.0, 0.1, 0.08]), np.array([0.45, 0.075, 0.0])
    assert np.allclose(stepping_demo.swing_position(start, end, 0.0), start)
    assert np.allclose(stepping_demo.swing_position(start, end, 1.0), end)
    eps = 1e-4
    for tau in (0.0, 1.0):  # zero velocity at lift-off and touchdown
        a = stepping_demo.swing_position(start, end, tau - eps)
        b = stepping_demo.swing_position(start, end, tau + eps)
        assert np.linalg.norm(b - a) / (2 * eps) < 1e-2
    middle = stepping_demo.swing_position(start, end, 0.5)
    assert middle[2] == pytest.approx(0.04 + stepping_demo.CLEARANCE)


def test_command_writes_video_html_and_json(tmp_path, capsys):
    pytest.importorskip("mujoco", reason="video needs mujoco (pip install 'vhip[humanoid]')")
    pytest.importorskip("imageio_ffmpeg", reason="video needs imageio-ffmpeg")
    video, html, js, png = (tmp_path / n for n in ("step.mp4", "step.html", "m.json", "frame.png"))
    argv = ["--step", "--duration", "0.36", "--fps", "10", "--width", "160", "--height", "120"]
    argv += ["--video", str(video), "--html", str(html), "--json", str(js), "--frame-png", str(png)]
    try:
        status = command.run(parsed_args(*argv, no_progress=True))
    except RenderError as exc:
        if "offscreen rendering failed" in str(exc):
            pytest.skip(f"no offscreen OpenGL here: {exc}")
        raise
    assert status == 0
    assert "steps taken        1" in capsys.readouterr().out
    assert video.read_bytes()[4:8] == b"ftyp" and video.stat().st_size > 1000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = html.read_text(encoding="utf-8")
    assert "<canvas" in text and "__DATA__" not in text
    saved = json.loads(js.read_text(encoding="utf-8"))
    assert saved["steps"] == 1
    first = stepping_demo.MIN_STEP_TIME
    assert first <= saved["touchdown_time"] < first + stepping_demo.CONTROL_PERIOD


def test_frame_without_mujoco_gl_in_the_environment(tmp_path):
    """The demo picks EGL itself (before MuJoCo is imported): no display needed, no MUJOCO_GL set."""
    pytest.importorskip("mujoco", reason="frames need mujoco (pip install 'vhip[humanoid]')")
    png = tmp_path / "frame.png"
    argv = ["-m", "vhip", "humanoid", "--step", "--duration", "0.3", "--width", "160", "--height", "120"]
    argv += ["--frame-png", str(png), "--no-progress"]
    bare = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "PYOPENGL_PLATFORM")}

    def run(env):
        return subprocess.run([sys.executable, *argv], capture_output=True, text=True, timeout=120, env=env)

    proc = run(bare)
    if proc.returncode != 0 and run({**bare, "MUJOCO_GL": "egl"}).returncode != 0:
        pytest.skip(f"no offscreen OpenGL (EGL) here: {proc.stderr.strip()}")
    assert proc.returncode == 0, proc.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--step", "--physics"], "--step"),
        (["--step", "--study", "out"], "--step"),
        (["--step", "--push", "1", "0"], "--push"),
        (["--step", "--support", "two"], "--support"),
        (["--step", "--duration", "-1"], "duration"),
        (["--step", "--video", "out.avi"], "--video"),
        (["--step", "--json", "/nonexistent-dir/m.json"], "does not exist"),
        (["--step", "--duration", "0.15"], "expected one step"),
    ],
)
def test_bad_options_exit_2_with_one_line(argv, needle, capsys):
    assert command.main([*argv, "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("vhip: error: ") and needle in err and "\n" not in err


def test_errors_are_vhip_errors():
    with pytest.raises(VHIPError, match="--step") as info:
        command.run(parsed_args("--step", "--physics", no_progress=True))
    assert isinstance(info.value, HumanoidError) and isinstance(info.value, ValueError)


def test_frames_outline_the_landing_foothold_until_touchdown():
    from types import SimpleNamespace

    from vhip.humanoid.render_video import frame_overlays

    n = 5
    trajectory = SimpleNamespace(
        t=np.arange(n) * 0.1, com=np.zeros((n, 3)), com_ref=np.zeros((n, 3)), cop=np.zeros((n, 3))
    )
    support = [0, 0, 0, 1, 1]
    landing = np.ones((4, 3))
    overlays = list(
        frame_overlays(
            trajectory,
            np.arange(n),
            lambda k: np.zeros((4, 3)),
            lambda k, err: [f"{k}"],
            lambda k: landing if support[k] == 0 else None,
        )
    )
    assert [o.target is landing for o in overlays] == [True, True, True, False, False]
    assert overlays[-1].target is None
