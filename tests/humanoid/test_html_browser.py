"""The HTML players open in a real browser (headless Chromium) and show the robot and the timeline.

Skipped when ``/usr/bin/chromium`` is absent (Debian package ``chromium``).
"""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest
from humanoid_support import KINEMATIC, PHYSICS, require_modules

pytestmark = pytest.mark.integration
CHROMIUM = "/usr/bin/chromium"
if not os.path.exists(CHROMIUM):
    pytest.skip(
        "headless browser test needs /usr/bin/chromium (apt-get install chromium)", allow_module_level=True
    )
require_modules({**KINEMATIC, **PHYSICS})
Image = pytest.importorskip("PIL.Image")

WIDTH, HEIGHT, BAR = 800, 600, 64  # window [px]; the player's bar (slider, time) is the bottom 64 px


def screenshot(page, out) -> np.ndarray:
    """RGB screenshot of a local page after 1.5 s of (virtual) time, software WebGL."""
    subprocess.run(
        [
            CHROMIUM,
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--hide-scrollbars",
            f"--window-size={WIDTH},{HEIGHT}",
            "--virtual-time-budget=1500",
            f"--screenshot={out}",
            f"file://{page}",
        ],
        capture_output=True,
        timeout=60,
        check=False,
    )
    assert out.exists(), "chromium wrote no screenshot"
    return np.asarray(Image.open(out).convert("RGB")).astype(int)


def assert_robot_and_timeline(image: np.ndarray) -> None:
    scene, bar = image[: HEIGHT - BAR], image[HEIGHT - BAR :]
    r, g, b = scene[..., 0], scene[..., 1], scene[..., 2]
    orange = (r > 180) & (g > 60) & (g < 170) & (b < 90)  # the JVRC-1 shell colour
    assert orange.sum() > 300, "no robot in the WebGL view"
    assert scene.std() > 10, "blank page"
    blue = (bar[..., 2] > 180) & (bar[..., 0] < 80)  # the time slider
    dark = bar.sum(axis=2) < 200  # the time label and the button's text
    assert blue.sum() > 50 and dark.sum() > 50, "no timeline under the view"


def test_kinematic_player_in_chromium(tmp_path):
    from vhip.humanoid.kinematic_run import run_humanoid_push

    page = tmp_path / "kinematic.html"
    run_humanoid_push(duration=0.15, html=str(page), fps=10, progress=False)
    assert_robot_and_timeline(screenshot(page, tmp_path / "kinematic.png"))


def test_physics_player_in_chromium(tmp_path):
    from vhip.humanoid.physics.outputs import write_physics_html
    from vhip.humanoid.physics.simulate import RunOptions, run

    page = tmp_path / "physics.html"
    result = run(RunOptions(support="one", push=(0.1, 0.0), push_time=0.05, duration=0.3, record=True), False)
    write_physics_html(result, str(page), 10.0)
    assert_robot_and_timeline(screenshot(page, tmp_path / "physics.png"))
