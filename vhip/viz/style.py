r"""Shared figure helpers: colours, figures outside pyplot, bound lines, output checks.

matplotlib is imported inside the functions (``pip install "vhip[plot]"``);
figures built with :func:`figure` need no pyplot and no display.

Units in every figure: positions [m], times [s], stiffness :math:`\lambda`
and :math:`\omega^2` [s^-2], solve times [us].
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

from .._optional import require
from ..exceptions import RenderError
from .video import check_output

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

COLORS = {
    "com": "tab:blue",
    "cop": "tab:red",
    "lambda": "tab:green",
    "omega2": "tab:purple",
    "bound": "0.45",
    "polygon": "tab:orange",
    "plan": "k",
}
FIGURE_FORMATS = (".png", ".pdf", ".svg")


def new_axes(projection: str | None = None) -> Axes:
    """Axes on a new pyplot figure (for interactive use)."""
    plt = require("matplotlib.pyplot")
    fig = plt.figure(figsize=(6.4, 4.2))
    return fig.add_subplot(projection=projection)


def figure(size: tuple[float, float]) -> Figure:
    """A figure outside pyplot (Agg canvas), safe in scripts, tests and threads."""
    require("matplotlib")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)  # a canvas that can render (tight boxes, pixel buffers) without pyplot
    return fig


def bounds_lines(ax: Axes, lo: float, hi: float, label: str) -> None:
    """Dashed horizontal lines at two bounds (infinite ones skipped)."""
    for i, value in enumerate((lo, hi)):
        if math.isfinite(value):
            ax.axhline(value, color=COLORS["bound"], ls="--", lw=1.0, label=label if i == 0 else None)


def check_figure_path(path: str | os.PathLike[str], option: str = "output") -> str:
    """Validate a figure path before any work (.png, .pdf or .svg; the rules of :func:`check_output`).

    Raises:
        RenderError: Naming the option, the path and what is wrong.
    """
    return check_output(path, FIGURE_FORMATS, option)


def save(fig: Any, path: str, dpi: int = 110, **kwargs: Any) -> str:
    """Save a figure; returns the path.

    Raises:
        RenderError: The file cannot be written (disk full, folder removed meanwhile...).
    """
    try:
        fig.savefig(path, dpi=dpi, **kwargs)
    except OSError as exc:
        raise RenderError(f"cannot write {path!r}: {exc.strerror or exc}") from None
    return path


__all__ = ["COLORS", "FIGURE_FORMATS", "bounds_lines", "check_figure_path", "figure", "new_axes", "save"]
