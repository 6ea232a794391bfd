"""``vhip step``: take a step when balance in place is impossible (issue 13).

Default: scenario B of the stepping notes (CoM above the stance foot, one foothold 0.45 m ahead),
1.2 m/s along x, no swing-time limit. ``--study`` prints the notes' table instead (slow: minutes).
"""

from __future__ import annotations

import argparse
import os
from typing import Any

import numpy as np

from ..exceptions import ProblemError, RenderError
from ..model.constants import DEFAULT_GRAVITY
from ..viz.style import FIGURE_FORMATS
from ..viz.video import FORMATS as VIDEO_FORMATS
from ..viz.video import MAX_FPS, check_output
from ._common import add_push_argument, count, fmt, number, pushes_of, require_plot_extra, run_settings

DESCRIPTION = """\
Push recovery with one step of the variable-height inverted pendulum (T-RO 2019 one-step model,
exact verdicts). The stepping controller balances in place while it can, otherwise steps to the best
candidate foothold (criterion --criterion), then stops on it. Scenarios of the stepping notes: B (CoM
above the stance foot) and A (stance foot 0.35 m ahead of the CoM); lambda in [0.1 g, 2 g],
z_f = 0.8 m, feet 0.12 x 0.06 m half-sizes. --staircase walks a capture-walkgen staircase instead.
"""

G = DEFAULT_GRAVITY  # [m s^-2]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``vhip step``."""
    scene = parser.add_argument_group("scenario (world frame, metres)")
    scene.add_argument("--scenario", choices=("B", "A"), default="B", help="the notes' scenario")
    scene.add_argument(
        "--distance",
        type=number(-MAX_REACH, MAX_REACH),
        default=0.45,
        help=f"step length d [m], negative for a step back (|d| at most {MAX_REACH:g}; the feet, 0.24 m "
        "long, may not overlap; --max-leg-length bounds the leg)",
    )
    scene.add_argument(
        "--rise", type=number(-MAX_REACH, MAX_REACH), default=0.0, help="height of the foothold [m] (stairs)"
    )
    scene.add_argument(
        "--lateral",
        type=number(-MAX_REACH, MAX_REACH),
        default=0.0,
        help="lateral offset of the foothold [m]",
    )
    scene.add_argument(
        "--grid",
        nargs=2,
        type=count(1, 200),
        metavar=("NX", "NY"),
        default=None,
        help="candidate footholds on a grid of NX x NY around the foothold (0.3 x 0.4 m) instead of one",
    )
    scene.add_argument(
        "--speed", type=number(-MAX_SPEED, MAX_SPEED), default=1.2, help="initial CoM velocity along x [m/s]"
    )
    add_push_argument(scene)
    ctl = parser.add_argument_group("stepping controller")
    ctl.add_argument(
        "--min-step-time",
        type=number(0.0, 10.0),
        default=0.0,
        help="shortest swing, lift-off to touchdown [s]",
    )
    ctl.add_argument(
        "--criterion", choices=("cost", "latest", "nearest"), default="cost", help="foothold choice"
    )
    ctl.add_argument(
        "--binding-profile",
        choices=("latest", "cheapest"),
        default="latest",
        help="profile a swing follows where --min-step-time binds: the latest step (most time in hand) "
        "or plan_step's cheapest one (faster to plan)",
    )
    ctl.add_argument("--nb-steps", type=count(2, 1000), default=10, help="grid size N")
    ctl.add_argument(
        "--swing-refinements",
        type=count(2, 500),
        nargs="*",
        default=None,
        metavar="M",
        help="multiples of N of the finer grids a swing replan tries when none on the grid of N lands late "
        "enough (default: StepStabilizer's, 2; the option alone: none)",
    )
    ctl.add_argument(
        "--max-height",
        type=number(0.8, 100.0),
        default=None,
        help="highest CoM height above the contact in use [m], in place and along every step plan "
        "(default: none; at least the rest height, 0.8 m)",
    )
    ctl.add_argument(
        "--min-height",
        type=number(0.0, 0.8),
        default=None,
        help="lowest CoM height above the contact in use [m] (default: none; at most the rest height)",
    )
    ctl.add_argument(
        "--max-leg-length",
        type=number(0.8, 100.0),
        default=None,
        help="largest distance from the CoM to the point of the foot in contact along every step plan [m] "
        "(default: none; at least the rest height, 0.8 m)",
    )
    ctl.add_argument(
        "--friction",
        type=number(0.0, 100.0, strict=True),
        default=None,
        help="friction coefficient of the contacts: in place each cycle's first contact force, and along "
        "every step plan its first force, the force at touchdown and at rest (default: none)",
    )
    ctl.add_argument(
        "--cop-margin",
        type=number(0.0, 1.0),
        default=0.0,
        help="distance every CoP keeps to the edges of the foot in contact [m], in place, at takeoff and "
        "after landing (default: 0, the notes' model; a robot wants a few mm, e.g. 0.005)",
    )
    ctl.add_argument("--dt", type=number(0.0, 1.0, strict=True), default=0.03, help="control period [s]")
    ctl.add_argument(
        "--duration",
        type=number(0.0, 600.0, strict=True),
        default=None,
        help=f"simulated time [s] (default {DURATION:g}; with --staircase, {SECONDS_PER_STEP:g} s per step "
        f"+ {DURATION:g} s, enough to walk it)",
    )
    ctl.add_argument(
        "--staircase", choices=("regular", "elliptic"), default=None, help="walk a capture-walkgen staircase"
    )
    out = parser.add_argument_group("outputs")
    out.add_argument("--json", metavar="FILE.json", help="save the run (time series and metrics) as JSON")
    out.add_argument("--plot", metavar="FILE.png", help="figure of the run (needs the plot extra)")
    out.add_argument(
        "--map", metavar="FILE.png", help="foothold map of the initial state (needs the plot extra)"
    )
    out.add_argument(
        "--map-window",
        nargs=4,
        type=number(-100.0, 100.0),
        metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
        help="footholds of --map, world x and y [m] (default: the stance +-0.8 m x +-0.6 m and 0.5 m "
        "around the linear pendulum's capture point), 50 per metre and at least 81 x 61",
    )
    out.add_argument(
        "--animate", metavar="FILE", help="render the run to .mp4 or .gif (needs the plot extra)"
    )
    out.add_argument(
        "--fps", type=number(0.0, MAX_FPS, strict=True), default=30.0, help="frames per second of --animate"
    )
    out.add_argument(
        "--study", action="store_true", help="print the stepping notes' table instead of a run (minutes)"
    )


MAX_REACH = 2.0
"""Largest foothold distance, rise and lateral offset [m] of a scenario: the model has no leg, so it
would step (and rest) any distance away; 2 m is already more than a humanoid's reach."""
MAX_SPEED = 20.0
"""Largest initial speed [m/s] of a scenario."""
DURATION = 5.0
"""Default simulated time [s] of a step scenario (and the rest time added to a staircase walk)."""
SECONDS_PER_STEP = 2.0
"""Simulated time [s] allowed per step of a staircase by default (the walks take 1.3-1.6 s per step)."""

_SCENE_DEFAULTS = {"distance": 0.45, "rise": 0.0, "lateral": 0.0, "speed": 1.2, "grid": None, "scenario": "B"}


def check_scene(args: argparse.Namespace) -> None:
    """Refuse options that ``--staircase`` or ``--study`` would ignore (ProblemError naming them)."""
    if not (args.study or args.staircase):
        return
    given = [f"--{name}" for name, default in _SCENE_DEFAULTS.items() if getattr(args, name) != default]
    if args.study:
        given += [f"--{name}" for name in _OUTPUTS if getattr(args, name) is not None]
        given += ["--staircase"] if args.staircase else []
        why = "not used with --study (it prints the notes' table, for their scenarios)"
    else:
        given += ["--map"] if args.map is not None else []
        given += ["--map-window"] if args.map_window is not None else []
        why = "not used with --staircase (its contacts are fixed; a foothold map is of one scenario)"
    if given:
        raise ProblemError(", ".join(given), _values(args, given), why)


def check_map_window(args: argparse.Namespace) -> None:
    """Refuse a ``--map-window`` without ``--map``, empty, or too large (ProblemError naming it)."""
    if args.map_window is None:
        return
    if args.map is None:
        raise ProblemError("--map-window", args.map_window, "is the window of --map: give --map FILE.png too")
    x_lo, x_hi, y_lo, y_hi = args.map_window
    if not (x_lo < x_hi and y_lo < y_hi):
        raise ProblemError("--map-window", args.map_window, "needs XMIN < XMAX and YMIN < YMAX")
    if (x_hi - x_lo) * (y_hi - y_lo) > MAX_MAP_AREA:
        raise ProblemError(
            "--map-window", args.map_window, f"covers more than {MAX_MAP_AREA:g} m^2 (50 footholds per metre)"
        )


def _values(args: argparse.Namespace, options: list[str]) -> Any:
    """The values of command-line options, one alone as itself (for the error messages)."""
    values = [getattr(args, option[2:].replace("-", "_")) for option in options]
    return values[0] if len(values) == 1 else values


_OUTPUTS = ("json", "plot", "map", "animate")

MAX_MAP_AREA = 16.0
"""Largest ``--map-window`` [m^2] (40,000 footholds at 50 per metre)."""


def check_outputs(args: argparse.Namespace) -> None:
    """Check every output path before any work (RenderError naming the option); two may not share one."""
    formats = {"json": (".json",), "plot": FIGURE_FORMATS, "map": FIGURE_FORMATS, "animate": VIDEO_FORMATS}
    seen: dict[str, str] = {}
    for option in _OUTPUTS:
        path = getattr(args, option)
        if path is None:
            continue
        resolved = os.path.realpath(check_output(path, formats[option], f"--{option}"))
        if resolved in seen:
            raise RenderError(f"--{seen[resolved]} and --{option} name the same file {path!r:.120}")
        seen[resolved] = option
    if args.plot or args.map or args.animate:
        require_plot_extra(args.animate or None)


def _limits() -> dict[str, float]:
    return {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G}


def _setup(args: argparse.Namespace) -> tuple[Any, list[Any], np.ndarray, np.ndarray, bool]:
    """Stance, candidates, initial state and whether the candidates are a sequence to walk."""
    from ..analysis.stepping import scenario
    from ..stepping.maps import FootholdGrid

    if args.staircase:
        from ..stepping import staircases

        contacts = staircases.contacts(args.staircase)
        com, comd = staircases.start_state(contacts)
        return contacts[0], contacts[1:], com, comd, True
    stance, target, com = scenario(args.scenario, args.distance, args.rise)
    target_point = target.position + np.array([0.0, args.lateral, 0.0])
    if args.grid is not None:
        nx, ny = args.grid
        grid = FootholdGrid(
            x=target_point[0] + np.linspace(-0.15, 0.15, nx) if nx > 1 else [target_point[0]],
            y=target_point[1] + np.linspace(-0.2, 0.2, ny) if ny > 1 else [target_point[1]],
            z=args.rise,
        )
        candidates = grid.contacts()
    else:
        from ..model.contact import Contact

        candidates = [Contact(target_point, half_sizes=(0.12, 0.06))]
    return stance, candidates, com, np.array([args.speed, 0.0, 0.0]), False


def run(args: argparse.Namespace) -> int:
    """Run ``vhip step``; returns 0 when the CoM came to rest, 1 otherwise."""
    from ..analysis import stepping as study
    from ..problem.status import Code
    from ..simulation import simulate
    from ..stepping import StepStabilizer, one_step_codes

    check_outputs(args)
    check_scene(args)
    check_map_window(args)
    if args.study:
        print(study.format_table(study.table(show=True)))
        return 0
    stance, candidates, com, comd, walk = _setup(args)
    limits = _limits()
    controller = StepStabilizer(
        stance, candidates, min_step_time=args.min_step_time, dt=args.dt, nb_steps=args.nb_steps,
        criterion=args.criterion, sequence=walk, swing_refinements=args.swing_refinements,
        max_height=args.max_height, min_height=args.min_height, cop_margin=args.cop_margin,
        max_leg_length=args.max_leg_length, friction=args.friction, binding_profile=args.binding_profile,
        **limits,
    )  # fmt: skip
    if not walk:
        try:
            codes, _ = one_step_codes(
                stance, candidates, com, comd, min_step_time=args.min_step_time, nb_steps=args.nb_steps,
                full_search=False, cop_margin=args.cop_margin, **limits,
            )  # fmt: skip
        except ProblemError as exc:
            if exc.field != "targets":
                raise
            raise ProblemError(
                "--distance, --lateral",
                [args.distance, args.lateral],
                "a landing foot overlaps the stance foot (both 0.24 x 0.12 m): step 0.24 m or more ahead "
                "or back, or 0.12 m or more aside",
            ) from None
        capturable = int((codes[0] == Code.FEASIBLE_VERDICT.value).sum())
    pushes = pushes_of(args)
    duration = args.duration
    if duration is None:
        duration = DURATION + (SECONDS_PER_STEP * len(candidates) if walk else 0.0)
    result = simulate(controller, com, comd, dt=args.dt, duration=duration, pushes=pushes)
    m = result.metrics
    lines = [
        f"vhip step: {'staircase ' + args.staircase if walk else 'scenario ' + args.scenario}, "
        f"{_count(len(candidates), 'candidate')}, min step time {args.min_step_time:g} s, dt {args.dt:g} s",
        "  initial velocity   (" + ", ".join(f"{x:.2f}" for x in comd) + ") m/s",
    ]
    asked = _limits_asked(args)
    if asked:
        lines.append(f"  robot limits       {asked}")
    if not walk:
        verdict = "yes" if capturable else "no"
        among = f"{capturable} of {len(candidates)} candidates, " if len(candidates) > 1 else ""
        checked = any(
            v is not None for v in (args.max_leg_length, args.friction, args.max_height, args.min_height)
        )
        aside = "; plans also check the limits above" if checked else ""
        lines.append(f"  one-step verdict   {verdict} ({among}initial state{aside})")
    landed = result.support_switch_times
    shown = ", ".join(f"{t:.3f}" for t in landed[:4]) + " s"
    if len(landed) > 4:
        shown += f", ... ({len(landed)} in all)"
    when = f" (touchdown at {shown})" if len(landed) else ""
    lines.append(f"  steps taken        {controller.steps}{when}")
    if m["came_to_rest"]:
        lines.append(
            f"  came to rest       yes, after {m['time_to_rest']:.2f} s on contact "
            f"{next(i for i, c in enumerate(result.contacts) if c is result.final_contact)}"
        )
    else:
        lines.append(f"  came to rest       no: {m['failure'] or 'not within the duration'}")
    if len(result.t):
        lines.append(
            f"  CoM height         {m['height_min']:.3f} .. {m['height_max']:.3f} m above the support"
        )
        lines.append(
            f"  lambda applied     {fmt(m['lambda_applied_min'])} .. {fmt(m['lambda_applied_max'])} s^-2"
        )
    else:
        lines.append("  controls           none (the run failed at its first cycle)")
    margin = m["cop_margin"]
    if margin is not None:
        lines.append(f"  CoP margin         {max(margin, 0.0) * 1e3:.2f} mm (on the foot in contact)")
    if controller.cycle_plan_times:
        times = np.array(controller.cycle_plan_times) * 1e6
        lines.append(
            f"  plan time / cycle  median {np.median(times):.0f} us, p99 {np.percentile(times, 99):.0f} us, "
            f"max {times.max():.0f} us ({_count(len(times), 'cycle')}, "
            f"{_count(len(controller.plan_times), 'plan')})"
        )
    print("\n".join(lines))
    if args.json:
        settings = run_settings(args)
        settings["duration"] = duration  # (the default depends on the run)
        print(f"  saved              {result.save_json(args.json, settings)}")
    if args.plot:
        from ..viz.step_plots import save_step_figure

        limits_drawn = (args.min_height, args.max_height)
        saved = save_step_figure(result, args.plot, candidates=candidates, height_limits=limits_drawn)
        print(f"  figure             {saved}")
    if args.map and not walk:
        print(f"  foothold map       {_save_map(args, stance, candidates, com, comd, limits)}")
    if args.animate and len(result.t) == 0:
        print("  animation          not made: the run has no control cycle (it failed at the first)")
    elif args.animate:
        from ..viz.step_plots import animate_step_run

        print(f"  animation          {animate_step_run(result, args.animate, fps=args.fps)}")
    return 0 if result.came_to_rest else 1


def _map_window(args: argparse.Namespace, stance: Any, xi: Any) -> tuple[float, float, float, float]:
    """``--map-window``, or the stance +-0.8 m x +-0.6 m and 0.5 m around the (linear pendulum's) capture
    point, near which the capturable footholds begin."""
    if args.map_window is not None:  # checked before the run (check_map_window)
        x_lo, x_hi, y_lo, y_hi = args.map_window
        return x_lo, x_hi, y_lo, y_hi
    x0, y0 = stance.position[:2]
    return (
        min(x0 - 0.8, xi[0] - 0.5),
        max(x0 + 0.8, xi[0] + 0.5),
        min(y0 - 0.6, xi[1] - 0.5),
        max(y0 + 0.6, xi[1] + 0.5),
    )


def _save_map(
    args: argparse.Namespace, stance: Any, candidates: Any, com: Any, comd: Any, limits: Any
) -> str:
    """Compute and save ``--map``; returns what to print (the path, the rate, and what the window cuts)."""
    from ..model.pendulum import lip_capture_point
    from ..stepping.maps import FootholdGrid, foothold_map
    from ..viz.step_plots import save_foothold_map

    xi = lip_capture_point(com[:2], comd[:2], com[2] - stance.position[2], G)
    x_lo, x_hi, y_lo, y_hi = _map_window(args, stance, xi)
    grid = FootholdGrid(
        x=np.linspace(x_lo, x_hi, max(81, round(50 * (x_hi - x_lo)) + 1)),
        y=np.linspace(y_lo, y_hi, max(61, round(50 * (y_hi - y_lo)) + 1)),
        z=args.rise,
    )
    fmap = foothold_map(
        stance, grid, com, comd, min_step_time=args.min_step_time, nb_steps=args.nb_steps,
        cop_margin=args.cop_margin, max_height=args.max_height, min_height=args.min_height,
        max_leg_length=args.max_leg_length, friction=args.friction, **limits,
    )  # fmt: skip
    saved = save_foothold_map(fmap, stance, args.map, candidates=candidates, com=com, capture_point=xi)
    notes = f"{fmap.rate:.0f} footholds/s"
    if fmap.within_limits is not None:
        kept, total = int(fmap.within_limits.sum()), int(fmap.capturable.sum())
        notes += f"; {kept} of {total} capturable within the limits, {fmap.limits_elapsed:.2f} s of plans"
    shown = fmap.capturable if fmap.within_limits is None else fmap.within_limits
    if shown[0].any() or shown[-1].any() or shown[:, 0].any() or shown[:, -1].any():
        which = "capturable footholds" if fmap.within_limits is None else "footholds within the limits"
        notes += f"; the {which} reach the window's edge and may go on beyond it (--map-window)"
    return f"{saved} ({notes})"


def _limits_asked(args: argparse.Namespace) -> str:
    """The robot limits given on the command line, in words ('' for none)."""
    parts = []
    if args.cop_margin:
        parts.append(f"CoP margin {args.cop_margin * 1e3:g} mm")
    if args.max_leg_length is not None:
        parts.append(f"leg length <= {args.max_leg_length:g} m (step plans)")
    if args.friction is not None:
        parts.append(f"friction mu = {args.friction:g}")
    if args.max_height is not None:
        parts.append(f"CoM height <= {args.max_height:g} m")
    if args.min_height is not None:
        parts.append(f"CoM height >= {args.min_height:g} m")
    return ", ".join(parts)


def _count(number: int, noun: str) -> str:
    return f"{number} {noun}{'' if number == 1 else 's'}"


__all__ = ["DESCRIPTION", "add_arguments", "check_outputs", "run"]
