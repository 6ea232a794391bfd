"""``vhip step``: a run with a step, outputs checked before work, one-line errors, figures and a map."""

from __future__ import annotations

import json

import pytest

from vhip.cli import main

pytestmark = pytest.mark.integration


def test_step_run_and_outputs(tmp_path, capsys):
    out_json = tmp_path / "run.json"
    plot = tmp_path / "run.png"
    fmap = tmp_path / "map.png"
    argv = ["step", "--speed", "0.9", "--min-step-time", "0.2", "--json", str(out_json), "--plot", str(plot)]
    code = main([*argv, "--map", str(fmap)])
    text = capsys.readouterr().out
    assert code == 0, text
    assert "steps taken        1" in text and "came to rest       yes" in text and "plan time" in text
    assert json.loads(out_json.read_text())["metrics"]["came_to_rest"] is True
    assert plot.stat().st_size > 10_000 and fmap.stat().st_size > 10_000


def test_step_too_fast_exits_1(capsys):
    assert main(["step", "--speed", "3.0"]) == 1
    assert "came to rest       no" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [
        ["step", "--plot", "/nonexistent/dir/run.png"],
        ["step", "--plot", "run.txt"],
        ["step", "--min-step-time", "-1"],
        ["step", "--scenario", "C"],
        ["step", "--swing-refinements", "1"],
        ["step", "--swing-refinements", "3", "2"],
    ],
)
def test_bad_options_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") <= 3 and "error" in err


def test_swing_refinements_reach_the_first_cycle_limit(capsys):
    """B, d = 0.60, T = 0.2 s at its first-cycle limit 1.46 m/s: at rest with the 2N grid, not without it."""
    argv = ["step", "--distance", "0.6", "--min-step-time", "0.2", "--speed", "1.46"]
    assert main(argv) == 0
    assert "came to rest       yes" in capsys.readouterr().out
    assert main([*argv, "--swing-refinements"]) == 1
    assert "came to rest       no" in capsys.readouterr().out


def test_grid_of_candidates(capsys):
    assert main(["step", "--speed", "1.0", "--grid", "3", "3", "--lateral", "0.1"]) == 0
    assert "9 candidate(s)" in capsys.readouterr().out


def test_staircase_is_walked_with_the_default_duration_and_refuses_scene_options(capsys):
    from vhip.cli import main

    assert main(["step", "--staircase", "regular"]) == 0
    out = capsys.readouterr().out
    assert "steps taken        11" in out and "came to rest       yes" in out
    assert main(["step", "--staircase", "regular", "--distance", "0.3"]) == 2
    assert "--distance" in capsys.readouterr().err


def test_swing_refinements_help_states_the_controllers_default(capsys):
    """The CLI names the default in words (it imports the stepping package lazily): keep them equal."""
    from vhip.stepping.controller import SWING_REFINEMENTS

    with pytest.raises(SystemExit):
        main(["step", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    stated = ", ".join(str(m) for m in SWING_REFINEMENTS)
    assert f"(default: StepStabilizer's, {stated};" in text
