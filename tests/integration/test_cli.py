"""The vhip command: summary, JSON, one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from vhip.cli import main

pytestmark = pytest.mark.integration


def test_simulate_default(capsys, tmp_path):
    out = tmp_path / "run.json"
    assert main(["simulate", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "came to rest       yes" in text and "CoM height" in text
    data = json.loads(out.read_text())
    assert data["metrics"]["came_to_rest"] is True


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--dt", "-1"],
        ["simulate", "--dt", "abc"],
        ["simulate", "--velocity", "1", "2"],
        ["simulate", "--solver", "nope"],
        ["simulate", "--nb-steps", "1"],
        ["simulate", "--contact-rpy", "0", "1.6", "0"],
        ["simulate", "--bogus"],
        ["fly"],
    ],
)
def test_bad_options_are_one_line_errors(argv):
    proc = subprocess.run([sys.executable, "-m", "vhip.cli", *argv], capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vhip: error:"), proc.stderr
    assert "Traceback" not in proc.stderr


def test_uncapturable_run_exits_1(capsys):
    assert main(["simulate", "--velocity", "4", "0", "-2"]) == 1
    assert "came to rest       no" in capsys.readouterr().out


def test_simulate_plot_animate_and_plan(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    fig, gif, plan = tmp_path / "run.png", tmp_path / "run.gif", tmp_path / "plan.png"
    assert main(
        ["simulate", "--duration", "0.6", "--plot", str(fig), "--animate", str(gif), "--fps", "5"]
    ) in (0, 1)
    assert fig.stat().st_size > 10_000 and gif.stat().st_size > 10_000
    assert main(["plan", "-o", str(plan)]) == 0
    assert plan.stat().st_size > 10_000
    assert "omega_i" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--plot", "run.jpg"],
        ["simulate", "--animate", "run.avi"],
        ["plan", "--cop-gain", "0.5"],
        ["plan", "--comd", "nan", "0", "0"],
    ],
)
def test_bad_figure_options(argv, tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "vhip.cli", *argv], capture_output=True, text=True, cwd=tmp_path
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vhip: error:"), proc.stderr


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["simulate", "--friction", "0.3"], "friction=0.3: must be >= 0.448"),
        (["simulate", "--friction", "-1"], "--friction"),
        (["simulate", "--min-height", "0.9"], "min_height=0.9"),
        (["simulate", "--json", "/nonexistent-vhip/dir/run.json"], "does not exist"),
    ],
)
def test_robot_limit_and_output_errors_say_what_is_wrong(argv, message):
    proc = subprocess.run([sys.executable, "-m", "vhip", *argv], capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vhip: error:") and message in lines[0], proc.stderr


def test_robot_limits_reach_the_stabilizer(capsys, tmp_path):
    out = tmp_path / "run.json"
    argv = [
        "simulate",
        "--friction",
        "0.7",
        "--cop-margin",
        "0.01",
        "--cop-gain",
        "adaptive",
        "--json",
        str(out),
    ]
    assert main(argv) == 0
    data = json.loads(out.read_text())
    assert data["metrics"]["came_to_rest"] is True
    assert data["metrics"]["peak_friction"] <= 0.7 + 1e-9
    # the height cap below the paper's rise: this push cannot be stopped with it, said as a status
    assert main(["simulate", "--max-height", "0.85"]) == 1
    assert "height_limit" in capsys.readouterr().out


def test_version_and_module_entry_points():
    import vhip

    for module in ("vhip", "vhip.cli"):
        proc = subprocess.run([sys.executable, "-m", module, "--version"], capture_output=True, text=True)
        assert proc.returncode == 0 and proc.stdout.strip() == f"vhip {vhip.__version__}"


# --- robustness: bad outputs and options are one-line errors before any work ---------------------


@pytest.fixture
def out_dir(tmp_path):
    """A working folder with folders named like output files, a plain file and a compare folder."""
    for name in ("dir.png", "dir.gif", "dir.json", "dir.md", "cmp/compare.json"):
        (tmp_path / name).mkdir(parents=True)
    (tmp_path / "afile").write_text("not a folder")
    return tmp_path


ROBUST_CASES = [
    (["simulate", "--plot", "dir.png"], "existing folder"),
    (["simulate", "--animate", "dir.gif"], "existing folder"),
    (["simulate", "--json", "dir.json"], "existing folder"),
    (["plan", "-o", "dir.png"], "existing folder"),
    (["bench", "--quick", "--launches", "1", "--json", "dir.json"], "existing folder"),
    (["bench", "--quick", "--launches", "1", "--markdown", "dir.md"], "existing folder"),
    (["simulate", "--json", ""], "empty"),
    (["simulate", "--plot", ""], "empty"),
    (["simulate", "--animate", ""], "empty"),
    (["plan", "-o", ""], "empty"),
    (["bench", "--quick", "--json", ""], "empty"),
    (["compare", "--quick", "--out", ""], "empty"),
    (["compare", "--quick", "--out", "afile"], "cannot write"),
    (["compare", "--quick", "--out", "cmp"], "existing folder"),
    (["simulate", "--plot", "x.png/"], "names a folder"),
    (["simulate", "--json", "x" * 5000 + ".json"], "cannot be written"),
    (["simulate", "--animate", "x.gif", "--fps", "1e9"], "--fps"),
    (["simulate", "--animate", "x.gif", "--fps", "1e300"], "--fps"),
    (["simulate", "--animate", "x.gif", "--duration", "1000"], "frames"),
    (["bench", "--quick", "--launches", "1", "--seed", "-1"], "--seed"),
    (
        ["simulate", "--controller", "2d", "--cop-gain", "3"],
        "--cop-gain=3.0: applies to --controller 3d only",
    ),
    (
        ["simulate", "--controller", "2d", "--cop-margin", "0.05"],
        "--cop-margin=0.05: applies to --controller 3d",
    ),
    (["plan", "--controller", "2d", "--cop-gain", "2"], "--controller 3d only"),
    (["simulate", "--foot-half-sizes", "1e300", "1e300"], "--foot-half-sizes"),  # no RuntimeWarning line
    (["simulate", "--dt", "1e-310"], "max_cycles"),
    (["simulate", "--dt", "5e-324"], "max_cycles"),
]
if sys.platform.startswith("linux"):
    ROBUST_CASES += [
        (["simulate", "--plot", "/proc/x.png"], "cannot be written"),  # os.access passes as root
        (["plan", "-o", "/proc/x.png"], "cannot be written"),
    ]


@pytest.mark.parametrize(("argv", "message"), ROBUST_CASES, ids=[" ".join(a)[:60] for a, _ in ROBUST_CASES])
def test_bad_outputs_and_options_fail_before_any_work(argv, message, out_dir):
    before = sorted(p.name for p in out_dir.iterdir())
    proc = subprocess.run(
        [sys.executable, "-m", "vhip", *argv], capture_output=True, text=True, cwd=out_dir, timeout=120
    )  # the long runs (bench: minutes, compare: 40 s, an animation) never start
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vhip: error:"), proc.stderr
    assert message in lines[0], lines[0]
    assert sorted(p.name for p in out_dir.iterdir()) == before  # the write probes left nothing behind


def test_cop_options_default_to_the_paper_for_3d_only(capsys):
    from vhip.cli import parser
    from vhip.cli._common import check_model_options

    args = parser().parse_args(["simulate"])
    assert args.cop_gain is None and args.cop_margin is None  # so that an explicit 2d use is detected
    check_model_options(args)
    assert args.cop_gain == 2.0 and args.cop_margin == 0.0  # the paper's k = 2, no margin
    args = parser().parse_args(["simulate", "--controller", "2d"])
    check_model_options(args)
    assert args.cop_gain is None and args.cop_margin is None
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--controller 3d only (default: 2, the paper's)" in text
    assert "--controller 3d only (default: 0)" in text
    assert main(["simulate", "--controller", "2d", "--duration", "0.3"]) in (0, 1)


@pytest.mark.parametrize("command", sorted(__import__("vhip.cli", fromlist=["COMMANDS"]).COMMANDS))
def test_help_never_shows_an_empty_default(command, capsys):
    with pytest.raises(SystemExit) as exc:
        main([command, "--help"])
    assert exc.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "(default: )" not in text and "(default: None)" not in text and "(default: [])" not in text


def test_2d_controller_runs_with_its_defaults(capsys, tmp_path):
    assert main(["simulate", "--controller", "2d"]) == 0  # stops at rest, as the paper's benchmark
    assert "came to rest       yes" in capsys.readouterr().out
    assert main(["plan", "--controller", "2d", "-o", str(tmp_path / "plan.png")]) == 0
    assert (tmp_path / "plan.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "argv, match",
    [
        (["simulate", "--dt", "10"], "shorter than one control cycle"),
        (["simulate", "--push", "100", "1", "0", "0"], "before the end of the run"),
        (["step", "--min-step-time", "1e308"], "--min-step-time"),
    ],
)
def test_run_shape_errors_are_one_line(argv, match, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own checks exit from the parser
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("vhip: error:") and match in err and "Traceback" not in err


def test_a_missing_plot_extra_is_reported_before_the_work(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now raises ImportError
    monkeypatch.setattr("vhip.analysis.compare.run_comparison", lambda **_: pytest.fail("compare ran"))
    assert main(["compare", "--quick", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("vhip: error:") and 'pip install "vhip[plot]"' in err
    assert main(["simulate", "--plot", str(tmp_path / "run.png")]) == 2
    assert "matplotlib" in capsys.readouterr().err
    assert not (tmp_path / "compare.json").exists()


def test_a_state_the_2d_controller_cannot_act_on_is_a_one_line_error(capsys):
    argv = [
        "simulate",
        "--controller",
        "2d",
        "--contact-rpy",
        "0",
        "-0.2",
        "0.8",
        "--velocity",
        "0.8",
        "0",
        "0",
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("vhip: error:") and "sagittal" in err and "--controller 3d" in err


@pytest.mark.parametrize("value", ["-1e-1", "-.5E0", "-2.", "-0.1"])
def test_negative_numbers_in_any_notation_are_values(value, capsys):
    """argparse alone takes ``-1e-1`` for an option; the vhip parser reads it as a number."""
    assert main(["simulate", "--velocity", "0.3", value, "0", "--duration", "0.3"]) in (0, 1)
    assert f"[0.3, {float(value)}, 0.0]" in capsys.readouterr().out


@pytest.mark.parametrize("value", ["-inf", "-nan", "-Infinity"])
def test_negative_non_finite_values_get_the_option_s_message(value):
    proc = subprocess.run(
        [sys.executable, "-m", "vhip.cli", "simulate", "--dt", value], capture_output=True, text=True
    )
    assert (
        proc.returncode == 2 and "argument --dt" in proc.stderr and "expected one argument" not in proc.stderr
    )
