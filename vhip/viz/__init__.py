"""Layer 7, visualisation: figures of solutions, plans, runs, comparisons; animations (extra ``plot``).

matplotlib and imageio are imported inside the functions that use them.
"""

from .animation import animate_run, frame_states
from .compare_plots import save_compare_figure
from .plan_plots import plot_plan_vs_run, save_plan_figure
from .run_plots import draw_polygon_3d, plot_run_3d, plot_run_timeseries, save_run_figure
from .solution_plots import plot_stiffness_s, plot_stiffness_t
from .style import COLORS
from .video import VideoWriter

__all__ = [
    "COLORS",
    "VideoWriter",
    "animate_run",
    "draw_polygon_3d",
    "frame_states",
    "plot_plan_vs_run",
    "plot_run_3d",
    "plot_run_timeseries",
    "plot_stiffness_s",
    "plot_stiffness_t",
    "save_compare_figure",
    "save_plan_figure",
    "save_run_figure",
]
