r"""Figures of a plan: :math:`\lambda(s), \omega^2(s)` and :math:`\lambda(t), \omega^2(t)` (Appendix B)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..exceptions import PlanError
from ..problem.solution import CaptureSolution
from .style import COLORS, bounds_lines, new_axes

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def plot_stiffness_s(solution: CaptureSolution, ax: Axes | None = None) -> Axes:
    r"""Stiffness :math:`\lambda(s)` (piecewise constant) with :math:`\omega^2(s)` [s^-2].

    :math:`s = 1` is the present and :math:`s \to 0` is :math:`t \to \infty`,
    so time runs from right to left. The stiffness bounds are dashed and
    :math:`\lambda_0 = g / z_f` (Eq. (36)) is the leftmost segment.

    Args:
        solution: A found capture solution.
        ax: Axes to draw on (default: a new figure).

    Returns:
        The axes.
    """
    if not solution.found:
        raise PlanError(f"no solution to plot (status {solution.status.value})")
    ax = ax if ax is not None else new_axes()
    problem = solution.problem
    s_grid = problem.s
    lambdas = solution.lambdas
    assert lambdas is not None
    ax.stairs(lambdas, s_grid, baseline=None, color=COLORS["lambda"], lw=2.0, label=r"$\lambda(s)$")
    s_fine = np.linspace(s_grid[1] * 1e-3, 1.0, 400)
    ax.plot(
        s_fine, solution.omega_from_s(s_fine) ** 2, color=COLORS["omega2"], lw=1.5, label=r"$\omega^2(s)$"
    )
    ax.plot(
        1.0,
        solution.omega_i**2,
        "o",
        color=COLORS["omega2"],
        ms=5,
        clip_on=False,
        label=r"$\omega_i^2$ (now)",
    )
    bounds_lines(ax, problem.lambda_min, problem.lambda_max, r"$\lambda_{\min}, \lambda_{\max}$")
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel(r"$s$  (1 = now, 0 = $t \to \infty$)")
    ax.set_ylabel(r"stiffness, damping$^2$ [s$^{-2}$]")
    ax.set_title(r"Plan in $s$: $\lambda(s)$ and $\omega^2(s)$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    return ax


def plot_stiffness_t(solution: CaptureSolution, ax: Axes | None = None, horizon: float | None = None) -> Axes:
    r"""Stiffness :math:`\lambda(t)` with :math:`\omega^2(t)` [s^-2] (Appendix B).

    Dotted vertical lines are the switch times (53); the last one is the
    switch to :math:`s_1`, after which the plan is the LIPM.

    Args:
        solution: A found capture solution.
        ax: Axes to draw on (default: a new figure).
        horizon: Last time shown [s] (default: last switch + 1 s).

    Returns:
        The axes.
    """
    if not solution.found:
        raise PlanError(f"no solution to plot (status {solution.status.value})")
    ax = ax if ax is not None else new_axes()
    problem = solution.problem
    switches = solution.switch_times
    t_end = float(switches[-1] + 1.0) if horizon is None else float(horizon)
    t = np.union1d(np.linspace(0.0, t_end, 500), switches[switches <= t_end])
    ax.step(t, solution.lambda_from_t(t), where="post", color=COLORS["lambda"], lw=2.0, label=r"$\lambda(t)$")
    ax.plot(t, solution.omega_from_t(t) ** 2, color=COLORS["omega2"], lw=1.5, label=r"$\omega^2(t)$")
    for i, ts in enumerate(switches[1:]):
        ax.axvline(ts, color="0.7", ls=":", lw=0.8, label="switch times" if i == 0 else None)
    bounds_lines(ax, problem.lambda_min, problem.lambda_max, r"$\lambda_{\min}, \lambda_{\max}$")
    ax.set_xlim(0.0, t_end)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"stiffness, damping$^2$ [s$^{-2}$]")
    ax.set_title(r"Plan in time: $\lambda(t)$ and $\omega^2(t)$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    return ax


__all__ = ["plot_stiffness_s", "plot_stiffness_t"]
