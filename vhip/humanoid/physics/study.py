"""Push-limit study: the largest push recovered per direction and support, on the robot and on the point mass.

For each support (one foot, two feet), direction (forward, backward, lateral,
45 deg) and controller (vhip, the DCM peer), a bisection on the push speed
[m/s] finds the largest push after which the robot comes to rest without
falling, with sole slip < :data:`MAX_SLIP` and tilt < :data:`MAX_TILT`. The
point-mass limit beside it is the same bisection on the exact pendulum, with
the full sole polygon and the paper's stiffness bounds [0.1 g, 2 g].

On one foot (the right one) "lateral" pushes to the right, away from the
lifted foot; on two feet to the left (the support is symmetric).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable
from dataclasses import replace
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ...control import DCMController, Stabilizer3D
from ...exceptions import NoSolutionFound
from ...model import DEFAULT_GRAVITY, integrate

#: Direction name -> unit push direction (x forward, y left) for one foot and for two feet.
DIRECTIONS = {
    "one": {
        "forward": (1.0, 0.0),
        "backward": (-1.0, 0.0),
        "lateral": (0.0, -1.0),
        "45 deg": (math.sqrt(0.5), -math.sqrt(0.5)),
    },
    "two": {"forward": (1.0, 0.0), "lateral": (0.0, 1.0), "45 deg": (math.sqrt(0.5), math.sqrt(0.5))},
}
SUPPORT_NAMES = {"one": "one foot", "two": "two feet"}
MAX_SLIP = 5e-3
MAX_TILT = math.radians(2.0)
PUSH_TIME = 0.3
#: The robot must be at rest within this time [s] after the push (two-feet pushes near the limit
#: take 2.3-2.5 s: the plan uses its height range, then settles).
RECOVERY_TIME = 3.0
UPPER = 1.2


class Cell(NamedTuple):
    """One cell of the table.

    Attributes:
        support, direction, controller: The cell.
        limit: Largest push the robot recovers from [m/s].
        point_mass: Largest push the paper's point mass recovers from [m/s] (full sole, [0.1 g, 2 g],
            no height limit, no CoP margin).
        plan: Largest push the same controller recovers from on the exact pendulum within the robot's
            planning limits (CoP region, stiffness bounds, reach, margin) [m/s].
        metrics: The robot's run at ``limit`` (None if no push was recovered).
    """

    support: str
    direction: str
    controller: str
    limit: float
    point_mass: float
    plan: float
    metrics: dict[str, Any] | None


def bisect(success: Callable[[float], bool], upper: float, iterations: int) -> float:
    """Largest speed in [0, upper] for which ``success`` holds (assumed monotone), to upper / 2^iterations."""
    lo, hi = 0.0, upper
    if success(hi):
        return hi
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if success(mid):
            lo = mid
        else:
            hi = mid
    return lo


def recovered(m: dict[str, Any]) -> bool:
    """The study's success test of a physics run."""
    return (
        (not m["fell"])
        and m["came_to_rest"]
        and m["sole_slip_max"] < MAX_SLIP
        and m["sole_tilt_max"] < MAX_TILT
    )


def pendulum_recovers(
    controller: Any, rest: NDArray, velocity: tuple[float, float], duration: float = 4.0
) -> bool:
    """Whether the exact pendulum under ``controller`` (10 ms cycles) comes to rest after the push."""
    gravity = controller.gravity
    c, v = rest.copy(), np.array([velocity[0], velocity[1], 0.0])
    for _ in range(int(duration / 0.01)):
        try:
            controls = controller.compute(c, v)
        except NoSolutionFound:
            return False
        if controls.fallback is not None:
            return False  # no capture plan: the point mass counts as fallen
        c, v = integrate(c, v, controls.cop, controls.lambda_i, 0.01, gravity)
        if c[2] - rest[2] < -0.3:
            return False
    return bool(np.linalg.norm(c - rest) < 0.01 and np.linalg.norm(v) < 0.02)


def point_mass_controller(kind: str, region: Any, height: float, gravity: float = DEFAULT_GRAVITY) -> Any:
    """The paper's point mass: full support polygon, [0.1 g, 2 g], no height limit, no CoP margin."""
    lo, hi = 0.1 * gravity, 2.0 * gravity
    if kind == "vhip":
        return Stabilizer3D(region, height, lo, hi, gravity=gravity, cop_gain="adaptive", cop_margin=0.0)
    return DCMController(region, height, lo, hi, gravity=gravity, cop_margin=0.0)


def point_mass_recovers(
    kind: str,
    region: Any,
    height: float,
    velocity: tuple[float, float],
    gravity: float = DEFAULT_GRAVITY,
    duration: float = 4.0,
) -> bool:
    """Whether the paper's point mass (:func:`point_mass_controller`) comes to rest after the push."""
    rest = region.position + np.array([0.0, 0.0, height])
    return pendulum_recovers(point_mass_controller(kind, region, height, gravity), rest, velocity, duration)


def robot_limit(
    prepared: Any,
    controller: str,
    unit: tuple[float, float],
    torque_limit: float | None,
    iterations: int,
    upper: float = UPPER,
) -> tuple[float, dict[str, Any] | None]:
    """Largest push [m/s] along ``unit`` the robot recovers from, and the metrics of that run."""
    from .simulate import run

    runs: dict[float, dict[str, Any]] = {}

    def success(speed: float) -> bool:
        options = replace(
            prepared.options,
            controller=controller,
            push_time=PUSH_TIME,
            push=(speed * unit[0], speed * unit[1]),
            duration=PUSH_TIME + RECOVERY_TIME,
            torque_limit=torque_limit,
            record=False,
        )
        runs[speed] = run(options, progress=False, prepared=prepared).metrics
        return recovered(runs[speed])

    limit = bisect(success, upper, iterations)
    return limit, runs.get(limit)


def point_mass_limit(controller: str, region: Any, height: float, unit: tuple[float, float]) -> float:
    """Largest push [m/s] along ``unit`` the paper's point mass recovers from (to 3 / 2^8 m/s)."""
    return bisect(
        lambda s: point_mass_recovers(controller, region, height, (s * unit[0], s * unit[1])), 3.0, 8
    )


def plan_limit(prepared: Any, controller: str, unit: tuple[float, float]) -> float:
    """Largest push [m/s] along ``unit`` the controller recovers from on the exact pendulum within the
    robot's planning limits (what the plan allows; the robot then has to track it)."""
    from .balance import BalanceController

    balance = BalanceController(
        controller,
        prepared.limits,
        prepared.options.target_height,
        prepared.gravity,
        prepared.physics.robot.mass,
    )
    rest = balance.rest_point()
    return bisect(lambda s: pendulum_recovers(balance.controller, rest, (s * unit[0], s * unit[1])), 3.0, 8)


def study(
    quick: bool = False,
    torque_limit: float | None = None,
    progress: bool | None = None,
    supports: tuple[str, ...] = ("one", "two"),
    controllers: tuple[str, ...] = ("vhip", "dcm"),
    log: Callable[[str], None] = print,
    directions: tuple[str, ...] | None = None,
    **options: Any,
) -> list[Cell]:
    """Run the bisections (``quick``: 4 iterations instead of 7); returns the table's cells.

    The robot's bisection searches [0, min(1.2, 1.5 x plan limit + 0.05)] m/s (resolution about
    5 mm/s with 7 iterations): the robot tracks its plan, so its limit lies near the plan's.

    ``directions`` restricts the directions (None: all of :data:`DIRECTIONS`); other keywords
    are :class:`~vhip.humanoid.physics.simulate.RunOptions` fields (e.g. ``target_height``).
    """
    from .model import build_model
    from .simulate import RunOptions, setup

    iterations = 4 if quick else 7
    physics = build_model(torque_limit)
    cells = []
    for support in supports:
        prepared = setup(RunOptions(support=support, torque_limit=torque_limit, **options), physics)
        region = prepared.limits.point_mass_region
        height = prepared.options.target_height
        for direction, unit in DIRECTIONS[support].items():
            if directions is not None and direction not in directions:
                continue
            for controller in controllers:
                pl = plan_limit(prepared, controller, unit)
                upper = min(UPPER, 1.5 * pl + 0.05)  # the robot tracks the plan: search near its limit
                limit, metrics = robot_limit(prepared, controller, unit, torque_limit, iterations, upper)
                pm = point_mass_limit(controller, region, height, unit)
                cell = Cell(support, direction, controller, limit, pm, pl, metrics)
                log(
                    f"{support} foot, {direction:8s} {controller:4s}: robot {limit:.3f} m/s, "
                    f"plan {pl:.3f} m/s, point mass {pm:.3f} m/s"
                )
                cells.append(cell)
    return cells


def table(cells: list[Cell]) -> str:
    """Markdown table of the study: robot / plan within the robot's limits / the paper's point mass."""
    lines = [
        "| support, direction | vhip: robot / plan / point mass | DCM peer: robot / plan / point mass "
        "| vhip at its limit: peak torque, CoM vs plan, tilt, slip |",
        "| --- | --- | --- | --- |",
    ]
    keys = sorted({(c.support, c.direction) for c in cells}, key=lambda k: (k[0] != "one", k[1]))
    for support, direction in keys:
        row = {c.controller: c for c in cells if (c.support, c.direction) == (support, direction)}
        text = [f"{SUPPORT_NAMES[support]}, {direction}"]
        for name in ("vhip", "dcm"):
            c = row.get(name)
            text.append("–" if c is None else f"{c.limit:.3f} / {c.plan:.3f} / {c.point_mass:.3f}")
        v = row.get("vhip")
        if v is not None and v.metrics:
            m = v.metrics
            text.append(
                f"{m['peak_torque_ratio'] * 100:.0f}%, {m['com_deviation_max'] * 1e3:.1f} mm, "
                f"{math.degrees(m['sole_tilt_max']):.2f} deg, {m['sole_slip_max'] * 1e3:.1f} mm"
            )
        else:
            text.append("–")
        lines.append("| " + " | ".join(text) + " |")
    return "\n".join(lines)


def save(cells: list[Cell], folder: str) -> list[str]:
    """Write ``push_limits.md`` and ``push_limits.json`` (and a figure with matplotlib) in ``folder``."""
    os.makedirs(folder, exist_ok=True)
    paths = [os.path.join(folder, "push_limits.md"), os.path.join(folder, "push_limits.json")]
    with open(paths[0], "w", encoding="utf-8") as handle:
        handle.write(table(cells) + "\n")
    with open(paths[1], "w", encoding="utf-8") as handle:
        json.dump([c._asdict() for c in cells], handle, indent=1)
    try:
        paths.append(figure(cells, os.path.join(folder, "push_limits.png")))
    except ImportError:
        pass
    return paths


def figure(cells: list[Cell], path: str) -> str:
    """Bar chart of the largest push per cell: robot, plan within its limits, paper's point mass."""
    from ..._optional import require

    require("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = sorted({(c.support, c.direction) for c in cells}, key=lambda k: (k[0] != "one", k[1]))
    x = np.arange(len(labels))
    fig, ax = plt.subplots(figsize=(10, 4.2))
    width = 0.13
    series = (("limit", "JVRC-1 in MuJoCo", 1.0), ("plan", "plan in the robot's limits", 0.55),
              ("point_mass", "paper's point mass", 0.25))  # fmt: skip
    for i, (name, colour) in enumerate((("vhip", "tab:blue"), ("dcm", "tab:orange"))):
        for j, (field, text, alpha) in enumerate(series):
            values = [
                next(
                    (
                        getattr(c, field)
                        for c in cells
                        if (c.support, c.direction) == k and c.controller == name
                    ),
                    0.0,
                )
                for k in labels
            ]
            offset = (3 * i + j - 2.5) * width
            ax.bar(x + offset, values, width, color=colour, alpha=alpha, label=f"{name}: {text}")
    ax.set_xticks(x, [f"{SUPPORT_NAMES[s]}: {d}" for s, d in labels], rotation=20)
    ax.set_ylabel("largest push recovered [m/s]")
    ax.set_title("JVRC-1, 100 N m: largest push recovered without stepping")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run_study_command(args: Any, progress: bool | None) -> int:
    """``vhip humanoid --study DIR [--quick] [--torque-limit NM] [--plan-limits {actuation,sole}]``."""
    from ..._validation import output_folder
    from ...exceptions import RenderError
    from ..errors import HumanoidOptionError
    from ..render_video import offscreen_gl
    from .command import plan_limits_option

    plan_limits = plan_limits_option(args)  # before the folder is made
    try:
        output_folder("--study", args.study)  # before the study: it takes minutes
    except RenderError as exc:
        raise HumanoidOptionError(str(exc)) from None
    offscreen_gl()
    cells = study(
        quick=getattr(args, "quick", False),
        torque_limit=getattr(args, "torque_limit", None),
        progress=progress,
        **({} if plan_limits is None else {"plan_limits": plan_limits}),
    )
    print(table(cells))
    for path in save(cells, args.study):
        print(f"saved {path}")
    return 0


__all__ = [
    "DIRECTIONS",
    "Cell",
    "bisect",
    "point_mass_recovers",
    "recovered",
    "run_study_command",
    "save",
    "study",
    "table",
]
