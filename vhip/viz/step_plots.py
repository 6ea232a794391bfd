r"""Figures of stepping: a run with support switches, and foothold maps.

* :func:`save_step_figure`: top view of the feet with the CoM ground track
  and the CoP on each foot (coloured by support), a side view, and the time
  series of the CoM height above the support, :math:`\lambda` [s^-2] and the
  support index; touchdowns are marked.
* :func:`save_foothold_map`: which footholds of a grid bring the state to
  rest in one step (and, with a minimum swing time, the latest touchdown [s]).
* :func:`animate_step_run`: the run's animation
  (:func:`vhip.viz.animation.animate_run` draws every contact of the run, so
  the swing target from the start, and the CoP on both feet).
"""

from __future__ import annotations

import os
import textwrap
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _validation as check
from ..exceptions import ProblemError, RenderError
from ..model.contact import Contact
from ..simulation.result import SimulationResult
from ..stepping.maps import FootholdMap
from .animation import animate_run
from .run_plots import check_result
from .style import COLORS, bounds_lines, check_figure_path, figure

MAX_LEGEND_SUPPORTS = 4
"""Supports named one by one in the legend of a stepping figure (more: one entry for all)."""
SUPPORT_COLORS = ("tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")


def _support_color(k: int) -> str:
    return SUPPORT_COLORS[k % len(SUPPORT_COLORS)]


def _draw_feet_top(ax: Any, contacts: list) -> None:
    for k, contact in enumerate(contacts):
        verts = contact.world_vertices
        closed = np.vstack([verts, verts[:1]])
        ax.fill(closed[:, 0], closed[:, 1], color=COLORS["polygon"], alpha=0.25 if k else 0.4)
        ax.plot(closed[:, 0], closed[:, 1], color=_support_color(k), lw=1.2)
        ax.plot(*contact.position[:2], "+", color="k", ms=7)


def _arrow(ax: Any, start: NDArray[np.float64], delta: NDArray[np.float64]) -> None:
    """An arrow from ``start`` by ``delta`` (2-D, data units), inside the axes' limits."""
    end = start + delta
    ax.plot([start[0], end[0]], [start[1], end[1]], alpha=0.0)  # so that the limits take the arrow in
    ax.annotate("", end, start, arrowprops={"arrowstyle": "->", "color": COLORS["com"], "lw": 1.2})


def _draw_unused_candidates(top: Any, side: Any, candidates: Any, used: list) -> None:
    """The candidate footholds that the run did not stand on, outlined (dashed) in both views."""
    for k, contact in enumerate(candidates):
        if not isinstance(contact, Contact):
            raise ProblemError(f"candidates[{k}]", repr(contact)[:60], "must be a vhip.Contact (a foothold)")
    unused = [c for c in candidates if not any(c is u for u in used)]
    for n, contact in enumerate(unused):
        verts = contact.world_vertices
        closed = np.vstack([verts, verts[:1]])
        label = "candidate foothold (not used)" if n == 0 else None
        top.plot(closed[:, 0], closed[:, 1], color="tab:orange", lw=1.0, ls="--", label=label)
        side.plot([verts[:, 0].min(), verts[:, 0].max()], [contact.position[2]] * 2, color="tab:orange", lw=2,
                  ls="--")  # fmt: skip


def touchdowns(result: SimulationResult) -> np.ndarray:
    """Times [s] at which the support changed (:attr:`SimulationResult.support_switch_times`)."""
    return result.support_switch_times


VELOCITY_ARROW_TIME = 0.25
"""The initial-velocity arrow of a stepping figure is the distance [m] covered in this time [s]."""


def save_step_figure(
    result: SimulationResult,
    path: str | os.PathLike[str],
    title: str | None = None,
    candidates: Any = (),
    height_limits: tuple[float | None, float | None] = (None, None),
) -> str:
    """Save the figure of a stepping run (module docstring); returns the path.

    ``candidates``: the footholds the controller could choose from (contacts), outlined where the run did
    not use them. The start of the CoM and its initial velocity are marked, so that a run that failed at
    its first cycle still shows the state and the footholds it was given. ``height_limits``: the
    controller's ``(min_height, max_height)`` [m] (None: none), drawn on the height panel.
    """
    check_result(result)
    path = check_figure_path(path)
    from matplotlib.ticker import MaxNLocator

    fig = figure((12.0, 7.5))
    grid = fig.add_gridspec(3, 2, width_ratios=(1.2, 1.0))
    top = fig.add_subplot(grid[:2, 0])
    side = fig.add_subplot(grid[2, 0])
    _draw_unused_candidates(top, side, candidates, result.contacts)
    _draw_feet_top(top, result.contacts)
    top.plot(result.com[:, 0], result.com[:, 1], color=COLORS["com"], lw=1.8, label="CoM ground track")
    start, velocity = result.com[0], result.comd[0] * VELOCITY_ARROW_TIME
    top.plot(*start[:2], "o", color=COLORS["com"], ms=6, label="CoM at the start")
    _arrow(top, start[:2], velocity[:2])
    top.plot(
        [], [], color=COLORS["com"], lw=0.8, label=f"initial velocity ({VELOCITY_ARROW_TIME:g} s of travel)"
    )
    supports = np.unique(result.contact_index)
    for n, k in enumerate(supports):
        sel = result.contact_index == k
        if len(supports) <= MAX_LEGEND_SUPPORTS:
            label = f"CoP on contact {k}"
        else:  # one entry for the whole walk: the colours follow the support
            label = "CoP (coloured by support)" if n == 0 else None
        top.plot(*result.cop[sel, :2].T, ".", color=_support_color(int(k)), ms=4, label=label)
    # open and under the CoPs, which end there
    if len(result.t):  # (a run with no control cycle has no rest point to aim at)
        rest_label = "rest point" if result.came_to_rest else "rest point (not reached)"
        top.plot(*result.rest_point[:2], "*", mfc="none", mec="k", ms=12, zorder=1.5, label=rest_label)
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title("Feet, CoM ground track and CoP on each support (top view)")
    top.legend(fontsize="x-small", loc="best")
    side.plot(result.com[:, 0], result.com[:, 2], color=COLORS["com"], lw=1.8, label="CoM")
    side.plot(start[0], start[2], "o", color=COLORS["com"], ms=6)
    _arrow(side, start[[0, 2]], velocity[[0, 2]])
    for k in np.unique(result.contact_index):
        sel = result.contact_index == k
        side.plot(result.cop[sel, 0], result.cop[sel, 2], ".", color=_support_color(int(k)), ms=4)
    for contact in result.contacts:
        xs = contact.world_vertices[:, 0]
        side.plot([xs.min(), xs.max()], [contact.position[2]] * 2, color="k", lw=3)
    side.set_xlabel("x [m]")
    side.set_ylabel("z [m]")
    side.set_title("Side view")
    side.grid(alpha=0.3)
    t = result.t
    heights = np.array([result.contacts[i].position[2] for i in result.contact_index])
    ax_h = fig.add_subplot(grid[0, 1])
    ax_h.plot(t, result.com[: len(t), 2] - heights, color=COLORS["com"], label="CoM above the support point")
    bounds_lines(ax_h, *result.rest_heights, "target height")
    for n, limit in enumerate(v for v in height_limits if v is not None):
        value = check.real("height_limits", limit, unit="m")
        ax_h.axhline(value, color="tab:red", ls=":", lw=1.2, label="CoM height limit" if n == 0 else None)
    ax_h.set_ylabel("height [m]")
    ax_h.ticklabel_format(axis="y", useOffset=False)
    low, high = ax_h.get_ylim()
    if high - low < 0.02:  # a constant height: show +-1 cm, not round-off
        middle = 0.5 * (low + high)
        ax_h.set_ylim(middle - 0.01, middle + 0.01)
    ax_l = fig.add_subplot(grid[1, 1], sharex=ax_h)
    ax_l.step(t, result.lambda_i, where="post", color=COLORS["lambda"], label=r"$\lambda$")
    bounds_lines(ax_l, *result.lambda_bounds, "bounds")
    ax_l.set_ylabel(r"$\lambda$ [s$^{-2}$]")
    ax_s = fig.add_subplot(grid[2, 1], sharex=ax_h)
    ax_s.step(t, result.contact_index, where="post", color="k", label="support index")
    ax_s.set_ylabel("support")
    ax_s.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax_s.set_xlabel("time [s]")
    for ax in (ax_h, ax_l, ax_s):
        for td in touchdowns(result):
            ax.axvline(td, color="0.5", ls=":", lw=1.0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small", loc="best")
        if len(t) == 0:
            ax.text(0.5, 0.3, "no control cycle: the run failed at its first one", transform=ax.transAxes,
                    ha="center", va="center", color="0.3", bbox={"fc": "white", "ec": "0.8"})  # fmt: skip
    steps = len(touchdowns(result))
    if title is None:
        title = f"Stepping run: {steps} step(s), came to rest: {'yes' if result.came_to_rest else 'no'}"
        if result.failure:
            title += "\n" + textwrap.fill(result.failure, 120, max_lines=3, placeholder=" ...")
    fig.suptitle(title, fontsize="large")
    fig.savefig(path, dpi=110)
    return path


def save_foothold_map(
    fmap: FootholdMap,
    stance: Any,
    path: str | os.PathLike[str],
    title: str | None = None,
    candidates: Any = (),
    com: Any = None,
    capture_point: Any = None,
) -> str:
    """Save a foothold map: capturable footholds (and the latest touchdown [s] with a swing-time limit).

    ``candidates`` (contacts), ``com`` and ``capture_point`` (horizontal points [m]) are marked when given.
    """
    path = check_figure_path(path)
    grid = fmap.grid
    x = np.asarray(grid.x)
    y = np.asarray(grid.y)
    fig = figure((7.5, 5.5))
    ax = fig.add_subplot()
    extent = (x[0], x[-1], y[0], y[-1]) if len(x) > 1 and len(y) > 1 else None
    if fmap.min_step_time > 0.0 and fmap.full_search:
        values = np.where(fmap.capturable, fmap.latest, np.nan)
        image = ax.imshow(values, origin="lower", extent=extent, aspect="auto", cmap="viridis")
        fig.colorbar(image, ax=ax, label="latest touchdown [s]")
    else:
        image = ax.imshow(fmap.capturable.astype(float), origin="lower", extent=extent, aspect="auto",
                          cmap="Greens", vmin=0.0, vmax=1.0)  # fmt: skip
    from matplotlib.patches import Patch

    _draw_feet_top(ax, [stance])
    handles = []
    if not (fmap.min_step_time > 0.0 and fmap.full_search):
        handles.append(Patch(color=image.cmap(0.85), label="capturable in one step"))
    if fmap.within_limits is not None:  # capturable, but the plan to it breaks a robot limit: grey on top
        broken = fmap.capturable & ~fmap.within_limits
        overlay = np.zeros((*broken.shape, 4))
        overlay[broken] = (0.45, 0.45, 0.45, 1.0)
        ax.imshow(overlay, origin="lower", extent=extent, aspect="auto")
        handles.append(Patch(color=(0.45, 0.45, 0.45), label="capturable, but its plan breaks a robot limit"))
    if len(candidates):
        points = np.array([_point(getattr(c, "position", c), "candidates") for c in candidates])
        handles += ax.plot(*points.T, "o", mfc="none", mec="tab:orange", ms=6, label="candidate footholds")
    if com is not None:
        handles += ax.plot(*_point(com, "com"), "o", color=COLORS["com"], ms=6, label="CoM")
    if capture_point is not None:
        handles += ax.plot(
            *_point(capture_point, "capture_point"), "x", color="k", ms=8, label="capture point (LIP)"
        )
    if handles:
        ax.legend(handles=handles, fontsize="x-small", loc="upper left")
    ax.set_xlabel("foothold x [m]")
    ax.set_ylabel("foothold y [m]")
    share = 100.0 * fmap.capturable.mean()
    default = (
        f"One-step capturable footholds ({share:.0f}% of {fmap.codes.size}, T >= {fmap.min_step_time:g} s)"
    )
    if fmap.within_limits is not None:
        default += f"; {100.0 * fmap.within_limits.mean():.0f}% within the robot limits"
    ax.set_title(title if title is not None else default)
    fig.savefig(path, dpi=110)
    return path


def _point(value: Any, name: str) -> NDArray[np.float64]:
    """The horizontal part (x, y) [m] of a point or contact position to mark; RenderError if not one."""
    try:
        point = np.asarray(value, dtype=float).reshape(-1)[:2]
    except (TypeError, ValueError):
        point = np.empty(0)
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise RenderError(f"{name}: {value!r:.80} is not a finite point (or a contact) to mark")
    return point


def animate_step_run(
    result: SimulationResult, path: str | os.PathLike[str], fps: float = 30, **kwargs: Any
) -> str:
    """Animation of a stepping run (module docstring); returns the path."""
    kwargs.setdefault("title", "VHIP stepping: support switches at touchdown (vertical axis not to scale)")
    return animate_run(result, path, fps=fps, **kwargs)


__all__ = ["animate_step_run", "save_foothold_map", "save_step_figure", "touchdowns"]
