"""``vhip simulate``: closed-loop push recovery (default: the paper's scenario, Section V)."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from ..exceptions import NoSolutionFound, RenderError
from ..scenarios import paper
from ..viz.animation import MAX_FRAMES
from ..viz.style import FIGURE_FORMATS
from ..viz.video import FORMATS as VIDEO_FORMATS
from ..viz.video import MAX_FPS, check_output
from ._common import (
    add_model_arguments,
    add_push_argument,
    check_model_options,
    contact_of,
    fmt,
    number,
    paper_velocity,
    pushes_of,
    require_plot_extra,
    run_settings,
    stabilizer_of,
    target_height,
)

DESCRIPTION = """\
Closed-loop push recovery of the variable-height inverted pendulum.

Default: the paper's scenario (Section V): a 1.4 m/s push (1.3 e_x + 0.2 e_y + 0.5 e_z in the frame of
Fig. 1) absorbed on a tilted foothold with the paper's CoP gain k = 2. Vectors are in the world frame.
With --controller 2d the default velocity drops its lateral part (Problem 1 is sagittal), and the
run stops once at rest, as the paper's benchmark: with the CoP fixed at the contact point, Problem 1
brings the CoM to rest but cannot hold it there.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``vhip simulate``."""
    add_model_arguments(parser)
    state = parser.add_argument_group("initial state and pushes (world frame)")
    state.add_argument(
        "--com",
        nargs=3,
        type=number(),
        metavar=("X", "Y", "Z"),
        default=None,
        help="initial CoM [m] (default: above the origin at the target height)",
    )
    state.add_argument(
        "--velocity",
        "--comd",
        dest="velocity",
        nargs=3,
        type=number(),
        metavar=("VX", "VY", "VZ"),
        default=None,
        help=f"initial CoM velocity [m/s] (default: the paper's push, {paper_velocity('3d')} "
        "in the world frame)",
    )
    add_push_argument(state)
    state.add_argument(
        "--mass",
        type=number(0.0, strict=True),
        default=paper.MASS,
        help="mass [kg] for the contact force (the paper's HRP-4 point mass)",
    )
    run = parser.add_argument_group("run")
    run.add_argument("--dt", type=number(0.0, strict=True), default=0.03, help="control period [s]")
    run.add_argument("--duration", type=number(0.0, strict=True), default=4.0, help="simulated time [s]")
    run.add_argument(
        "--rest-tolerance",
        type=number(0.0, strict=True),
        default=2e-3,
        help="distance to the rest point counted as rest [m]",
    )
    out = parser.add_argument_group("outputs")
    out.add_argument("--json", metavar="FILE.json", help="save the run (time series and metrics) as JSON")
    out.add_argument("--plot", metavar="FILE.png", help="save a figure of the run (needs the plot extra)")
    out.add_argument(
        "--animate", metavar="FILE", help="render the run to .mp4 or .gif (needs the plot extra)"
    )
    out.add_argument(
        "--fps",
        type=number(0.0, MAX_FPS, strict=True),
        default=30.0,
        help=f"frames per second of --animate, in (0, {MAX_FPS:g}]",
    )


def check_outputs(args: argparse.Namespace) -> None:
    """Check every output path, and the frame count of --animate, before any work (RenderError)."""
    if args.json is not None:
        check_output(args.json, (".json",), "--json")
    if args.plot is not None:
        check_output(args.plot, FIGURE_FORMATS, "--plot")
    if args.plot is not None or args.animate is not None:
        require_plot_extra(args.animate)
    if args.animate is not None:
        check_output(args.animate, VIDEO_FORMATS, "--animate")
        frames = math.floor(args.duration * args.fps + 1e-9) + 1
        if frames > MAX_FRAMES:
            raise RenderError(
                f"--animate: {args.duration:g} s at --fps {args.fps:g} is {frames} frames, more than "
                f"{MAX_FRAMES}: lower --fps or --duration"
            )


def run(args: argparse.Namespace) -> int:
    """Run ``vhip simulate``; returns 0 when the CoM came to rest, 1 otherwise."""
    from ..simulation import simulate

    check_model_options(args)
    check_outputs(args)
    contact = contact_of(args)
    z_f = target_height(args)
    z_nominal = z_f if isinstance(z_f, float) else 0.5 * (z_f[0] + z_f[1])
    com = np.array(args.com if args.com is not None else (0.0, 0.0, contact.position[2] + z_nominal))
    comd = np.array(args.velocity if args.velocity is not None else paper_velocity(args.controller))
    controller = stabilizer_of(args, contact, mass=args.mass)
    pushes = pushes_of(args)
    try:  # a state the controller cannot act on is bad input (exit 2), not a failed run
        controller.compute(com, comd)
    except NoSolutionFound:
        pass  # an unstoppable state is a result: the run reports it
    # Problem 1 keeps the CoP at the contact point, which cannot hold the rest state (README,
    # findings): 2d runs stop at rest, as the paper's benchmark does.
    result = simulate(controller, com, comd, dt=args.dt, duration=args.duration, pushes=pushes,
                      rest_tolerance=args.rest_tolerance, stop_at_rest=args.controller == "2d")  # fmt: skip
    print(summary(args, controller, result, comd))
    if args.json is not None:
        print(f"  saved              {result.save_json(args.json, run_settings(args))}")
    if args.plot is not None:
        from ..viz.run_plots import save_run_figure

        print(f"  figure             {save_run_figure(result, args.plot)}")
    if args.animate is not None:
        from ..viz.animation import animate_run

        print(f"  animation          {animate_run(result, args.animate, fps=args.fps)}")
    return 0 if result.came_to_rest else 1


def summary(args: argparse.Namespace, controller: Any, result: Any, comd: np.ndarray) -> str:
    """The printed summary of a run (no NaN or inf: missing values print as '-')."""
    m = result.metrics
    lmin, lmax = controller.lambda_min, controller.lambda_max
    gain = "" if args.controller == "2d" else f", CoP gain {args.cop_gain}"
    lines = [
        f"vhip simulate: {args.controller.upper()} stabilizer{gain}, solver {controller.backend.name}, "
        f"dt {args.dt:g} s, {m['cycles']} cycles",
        f"  initial speed      {math.sqrt(float(comd @ comd)):.2f} m/s "
        f"(world frame {comd.round(3).tolist()}), "
        f"contact at {controller.contact.position.round(3).tolist()} m",
    ]
    if m["came_to_rest"]:
        lines.append(
            f"  came to rest       yes, within {args.rest_tolerance * 1e3:g} mm "
            f"after {m['time_to_rest']:.2f} s"
        )
    else:
        lines.append(
            f"  came to rest       no: {m['failure'] or 'not within the duration (try a longer --duration)'}"
        )
    lines.append(
        f"  CoM height         {m['height_min']:.3f} .. {m['height_max']:.3f} m "
        f"(variation {m['height_variation'] * 100:.1f} cm)"
    )
    lines.append(
        f"  lambda applied     {fmt(m['lambda_applied_min'])} .. {fmt(m['lambda_applied_max'])} s^-2 "
        f"(bounds {lmin:.2f} .. {lmax:.2f})"
    )
    margin = m["cop_margin"]
    if margin is not None:
        note = " (on an edge: an omega bound of Eq. 43 was active)" if abs(margin) < 1e-9 else ""
        lines.append(f"  CoP margin         {max(margin, 0.0) * 1e3:.2f} mm to the foot's edges{note}")
    if m["peak_force"] is not None:
        lines.append(
            f"  contact force      peak {m['peak_force']:.0f} N for {controller.mass:g} kg, "
            f"friction needed {fmt(m['peak_friction'])}"
        )
    if m["solve_time_median"] is not None:
        lines.append(
            f"  solve time         median {m['solve_time_median'] * 1e6:.1f} us, "
            f"mean {m['solve_time_mean'] * 1e6:.1f} us"
        )
    return "\n".join(lines)


__all__ = ["DESCRIPTION", "add_arguments", "paper_velocity", "run", "summary"]
