"""Deprecated: moved to :mod:`vhip.viz` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .viz import (
    COLORS,
    draw_polygon_3d,
    plot_plan_vs_run,
    plot_run_3d,
    plot_run_timeseries,
    plot_stiffness_s,
    plot_stiffness_t,
    save_plan_figure,
    save_run_figure,
)

moved(__name__, "vhip.viz")

__all__ = [
    "COLORS",
    "draw_polygon_3d",
    "plot_plan_vs_run",
    "plot_run_3d",
    "plot_run_timeseries",
    "plot_stiffness_s",
    "plot_stiffness_t",
    "save_plan_figure",
    "save_run_figure",
]
