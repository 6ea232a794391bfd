"""Stepping figures and animation: a run with a support switch, a foothold map."""

from __future__ import annotations

import numpy as np
import pytest

import vhip
from vhip.stepping.maps import FootholdGrid, foothold_map

pytest.importorskip("matplotlib")
pytestmark = pytest.mark.integration

KW = {"target_height": 0.8, "lambda_min": 0.981, "lambda_max": 19.62}


def stepping_run():
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0.1, 0], half_sizes=(0.12, 0.06))
    controller = vhip.StepStabilizer(stance, [target], min_step_time=0.3, **KW)
    return stance, vhip.simulate(controller, [0, 0, 0.8], [0.9, 0.1, 0], duration=2.0)


def test_step_figure_and_animation(tmp_path):
    from vhip.viz.step_plots import animate_step_run, save_step_figure, touchdowns

    _, result = stepping_run()
    assert len(touchdowns(result)) == 1
    png = save_step_figure(result, tmp_path / "run.png")
    gif = animate_step_run(result, tmp_path / "run.gif", fps=10, progress=False, max_frames=4, dpi=40)
    assert (tmp_path / "run.png").stat().st_size > 10_000 and png.endswith(".png")
    assert (tmp_path / "run.gif").stat().st_size > 1_000 and gif.endswith(".gif")


def test_animation_support_follows_the_touchdown():
    """The frames name the support; it changes at the touchdown, also within a cycle."""
    from vhip.viz.animation import support_at

    _, result = stepping_run()
    (landing,) = result.support_switch_times
    times = np.array([0.0, landing - 1e-3, landing + 1e-3, 1.5])
    assert support_at(result, times).tolist() == [0, 0, 1, 1]


def test_foothold_map_array_and_figure(tmp_path):
    from vhip.viz.step_plots import save_foothold_map

    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    grid = FootholdGrid(x=np.linspace(-0.6, 0.8, 29), y=np.linspace(-0.4, 0.4, 17))
    fmap = foothold_map(stance, grid, [0, 0, 0.8], [1.2, 0, 0], **KW)
    assert fmap.capturable.shape == grid.shape == (17, 29)
    assert fmap.capturable.any() and not fmap.capturable[:, grid.x < 0].any()
    # the map agrees with the single verdict at a capturable and an overlapping foothold
    i, j = np.argwhere(fmap.capturable)[0]
    target = grid.template([grid.x[j], grid.y[i], 0.0])
    assert vhip.one_step_capturable(stance, target, [0, 0, 0.8], [1.2, 0, 0], **KW)
    assert (fmap.codes[:, np.abs(grid.x) < 0.2] == -100).any()
    save_foothold_map(fmap, stance, tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 5_000
    marked = save_foothold_map(
        fmap, stance, tmp_path / "marked.png", candidates=[target, [0.5, 0.1]], com=[0, 0, 0.8],
        capture_point=[0.34, 0.0],
    )  # fmt: skip
    assert (tmp_path / "marked.png").stat().st_size > 5_000 and marked.endswith("marked.png")
    for bad in ({"com": "x"}, {"candidates": [None]}, {"capture_point": [np.nan, 0.0]}):
        with pytest.raises(vhip.RenderError, match=next(iter(bad))):
            save_foothold_map(fmap, stance, tmp_path / "bad.png", **bad)


def test_foothold_map_with_robot_limits_greys_what_the_plans_break(tmp_path):
    from vhip.viz.step_plots import save_foothold_map

    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    grid = FootholdGrid(x=np.linspace(0.2, 0.8, 13), y=np.linspace(-0.3, 0.3, 7))
    plain = foothold_map(stance, grid, [0, 0, 0.8], [1.0, 0, 0], **KW)
    assert plain.within_limits is None and plain.limits_elapsed == 0.0
    fmap = foothold_map(stance, grid, [0, 0, 0.8], [1.0, 0, 0], max_leg_length=0.9, **KW)
    broken = fmap.capturable & ~fmap.within_limits
    assert broken.any() and fmap.within_limits.any() and np.array_equal(fmap.capturable, plain.capturable)
    save_foothold_map(fmap, stance, tmp_path / "limits.png")
    assert (tmp_path / "limits.png").stat().st_size > 5_000


def test_animation_legend_names_each_item_once(tmp_path, monkeypatch):
    """With two contacts the legend still lists the contact point once."""
    from mpl_toolkits.mplot3d import Axes3D

    from vhip.viz.step_plots import animate_step_run

    labels = []
    legend = Axes3D.legend

    def recording_legend(self, *args, **kwargs):
        labels.append(self.get_legend_handles_labels()[1])
        return legend(self, *args, **kwargs)

    monkeypatch.setattr(Axes3D, "legend", recording_legend)
    _, result = stepping_run()
    assert len(result.contacts) == 2
    animate_step_run(result, tmp_path / "run.gif", fps=10, progress=False, max_frames=2, dpi=40)
    assert len(labels) == 1
    assert labels[0].count(r"contact point $r_f$") == 1
    assert len(labels[0]) == len(set(labels[0]))


def test_step_figure_of_a_run_that_failed_at_its_first_cycle(tmp_path, monkeypatch):
    """No control cycle: the figure still shows the start state, its velocity and the footholds offered,
    and says why the time series are empty."""
    from matplotlib.figure import Figure

    from vhip.viz.step_plots import save_step_figure

    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    offered = [vhip.Contact([0.45, y, 0], half_sizes=(0.12, 0.06)) for y in (-0.15, 0.15)]
    controller = vhip.StepStabilizer(stance, offered, **KW)
    result = vhip.simulate(controller, [0, 0, 0.8], [3.0, 0, 0], duration=1.0)
    assert len(result.t) == 0 and "too_fast" in result.failure
    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda fig, path, **kw: saved.append(fig))
    save_step_figure(result, tmp_path / "failed.png", candidates=offered)
    top, side, *series = saved[0].axes
    labels = top.get_legend_handles_labels()[1]
    assert "candidate foothold (not used)" in labels and "CoM at the start" in labels
    for view in (top, side):  # outlined in the top view, drawn as dashed soles in the side view
        assert sum(line.get_linestyle() == "--" for line in view.lines) == len(offered)
    assert top.get_xlim()[1] >= 0.75  # the velocity arrow (0.25 s at 3 m/s) is inside the view
    assert all("no control cycle" in " ".join(t.get_text() for t in ax.texts) for ax in series)
    with pytest.raises(vhip.ProblemError) as info:
        save_step_figure(result, tmp_path / "bad.png", candidates=[offered[0], (0.45, 0.0, 0.0)])
    assert info.value.field == "candidates[1]"


def test_step_figure_draws_the_height_limits(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    from vhip.viz.step_plots import save_step_figure

    _, result = stepping_run()
    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda fig, path, **kw: saved.append(fig))
    save_step_figure(result, tmp_path / "run.png", height_limits=(0.7, 0.9))
    heights = saved[0].axes[2]  # top view, side view, then the height panel
    drawn = [line.get_ydata()[0] for line in heights.lines if line.get_label() == "CoM height limit"]
    assert drawn == [0.7] and any(line.get_ydata()[0] == 0.9 for line in heights.lines)
    with pytest.raises(vhip.ProblemError) as info:
        save_step_figure(result, tmp_path / "bad.png", height_limits=(None, "high"))
    assert info.value.field == "height_limits"
