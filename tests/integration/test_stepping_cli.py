"""``vhip step``: a run with a step, outputs checked before work, one-line errors, figures and a map."""

from __future__ import annotations

import json

import pytest

import vhip
from vhip.cli import main
from vhip.stepping import plan_step

LIMITS = {"target_height": 0.8, "lambda_min": 0.981, "lambda_max": 19.62}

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
    assert "CoM height" in text and "above the support" in text
    saved = json.loads(out_json.read_text())
    assert saved["metrics"]["came_to_rest"] is True
    assert saved["settings"]["min_step_time"] == 0.2 and saved["settings"]["max_leg_length"] is None
    assert main(["step", "--speed", "0.9", "--min-step-time", "0.3", "--max-leg-length", "0.89",
                 "--friction", "0.6", "--json", str(out_json)]) == 0  # fmt: skip
    settings = json.loads(out_json.read_text())["settings"]
    assert settings["max_leg_length"] == 0.89 and settings["friction"] == 0.6 and settings["speed"] == 0.9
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
        ["step", "--distance", "100"],  # the model has no leg: no step beyond 2 m
        ["step", "--speed", "1e308"],
        ["step", "--dt", "5"],
        ["step", "--fps", "1e6"],
        ["step", "--json", ""],
        ["step", "--distance", "0.1"],  # the feet would overlap: named as --distance
        ["step", "--max-height", "0.5"],  # below the rest height 0.8 m
        ["step", "--min-height", "0.9"],
        ["step", "--cop-margin", "-0.001"],
        ["step", "--max-leg-length", "0.5"],  # shorter than the leg at rest, 0.8 m
        ["step", "--friction", "0"],
        ["step", "--cop-margin", "0.07"],  # more than the foot's inradius, 6 cm
        ["step", "--cop-margin", "0.06"],  # the foot's inradius: nothing left of it
        ["step", "--cop-margin", "2"],
        ["step", "--map-window", "0", "1", "0", "1"],  # without --map
        ["step", "--map", "map.png", "--map-window", "1", "0", "0", "1"],
        ["step", "--map", "map.png", "--map-window", "-5", "5", "-5", "5"],  # 100 m^2
        ["step", "--map", "map.png", "--map-window", "0", "1", "0", "nan"],
        ["step", "--staircase", "regular", "--map-window", "0", "1", "0", "1"],
    ],
)
def test_bad_options_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") <= 3 and "error" in err


def test_map_window_and_what_it_cuts(tmp_path, capsys):
    """The default window cuts the capturable set ahead (no leg reach: it goes on); a window the set lies
    inside says nothing of the kind, and its footholds are those of the window."""
    fmap = tmp_path / "map.png"
    assert main(["step", "--speed", "0.9", "--min-step-time", "0.3", "--map", str(fmap)]) == 0
    assert "reach the window's edge" in capsys.readouterr().out
    argv = ["step", "--speed", "0.6", "--min-step-time", "0.3", "--max-leg-length", "0.85"]
    assert main([*argv, "--map", str(fmap), "--map-window", "-0.3", "1.2", "-0.5", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "foothold map" in out and "reach the window's edge" not in out and fmap.stat().st_size > 10_000


def test_cop_margin_up_to_the_feet_is_accepted(capsys):
    """The margin is checked against the feet (6 cm half-width), not a fixed cap of the command."""
    assert main(["step", "--speed", "0.6", "--cop-margin", "0.055"]) == 0
    assert "CoP margin         55.00 mm" in capsys.readouterr().out


def test_swing_refinements_reach_the_first_cycle_limit(capsys):
    """B, d = 0.60, T = 0.2 s at its first-cycle limit 1.46 m/s: at rest with the 2N grid, and without
    it (the controller holds its last plan through the cycles where N has none); 1.47 m/s fails."""
    argv = ["step", "--distance", "0.6", "--min-step-time", "0.2", "--speed", "1.46"]
    assert main(argv) == 0
    assert "came to rest       yes" in capsys.readouterr().out
    assert main([*argv, "--swing-refinements"]) == 0
    assert "came to rest       yes" in capsys.readouterr().out
    argv[-1] = "1.47"
    assert main(argv) == 1
    assert "came to rest       no" in capsys.readouterr().out


def test_max_height_bounds_the_step(capsys):
    """At 0.9 m/s with a 0.3 s swing the step lifts the CoM to 0.98 m; with --max-height 0.84 the
    controller says that the plan to each candidate goes higher, and by how much."""
    assert main(["step", "--speed", "0.9", "--min-step-time", "0.3"]) == 0
    assert "0.800 .. 0.981 m above the support" in capsys.readouterr().out
    assert main(["step", "--speed", "0.9", "--min-step-time", "0.3", "--max-height", "0.84"]) == 1
    out = capsys.readouterr().out
    # the message gives the plan that breaks the limit least: plan_step's (the cheapest late enough)
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0, 0], half_sizes=(0.12, 0.06))
    com, comd = [0.0, 0.0, 0.8], [0.9, 0.0, 0.0]
    high = plan_step(stance, [target], com, comd, min_step_time=0.3, **LIMITS).height_range(com, comd)[1]
    assert "(height_limit)" in out and "above max_height 0.84 m" in out and f"reaches {high:.3f} m" in out
    assert main(["step", "--speed", "1.0", "--max-height", "0.9"]) == 0
    assert "came to rest       yes" in capsys.readouterr().out


def test_cop_margin_is_kept_and_lowers_the_limit(capsys):
    """B, d = 0.45, T = 0.3 s: 0.96 m/s comes to rest with the CoP on the foot's edge, not with 5 mm kept."""
    assert main(["step", "--speed", "0.96", "--min-step-time", "0.3"]) == 0
    assert "CoP margin         0.00 mm" in capsys.readouterr().out
    assert main(["step", "--speed", "0.96", "--min-step-time", "0.3", "--cop-margin", "0.005"]) == 1
    assert "one-step verdict   no" in capsys.readouterr().out
    assert main(["step", "--speed", "0.9", "--min-step-time", "0.3", "--cop-margin", "0.005"]) == 0
    assert "CoP margin         5.00 mm" in capsys.readouterr().out


def test_max_leg_length_bounds_the_step(capsys):
    """At 0.9 m/s with a 0.3 s swing the stance leg stretches to 0.86 m before touchdown (plan_step's profile;
    0.89 m on the controller's latest-step one): 0.86 m refuses the step, naming the least it needs."""
    assert main(["step", "--speed", "0.9", "--min-step-time", "0.3", "--max-leg-length", "0.86"]) == 1
    out = capsys.readouterr().out
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0, 0], half_sizes=(0.12, 0.06))
    com, comd = [0.0, 0.0, 0.8], [0.9, 0.0, 0.0]
    leg = plan_step(stance, [target], com, comd, min_step_time=0.3, **LIMITS).leg_lengths(com, comd)[0]
    assert 0.86 < leg < 0.865
    assert "(reach_limit)" in out and f"reaches {leg:.3f} m from the stance contact's point" in out
    assert "robot limits       leg length <= 0.86 m (step plans)" in out
    assert "one-step verdict   yes (initial state; plans also check the limits above)" in out
    assert main(["step", "--speed", "0.9", "--min-step-time", "0.3", "--max-leg-length", "0.95"]) == 0
    assert "came to rest       yes" in capsys.readouterr().out


def test_friction_bounds_the_landing(capsys):
    """At 1.2 m/s the landing force needs mu = 0.469: --friction 0.3 refuses the step, 0.5 takes it."""
    assert main(["step", "--friction", "0.3"]) == 1
    out = capsys.readouterr().out
    assert "(friction_limit)" in out and "needs 0.469 at touchdown" in out
    assert "robot limits       friction mu = 0.3" in out
    assert main(["step", "--friction", "0.5"]) == 0
    assert "came to rest       yes" in capsys.readouterr().out


def test_grid_of_candidates(capsys):
    assert main(["step", "--speed", "1.0", "--grid", "3", "3", "--lateral", "0.1"]) == 0
    assert "9 candidates," in capsys.readouterr().out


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


@pytest.mark.parametrize(
    "extra",
    [
        ["--plot", "{d}/same.png", "--map", "{d}/same.png"],
        ["--staircase", "regular", "--map", "{d}/map.png"],
        ["--study", "--plot", "{d}/study.png"],
        ["--study", "--speed", "2"],
    ],
)
def test_ignored_or_clashing_outputs_exit_2_before_work(extra, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        raise SystemExit(main(["step", *(a.format(d=tmp_path) for a in extra)]))
    assert exc.value.code == 2 and "error" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())  # nothing written


def test_verdict_over_every_candidate_and_a_step_at_once(capsys, tmp_path):
    """With a grid the verdict counts the candidates; a step taken at the first cycle is a touchdown at 0."""
    out_json = tmp_path / "run.json"
    assert main(["step", "--criterion", "nearest", "--grid", "3", "3", "--json", str(out_json)]) == 0
    text = capsys.readouterr().out
    assert "one-step verdict   yes (3 of 9 candidates, initial state)" in text
    assert "steps taken        1 (touchdown at 0.000 s)" in text and "on contact 1" in text
    assert json.loads(out_json.read_text())["support_switch_times"] == [0.0]  # the JSON agrees


def test_binding_profile_option(capsys, tmp_path):
    """--binding-profile cheapest at 0.9 m/s, T = 0.3 s: lands at the swing time and comes to rest;
    the JSON records the option; a value not offered exits 2."""
    out_json = tmp_path / "run.json"
    args = ["step", "--speed", "0.9", "--min-step-time", "0.3", "--binding-profile", "cheapest"]
    assert main([*args, "--json", str(out_json)]) == 0
    text = capsys.readouterr().out
    assert "steps taken        1 (touchdown at 0.300 s)" in text and "came to rest       yes" in text
    assert json.loads(out_json.read_text())["settings"]["binding_profile"] == "cheapest"
    with pytest.raises(SystemExit) as exc:
        main(["step", "--binding-profile", "fastest"])
    assert exc.value.code == 2


def test_failed_run_skips_the_animation(tmp_path, capsys):
    """A run that fails at its first cycle has nothing to animate: a note, exit 1, the figure still made."""
    plot, video = tmp_path / "fail.png", tmp_path / "fail.gif"
    assert main(["step", "--speed", "2.0", "--plot", str(plot), "--animate", str(video)]) == 1
    text = capsys.readouterr().out
    assert "animation          not made" in text and plot.exists() and not video.exists()
    assert "capture point (linear pendulum)" in text
