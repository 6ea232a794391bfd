"""Figures of closed-loop runs: the CoM path in 3D (Figs. 2-3) and time series."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .._optional import require
from ..exceptions import RenderError
from ..model.contact import Contact
from ..simulation.result import SimulationResult
from .style import COLORS, bounds_lines, check_figure_path, figure, new_axes, save

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def check_result(result: object) -> SimulationResult:
    """The run to draw, or a RenderError when it is not a :class:`vhip.SimulationResult` with cycles."""
    if not isinstance(result, SimulationResult):
        raise RenderError(f"result={result!r:.80}: must be a vhip.SimulationResult (from vhip.simulate)")
    return result


def set_limits_3d(ax: Any, points: NDArray[np.float64], vertical_scale: float | None) -> None:
    """Limits around ``points``: equal horizontal scales; vertical true to scale or compressed.

    ``vertical_scale`` is the drawn height of the box relative to its width
    (None: the true scale, often a tall thin box for a standing pendulum).
    """
    from matplotlib.ticker import MaxNLocator

    lo, hi = points.min(axis=0), points.max(axis=0)
    center = 0.5 * (lo + hi)
    half = 0.55 * np.maximum(hi - lo, 0.05)
    half[:2] = max(half[0], half[1])
    lo, hi = center - half, center + half
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    height = half[2] / half[0] if vertical_scale is None else vertical_scale
    ax.set_box_aspect((1.0, 1.0, height))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))


def draw_polygon_3d(ax: Any, contact: Contact, alpha: float = 0.35, label: bool = True) -> None:
    """Draw a contact polygon (filled, in the world frame) and its contact point on 3D axes.

    ``label``: name the contact point in the legend (once per figure).
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    verts = contact.world_vertices
    poly = Poly3DCollection([verts], facecolor=COLORS["polygon"], edgecolor="k", alpha=alpha, lw=1.0)
    ax.add_collection3d(poly)
    ax.plot(*contact.position, "k+", ms=8, label=r"contact point $r_f$" if label else None)


def plot_run_3d(
    result: SimulationResult, ax: Axes | None = None, legs: int = 8, vertical_scale: float | None = 1.2
) -> Axes:
    """CoM path in 3D over the contact polygon, with the CoP trace and a few legs (Figs. 2-3).

    Horizontal axes share one scale [m]; the vertical axis is compressed to
    ``vertical_scale`` times the box width (None: true scale), which the
    title says.

    Args:
        result: A closed-loop run from :func:`vhip.simulation.simulate`.
        ax: 3D axes (``projection="3d"``) to draw on (default: a new figure).
        legs: Number of CoP-to-CoM segments (the pendulum's leg) drawn along the run.
        vertical_scale: Drawn height of the box relative to its width, or None.

    Returns:
        The axes.
    """
    check_result(result)
    ax = ax if ax is not None else new_axes("3d")
    com, cop = result.com, result.cop
    draw_polygon_3d(ax, result.contact)
    ax.plot(*com.T, color=COLORS["com"], lw=2.0, label="CoM path")
    ax.plot(*com[0], "o", color=COLORS["com"], ms=6, label="initial CoM")
    ax.plot(*result.rest_point, "*", color="k", ms=9, label="rest point")
    if len(cop):
        ax.plot(*cop.T, ".-", color=COLORS["cop"], ms=3, lw=1.0, label="CoP trace")
        ax.plot(*cop[0], "o", color=COLORS["cop"], ms=6, label="initial CoP")
        # legs at times spread over the part of the run that moves
        moving = np.nonzero(result.distance_to_rest[:-1] > result.rest_tolerance)[0]
        last = int(moving[-1]) if len(moving) else 0
        for i, idx in enumerate(np.unique(np.linspace(0, last, max(legs, 1)).astype(int))):
            seg = np.stack([cop[idx], com[idx]])
            ax.plot(*seg.T, color="0.35", lw=0.9, alpha=0.8, label="leg (CoP to CoM)" if i == 0 else None)
    set_limits_3d(ax, np.vstack([com, result.contact.world_vertices, cop.reshape(-1, 3)]), vertical_scale)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    scale = "" if vertical_scale is None else "\n(vertical axis not to scale)"
    ax.set_title("CoM path and CoP trace (world frame)" + scale)
    ax.legend(fontsize="x-small", loc="upper left")
    return ax


def plot_run_timeseries(result: SimulationResult, axes: Any = None) -> Any:
    r"""Four time series of a run: CoM height, CoP in the contact frame, :math:`\lambda`, solve time.

    * CoM height above the contact point [m] with the target height;
    * CoP coordinates in the contact frame [m] against the polygon's bounds
      (its bounding box in that frame: the half-sizes of a rectangle);
    * stiffness :math:`\lambda` [s^-2] against :math:`[\lambda_{\min}, \lambda_{\max}]`;
    * solver time per cycle [us] (log scale, cycles at rest omitted).

    Args:
        result: A closed-loop run.
        axes: Four axes (default: a new figure with four rows).

    Returns:
        The four axes.
    """
    check_result(result)
    if axes is None:
        plt = require("matplotlib.pyplot")
        _, axes = plt.subplots(4, 1, figsize=(6.4, 8.0), sharex=True, layout="constrained")
    ax_h, ax_p, ax_l, ax_s = axes
    t_states = np.append(result.t, result.final_time)
    contact = result.contact
    heights = result.com[:, 2] - contact.position[2]
    ax_h.plot(t_states, heights, color=COLORS["com"], lw=1.8, label="CoM height")
    target = result.rest_point[2] - contact.position[2]
    ax_h.axhline(target, color=COLORS["bound"], ls="--", lw=1.0, label=f"target $z_f$ = {target:.2f} m")
    ax_h.set_ylabel("height [m]")
    ax_h.set_title("CoM height above the contact point")

    if len(result.cop):
        local = (result.cop - contact.position) @ contact.rotation[:, :2]
        ax_p.step(result.t, local[:, 0], where="post", color=COLORS["cop"], lw=1.5, label="CoP x")
        ax_p.step(result.t, local[:, 1], where="post", color="tab:brown", lw=1.5, label="CoP y")
    lo, hi = contact.vertices.min(axis=0), contact.vertices.max(axis=0)
    for i, (name, color) in enumerate((("x", COLORS["cop"]), ("y", "tab:brown"))):
        ax_p.axhline(hi[i], color=color, ls="--", lw=1.0, alpha=0.8, label=f"{name} bounds")
        ax_p.axhline(lo[i], color=color, ls="--", lw=1.0, alpha=0.8)
    ax_p.set_ylim(1.15 * min(lo), 1.15 * max(hi))
    ax_p.set_ylabel("CoP [m]")
    ax_p.set_title("CoP in the contact frame, against the polygon")

    if len(result.lambda_i):
        ax_l.step(result.t, result.lambda_i, where="post", color=COLORS["lambda"], lw=1.8, label=r"$\lambda$")
    bounds_lines(ax_l, *result.lambda_bounds, r"$\lambda_{\min}, \lambda_{\max}$")
    ax_l.set_ylabel(r"$\lambda$ [s$^{-2}$]")
    ax_l.set_title("Leg stiffness")

    solved = result.solve_time > 0
    if np.any(solved):
        ax_s.plot(result.t[solved], result.solve_time[solved] * 1e6, ".", color="k", ms=4, label="solve time")
        ax_s.set_yscale("log")
        from matplotlib.ticker import LogLocator, StrMethodFormatter

        ax_s.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax_s.yaxis.set_major_formatter(StrMethodFormatter("{x:g}"))
        ax_s.yaxis.set_minor_formatter(StrMethodFormatter(""))
    ax_s.set_ylabel("solve time [us]")
    ax_s.set_xlabel("time [s]")
    ax_s.set_title("Capture-problem solve time per cycle")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.set_xlim(0.0, max(result.final_time, 1e-3))
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="x-small", loc="upper right", ncol=2)
    return axes


def save_run_figure(result: SimulationResult, path: str | os.PathLike[str], title: str | None = None) -> str:
    """Save a multi-panel figure of a run: 3D path (left) and four time series (right).

    Args:
        result: A closed-loop run.
        path: Output file (.png, .pdf or .svg).
        title: Figure title (default: a summary of the run's metrics).

    Returns:
        The path written.
    """
    check_result(result)
    path = check_figure_path(path)
    fig = figure((13.0, 8.0))
    grid = fig.add_gridspec(4, 2, width_ratios=(1.15, 1.0))
    ax3 = fig.add_subplot(grid[:, 0], projection="3d")
    plot_run_3d(result, ax3)
    ax3.view_init(elev=22, azim=-60)
    axes = [fig.add_subplot(grid[0, 1])]
    axes += [fig.add_subplot(grid[i, 1], sharex=axes[0]) for i in range(1, 4)]
    plot_run_timeseries(result, axes)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    fig.suptitle(title if title is not None else _run_summary(result), fontsize="large")
    return save(fig, path, dpi=110)


def _run_summary(result: SimulationResult) -> str:
    m = result.metrics
    speed = float(np.linalg.norm(result.comd[0]))
    rest = f"at rest after {m['time_to_rest']:.2f} s" if m["came_to_rest"] else "not at rest"
    if m["failure"]:
        rest = f"failed ({m['failure'][:60]})"
    return (
        f"Push recovery from {speed:.2f} m/s: {rest}, CoM height variation "
        f"{m['height_variation'] * 100:.1f} cm, dt = {result.dt * 1e3:.0f} ms"
    )


__all__ = [
    "check_result",
    "draw_polygon_3d",
    "plot_run_3d",
    "plot_run_timeseries",
    "save_run_figure",
    "set_limits_3d",
]
