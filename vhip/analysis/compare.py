"""What CoM height variation buys: vhip against capture-point controllers, measured.

``vhip compare`` runs every controller in closed loop (dt = 0.03 s, until at
rest or 5 s) under the same stiffness bounds [0.1 g, 2 g] and foot
(0.12 m x 0.06 m half-sizes), and writes:

* the **stepping scenario** table: a CoM at 0.8 m moving at speed v towards a
  flat contact 0.2 m or 0.35 m ahead; for each controller, the set of speeds
  it brings to rest, as a share of the *physical limit* (speeds for which some
  CoP held on the foot and some stiffness profile in the bounds stop the CoM,
  Eqs. (23)-(24), free final height) and of the LIPM capture-point controller;
* a **capture-region map** over (approach speed, CoM height) for the 0.35 m
  step;
* a **push-recovery sweep** on a tilted foot: pushes from rest by direction and
  magnitude, with the success rate, time to rest and height excursion.

The stepping scenario and the sweep run twice: without robot limits (the
paper's setting) and with them (:data:`ROBOT`: a 1 cm CoP margin, friction
0.7 and a CoM at most 10 cm above its target height). With limits, a run
counts only if no cycle breaks them (CoP margin, friction ratio of the
applied force, CoM height): controllers that do not plan with them (the
peers) may reach rest by breaking them, and that is not a success. vhip's
stabilizers never break them (the counts of violations are reported).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from .._progress import progress
from ..control import (
    CapturePointController,
    DCMController,
    KoolenController,
    LinearFeedbackController,
    Stabilizer2D,
    Stabilizer3D,
)
from ..control.base import Controller
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact, rotation_from_rpy
from ..model.frame import omega_bounds
from ..simulation import SimulationResult, simulate
from ..solvers.dedicated.batch import solve_capture_problems
from .capturability import physical_limit_2d

G = DEFAULT_GRAVITY  # [m s^-2]
LAMBDA_MIN, LAMBDA_MAX = 0.1 * G, 2.0 * G
FOOT = (0.12, 0.06)
Z_F = 0.8
HEIGHT_RANGE = (0.7, 0.9)


class Limits(NamedTuple):
    """Robot limits a comparison runs under.

    Attributes:
        name: Label.
        cop_margin: CoP margin [m].
        friction: Friction coefficient (None: free).
        height_above_target: Highest CoM height above the (highest) target height [m] (None: free).
    """

    name: str
    cop_margin: float = 0.0
    friction: float | None = None
    height_above_target: float | None = None


FREE = Limits("without robot limits")
ROBOT = Limits("with robot limits (margin 1 cm, mu 0.7, z_max = z_f + 0.10 m)", 0.01, 0.7, 0.10)


def _stabilizer_limits(target: float | tuple[float, float], limits: Limits) -> dict[str, Any]:
    high = target if isinstance(target, float) else target[1]
    offset = limits.height_above_target
    return {
        "friction": limits.friction,
        "max_height": None if offset is None else max(high, Z_F + offset),
    }


def _vhip3d(target: float | tuple[float, float], **kwargs: Any) -> Callable[[Contact, Limits], Controller]:
    return lambda c, lim: Stabilizer3D(
        c, target, LAMBDA_MIN, LAMBDA_MAX, gravity=G, cop_margin=lim.cop_margin,
        **_stabilizer_limits(target, lim), **kwargs,
    )  # fmt: skip


#: name -> factory(contact, limits) of the compared controllers (limits applied where the controller has them)
METHODS: dict[str, Callable[[Contact, Limits], Controller]] = {
    "vhip 3D, adaptive k, z_f in [0.7, 0.9]": _vhip3d(HEIGHT_RANGE),
    "vhip 3D, adaptive k": _vhip3d(Z_F),
    "vhip 3D, k = 2 (paper)": _vhip3d(Z_F, cop_gain=2.0),
    "vhip 2D, Problem 1 (paper)": lambda c, lim: Stabilizer2D(
        c, Z_F, LAMBDA_MIN, LAMBDA_MAX, gravity=G, **_stabilizer_limits(Z_F, lim)
    ),
    "LIPM capture point, k = 2": lambda c, lim: CapturePointController(
        c, Z_F, LAMBDA_MIN, LAMBDA_MAX, gravity=G, cop_margin=lim.cop_margin
    ),
    "DCM / VRP (Englsberger 2015)": lambda c, lim: DCMController(
        c, Z_F, LAMBDA_MIN, LAMBDA_MAX, gravity=G, cop_margin=lim.cop_margin
    ),
    "height variation (Koolen 2016)": lambda c, lim: KoolenController(
        c, Z_F, LAMBDA_MIN, LAMBDA_MAX, gravity=G
    ),
    "VHIP linear feedback (Caron 2020)": lambda c, lim: LinearFeedbackController(
        c, Z_F, LAMBDA_MIN, LAMBDA_MAX, gravity=G, cop_margin=lim.cop_margin
    ),
}
#: the controllers of vhip, which must never break the limits they plan with
VHIP_METHODS = ("vhip 3D, adaptive k, z_f in [0.7, 0.9]", "vhip 3D, adaptive k", "vhip 3D, k = 2 (paper)",
                "vhip 2D, Problem 1 (paper)")  # fmt: skip
LIPM = "LIPM capture point, k = 2"
OPEN_LOOP = "vhip 3D, k = 2: exact first-cycle verdict (batch)"
#: methods shown on the capture-region map
MAP_METHODS = [
    "vhip 3D, adaptive k, z_f in [0.7, 0.9]",
    "vhip 3D, k = 2 (paper)",
    LIPM,
    "vhip 2D, Problem 1 (paper)",
]


def run(controller: Controller, com: np.ndarray, comd: np.ndarray, limits: Limits = FREE) -> dict[str, Any]:
    """Closed-loop run: came to rest without breaking the limits? Time to rest, height excursion."""
    result = simulate(controller, com, comd, dt=0.03, duration=5.0, stop_at_rest=True)
    m = result.metrics
    violated = breaks_limits(result, limits)
    return {
        "rest": bool(m["came_to_rest"]) and not violated,
        "violated": violated,
        "time": m["time_to_rest"],
        "excursion": m["height_variation"],
    }


def breaks_limits(result: SimulationResult, limits: Limits) -> bool:
    """Whether any cycle of a run breaks the limits: CoP margin, friction of the applied force, CoM height."""
    if not len(result.t):
        return False
    if limits.cop_margin > 0.0 and result.cop_margin < limits.cop_margin - 1e-9:
        return True
    if limits.friction is not None and float(np.max(result.friction_ratios)) > limits.friction + 1e-9:
        return True
    if limits.height_above_target is not None:
        high = result.rest_heights[1]
        z_max = max(high, Z_F + limits.height_above_target)
        heights = [result.contact.height_above(c) for c in result.com]
        if max(heights) > z_max + 1e-3:
            return True
    return False


def stepping(distance: float, speeds: np.ndarray, limits: Limits = FREE) -> dict[str, Any]:
    """Speeds brought to rest by each method for a flat contact ``distance`` [m] ahead.

    The physical limit is :func:`vhip.analysis.physical_limit_2d` on the foot
    shrunk by the CoP margin, with the friction of the initial force (an upper
    bound: the height limit is not part of it).
    """
    contact = Contact([distance, 0.0, 0.0], half_sizes=FOOT)
    com = np.array([0.0, 0.0, Z_F])
    half = FOOT[0] - limits.cop_margin
    physical = np.array(
        [
            physical_limit_2d(v, distance, half, Z_F, LAMBDA_MIN, LAMBDA_MAX, G, friction=limits.friction)
            for v in speeds
        ]
    )
    out: dict[str, Any] = {"distance": distance, "speeds": speeds.tolist(), "physical": physical.tolist(),
                           "violations": {}}  # fmt: skip
    for name, factory in progress(METHODS.items(), desc=f"stepping {distance:.2f} m", unit="method"):
        runs = [run(factory(contact, limits), com, np.array([v, 0.0, 0.0]), limits) for v in speeds]
        out[name] = [r["rest"] for r in runs]
        out["violations"][name] = sum(r["violated"] for r in runs)
    return out


def shares(table: dict[str, Any]) -> dict[str, dict[str, float]]:
    """Share of the physical limit's speeds (and of the LIPM's) that each method captures."""
    physical = np.array(table["physical"])
    speeds = np.array(table["speeds"])
    lipm = np.array(table[LIPM])
    result = {}
    for name in METHODS:
        ok = np.array(table[name])
        result[name] = {
            "of_physical": float(np.sum(ok & physical) / max(1, np.sum(physical))),
            "of_lipm": float(np.sum(ok) / max(1, np.sum(lipm))),
            "v_min": float(speeds[ok].min()) if ok.any() else math.nan,
            "v_max": float(speeds[ok].max()) if ok.any() else math.nan,
        }
    result["physical limit"] = {
        "of_physical": 1.0,
        "of_lipm": float(np.sum(physical) / max(1, np.sum(lipm))),
        "v_min": float(speeds[physical].min()),
        "v_max": float(speeds[physical].max()),
    }
    return result


def capture_map(distance: float, speeds: np.ndarray, heights: np.ndarray, methods: list[str]) -> dict:
    """Which (speed, CoM height) states each method brings to rest (flat step ``distance`` ahead)."""
    contact = Contact([distance, 0.0, 0.0], half_sizes=FOOT)
    maps: dict[str, Any] = {"speeds": speeds.tolist(), "heights": heights.tolist()}
    maps["physical limit"] = [
        [physical_limit_2d(v, distance, FOOT[0], z, LAMBDA_MIN, LAMBDA_MAX, G) for v in speeds]
        for z in heights
    ]
    for name in progress(methods, desc="capture map", unit="method"):
        maps[name] = [
            [
                run(METHODS[name](contact, FREE), np.array([0.0, 0.0, z]), np.array([v, 0.0, 0.0]))["rest"]
                for v in speeds
            ]
            for z in heights
        ]
    return maps


def open_loop_map(distance: float, speeds: np.ndarray, heights: np.ndarray, cop_gain: float = 2.0) -> list:
    """Exact first-cycle capturability of the paper's 3D problem over the map, batch-solved.

    The omega range of each state comes from Eq. (43)
    (:func:`vhip.model.frame.omega_bounds`); :func:`vhip.solve_capture_problems`
    then decides every state of the grid at once.
    """
    contact = Contact([distance, 0.0, 0.0], half_sizes=FOOT)
    A, b = contact.horizontal_halfspace()
    A = np.ascontiguousarray(A)
    v, z = np.meshgrid(speeds, heights)
    cap = math.sqrt(LAMBDA_MAX)
    bounds = np.array(
        [
            omega_bounds(A, b, 1.0, 0.0, -distance, 0.0, float(speed), 0.0, cop_gain, cap)
            for speed in v.ravel()
        ]
    )
    batch = solve_capture_problems(
        LAMBDA_MIN, LAMBDA_MAX, Z_F, z.ravel(), 0.0, bounds[:, 0], bounds[:, 1], gravity=G
    )
    return batch.found.reshape(v.shape).tolist()


def map_sizes(cmap: dict) -> dict[str, dict[str, float]]:
    """Region size of each map relative to the physical limit's and to the LIPM's."""
    physical = np.array(cmap["physical limit"])
    lipm = np.array(cmap[LIPM])
    sizes = {}
    for name, grid in cmap.items():
        if name in ("speeds", "heights"):
            continue
        g = np.array(grid)
        sizes[name] = {
            "of_physical": float(np.sum(g & physical) / max(1, physical.sum())),
            "vs_lipm": float(g.sum() / max(1, lipm.sum())),
        }
    return sizes


def push_sweep(directions: np.ndarray, magnitudes: np.ndarray, limits: Limits = FREE) -> dict[str, Any]:
    """Pushes from rest on a tilted foot: success rate, time to rest, height excursion per method."""
    contact = Contact([0.0, 0.0, 0.0], rotation_from_rpy(-0.2, -0.15, 0.3), half_sizes=FOOT)
    com = contact.position + np.array([0.0, 0.0, Z_F])
    out: dict[str, Any] = {"directions": directions.tolist(), "magnitudes": magnitudes.tolist()}
    for name, factory in progress(METHODS.items(), desc="push sweep", unit="method"):
        grid, times, excursions, violations = [], [], [], 0
        for theta in directions:
            row = []
            for mag in magnitudes:
                comd = mag * np.array([math.cos(theta), math.sin(theta), 0.0])
                r = run(factory(contact, limits), com, comd, limits)
                violations += int(r["violated"])
                row.append(r["rest"])
                if r["rest"] and mag > 0:
                    times.append(r["time"])
                    excursions.append(r["excursion"])
            grid.append(row)
        ok = np.array(grid)
        out[name] = {
            "grid": ok.tolist(),
            "success_rate": float(ok.mean()),
            "largest_push_all_directions": float(
                max([m for j, m in enumerate(magnitudes) if ok[:, : j + 1].all()], default=0.0)
            ),
            "time_to_rest_median": float(np.median(times)) if times else None,
            "height_excursion_median": float(np.median(excursions)) if excursions else None,
            "violations": violations,
        }
    return out


def markdown(stepping_tables: list[dict], sweep: dict) -> str:
    steps = " | ".join(
        f"step {t['distance']:.2f} m: speeds [m/s], share of physical limit, vs LIPM" for t in stepping_tables
    )
    pushes = "pushes: success, largest in all directions [m/s], time to rest [s], height excursion [cm]"
    lines = [f"| controller | {steps} | {pushes} |"]
    lines.append("| --- |" + " --- |" * (len(stepping_tables) + 1))
    all_shares = [shares(t) for t in stepping_tables]
    for name in [*METHODS, "physical limit"]:
        cells = []
        for s in all_shares:
            r = s[name]
            cells.append(
                f"{r['v_min']:.2f}-{r['v_max']:.2f}, {100 * r['of_physical']:.0f}%, {r['of_lipm']:.2f}x"
            )
        if name in sweep:
            p = sweep[name]
            t = "-" if p["time_to_rest_median"] is None else f"{p['time_to_rest_median']:.2f}"
            e = "-" if p["height_excursion_median"] is None else f"{100 * p['height_excursion_median']:.1f}"
            cells.append(f"{100 * p['success_rate']:.0f}%, {p['largest_push_all_directions']:.2f}, {t}, {e}")
        else:
            cells.append("")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def map_markdown(cmap: dict) -> str:
    lines = [
        "",
        "| capture region, contact 0.35 m ahead (speed x height) | share of physical limit | size vs LIPM |",
        "| --- | --- | --- |",
    ]
    for name, s in map_sizes(cmap).items():
        lines.append(f"| {name} | {100 * s['of_physical']:.0f}% | {s['vs_lipm']:.2f}x |")
    return "\n".join(lines) + "\n"


def run_comparison(quick: bool = False) -> dict[str, Any]:
    """Run every comparison; returns the tables, map, sweeps, Markdown and timing (JSON-friendly)."""
    t0 = time.perf_counter()
    step = 0.05 if quick else 0.01
    speeds = np.round(np.arange(0.05, 2.6, step), 4)
    directions = np.linspace(0, 2 * math.pi, 4 if quick else 12, endpoint=False)
    magnitudes = np.round(np.arange(0.05, 0.8 if quick else 0.85, 0.15 if quick else 0.05), 4)
    results: dict[str, Any] = {}
    for key, limits in (("free", FREE), ("robot", ROBOT)):
        tables = [stepping(d, speeds, limits) for d in (0.2, 0.35)]
        sweep = push_sweep(directions, magnitudes, limits)
        results[key] = {"limits": limits._asdict(), "stepping": tables, "shares": [shares(t) for t in tables],
                        "sweep": sweep}  # fmt: skip
    map_speeds = np.round(np.arange(0.3, 2.5, 0.1 if quick else 0.04), 4)
    map_heights = np.round(np.linspace(0.6, 1.0, 5 if quick else 17), 4)
    cmap = capture_map(0.35, map_speeds, map_heights, MAP_METHODS)
    cmap[OPEN_LOOP] = open_loop_map(0.35, map_speeds, map_heights)
    free, robot = results["free"], results["robot"]
    text = (
        markdown(free["stepping"], free["sweep"]) + map_markdown(cmap)
        + f"\n{ROBOT.name}:\n\n" + markdown(robot["stepping"], robot["sweep"])
        + violations_markdown(robot)
    )  # fmt: skip
    return {
        **free,
        "robot": robot,
        "map": cmap,
        "map_sizes": map_sizes(cmap),
        "markdown": text,
        "seconds": time.perf_counter() - t0,
    }


def violations_markdown(results: dict[str, Any]) -> str:
    """Runs that broke the limits (stepping and sweep), per controller."""
    lines = [
        "",
        "| controller | runs breaking the limits (stepping 0.20 m, 0.35 m, pushes) |",
        "| --- | --- |",
    ]
    for name in METHODS:
        counts = [t["violations"][name] for t in results["stepping"]] + [results["sweep"][name]["violations"]]
        lines.append(f"| {name} | {', '.join(str(c) for c in counts)} |")
    return "\n".join(lines) + "\n"


__all__ = [
    "FREE",
    "LIPM",
    "MAP_METHODS",
    "METHODS",
    "OPEN_LOOP",
    "ROBOT",
    "VHIP_METHODS",
    "Limits",
    "breaks_limits",
    "capture_map",
    "map_sizes",
    "markdown",
    "open_loop_map",
    "push_sweep",
    "run",
    "run_comparison",
    "shares",
    "stepping",
    "violations_markdown",
]
