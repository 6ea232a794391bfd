"""The examples run standalone, with current names only, and write where they are told."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.integration

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _run(script: str, *argv: str, cwd: Path) -> str:
    proc = subprocess.run(
        [sys.executable, "-W", "error::DeprecationWarning", str(EXAMPLES / script), *argv],
        capture_output=True, text=True, cwd=cwd, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_control_loop_example(tmp_path):
    out = _run("control_loop.py", cwd=tmp_path)
    assert "after 100 cycles" in out and "force" in out


def test_figure_examples_write_to_the_current_folder_or_the_given_path(tmp_path):
    pytest.importorskip("matplotlib")
    out = _run("plot_push_recovery.py", cwd=tmp_path)
    assert (tmp_path / "push_recovery.png").stat().st_size > 10_000
    assert "at rest after 2.58 s" in out  # the README's number
    target = tmp_path / "sub" / "fig2.svg"
    target.parent.mkdir()
    out = _run(
        "fig2_saturation.py", "--output", str(target), "--distances", "0.175", "0.3", "0.4", cwd=tmp_path
    )
    assert target.stat().st_size > 10_000 and not (tmp_path / "fig2_saturation.png").exists()


def test_step_example_steps_once_when_in_place_is_not_enough(tmp_path):
    pytest.importorskip("matplotlib")
    out = _run("step_recovery.py", cwd=tmp_path)
    assert "touchdown at 0.30 s, at rest after 2.82 s" in out  # the README's numbers
    assert (tmp_path / "step_recovery.png").stat().st_size > 10_000
    out = _run("step_recovery.py", "--speed", "0.4", "--output", str(tmp_path / "slow.svg"), cwd=tmp_path)
    assert "no step, at rest after" in out  # stopped in place
    for argv in (["--speed", "nan"], ["--output", str(tmp_path / "run.xyz")]):
        proc = subprocess.run(
            [sys.executable, str(EXAMPLES / "step_recovery.py"), *argv],
            capture_output=True, text=True, cwd=tmp_path, timeout=600,
        )  # fmt: skip
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "error" in proc.stderr, proc.stderr


def test_step_limits_example_maps_and_steps_within_the_robot_limits(tmp_path):
    pytest.importorskip("matplotlib")
    out = _run("step_limits.py", cwd=tmp_path)
    assert "655 capturable footholds, 149 within the robot's limits" in out  # the README's numbers
    assert "stepped to (0.60, 0.10) m of 25 candidates" in out and "CoP margin 5.0 mm" in out
    assert (tmp_path / "step_limits.png").stat().st_size > 10_000
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / "step_limits.py"), "--output", str(tmp_path / "map.xyz")],
        capture_output=True, text=True, cwd=tmp_path, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "error" in proc.stderr, proc.stderr


def test_saturation_sweep_uses_the_cop_first_then_the_height():
    from vhip.analysis.saturation import default_foothold, saturation_sweep

    contact = default_foothold()
    close, middle, far = saturation_sweep([0.175, 0.3, 0.4], contact=contact)
    half_length = 0.12
    for run in (close, middle, far):
        assert run.result is not None and run.result.metrics["came_to_rest"]
    local = [contact.local_coordinates(run.initial_cop)[0] for run in (close, middle, far)]
    z = [run.result.com[:, 2] for run in (close, middle, far)]
    # middle distance: CoP inside the sole, constant height as a LIPM
    assert abs(local[1]) < half_length - 0.05 and np.ptp(z[1]) < 2e-3
    # closer: CoP saturated on the front edge, CoM rises; further: back edge, CoM lowers
    assert local[0] == pytest.approx(half_length, abs=1e-6) and z[0].max() - 0.8 > 0.05
    assert local[2] == pytest.approx(-half_length, abs=1e-6) and 0.8 - z[2].min() > 0.05
    with pytest.raises(Exception, match="distances"):
        saturation_sweep([0.2, float("nan")])


def test_plan_caption_explains_the_receding_horizon():
    import vhip
    from vhip.control.plan import plan_trajectory
    from vhip.scenarios import push_recovery
    from vhip.simulation import simulate
    from vhip.viz.plan_plots import receding_horizon_caption

    sc = push_recovery()
    ctrl = vhip.Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds, cop_gain=2.0, cop_margin=0.0)
    controls = ctrl.compute(sc.com, sc.comd)
    plan = plan_trajectory(
        controls, sc.com, sc.comd, np.linspace(0, 2.5, 251), cop_gain=2.0, contact=sc.contact
    )
    text = receding_horizon_caption(plan, simulate(ctrl, sc.com, sc.comd, duration=2.5))
    assert "receding horizon" in text and "+29.9 cm" in text and "+11.1 cm" in text
