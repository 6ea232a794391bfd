"""``vhip plan``: solve one state and plot its plan (Appendix B) beside the closed loop."""

from __future__ import annotations

import argparse

import numpy as np

from ..exceptions import NoSolutionFound, PlanError
from ..scenarios import paper
from ..viz.style import check_figure_path
from ._common import (
    add_model_arguments,
    check_model_options,
    contact_of,
    number,
    paper_velocity,
    stabilizer_of,
)

DESCRIPTION = """\
Solve the capture problem of one state and draw its plan: lambda and omega^2 in s and in time, the
planned CoM and CoP, and (by default) the closed loop from the same state, which re-plans every cycle
and so departs from the first plan. Vectors are in the world frame; default: the paper's push.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``vhip plan``."""
    add_model_arguments(parser)
    sc = paper.push_recovery()
    parser.add_argument(
        "--com",
        nargs=3,
        type=number(),
        metavar=("X", "Y", "Z"),
        default=tuple(sc.com.tolist()),
        help="CoM position [m]",
    )
    parser.add_argument(
        "--comd",
        "--velocity",
        dest="comd",
        nargs=3,
        type=number(),
        metavar=("VX", "VY", "VZ"),
        default=None,
        help=f"CoM velocity [m/s] (default: the paper's push, {paper_velocity('3d')}; with --controller 2d "
        f"without its lateral part, {paper_velocity('2d')})",
    )
    parser.add_argument(
        "--closed-loop",
        type=number(0.0, 60.0),
        default=3.0,
        metavar="SECONDS",
        help="also simulate the closed loop for this long [s] and draw it (0: plan only)",
    )
    parser.add_argument("--output", "-o", default="plan.png", metavar="FILE.png", help="figure file")


def run(args: argparse.Namespace) -> int:
    """Run ``vhip plan``; returns 0."""
    from ..simulation import simulate
    from ..viz.plan_plots import save_plan_figure

    check_model_options(args)
    output = check_figure_path(args.output, "--output")
    com = np.array(args.com)
    comd = np.array(args.comd if args.comd is not None else paper_velocity(args.controller))
    contact = contact_of(args)
    ctrl = stabilizer_of(args, contact)
    try:
        controls = ctrl.compute(com, comd)
    except NoSolutionFound as exc:
        raise PlanError(f"state is not capturable: {exc}") from None
    if controls.solution is None:
        raise PlanError("the CoM is at rest at its target: there is nothing to plan")
    result = (
        simulate(ctrl, com, comd, dt=0.03, duration=args.closed_loop, stop_at_rest=args.controller == "2d")
        if args.closed_loop > 0
        else None
    )  # 2d stops at rest: Problem 1 cannot hold it (see vhip simulate --help)
    save_plan_figure(controls, com, comd, controls.cop_gain, output, result=result, contact=contact,
                     gravity=ctrl.gravity)  # fmt: skip
    sol = controls.solution
    print(
        f"vhip plan: {args.controller.upper()} stabilizer, omega_i {sol.omega_i:.3f} s^-1, "
        f"lambda_i {sol.lambda_i:.2f} s^-2, last switch at {sol.switch_times[-1]:.3f} s"
    )
    print(f"  saved {output}")
    return 0


__all__ = ["DESCRIPTION", "add_arguments", "run"]
