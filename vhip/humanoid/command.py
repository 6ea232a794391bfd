"""``vhip humanoid``: the options and the entry point the CLI calls (:func:`add_arguments`, :func:`run`).

Without ``--physics``: the kinematic demo (the point-mass stabilizer tracked
by whole-body IK, :mod:`vhip.humanoid.kinematic`); with ``--step``, its stepping
version (the point-mass :class:`vhip.stepping.StepStabilizer` takes one step,
:mod:`vhip.humanoid.stepping_demo`). With ``--physics``: JVRC-1
in MuJoCo, balanced by the stabilizer (or the DCM peer) through a whole-body
inverse-dynamics QP (:mod:`vhip.humanoid.physics`); ``--study`` bisects the
largest push recovered per direction and support.

Bad options raise :class:`~vhip.humanoid.errors.HumanoidOptionError` (one
line, exit status 2 in the CLI) before anything is simulated.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ..exceptions import VHIPError
from .errors import HumanoidOptionError
from .kinematic import DURATION, IK_SUBSTEPS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the humanoid demo's options to an argparse (sub)parser."""
    parser.add_argument("--video", metavar="FILE", help="render a video offscreen (.mp4 or .gif)")
    parser.add_argument("--html", metavar="FILE", help="write a self-contained interactive HTML player")
    parser.add_argument("--json", metavar="FILE", help="save the metrics as JSON")
    parser.add_argument("--frame-png", metavar="FILE", help="save one video frame as PNG")
    parser.add_argument(
        "--duration",
        type=float,
        default=None,
        help=f"simulated time [s] (default {DURATION:g}; with --physics, see below)",
    )
    parser.add_argument("--fps", type=float, default=30.0, help="video frame rate [Hz]")
    parser.add_argument("--width", type=int, default=960, help="video width [px]")
    parser.add_argument("--height", type=int, default=720, help="video height [px]")
    parser.add_argument("--substeps", type=int, default=IK_SUBSTEPS, help="IK steps per 30 ms control cycle")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    parser.add_argument(
        "--step",
        action="store_true",
        help="kinematic stepping demo: pushed too hard to stop in place, JVRC-1 takes one step "
        "(vhip StepStabilizer tracked by whole-body IK; not with --physics)",
    )
    physics = parser.add_argument_group("real dynamics (MuJoCo)")
    physics.add_argument(
        "--physics",
        action="store_true",
        help="simulate JVRC-1 in MuJoCo under a whole-body inverse-dynamics controller",
    )
    physics.add_argument(
        "--support",
        default="one",
        metavar="{one,two}",
        help="stand on the right foot (left lifted) or on both feet (default one)",
    )
    physics.add_argument(
        "--push",
        nargs=2,
        type=float,
        default=None,
        metavar=("VX", "VY"),
        help="horizontal velocity impulse on the pelvis [m/s], world frame",
    )
    physics.add_argument(
        "--push-time", type=float, default=None, metavar="T", help="time of the push [s] (default 1.0)"
    )
    physics.add_argument(
        "--torque-limit",
        type=float,
        default=None,
        metavar="NM",
        help="joint torque limit [N m] (default: the URDF's effort limits)",
    )
    physics.add_argument(
        "--controller",
        default="vhip",
        metavar="{vhip,dcm}",
        help="balance controller: vhip Stabilizer3D or the DCM / VRP peer (default vhip)",
    )
    physics.add_argument(
        "--scenario",
        default="flat",
        metavar="{flat,tilted}",
        help="flat floor, or the paper's tilted foothold with its 1.4 m/s CoM velocity",
    )
    physics.add_argument(
        "--plan-limits",
        default=None,
        metavar="{actuation,sole}",
        help="what the balance plan may use: limits derived from the torque limits, or the paper's "
        "point mass (whole sole, [0.1 g, 2 g]; the QP then finds what the torques allow). Default: "
        "actuation on flat ground, sole in the tilted scenario",
    )
    physics.add_argument(
        "--study",
        metavar="DIR",
        help="bisect the largest push recovered per direction and support, results in DIR",
    )
    physics.add_argument("--quick", action="store_true", help="with --study: coarse bisection")


def run(args: argparse.Namespace) -> int:
    """Execute the demo from parsed :func:`add_arguments` options; returns the exit status.

    0 on success (kinematic: limits held and CoM tracked; ``--step``: also one
    step, landed within 5 mm; physics: the robot did not fall), 1 otherwise.

    Raises:
        HumanoidOptionError: Bad options (the CLI prints ``vhip: error: ...``).
        MissingDependency: A dependency is missing (naming the extra).
    """
    progress = False if getattr(args, "no_progress", False) else None
    physics = getattr(args, "physics", False) or getattr(args, "study", None)
    if getattr(args, "quick", False) and not getattr(args, "study", None):
        raise HumanoidOptionError("--quick: only applies to --study DIR")
    step = getattr(args, "step", False)
    if step and physics:
        raise HumanoidOptionError("--step: the kinematic stepping demo, not with --physics or --study")
    if not physics:
        physics_only = {
            "--push": getattr(args, "push", None) is not None,
            "--push-time": getattr(args, "push_time", None) is not None,
            "--torque-limit": getattr(args, "torque_limit", None) is not None,
            "--support": getattr(args, "support", "one") != "one",
            "--controller": getattr(args, "controller", "vhip") != "vhip",
            "--scenario": getattr(args, "scenario", "flat") != "flat",
            "--plan-limits": getattr(args, "plan_limits", None) is not None,
        }
        given = [name for name, used in physics_only.items() if used]
        if given:
            raise HumanoidOptionError(
                f"{', '.join(given)}: only with --physics (or --study DIR), not in the kinematic demo"
            )
    if physics:
        from .physics.command import run_physics

        return run_physics(args, progress)
    if step:
        return run_step(args, progress)
    from .kinematic_run import format_metrics, kinematic_ok, run_humanoid_push

    metrics = run_humanoid_push(**_demo_options(args, DURATION, progress))
    print(format_metrics(metrics))
    return 0 if kinematic_ok(metrics) else 1


def _demo_options(args: argparse.Namespace, duration: float, progress: bool | None) -> dict:
    """The keyword arguments the two kinematic demos share, from the parsed options."""
    return {
        "duration": duration if args.duration is None else args.duration,
        "video": args.video,
        "html": args.html,
        "json_path": getattr(args, "json", None),
        "frame_png": getattr(args, "frame_png", None),
        "fps": args.fps,
        "width": args.width,
        "height": args.height,
        "substeps": getattr(args, "substeps", IK_SUBSTEPS),
        "progress": progress,
    }


def run_step(args: argparse.Namespace, progress: bool | None) -> int:
    """``vhip humanoid --step`` (options already checked against ``--physics``); the exit status."""
    from .stepping_demo import STEP_DURATION, format_step_metrics, run_humanoid_step, step_ok

    metrics = run_humanoid_step(**_demo_options(args, STEP_DURATION, progress))
    print(format_step_metrics(metrics))
    return 0 if step_ok(metrics) else 1


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit status 2
        sys.stderr.write(f"vhip: error: {message}\n")
        raise SystemExit(2)


def main(argv: Sequence[str] | None = None) -> int:
    """Stand-alone entry point (``python -m vhip.humanoid``)."""
    parser = _Parser(prog="vhip humanoid", description=__doc__.splitlines()[0])
    add_arguments(parser)
    args = parser.parse_args(argv)
    try:
        return run(args)
    except (VHIPError, OSError) as exc:
        sys.stderr.write(f"vhip: error: {exc}\n")
        return 2


__all__ = ["add_arguments", "main", "run", "run_step"]
