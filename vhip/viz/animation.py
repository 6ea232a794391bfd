r"""Animation of a closed-loop run: the pendulum's leg over the contact polygon(s).

Each frame shows the contact polygons, the leg from the current CoP to the
CoM, the CoM trace so far, the CoP trace, and the current stiffness
:math:`\lambda` [s^-2] and time [s] as text. Frames are drawn with
matplotlib's Agg canvas (no pyplot, no display) and written by
:class:`vhip.viz.video.VideoWriter` (mp4 or gif, real-time playback).

Frames are sampled at ``fps`` in simulated time; within a control cycle the
state is the exact pendulum motion under the cycle's controls, with the
run's recorded pushes applied at their times.
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _validation as check
from .._optional import require
from .._progress import progress as progress_bar
from ..exceptions import RenderError
from ..simulation.result import SimulationResult
from .run_plots import check_result, draw_polygon_3d, set_limits_3d
from .style import COLORS
from .video import MAX_FPS, VideoWriter, check_output

MAX_FRAMES = 20_000
"""Most frames one :func:`animate_run` renders (11 min at 30 fps): lower ``fps`` or set ``max_frames``."""
DPI_RANGE = (10.0, 1000.0)
"""Accepted ``dpi`` values [dots per inch]."""
PIXEL_RANGE = (16, 8192)
"""Accepted frame width and height [px] (``size * dpi``)."""


def frame_states(
    result: SimulationResult, times: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """CoM [m], CoP [m] and stiffness [s^-2] of a run at arbitrary times [s].

    Args:
        result: A closed-loop run with at least one cycle.
        times: Times [s] within ``[0, result.final_time]``.

    Returns:
        CoM positions (n x 3), CoPs (n x 3) and stiffnesses (n,).
    """
    check_result(result)
    if len(result.t) == 0:
        raise RenderError("the run has no control cycle to animate")
    return result.states_at(times)


def animate_run(
    result: SimulationResult,
    path: str | os.PathLike[str],
    fps: float = 30,
    progress: bool = True,
    size: tuple[float, float] = (6.4, 4.8),
    dpi: int = 100,
    max_frames: int | None = None,
    elev: float = 20.0,
    azim: float = -60.0,
    title: str = "VHIP push recovery (vertical axis not to scale)",
) -> str:
    r"""Render a run to an ``.mp4`` or ``.gif`` file.

    With several contacts (steps), each frame names the contact in support, and the CoP trace
    breaks where the support changes.

    Args:
        result: A closed-loop run (from :func:`vhip.simulation.simulate`).
        path: Output file (``str`` or ``os.PathLike``); the extension picks
            the format (``.mp4`` or ``.gif``).
        fps: Frames per second [1/s], a real in (0, :data:`~vhip.viz.video.MAX_FPS`];
            playback is in real (simulated) time.
        progress: Show a progress bar (on a terminal): True or False.
        size: Figure width and height [in], two positive numbers; pixels are
            ``size * dpi``, each within :data:`PIXEL_RANGE`.
        dpi: Dots per inch, within :data:`DPI_RANGE`.
        max_frames: Render at most this many frames (from the start), an
            integer in [1, :data:`MAX_FRAMES`], or None for the whole run.
        elev: Camera elevation [deg], finite.
        azim: Camera azimuth [deg], finite.
        title: The figure's title.

    Returns:
        The path written.

    Raises:
        RenderError: A bad path or option (naming it), a run with no cycle,
            more than :data:`MAX_FRAMES` frames, or an encoder error.
    """
    check_result(result)
    text = check_output(path)
    fps = check.render_real("fps", fps, 0.0, MAX_FPS, strict_low=True, unit="1/s")
    progress = check.render_flag("progress", progress)
    dpi = check.render_real("dpi", dpi, *DPI_RANGE)
    size = _figure_size(size, dpi)
    if max_frames is not None:
        max_frames = check.render_integer(
            "max_frames", max_frames, 1, MAX_FRAMES, why=f"at most MAX_FRAMES = {MAX_FRAMES} frames"
        )
    elev = check.render_real("elev", elev, -math.inf, math.inf, unit="deg")
    azim = check.render_real("azim", azim, -math.inf, math.inf, unit="deg")
    if len(result.t) == 0:
        raise RenderError("the run has no control cycle to animate")
    count = max(1, math.floor(result.final_time * fps + 1e-9) + 1)
    if max_frames is not None:
        count = min(count, max_frames)
    if count > MAX_FRAMES:
        raise RenderError(
            f"{count} frames ({result.final_time:g} s at fps = {fps:g}) exceeds MAX_FRAMES = {MAX_FRAMES}: "
            "lower fps or set max_frames"
        )
    times = np.minimum(np.arange(count) / fps, result.final_time)
    coms, cops, lambdas = frame_states(result, times)
    support = support_at(result, times)
    cop_path, cop_ends = [], []  # the CoP trace, with a gap (NaN) at each change of support
    for n in range(count):
        if n and support[n] != support[n - 1]:
            cop_path.append(np.full(3, np.nan))
        cop_path.append(cops[n])
        cop_ends.append(len(cop_path))
    cop_trace_points = np.array(cop_path)
    require("matplotlib")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    width_px, height_px = size
    fig = Figure(figsize=(width_px / dpi, height_px / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax: Any = fig.add_subplot(projection="3d")
    fig.subplots_adjust(left=0.0, right=0.96, bottom=0.07, top=0.93)
    for index, contact in enumerate(result.contacts):
        draw_polygon_3d(ax, contact, label=index == 0)
    ax.plot(*result.rest_point, "*", color="k", ms=8, label="rest point")
    outline = np.vstack([result.com, result.cop, *[c.world_vertices for c in result.contacts]])
    set_limits_3d(ax, outline, 1.2)
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    (trace,) = ax.plot([], [], [], color=COLORS["com"], lw=1.8, label="CoM trace")
    (cop_trace,) = ax.plot([], [], [], color=COLORS["cop"], lw=1.2, label="CoP trace")
    (leg,) = ax.plot([], [], [], color="0.2", lw=2.5, label="leg (CoP to CoM)")
    (mass,) = ax.plot([], [], [], "o", color=COLORS["com"], ms=10)
    (foot,) = ax.plot([], [], [], "o", color=COLORS["cop"], ms=5)
    ax.legend(fontsize="x-small", loc="upper left")
    label = fig.text(0.98, 0.97, "", ha="right", va="top", fontsize="small")
    fig.suptitle(str(title), fontsize="medium", x=0.02, ha="left")
    with VideoWriter(text, fps) as writer:
        for n in progress_bar(
            range(count), desc="rendering", unit="frame", enabled=None if progress else False
        ):
            trace.set_data_3d(*coms[: n + 1].T)
            cop_trace.set_data_3d(*cop_trace_points[: cop_ends[n]].T)
            leg.set_data_3d(*np.stack([cops[n], coms[n]]).T)
            mass.set_data_3d([coms[n, 0]], [coms[n, 1]], [coms[n, 2]])
            foot.set_data_3d([cops[n, 0]], [cops[n, 1]], [cops[n, 2]])
            text_n = f"t = {times[n]:.2f} s\n$\\lambda$ = {lambdas[n]:.2f} s$^{{-2}}$"
            if len(result.contacts) > 1:
                text_n += f"\nsupport: contact {support[n]}"
            label.set_text(text_n)
            canvas.draw()
            rgba = np.asarray(canvas.buffer_rgba())
            writer.write(rgba[:, :, :3])
    return text


def support_at(result: SimulationResult, times: NDArray[np.float64]) -> NDArray[np.int64]:
    """Index in ``result.contacts`` of the contact in support at each time [s] (touchdowns within a
    cycle included)."""
    cycle = np.clip(np.searchsorted(result.t, times, side="right") - 1, 0, len(result.t) - 1)
    support = np.asarray(result.contact_index)[cycle].astype(np.int64)
    for time, index, _cop in result.touchdowns:
        k = np.searchsorted(result.t, time, side="right") - 1  # the cycle of the touchdown
        support[(cycle == k) & (times >= time)] = index
    return support


def _figure_size(size: Any, dpi: float) -> tuple[int, int]:
    """Frame width and height [px] of ``size`` [in] at ``dpi``, checked against :data:`PIXEL_RANGE`."""
    if isinstance(size, (str, bytes)) or not hasattr(size, "__len__") or len(size) != 2:
        raise RenderError(f"size={size!r:.120}: must be two numbers (width, height) [in]")
    pixels = []
    for name, value in zip(("width", "height"), size, strict=True):
        inches = check.render_real(f"size ({name})", value, 0.0, math.inf, strict_low=True, unit="in")
        px = round(min(inches * dpi, 1e9))
        if not PIXEL_RANGE[0] <= px <= PIXEL_RANGE[1]:
            raise RenderError(
                f"size={tuple(size)!r:.120}: the {name} is {inches:g} in x {dpi:g} dpi = "
                f"{inches * dpi:.4g} px, outside [{PIXEL_RANGE[0]}, {PIXEL_RANGE[1]}] px"
            )
        pixels.append(px)
    return pixels[0], pixels[1]


__all__ = ["DPI_RANGE", "MAX_FRAMES", "PIXEL_RANGE", "animate_run", "frame_states"]
