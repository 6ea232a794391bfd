"""Figures, animation and ``vhip plan`` run headless and write non-empty files."""

from __future__ import annotations

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import vhip  # noqa: E402
from vhip import viz as plots  # noqa: E402
from vhip.cli import main  # noqa: E402
from vhip.control import Stabilizer3D  # noqa: E402
from vhip.control.plan import plan_stabilizer  # noqa: E402
from vhip.scenarios import push_recovery  # noqa: E402
from vhip.simulation import simulate  # noqa: E402
from vhip.viz.animation import animate_run  # noqa: E402

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def run():
    sc = push_recovery()
    ctrl = Stabilizer3D(sc.contact, sc.target_height, *sc.lambda_bounds)
    controls = ctrl.compute(sc.com, sc.comd)
    result = simulate(ctrl, sc.com, sc.comd, dt=0.05, duration=2.0)
    assert result.failure is None
    return sc, ctrl, controls, result


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _non_empty(path) -> None:
    assert path.exists() and path.stat().st_size > 1000


def test_axes_functions_draw_on_given_and_new_axes(run, tmp_path):
    sc, ctrl, controls, result = run
    sol = controls.solution
    fig, axes = plt.subplots(2, 2)
    assert plots.plot_stiffness_s(sol, axes[0, 0]) is axes[0, 0]
    assert plots.plot_stiffness_t(sol, axes[0, 1], horizon=2.0) is axes[0, 1]
    assert axes[0, 0].get_xlabel().startswith("$s$") and "[s" in axes[0, 0].get_ylabel()
    assert axes[0, 1].get_xlabel() == "time [s]"
    fig.savefig(tmp_path / "stiffness.png")
    _non_empty(tmp_path / "stiffness.png")
    ax3 = plots.plot_run_3d(result)
    assert ax3.name == "3d" and ax3.get_zlabel() == "z [m]"
    ax3.figure.savefig(tmp_path / "run3d.png")
    _non_empty(tmp_path / "run3d.png")
    series = plots.plot_run_timeseries(result)
    assert len(series) == 4 and series[-1].get_xlabel() == "time [s]"
    series[0].figure.savefig(tmp_path / "series.png")
    _non_empty(tmp_path / "series.png")
    _, plan = plan_stabilizer(ctrl, sc.com, sc.comd, np.linspace(0.0, 2.0, 81))
    pair = plots.plot_plan_vs_run(plan, result)
    pair[0].figure.savefig(tmp_path / "plan_vs_run.png")
    _non_empty(tmp_path / "plan_vs_run.png")


def test_save_run_and_plan_figures(run, tmp_path):
    sc, ctrl, controls, result = run
    assert plots.save_run_figure(result, tmp_path / "run.png") == str(tmp_path / "run.png")
    _non_empty(tmp_path / "run.png")
    plots.save_plan_figure(controls, sc.com, sc.comd, ctrl.cop_gain, tmp_path / "plan.png", result=result)
    _non_empty(tmp_path / "plan.png")
    svg = tmp_path / "plan.svg"
    plots.save_plan_figure(controls, sc.com, sc.comd, ctrl.cop_gain, svg, contact=sc.contact)
    _non_empty(svg)
    with pytest.raises(vhip.RenderError, match=r"must end with one of \.png"):
        plots.save_run_figure(result, tmp_path / "run.txt")
    with pytest.raises(vhip.RenderError, match="does not exist"):
        plots.save_run_figure(result, tmp_path / "missing" / "run.png")


@pytest.mark.parametrize("ext", ["gif", "mp4"])
def test_animation_writes_a_file(run, tmp_path, ext, capsys, monkeypatch):
    pytest.importorskip("PIL" if ext == "gif" else "imageio_ffmpeg")
    monkeypatch.setenv("VHIP_PROGRESS", "1")  # show the bar although stderr is not a terminal
    path = tmp_path / f"run.{ext}"
    animate_run(run[3], path, fps=10, size=(2.4, 1.8), dpi=50, max_frames=5)
    _non_empty(path)
    assert "5/5" in capsys.readouterr().err
    if ext == "gif":
        from PIL import Image

        with Image.open(path) as gif:
            assert gif.n_frames == 5
            delays = []
            for k in range(gif.n_frames):
                gif.seek(k)
                delays.append(gif.info["duration"])
        assert sum(delays) == 500  # 5 frames at 10 fps: real time


def test_gif_plays_in_real_time_at_30_fps(run, tmp_path):
    pytest.importorskip("PIL")
    from PIL import Image

    path = tmp_path / "run.gif"
    animate_run(run[3], path, fps=30, size=(1.6, 1.2), dpi=40, max_frames=30, progress=False)
    with Image.open(path) as gif:
        total = 0
        for k in range(gif.n_frames):
            gif.seek(k)
            total += gif.info["duration"]
    assert gif.n_frames == 30 and total == 1000  # 30 frames of 1/30 s, not 30 x 30 ms


def test_animation_rejects_bad_output(run, tmp_path):
    with pytest.raises(vhip.RenderError, match=r"\.mp4, \.gif"):
        animate_run(run[3], tmp_path / "run.avi")
    with pytest.raises(vhip.RenderError, match="fps"):
        animate_run(run[3], tmp_path / "run.gif", fps=0)


def test_plan_command_saves_the_figure(tmp_path, capsys):
    out = tmp_path / "plan.png"
    assert main(["plan", "--output", str(out), "--closed-loop", "0"]) == 0
    _non_empty(out)
    assert "saved" in capsys.readouterr().out
    out2 = tmp_path / "plan2.png"
    assert main(["plan", "--comd", "0.9", "-0.5", "0.2", "--closed-loop", "1.0", "-o", str(out2)]) == 0
    _non_empty(out2)


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (("--com", "nan", "0", "0.8"), "--com"),
        (("--target-height", "-1"), "--target-height"),
        (("--cop-gain", "1"), "--cop-gain"),
        (("--nb-steps", "1"), "--nb-steps"),
        (("--output", "plan.bmp"), "must end with one of"),
        (("--output", "/nonexistent/dir/plan.png"), "does not exist"),
        (("--com", "0", "0", "-0.5"), "com"),
        (("--comd", "30", "0", "0"), "capturable"),
        (("--contact-rpy", "20", "0", "0"), "degrees"),
    ],
)
def test_plan_command_bad_values_are_one_line_errors(argv, match, tmp_path, capsys):
    argv = list(argv) if "--output" in argv else [*argv, "--output", str(tmp_path / "plan.png")]
    try:
        status = main(["plan", *argv])
    except SystemExit as exc:  # argparse rejects the value itself
        status = exc.code
    assert status == 2
    err = capsys.readouterr().err
    assert err.startswith("vhip: error:") and err.count("\n") == 1 and match in err, err
    assert not (tmp_path / "plan.png").exists()
