"""Bad outputs and options get typed errors before any work: paths, videos, plans, the Koolen path.

Output files (figures, videos, JSON) raise RenderError; render options
(fps, dpi, size...) raise RenderError; plan arguments raise PlanError (or
ProblemError for a bad gravity); states raise StateError. Never a raw
TypeError / ValueError / OSError / ZeroDivisionError, never an integer taken
as a file descriptor, never unbounded work.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import vhip
from vhip.control import CapturePointController, KoolenController, Stabilizer2D, Stabilizer3D
from vhip.control.plan import MAX_HORIZON, MAX_SAMPLES, cop_fraction, plan_stabilizer, plan_trajectory
from vhip.viz.animation import MAX_FRAMES, animate_run
from vhip.viz.plan_plots import save_plan_figure
from vhip.viz.run_plots import save_run_figure
from vhip.viz.style import check_figure_path
from vhip.viz.video import VideoWriter, check_output

G = 9.81
COM, COMD = [-0.1, 0.0, 0.8], [0.35, 0.0, 0.0]


@pytest.fixture(scope="module")
def contact() -> vhip.Contact:
    return vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))


@pytest.fixture(scope="module")
def stabilizer(contact) -> Stabilizer3D:
    return Stabilizer3D(contact, 0.8, 0.1 * G, 2 * G, cop_gain=2.0)


@pytest.fixture(scope="module")
def controls(stabilizer):
    return stabilizer.compute(COM, COMD)


@pytest.fixture(scope="module")
def run(stabilizer) -> vhip.SimulationResult:
    return vhip.simulate(stabilizer, COM, COMD, dt=0.03, duration=0.3)


class _Path:
    """An os.PathLike whose __fspath__ returns what it was given (bytes, or a failure)."""

    def __init__(self, value):
        self.value = value

    def __fspath__(self):
        if isinstance(self.value, Exception):
            raise self.value
        return self.value


NOT_PATHS = [
    pytest.param(None, id="None"),
    pytest.param(3, id="int"),
    pytest.param(np.int64(3), id="np.int64"),
    pytest.param(True, id="bool"),
    pytest.param(1.5, id="float"),
    pytest.param([], id="list"),
    pytest.param(object(), id="object"),
    pytest.param(b"x.png", id="bytes"),
    pytest.param(_Path(b"x.png"), id="PathLike-bytes"),
    pytest.param(_Path(RuntimeError("no")), id="PathLike-raises"),
]


def _bad_locations(tmp_path: Path, suffix: str) -> list[tuple[str, str]]:
    """(path, expected message) pairs that are strings but cannot be written."""
    folder = tmp_path / f"dir{suffix}"
    folder.mkdir(exist_ok=True)
    cases = [
        ("", "empty"),
        (str(tmp_path / f"a\x00{suffix}"), "NUL"),
        (str(folder), "existing folder"),
        (str(tmp_path / f"x{suffix}") + os.sep, "names a folder"),
        (str(tmp_path / ("x" * 5000 + suffix)), "cannot be written"),
        (str(tmp_path / "missing" / f"x{suffix}"), "does not exist"),
    ]
    if sys.platform.startswith("linux") and os.path.isdir("/proc"):
        cases.append((f"/proc/x{suffix}", "cannot be written"))  # caught even as root (os.access passes)
    return cases


# --- output paths ---------------------------------------------------------------------------------


@pytest.mark.parametrize("value", NOT_PATHS)
def test_check_output_rejects_non_paths(value):
    with pytest.raises(vhip.RenderError, match="path"):
        check_output(value, (".png",), "--plot")
    with pytest.raises(vhip.RenderError):
        check_figure_path(value)


@pytest.mark.parametrize("suffix", [".png", ".gif", ".json"])
def test_check_output_rejects_unwritable_locations(tmp_path, suffix):
    for path, message in _bad_locations(tmp_path, suffix):
        with pytest.raises(vhip.RenderError, match=message):
            check_output(path, (suffix,), "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"dir{suffix}"]  # nothing created


def test_check_output_probe_leaves_files_as_they_were(tmp_path):
    new = tmp_path / "new.png"
    assert check_output(new, (".png",)) == str(new)
    assert not new.exists()  # created by the probe, then removed
    old = tmp_path / "old.png"
    old.write_bytes(b"keep me")
    assert check_output(old, (".png",)) == str(old)
    assert old.read_bytes() == b"keep me"  # opened for appending: not truncated


@pytest.mark.parametrize("value", NOT_PATHS)
def test_figures_and_videos_reject_non_paths(run, controls, contact, value):
    with pytest.raises(vhip.RenderError):
        save_run_figure(run, value)
    with pytest.raises(vhip.RenderError):
        animate_run(run, value, progress=False)
    with pytest.raises(vhip.RenderError):
        save_plan_figure(controls, COM, COMD, 2.0, value, contact=contact)
    with pytest.raises(vhip.RenderError):
        VideoWriter(value, 10.0)


def test_figures_and_videos_reject_unwritable_locations_before_drawing(run, controls, contact, tmp_path):
    for suffix, save in (
        (".png", lambda p: save_run_figure(run, p)),
        (".png", lambda p: save_plan_figure(controls, COM, COMD, 2.0, p, contact=contact)),
        (".gif", lambda p: animate_run(run, p, progress=False)),
    ):
        for path, message in _bad_locations(tmp_path, suffix):
            with pytest.raises(vhip.RenderError, match=message):
                save(path)


@pytest.mark.parametrize("value", NOT_PATHS)
def test_save_json_rejects_non_paths(run, value):
    with pytest.raises(vhip.RenderError):
        run.save_json(value)


def test_save_json_never_takes_an_integer_as_a_file_descriptor(run):
    read, write = os.pipe()
    try:
        for fd in (write, True, np.int64(write)):
            with pytest.raises(vhip.RenderError, match=r"file descriptor|not bool"):
                run.save_json(fd)
        os.write(write, b"still open")  # the descriptor was neither written nor closed
        assert os.read(read, 100) == b"still open"
    finally:
        os.close(read)
        os.close(write)


def test_save_json_rejects_unwritable_locations_and_writes_path_likes(run, tmp_path):
    for path, message in _bad_locations(tmp_path, ".json"):
        with pytest.raises(vhip.RenderError, match=message):
            run.save_json(path)
    target = tmp_path / "run.json"
    assert run.save_json(target) == str(target)  # a pathlib.Path is fine, the path returned as str
    assert target.stat().st_size > 100


def test_save_json_keeps_settings_and_rejects_bad_ones(run, tmp_path):
    target = tmp_path / "run.json"
    settings = {"max_leg_length": 0.9, "scenario": "B", "push": [[0.1, 0.5]], "friction": None}
    run.save_json(target, settings)
    assert json.loads(target.read_text())["settings"] == settings
    assert "settings" not in run.to_dict()
    for bad in ({"mu": math.nan}, {"mu": math.inf}, {1: 0.5}, {"contact": object()}, [("mu", 0.5)]):
        with pytest.raises(vhip.ProblemError) as info:
            run.save_json(tmp_path / "bad.json", bad)
        assert info.value.field == "settings"
    assert not (tmp_path / "bad.json").exists()  # checked before anything is written


# --- videos ---------------------------------------------------------------------------------------


def test_one_frame_gif(stabilizer, tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("PIL")
    from PIL import Image

    short = vhip.simulate(stabilizer, COM, COMD, duration=0.03)  # one cycle: one frame at 30 fps
    path = tmp_path / "one.gif"
    animate_run(short, path, progress=False, size=(1.6, 1.2), dpi=40)
    with Image.open(path) as gif:
        assert gif.n_frames == 1
    with Image.open(animate_run(short, tmp_path / "max1.gif", progress=False, size=(1.6, 1.2), dpi=40,
                                max_frames=1)) as gif:  # fmt: skip
        assert gif.n_frames == 1


@pytest.mark.parametrize("fps", [np.float32(10.0), np.int64(10), np.array(10.0), 10, 10.0])
def test_fps_accepts_numpy_scalars(run, tmp_path, fps):
    pytest.importorskip("matplotlib")
    pytest.importorskip("PIL")
    path = animate_run(
        run, tmp_path / "a.gif", fps=fps, progress=False, size=(1.6, 1.2), dpi=40, max_frames=2
    )
    assert Path(path).stat().st_size > 0


BAD_OPTIONS = [
    ("fps", True),
    ("fps", 0),
    ("fps", -1.0),
    ("fps", math.nan),
    ("fps", math.inf),
    ("fps", 1e9),
    ("fps", 1e300),
    ("fps", "10"),
    ("dpi", 0),
    ("dpi", "a"),
    ("dpi", -40),
    ("dpi", math.nan),
    ("dpi", 1e300),
    ("dpi", True),
    ("dpi", 5),
    ("size", "ab"),
    ("size", (math.nan, 2.0)),
    ("size", (-3.0, 2.0)),
    ("size", (0.0, 2.0)),
    ("size", (1e300, 2.0)),
    ("size", (3.0, 2.0, 1.0)),
    ("size", 3.0),
    ("size", ("3", 2.0)),
    ("elev", "a"),
    ("elev", math.nan),
    ("elev", None),
    ("azim", 1j),
    ("azim", math.inf),
    ("max_frames", "abc"),
    ("max_frames", "2"),
    ("max_frames", 2.9),
    ("max_frames", math.nan),
    ("max_frames", 10**400),
    ("max_frames", MAX_FRAMES + 1),
    ("max_frames", 0),
    ("max_frames", -5),
    ("max_frames", True),
    ("progress", "no"),
    ("progress", 0),
    ("progress", None),
]


@pytest.mark.parametrize(("option", "value"), BAD_OPTIONS, ids=[f"{o}={v!r:.20}" for o, v in BAD_OPTIONS])
def test_animate_options_are_validated(run, tmp_path, option, value):
    options = {"fps": 10.0, "progress": False, "size": (1.6, 1.2), "dpi": 40, "max_frames": 2}
    options[option] = value
    with pytest.raises(vhip.RenderError, match=option):
        animate_run(run, tmp_path / "a.gif", **options)
    assert not (tmp_path / "a.gif").exists()


def test_frame_count_is_capped(stabilizer, tmp_path):
    long_run = vhip.simulate(stabilizer, COM, COMD, dt=0.1, duration=700.0)
    assert long_run.final_time * 30 + 1 > MAX_FRAMES
    start = time.perf_counter()
    with pytest.raises(vhip.RenderError, match=r"MAX_FRAMES.*fps.*max_frames"):
        animate_run(long_run, tmp_path / "long.gif", fps=30, progress=False)
    assert time.perf_counter() - start < 10.0  # refused before rendering anything
    assert not (tmp_path / "long.gif").exists()


def test_video_writer_fps(tmp_path):
    assert VideoWriter(tmp_path / "a.gif", np.float32(12)).fps == 12.0
    for fps in (0, True, "10", 1e9, math.nan):
        with pytest.raises(vhip.RenderError, match="fps"):
            VideoWriter(tmp_path / "a.gif", fps)


# --- plans ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [None, "abc", object(), np.zeros(3)])
def test_plan_functions_reject_non_controls(controls, contact, tmp_path, bad):
    with pytest.raises(vhip.PlanError, match="controls"):
        plan_trajectory(bad, COM, COMD, [0.0, 1.0])
    with pytest.raises(vhip.PlanError, match="contact"):
        plan_trajectory(controls, COM, COMD, [0.0, 1.0], contact=bad if bad is not None else "abc")
    with pytest.raises(vhip.PlanError, match="stabilizer"):
        plan_stabilizer(bad, COM, COMD, [0.0, 1.0])
    with pytest.raises(vhip.PlanError, match="controls"):
        save_plan_figure(bad, COM, COMD, 2.0, tmp_path / "plan.png", contact=contact)


def test_plan_stabilizer_rejects_peers_and_bad_grids_before_solving(contact, stabilizer):
    with pytest.raises(vhip.PlanError, match="stabilizer"):
        plan_stabilizer(CapturePointController(contact, 0.8, 0.1 * G, 2 * G), COM, COMD, [0.0, 1.0])
    with pytest.raises(vhip.PlanError, match="MAX_HORIZON"):
        plan_stabilizer(stabilizer, COM, COMD, [0.0, 1e4])


@pytest.mark.parametrize("gravity", ["9.81", True, 1j, None, math.nan, -9.81])
def test_plan_gravity_is_a_real_number(controls, contact, tmp_path, gravity):
    with pytest.raises(vhip.ProblemError, match="gravity"):
        plan_trajectory(controls, COM, COMD, [0.0, 1.0], gravity=gravity)
    if gravity is not None:  # None is the default of save_plan_figure
        with pytest.raises(vhip.ProblemError, match="gravity"):
            save_plan_figure(controls, COM, COMD, 2.0, tmp_path / "p.png", contact=contact, gravity=gravity)


@pytest.mark.parametrize("horizon", ["2", True, 1j, math.nan, 0.0, -1.0, 1e4, MAX_HORIZON * 1.01])
def test_plan_figure_horizon_is_a_bounded_real_number(controls, contact, tmp_path, horizon):
    with pytest.raises(vhip.PlanError, match="horizon"):
        save_plan_figure(controls, COM, COMD, 2.0, tmp_path / "p.png", contact=contact, horizon=horizon)
    assert not (tmp_path / "p.png").exists()


def test_plan_figure_rejects_bad_result_and_contact(controls, contact, tmp_path):
    with pytest.raises(vhip.PlanError, match="result"):
        save_plan_figure(controls, COM, COMD, 2.0, tmp_path / "p.png", result="abc", contact=contact)
    with pytest.raises(vhip.PlanError, match="contact"):
        save_plan_figure(controls, COM, COMD, 2.0, tmp_path / "p.png", contact="abc")


def test_plan_grid_limits(controls):
    with pytest.raises(vhip.PlanError, match="MAX_HORIZON"):
        plan_trajectory(controls, COM, COMD, [0.0, 1e4])
    with pytest.raises(vhip.PlanError, match="MAX_HORIZON"):
        plan_trajectory(controls, COM, COMD, [0.0, 1e300])
    with pytest.raises(vhip.PlanError, match="MAX_SAMPLES"):
        plan_trajectory(controls, COM, COMD, np.linspace(0.0, 1.0, MAX_SAMPLES + 1))
    with pytest.raises(vhip.PlanError, match="MAX_SAMPLES"):
        plan_trajectory(controls, COM, COMD, np.linspace(0.0, 1.0, MAX_SAMPLES + 1).tolist())


def test_long_horizons_are_cheap(controls):
    """After the last switch the plan is one closed-form segment: no per-step loop up to the horizon."""
    t1 = float(controls.solution.switch_times[-1])
    start = time.perf_counter()
    plan = plan_trajectory(controls, COM, COMD, [0.0, t1, 20.0, 60.0])
    # the old per-step loop took seconds for 60 s (3000 steps) and minutes for 1e4 s
    assert time.perf_counter() - start < 1.0
    assert np.all(np.isfinite(plan.com))
    start = time.perf_counter()
    with pytest.raises(vhip.PlanError, match="float range"):  # was inf and NaN, with RuntimeWarnings
        plan_trajectory(controls, COM, COMD, [0.0, 1.0, MAX_HORIZON])
    assert time.perf_counter() - start < 1.0


def _zoh_after_last_switch(ctrl, controls, com, comd, horizon: float, h: float = 1e-4):
    """Reference: midpoint-CoP substeps of vhip.integrate from 0 to t1 + horizon."""
    sol = controls.solution
    k = getattr(ctrl, "cop_gain", None)
    offset = controls.cop - ctrl.contact.position
    ends = np.append(sol.switch_times, sol.switch_times[-1] + horizon)
    c, v = np.array(com, dtype=float), np.array(comd, dtype=float)
    for a, b in itertools.pairwise(ends):
        steps = int(np.ceil((b - a) / h))
        dt = (b - a) / steps
        lam = float(sol.lambda_from_t(0.5 * (a + b)))
        mids = a + dt * (np.arange(steps) + 0.5)
        if k is None:
            cops = np.broadcast_to(controls.cop, (steps, 3))
        else:
            cops = ctrl.contact.position + cop_fraction(sol, mids, k)[:, None] * offset
        for r in cops:
            c, v = vhip.integrate(c, v, r, lam, dt, G)
    return c, v


@pytest.mark.parametrize("gain", [None, 1.5, 2.0, 3.0])
def test_closed_form_after_the_last_switch_matches_substeps(contact, gain):
    if gain is None:
        ctrl = Stabilizer2D(contact, 0.8, 0.1 * G, 2 * G)
        com, comd = COM, COMD
    else:  # k = 2 is the resonant case of the closed form (E = tau exp(-w tau))
        ctrl = Stabilizer3D(contact, 0.8, 0.1 * G, 2 * G, cop_gain=gain)
        com, comd = COM, [0.35, 0.05, 0.0]
    controls = ctrl.compute(com, comd)
    t1 = float(controls.solution.switch_times[-1])
    plan = plan_trajectory(controls, com, comd, [0.0, t1, t1 + 0.5], G, contact=contact)
    c, v = _zoh_after_last_switch(ctrl, controls, com, comd, 0.5)
    assert np.max(np.abs(plan.com[-1] - c)) < 1e-6
    assert np.max(np.abs(plan.comd[-1] - v)) < 1e-6


# --- the Koolen path ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def koolen(contact) -> KoolenController:
    return KoolenController(contact, 0.8, 0.1 * G, 2 * G)


@pytest.mark.parametrize(
    "args",
    [
        (-0.1, 0.0, 0.8, 0.0),  # xd0 = 0: was ZeroDivisionError
        (0.0, 0.3, 0.8, 0.0),  # x0 = 0: singular system
        ("abc", 0.3, 0.8, 0.0),
        (-0.1, "0.3", 0.8, 0.0),
        (None, 0.3, 0.8, 0.0),
        (True, 0.3, 0.8, 0.0),
        (-0.1, True, 0.8, 0.0),
        (-0.1, 0.3, False, 0.0),
        (math.nan, 0.3, 0.8, 0.0),  # was NaN coefficients
        (-0.1, math.nan, 0.8, 0.0),
        (-0.1, 0.3, 0.8, math.inf),
        (1e200, 0.3, 0.8, 0.0),  # was OverflowError
        (-0.1, 1e200, 0.8, 0.0),
        (-0.1, 0.3, 0.8, 1j),
    ],
)
def test_koolen_path_coefficients_validates_its_inputs(koolen, args):
    with pytest.raises(vhip.StateError):
        koolen.path_coefficients(*args)


def test_koolen_path_coefficients_on_valid_input(koolen):
    x0, xd0, z0, zd0 = -0.1, 0.3, 0.82, 0.05
    a1, a2, a3 = koolen.path_coefficients(np.float32(x0), xd0, z0, np.float64(zd0))
    assert np.all(np.isfinite([a1, a2, a3]))
    f = 0.8 + a1 * x0 + a2 * x0**2 + a3 * x0**3
    slope = a1 + 2 * a2 * x0 + 3 * a3 * x0**2
    assert f == pytest.approx(z0, abs=1e-6) and slope == pytest.approx(zd0 / xd0, rel=1e-5)


@pytest.mark.parametrize(("com", "comd"), [([-1e100, 0.0, 0.8], COMD), (COM, [1e155, 0.0, 0.0])])
def test_koolen_compute_far_states_are_state_errors(koolen, com, comd):
    with pytest.raises(vhip.StateError):  # was OverflowError
        koolen.compute(com, comd)


# --- simulate -------------------------------------------------------------------------------------


@pytest.mark.parametrize("dt", [5e-324, 1e-310])
def test_simulate_subnormal_dt_is_a_problem_error(stabilizer, dt):
    with pytest.raises(vhip.ProblemError, match="max_cycles"):  # was OverflowError from math.floor(inf)
        vhip.simulate(stabilizer, COM, COMD, dt=dt, duration=1.0)
