"""Figures of one cycle's plan against the closed loop (what the stabilizer plans and does)."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .. import _validation as check
from .._optional import require
from ..control.controls import Controls
from ..control.plan import MAX_HORIZON, Plan, plan_trajectory
from ..exceptions import PlanError, ProblemError
from ..model.contact import Contact
from ..simulation.result import SimulationResult
from .solution_plots import plot_stiffness_s, plot_stiffness_t
from .style import check_figure_path, figure, save


def plot_plan_vs_run(plan: Plan, result: SimulationResult | None = None, axes: Any = None) -> Any:
    r"""Planned CoM and CoP (frame of Fig. 1) against a closed-loop run from the same state.

    Left: CoM coordinates :math:`x, y, z` [m] relative to the contact point
    in the plan's frame (:math:`\mathbf{e}_x` towards the contact point);
    right: CoP coordinates in the same frame. Planned: dashed; realised
    (closed loop, re-planned every cycle): solid.

    Args:
        plan: A plan from :func:`vhip.control.plan.plan_trajectory`.
        result: A run started from the plan's initial state (optional).
        axes: Two axes (default: a new figure).

    Returns:
        The two axes.
    """
    if plan.com is None or plan.cop is None:
        raise PlanError("plan has no CoM: build it with plan_trajectory")
    if axes is None:
        plt = require("matplotlib.pyplot")
        _, axes = plt.subplots(1, 2, figsize=(11.0, 4.0), layout="constrained")
    ax_c, ax_r = axes
    names = ("x", "y", "z")
    colors = ("tab:blue", "tab:orange", "tab:green")
    com_local = plan.local(plan.com)
    cop_local = plan.local(plan.cop)
    for i in range(3):
        ax_c.plot(plan.t, com_local[:, i], ls="--", color=colors[i], lw=1.6, label=f"planned {names[i]}")
    for i in range(2):
        ax_r.plot(plan.t, cop_local[:, i], ls="--", color=colors[i], lw=1.6, label=f"planned {names[i]}")
    if result is not None:
        t_states = np.append(result.t, result.final_time)
        real = plan.local(result.com)
        for i in range(3):
            ax_c.plot(t_states, real[:, i], color=colors[i], lw=1.2, alpha=0.85, label=f"realised {names[i]}")
        if len(result.cop):
            real_cop = plan.local(result.cop)
            for i in range(2):
                ax_r.step(
                    result.t,
                    real_cop[:, i],
                    where="post",
                    color=colors[i],
                    lw=1.2,
                    alpha=0.85,
                    label=f"realised {names[i]}",
                )
    if plan.switch_times is not None and len(plan.switch_times) > 1:
        for ax in axes:
            ax.axvline(plan.switch_times[-1], color="0.5", ls=":", lw=1.0, label=r"last switch ($s = s_1$)")
    ax_c.set_title(r"CoM in the frame of Fig. 1 (origin $r_f$)")
    ax_c.set_ylabel("position [m]")
    ax_r.set_title("CoP in the frame of Fig. 1")
    ax_r.set_ylabel("position [m]")
    for ax in axes:
        ax.set_xlabel("time [s]")
        ax.set_xlim(plan.t[0], plan.t[-1])
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small", ncol=2, loc="best")
    return axes


def save_plan_figure(
    controls: Any,
    com: Any,
    comd: Any,
    cop_gain: float | None,
    path: str | os.PathLike[str],
    result: SimulationResult | None = None,
    contact: Contact | None = None,
    gravity: float | None = None,
    horizon: float | None = None,
) -> str:
    r"""Save a figure of one cycle's plan: :math:`\lambda, \omega^2` in :math:`s` and :math:`t`, CoM and CoP.

    Args:
        controls: Output of a stabilizer's ``compute`` (:class:`vhip.control.Controls`, not at rest).
        com: CoM position [m] the controls were computed from.
        comd: CoM velocity [m/s] the controls were computed from.
        cop_gain: The 3D stabilizer's CoP gain :math:`k`, or None for a 2D plan.
        path: Output file (.png, .pdf or .svg), checked before any work.
        result: Optional closed-loop run from the same state (a
            :class:`vhip.SimulationResult`), drawn as "realised".
        contact: The stabilizer's contact (a :class:`vhip.Contact`); default
            ``result.contact``, else ``controls.contact``.
        gravity: Gravity [m s^-2], a finite number > 0 (default: the capture problem's).
        horizon: Plan horizon [s], a number in (0, :data:`vhip.control.plan.MAX_HORIZON`]
            (default: last switch time + 1.5 s).

    Returns:
        The path written.

    Raises:
        RenderError: A bad path, or the file cannot be written.
        PlanError: Rest controls (nothing planned), an argument of the wrong
            type (controls, result, contact), a bad horizon, or a plan that
            diverges out of the float range.
        ProblemError: A bad gravity or CoP gain.
    """
    path = check_figure_path(path)
    if not isinstance(controls, Controls):
        raise PlanError(
            f"controls={controls!r:.80}: must be vhip.control.Controls (a stabilizer's compute output)"
        )
    if result is not None and not isinstance(result, SimulationResult):
        raise PlanError(f"result={result!r:.80}: must be a vhip.SimulationResult or None")
    if contact is not None and not isinstance(contact, Contact):
        raise PlanError(f"contact={contact!r:.80}: must be a vhip.Contact or None")
    solution = controls.solution
    if solution is None:
        raise PlanError("rest controls: there is no plan to draw")
    if contact is None and result is not None:
        contact = result.contact
    g = check.positive("gravity", solution.problem.gravity if gravity is None else gravity, unit="m s^-2")
    if horizon is None:
        t_end = min(float(solution.switch_times[-1] + 1.5), MAX_HORIZON)
    else:
        try:
            t_end = check.real("horizon", horizon, low=0.0, strict_low=True, high=MAX_HORIZON, unit="s")
        except ProblemError as exc:
            raise PlanError(f"{exc} (the plan's horizon, at most MAX_HORIZON = {MAX_HORIZON:g} s)") from None
    times = np.union1d(np.linspace(0.0, t_end, 301), solution.switch_times[solution.switch_times <= t_end])
    plan = plan_trajectory(controls, com, comd, times, g, cop_gain=cop_gain, contact=contact)
    fig = figure((12.0, 8.6 if result is not None else 8.0))
    grid = fig.add_gridspec(2, 2)
    plot_stiffness_s(solution, fig.add_subplot(grid[0, 0]))
    plot_stiffness_t(solution, fig.add_subplot(grid[0, 1]), horizon=t_end)
    plot_plan_vs_run(plan, result, [fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])])
    kind = "2D (CoP fixed)" if cop_gain is None else f"3D, CoP gain k = {cop_gain:g}"
    fig.suptitle(
        f"Capture plan, {kind}: $\\omega_i$ = {solution.omega_i:.3f} s$^{{-1}}$, "
        f"$\\lambda_i$ = {solution.lambda_i:.2f} s$^{{-2}}$, last switch at "
        f"{solution.switch_times[-1]:.3f} s",
        fontsize="large",
    )
    if result is not None:
        fig.text(0.5, 0.005, receding_horizon_caption(plan, result), ha="center", va="bottom",
                 fontsize="small")  # fmt: skip
        fig.get_layout_engine().set(rect=(0.0, 0.06, 1.0, 0.94))
    return save(fig, path, dpi=110)


def receding_horizon_caption(plan: Plan, result: SimulationResult) -> str:
    """Why the closed loop departs from the first plan, with the two CoM height rises [cm]."""
    z0 = plan.local(plan.com)[0, 2]
    planned = 100.0 * (float(np.max(plan.local(plan.com)[:, 2])) - z0)
    realised = 100.0 * (float(np.max(plan.local(result.com)[:, 2])) - z0)
    return (
        f"Dashed: the plan solved once at t = 0 (CoM rise {planned:+.1f} cm). Solid: the closed loop, which "
        f"re-solves from the measured state every {1000 * result.dt:.0f} ms cycle and applies only the first "
        f"piece (receding horizon).\nEach new plan starts from a state that earlier plans already braked, so "
        f"it needs less height: the realised CoM rises {realised:+.1f} cm. Both come to rest at the target."
    )


__all__ = ["plot_plan_vs_run", "receding_horizon_caption", "save_plan_figure"]
