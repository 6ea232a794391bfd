"""Shared pieces of the command line: the parser, value types and the model options.

Conventions (stated in every ``--help``): vectors are in the world frame,
angles in radians, lengths in metres; the foot is given by its half-sizes.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from collections.abc import Callable
from typing import Any

from ..exceptions import ProblemError, RenderError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import check_rpy
from ..scenarios import paper

G = DEFAULT_GRAVITY  # [m s^-2]
#: The paper's stiffness bounds [0.1 g, 2 g] [s^-2]
LAMBDA_BOUNDS = (0.1 * G, 2.0 * G)
#: Defaults of --cop-gain and --cop-margin [m] with --controller 3d (the paper's k = 2, no margin)
COP_GAIN = 2.0
COP_MARGIN = 0.0
#: Largest foot half-size accepted on the command line [m]
MAX_FOOT_HALF_SIZE = 5.0


NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)
"""A value, not an option: argparse's own pattern misses exponents and inf (``--push 0.1 -1e-1 0 0``)."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line ``vhip: error: ...`` and exit status 2.

    Negative numbers in any float notation (``-1e-3``, ``-inf``) are values (:data:`NEGATIVE_NUMBER`).
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"vhip: error: {message}\n")
        raise SystemExit(2)


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Shows defaults (rounded, and not when there is none) and keeps the description's line breaks."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        if action.default in (None, [], False, argparse.SUPPRESS) or "(default" in (action.help or ""):
            return action.help
        return super()._get_help_string(action)

    def _expand_help(self, action: argparse.Action) -> str:
        default = action.default
        if isinstance(default, (list, tuple)) and len(default) > 0:
            action = argparse.Action(
                action.option_strings,
                action.dest,
                default=" ".join(f"{v:.6g}" if isinstance(v, float) else str(v) for v in default),
                help=action.help,
            )
        elif isinstance(default, float):
            action = argparse.Action(
                action.option_strings, action.dest, default=f"{default:.6g}", help=action.help
            )
        return super()._expand_help(action)


def require_plot_extra(video: str | None = None) -> None:
    """Check the ``plot`` extra before any work when figures (and a video) will be written.

    Raises:
        MissingDependency: matplotlib, or the video encoder for ``video``'s format, is missing.
    """
    from .._optional import require

    require("matplotlib")
    if video is not None:
        require("imageio")
        require("imageio_ffmpeg" if str(video).lower().endswith(".mp4") else "PIL")


def add_push_argument(group: Any) -> None:
    """``--push T VX VY VZ`` (repeatable): a velocity impulse [m/s] at time T [s], world frame."""
    group.add_argument(
        "--push",
        nargs=4,
        type=number(),
        action="append",
        metavar=("T", "VX", "VY", "VZ"),
        default=[],
        help="velocity impulse at time T [s] (repeatable)",
    )


def pushes_of(args: argparse.Namespace) -> list[tuple[float, list[float]]]:
    """The ``--push`` options as ``(time, delta_velocity)`` pairs for :func:`vhip.simulate`."""
    return [(p[0], p[1:]) for p in args.push]


def paper_velocity(controller: str) -> tuple[float, float, float]:
    """The paper's initial velocity in the world frame (without its lateral part for the 2D stabilizer)."""
    vx, vy, vz = paper.VELOCITY
    scenario = paper.push_recovery(velocity=(vx, 0.0 if controller == "2d" else vy, vz))
    return tuple(float(x) for x in scenario.comd.round(6))  # type: ignore[return-value]


def number(
    low: float | None = None, high: float | None = None, strict: bool = False
) -> Callable[[str], float]:
    """An argparse type: a finite number within optional bounds (``strict``: low excluded)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} must be finite")
        if low is not None and (value < low or (strict and value == low)):
            raise argparse.ArgumentTypeError(f"{text!r} must be {'>' if strict else '>='} {low:g}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"{text!r} must be <= {high:g}")
        return value

    return parse


def count(low: int = 1, high: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer within bounds."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if high is None and value < low:
            raise argparse.ArgumentTypeError(f"{text!r} must be an integer >= {low}")
        if value < low or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"{text!r} must be between {low} and {high}")
        return value

    return parse


def gain(text: str) -> float | str:
    """``adaptive`` or a finite number > 1."""
    if text == "adaptive":
        return text
    value = number()(text)
    if not value > 1.0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 1 or 'adaptive'")
    return value


def add_model_arguments(parser: argparse.ArgumentParser) -> None:
    """Options that choose the stabilizer, its contact and its limits (``simulate`` and ``plan``)."""
    group = parser.add_argument_group("stabilizer and contact (world frame, metres, radians)")
    group.add_argument(
        "--controller",
        choices=("3d", "2d"),
        default="3d",
        help="3d: Problem 2 (CoP and height); 2d: Problem 1 (CoP fixed, sagittal state)",
    )
    group.add_argument(
        "--contact-position",
        nargs=3,
        type=number(),
        metavar=("X", "Y", "Z"),
        default=paper.CONTACT_POSITION,
        help="foothold position [m]",
    )
    group.add_argument(
        "--contact-rpy",
        nargs=3,
        type=number(),
        metavar=("ROLL", "PITCH", "YAW"),
        default=paper.CONTACT_RPY,
        help="foothold roll, pitch, yaw [rad]",
    )
    group.add_argument(
        "--foot-half-sizes",
        nargs=2,
        type=number(0.0, MAX_FOOT_HALF_SIZE, strict=True),
        metavar=("HALF_LENGTH", "HALF_WIDTH"),
        default=paper.FOOT,
        help=f"half-length and half-width of the rectangular foot [m], each in (0, {MAX_FOOT_HALF_SIZE:g}]",
    )
    group.add_argument(
        "--target-height",
        nargs="+",
        type=number(0.0, strict=True),
        metavar="Z",
        default=[paper.TARGET_HEIGHT],
        help="stationary CoM height above the contact point [m], or a range Z_MIN Z_MAX",
    )
    group.add_argument(
        "--lambda-bounds",
        nargs=2,
        type=number(0.0, strict=True),
        metavar=("MIN", "MAX"),
        default=LAMBDA_BOUNDS,
        help="leg stiffness bounds [s^-2] (the paper's 0.1 g and 2 g)",
    )
    group.add_argument(
        "--cop-gain",
        type=gain,
        default=None,
        help=(
            "CoP gain k > 1 of Eq. (42), or 'adaptive' (recovers more); --controller 3d only "
            f"(default: {COP_GAIN:g}, the paper's)"
        ),
    )
    group.add_argument(
        "--cop-margin",
        type=number(0.0),
        default=None,
        help=(
            "distance kept between the CoP and the foot's edges [m]; --controller 3d only "
            f"(default: {COP_MARGIN:g})"
        ),
    )
    group.add_argument(
        "--friction",
        type=number(0.0, strict=True),
        default=None,
        help="friction coefficient mu of the contact (default: no friction limit)",
    )
    group.add_argument(
        "--max-height",
        type=number(0.0, strict=True),
        default=None,
        help=(
            "highest CoM height z_bar above the contact along the plan [m], "
            "measured like --target-height (default: none)"
        ),
    )
    group.add_argument(
        "--min-height",
        type=number(0.0, strict=True),
        default=None,
        help="lowest CoM height z_bar along the plan [m] (default: none)",
    )
    group.add_argument(
        "--nb-steps", type=count(2, 1000), default=10, help="grid size N of the capture problem"
    )
    group.add_argument("--solver", default=None, help="capture-problem backend (dedicated, ipopt)")


def target_height(args: argparse.Namespace) -> float | tuple[float, float]:
    """The ``--target-height`` value: a height or a (z_min, z_max) pair [m]."""
    values = list(args.target_height)
    if len(values) == 1:
        return values[0]
    if len(values) == 2 and values[0] <= values[1]:
        return (values[0], values[1])
    raise ProblemError("--target-height", values, "give one height or Z_MIN Z_MAX with Z_MIN <= Z_MAX [m]")


def contact_of(args: argparse.Namespace) -> Any:
    """The foothold of the model options (angles checked: radians, not degrees)."""
    from ..model.contact import Contact

    rpy = check_rpy(args.contact_rpy, "--contact-rpy")
    return Contact.from_rpy(args.contact_position, rpy, half_sizes=tuple(args.foot_half_sizes))


def check_model_options(args: argparse.Namespace) -> None:
    """Fill the 3D defaults of --cop-gain and --cop-margin; reject them with --controller 2d.

    Raises:
        ProblemError: --cop-gain or --cop-margin given with --controller 2d
            (Problem 1 keeps the CoP at the contact point).
    """
    if args.controller == "2d":
        for option, value in (("--cop-gain", args.cop_gain), ("--cop-margin", args.cop_margin)):
            if value is not None:
                raise ProblemError(
                    option, value, "applies to --controller 3d only (the 2D stabilizer keeps the CoP fixed)"
                )
        return
    if args.cop_gain is None:
        args.cop_gain = COP_GAIN
    if args.cop_margin is None:
        args.cop_margin = COP_MARGIN


def stabilizer_of(args: argparse.Namespace, contact: Any, **kwargs: Any) -> Any:
    """The stabilizer of the model options (after :func:`check_model_options`)."""
    from ..control.factory import make_stabilizer

    check_model_options(args)
    cop_gain = COP_GAIN if args.cop_gain is None else args.cop_gain

    lmin, lmax = args.lambda_bounds
    return make_stabilizer(
        args.controller, contact, target_height(args), lmin, lmax, cop_gain=cop_gain,
        nb_steps=args.nb_steps, solver=args.solver, gravity=G, cop_margin=args.cop_margin,
        friction=args.friction, max_height=args.max_height, min_height=args.min_height, **kwargs,
    )  # fmt: skip


def run_settings(args: argparse.Namespace) -> dict[str, Any]:
    """The command's options that JSON can hold (numbers, strings, lists, None), for ``--json``."""
    settings = {}
    for name, value in sorted(vars(args).items()):
        if isinstance(value, tuple):
            value = list(value)
        if (
            value is None
            or isinstance(value, (bool, int, str))
            or (isinstance(value, float) and math.isfinite(value))
        ):
            settings[name] = value
        elif isinstance(value, list) and all(
            isinstance(x, (bool, int, str)) or (isinstance(x, float) and math.isfinite(x)) for x in value
        ):
            settings[name] = value
    return settings


def write_text(path: str, text: str) -> None:
    """Write a text file (checked before the long work); RenderError if it fails now."""
    try:
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
    except OSError as exc:
        raise RenderError(f"cannot write {path!r}: {exc.strerror or exc}") from None


def fmt(value: float | None, spec: str = ".2f", missing: str = "-") -> str:
    """A number formatted, or ``missing`` for None and non-finite values (never 'nan' or 'inf')."""
    if value is None or not math.isfinite(value):
        return missing
    return format(value, spec)


__all__ = [
    "COP_GAIN",
    "COP_MARGIN",
    "LAMBDA_BOUNDS",
    "MAX_FOOT_HALF_SIZE",
    "HelpFormatter",
    "Parser",
    "add_model_arguments",
    "check_model_options",
    "contact_of",
    "count",
    "fmt",
    "gain",
    "number",
    "stabilizer_of",
    "target_height",
    "write_text",
]
