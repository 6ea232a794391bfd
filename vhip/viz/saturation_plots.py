"""Fig. 2 of the paper: CoM paths in the sagittal plane for a sweep of the CoM-to-contact distance d."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._optional import require
from ..analysis.saturation import SaturationRun
from ..exceptions import RenderError
from ..model.contact import Contact
from .style import check_figure_path, figure, save


def plot_saturation(runs: Sequence[SaturationRun], contact: Contact, axes: Any = None) -> Any:
    """CoM paths (x, z) [m] coloured by d above, the sole, its normal n and the initial CoPs (red) below.

    Args:
        runs: Output of :func:`vhip.analysis.saturation.saturation_sweep`.
        contact: The foothold of the sweep.
        axes: Two axes sharing x, CoM paths then sole (default: a new figure).

    Returns:
        The two axes.
    """
    if not runs:
        raise RenderError("no runs to draw")
    if axes is None:
        plt = require("matplotlib.pyplot")
        _, axes = plt.subplots(2, 1, figsize=(10.0, 7.0), layout="constrained",
                               gridspec_kw={"height_ratios": (2.2, 1)})  # fmt: skip
    ax_com, ax_sole = axes
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    distances = [run.distance for run in runs]
    lo, hi = min(distances), max(distances)
    for run in runs:
        color = cmap(0.0 if hi == lo else 0.9 * (run.distance - lo) / (hi - lo))
        if run.result is None:
            x0 = contact.position[0] - run.distance
            ax_com.plot([x0], [contact.position[2] + 0.8], "x", color=color, ms=7,
                        label=f"d = {run.distance:.3f} m: {run.failure}")  # fmt: skip
            continue
        com = run.result.com
        z_rise = 100.0 * (com[:, 2].max() - com[0, 2])
        z_drop = 100.0 * (com[:, 2].min() - com[0, 2])
        change = z_rise if z_rise >= -z_drop else z_drop
        change = 0.0 if abs(change) < 0.05 else change  # no "-0.0 cm"
        label = f"d = {run.distance:.3f} m (height {change:+.1f} cm)"
        ax_com.plot(com[:, 0], com[:, 2], color=color, lw=1.6, label=label)
        ax_com.plot(com[0, 0], com[0, 2], "o", color=color, ms=4)
        if run.initial_cop is not None:
            ax_sole.plot(
                run.initial_cop[0], run.initial_cop[2], "o", color="tab:red", ms=8, mec=color, mew=2.0
            )
    _draw_sole(ax_sole, contact)
    ax_com.plot([], [], "o", color="tab:red", mec="k", mew=0.5, label="initial CoP (below)")
    ax_com.set_ylabel("CoM height z [m]")
    ax_com.set_xlabel("CoM x [m]")
    ax_sole.set_ylabel("z [m]")
    ax_sole.set_xlabel("x [m]")
    x_sole = np.asarray(contact.world_vertices)[:, 0]
    x_lo, x_hi = ax_com.get_xlim()
    x_lim = (min(x_lo, x_sole.min() - 0.03), max(x_hi, x_sole.max() + 0.03))
    ax_com.set_xlim(x_lim)
    ax_sole.set_xlim(x_lim)
    ax_sole.set_ylim(contact.position[2] - 0.06, contact.position[2] + 0.2)
    ax_sole.set_aspect("equal", adjustable="box")
    ax_sole.set_title("sole (true scale), contact normal n and initial CoPs", fontsize="small")
    for ax in axes:
        ax.grid(alpha=0.3)
    ax_com.legend(fontsize="small", loc="center left", bbox_to_anchor=(1.02, 0.5))
    return axes


def _draw_sole(ax: Any, contact: Contact) -> None:
    """The sole's sagittal section and its normal n (in the x-z plane)."""
    corners = np.asarray(contact.world_vertices)
    xs = corners[:, 0]
    front, back = corners[np.argmax(xs)], corners[np.argmin(xs)]
    ax.plot([back[0], front[0]], [back[2], front[2]], color="k", lw=4, solid_capstyle="butt")
    n = np.asarray(contact.normal)
    p = np.asarray(contact.position)
    ax.annotate("", xy=(p[0] + 0.15 * n[0], p[2] + 0.15 * n[2]), xytext=(p[0], p[2]),
                arrowprops={"arrowstyle": "->", "color": "k"})  # fmt: skip
    ax.text(p[0] + 0.16 * n[0], p[2] + 0.16 * n[2], r" $\mathbf{n}$", ha="left", va="bottom")


def save_saturation_figure(
    runs: Sequence[SaturationRun], contact: Contact, path: str | os.PathLike[str], title: str | None = None
) -> str:
    """Save :func:`plot_saturation` to a .png, .pdf or .svg file; returns the path."""
    path = check_figure_path(path)
    fig = figure((10.0, 7.0))
    grid = fig.add_gridspec(2, 1, height_ratios=(2.2, 1))
    ax = fig.add_subplot(grid[0])
    plot_saturation(runs, contact, (ax, fig.add_subplot(grid[1])))
    ax.set_title(
        title or "CoP first, then height: CoM paths for a sweep of the CoM-to-contact distance d (Fig. 2)",
        fontsize="medium",
    )
    return save(fig, path, dpi=120)


__all__ = ["plot_saturation", "save_saturation_figure"]
