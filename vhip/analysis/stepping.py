r"""Stepping studies: speed limits of the stepping notes, verdict-versus-closed-loop sweeps, LIPM stepping.

Scenarios of ``shared/stepping/NOTES.md`` (lambda in [0.1 g, 2 g], z_f = 0.8 m,
N = 10, feet 0.12 x 0.06 m half-sizes, dt = 0.03 s, exact integration; the CoM
starts at (0, 0, 0.8) m moving along +x):

* ``"B"``: the stance foot under the CoM, the foothold ``d`` ahead of it;
* ``"A"``: the stance foot 0.35 m ahead of the CoM, the foothold ``d`` ahead of the stance foot.

``python -m vhip.analysis.stepping`` (or ``vhip step --study``) prints the
tables of docs/notes/stepping.md.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._progress import progress
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..simulation.simulate import simulate
from ..stepping import staircases
from ..stepping.capturable import one_step_codes
from ..stepping.controller import StepStabilizer

G = DEFAULT_GRAVITY  # [m s^-2]
LIMITS = {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G}
NOTES_COP_MARGIN = 0.0
"""The notes' model keeps no CoP margin [m] (:class:`vhip.StepStabilizer`'s default is 5 mm): the sweeps
and the tables use it, so that the closed loop compares with the verdicts of the T-RO model."""
FOOT = (0.12, 0.06)
STANCE_X = {"B": 0.0, "A": 0.35}
STEP_TIMES = (0.0, 0.2, 0.3, 0.4)
DISTANCES = (0.30, 0.45, 0.60)
DT = 0.03

#: The notes' table (one step, largest speed brought to rest [m/s]; A: the upper end of the range).
NOTES = {
    ("B", 0.30): (1.25, 0.81, 0.71, 0.67),
    ("B", 0.45): (1.87, 1.13, 0.96, 0.85),
    ("B", 0.60): (2.50, 1.45, 1.20, 1.04),
    ("A", 0.30): (2.71, 2.23, 2.11, 2.06),
    ("A", 0.45): (3.34, 2.48, 2.27, 2.21),
    ("A", 0.60): (3.96, 2.74, 2.48, 2.36),
}


def scenario(name: str, distance: float, rise: float = 0.0) -> tuple[Contact, Contact, np.ndarray]:
    """Stance contact, landing contact and initial CoM of a scenario (module docstring)."""
    x = STANCE_X[name]
    stance = Contact([x, 0.0, 0.0], half_sizes=FOOT)
    target = Contact([x + distance, 0.0, rise], half_sizes=FOOT)
    return stance, target, np.array([0.0, 0.0, 0.8])


def speeds(low: float, high: float, step: float = 0.01) -> np.ndarray:
    """Speeds [m/s] on a grid of ``step``."""
    return np.round(np.arange(low, high + 0.5 * step, step), 6)


def verdicts(
    name: str, distance: float, min_step_time: float, grid: np.ndarray, rise: float = 0.0
) -> np.ndarray:
    """Exact one-step verdicts (first cycle) for each speed of ``grid``."""
    stance, target, com = scenario(name, distance, rise)
    coms = np.tile(com, (len(grid), 1))
    comds = np.zeros((len(grid), 3))
    comds[:, 0] = grid
    codes, _ = one_step_codes(stance, [target], coms, comds, min_step_time=min_step_time, **LIMITS)
    return codes[:, 0] == -1


def verdict_range(
    name: str, distance: float, min_step_time: float, grid: np.ndarray | None = None, rise: float = 0.0
) -> tuple[float, float] | None:
    """Smallest and largest capturable speeds of the grid (first-cycle verdict)."""
    grid = speeds(0.01, 4.5) if grid is None else grid
    ok = grid[verdicts(name, distance, min_step_time, grid, rise)]
    return (float(ok.min()), float(ok.max())) if len(ok) else None


def run(
    name: str,
    distance: float,
    min_step_time: float,
    speed: float,
    rise: float = 0.0,
    duration: float = 6.0,
    **options: Any,
) -> Any:
    """Closed loop of :class:`vhip.stepping.StepStabilizer` (the one foothold of the scenario);
    ``options`` are further controller parameters (``binding_profile=``...)."""
    stance, target, com = scenario(name, distance, rise)
    controller = StepStabilizer(
        stance, [target], min_step_time=min_step_time, dt=DT, cop_margin=NOTES_COP_MARGIN, **LIMITS, **options
    )
    return simulate(controller, com, [speed, 0.0, 0.0], dt=DT, duration=duration, stop_at_rest=True)


def came_to_rest(result: Any) -> bool:
    """Whether a run ended at rest (on any contact)."""
    return bool(result.came_to_rest and result.failure is None)


@dataclass(frozen=True)
class Sweep:
    """Verdict versus closed loop over a speed grid."""

    name: str
    distance: float
    min_step_time: float
    grid: np.ndarray
    verdict: np.ndarray
    rested: np.ndarray
    cop_margin: float
    lambda_range: tuple[float, float]

    @property
    def mismatches(self) -> np.ndarray:
        """Speeds where the closed loop and the first-cycle verdict disagree."""
        return self.grid[self.verdict != self.rested]

    @property
    def closed_loop_limit(self) -> float | None:
        """Largest speed brought to rest."""
        return float(self.grid[self.rested].max()) if self.rested.any() else None

    @property
    def verdict_limit(self) -> float | None:
        """Largest speed of the first-cycle verdict."""
        return float(self.grid[self.verdict].max()) if self.verdict.any() else None


def sweep(
    name: str,
    distance: float,
    min_step_time: float,
    grid: np.ndarray,
    rise: float = 0.0,
    show: bool | None = False,
) -> Sweep:
    """Closed loops at every speed of ``grid`` and the first-cycle verdicts (``show``: a progress bar;
    None: on a terminal, or as ``VHIP_PROGRESS`` says)."""
    verdict = verdicts(name, distance, min_step_time, grid, rise)
    rested = np.zeros(len(grid), bool)
    margin = math.inf
    lam_lo, lam_hi = math.inf, -math.inf
    for k in progress(range(len(grid)), desc=f"{name} d={distance} T={min_step_time}", enabled=show):
        result = run(name, distance, min_step_time, float(grid[k]), rise)
        rested[k] = came_to_rest(result)
        if rested[k]:
            margin = min(margin, float(result.cop_margin))
            lo, hi = result.lambda_range
            lam_lo, lam_hi = min(lam_lo, lo), max(lam_hi, hi)
    return Sweep(name, distance, min_step_time, grid, verdict, rested, margin, (lam_lo, lam_hi))


def closed_loop_limit(
    name: str, distance: float, min_step_time: float, around: float, rise: float = 0.0
) -> float:
    """Largest speed [m/s] on the 0.01 grid brought to rest, searched down from ``around`` + 0.02."""
    v = round(around + 0.02, 2)
    while v > 0.0:
        if came_to_rest(run(name, distance, min_step_time, v, rise)):
            return v
        v = round(v - 0.01, 2)
    return 0.0


def lipm_limit(name: str, distance: float, min_step_time: float, half_length: float = FOOT[0]) -> float:
    r"""Largest speed of constant-height LIPM one-step capture (point-foot landing, :math:`\omega^2 = g/z_f`).

    The DCM :math:`\xi = x + \dot{x}/\omega` moves away from a constant CoP
    :math:`r_i` as :math:`e^{\omega t}`; it must reach :math:`r_f` at a step time
    :math:`\geq T`: :math:`\dot{x}_{\max} = \omega\, [r_i + (r_f - r_i)
    e^{-\omega T}]` with :math:`r_i` the front of the stance foot.
    """
    omega = math.sqrt(G / LIMITS["target_height"])
    x = STANCE_X[name]
    r_i = x + half_length
    r_f = x + distance
    return omega * (r_i + (r_f - r_i) * math.exp(-omega * min_step_time))


def table(
    step_times: Iterable[float] = STEP_TIMES, closed_loop: bool = True, show: bool | None = False
) -> list[dict]:
    """The notes' table: first-cycle verdict, closed loop and LIPM limits per scenario, distance and T
    (``show`` as in :func:`sweep`)."""
    rows = []
    cases = [(name, d) for name in ("B", "A") for d in DISTANCES]
    for name, d in progress(cases, desc="stepping limits", enabled=show):
        for k, T in enumerate(step_times):
            rng = verdict_range(name, d, T)
            row = {
                "scenario": name,
                "distance": d,
                "min_step_time": T,
                "verdict": rng,
                "notes": NOTES[(name, d)][k] if T in STEP_TIMES else None,
                "lipm": round(lipm_limit(name, d, T), 2),
            }
            if closed_loop and rng is not None:
                row["closed_loop"] = closed_loop_limit(name, d, T, rng[1])
            rows.append(row)
    return rows


def format_table(rows: list[dict]) -> str:
    """Markdown table of :func:`table`."""
    lines = [
        "| scenario | d [m] | T [s] | verdict range [m/s] | closed loop max | notes | LIPM |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        rng = r["verdict"]
        shown = "none" if rng is None else f"{rng[0]:.2f}-{rng[1]:.2f}"
        loop = r.get("closed_loop")
        lines.append(
            f"| {r['scenario']} | {r['distance']:.2f} | {r['min_step_time']:.1f} | {shown} | "
            f"{'' if loop is None else f'{loop:.2f}'} | {r['notes']} | {r['lipm']:.2f} |"
        )
    return "\n".join(lines)


def timed(function: Callable[[], Any], repeat: int = 200) -> float:
    """Median wall time [s] of ``function`` over ``repeat`` calls (after one warm-up call)."""
    function()
    samples = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return float(np.median(samples))


def walk_staircase(
    name: str, min_step_time: float = 0.3, dt: float = 0.03, duration: float | None = None
) -> dict[str, Any]:
    """Walk a staircase at the pendulum level; returns the row of the staircase table.

    Keys: ``staircase``, ``contacts``, ``min_step_time`` [s], ``success`` (every
    contact reached and at rest on the last), ``steps``, ``plan_median_us`` and
    ``plan_p99_us`` (planning time per control cycle that planned, all its plans:
    :attr:`~vhip.stepping.StepStabilizer.cycle_plan_times`), ``cop_margin``
    [m] (smallest distance of the CoP to the edges of the foot in contact),
    ``lambda_min`` / ``lambda_max`` [s^-2] applied, ``failure``, ``result``, ``controller``.
    """
    stairs = staircases.contacts(name)
    controller = StepStabilizer(
        stairs[0], stairs[1:], min_step_time=min_step_time, dt=dt, sequence=True, **LIMITS
    )
    com, comd = staircases.start_state(stairs)
    duration = duration if duration is not None else 2.0 * len(stairs) + 5.0
    result = simulate(controller, com, comd, dt=dt, duration=duration)  # starts at rest: no stop_at_rest
    times = np.array(controller.cycle_plan_times) * 1e6
    lam = result.lambda_range
    return {
        "staircase": name,
        "contacts": len(stairs),
        "min_step_time": min_step_time,
        "success": bool(result.came_to_rest and result.final_contact is stairs[-1]),
        "steps": controller.steps,
        "plan_median_us": float(np.median(times)) if len(times) else None,
        "plan_p99_us": float(np.percentile(times, 99)) if len(times) else None,
        "cop_margin": result.cop_margin,
        "lambda_min": lam[0] if lam else None,
        "lambda_max": lam[1] if lam else None,
        "failure": result.failure,
        "result": result,
        "controller": controller,
    }


def swing_verdict_times(
    stance: Contact, target: Contact, com: ArrayLike, speeds: ArrayLike, min_step_time: float, full: bool
) -> NDArray[np.float64]:
    """Time [us] of the minimum-swing-time verdict of each forward speed, inside one compiled batch of copies.

    Each state is timed on its own (the batch repeats it, so no Python overhead), because these verdicts
    range from microseconds (decided by the bound, or a plan found at once) to milliseconds (near the limit).
    """
    from .._jit import ensure_compiled
    from ..stepping.capturable import landing_pairs, setup
    from ..stepping.model import horizontal_vertices
    from ..stepping.verdict import batch_codes

    ensure_compiled("stepping")  # the kernels are called directly: purge a cache of other sources first
    data = setup(0.8, LIMITS["lambda_min"], LIMITS["lambda_max"], min_step_time, 10, G)
    pairs = landing_pairs(stance, [target])
    verts = horizontal_vertices(stance)
    copies = 5
    codes = np.empty((copies, 1), np.int64)
    latest = np.empty((copies, 1))
    coms = np.tile(np.asarray(com, float), (copies, 1))
    times = []
    for speed in np.asarray(speeds, float):
        comds = np.tile([speed, 0.0, 0.0], (copies, 1))
        args = (
            coms,
            comds,
            verts,
            len(verts),
            pairs,
            data.limits.record,
            data.limits.grid,
            min_step_time,
            full,
        )
        times.append(timed(lambda a=args: batch_codes(*a, codes, latest), 3) / copies * 1e6)
    return np.array(times)


def benchmark(repeat: int = 200) -> dict[str, float]:
    """Median timings [us] of the verdicts and plans (N = 10, scenario B, d = 0.45) and map rates [1/s].

    Verdicts without a swing-time limit are timed per state inside one batched call of 1000 states (no
    Python overhead); with one (T = 0.3 s), each of 100 states of forward speed 0.3-1.9 m/s on its own
    (:func:`swing_verdict_times`): median, 90th percentile and largest over the states;
    ``plan_*_kernel`` is one compiled plan (with a binding swing-time limit the controller's latest-step
    profile, or ``plan_step``'s cheapest one), ``plan_step`` the public call (validation included).
    Maps with a swing-time limit run over numba's threads (``threads``) and on one thread
    (medians of 3 maps).
    """
    import numba

    from .._jit import ensure_compiled
    from ..stepping.capturable import landing_pairs, setup
    from ..stepping.maps import FootholdGrid, foothold_map
    from ..stepping.model import horizontal_vertices
    from ..stepping.plan import plan_step
    from ..stepping.plan_kernel import plan_pair
    from ..stepping.verdict import batch_codes

    ensure_compiled("stepping")  # the kernels are called directly: purge a cache of other sources first
    stance, target, com = scenario("B", 0.45)
    stair = Contact([0.3, 0.0, 0.15], half_sizes=FOOT)
    out: dict[str, float] = {}
    rng = np.random.default_rng(0)
    coms = np.tile(com, (1000, 1))
    comds = np.zeros((1000, 3))
    comds[:, 0] = rng.uniform(0.3, 1.9, 1000)
    verts = horizontal_vertices(stance)
    for label, foothold in (("flat", target), ("stairs", stair)):
        data = setup(0.8, LIMITS["lambda_min"], LIMITS["lambda_max"], 0.0, 10, G)
        pairs = landing_pairs(stance, [foothold])
        codes = np.empty((1000, 1), np.int64)
        latest = np.empty((1000, 1))
        args = (coms, comds, verts, len(verts), pairs, data.limits.record, data.limits.grid, 0.0, True)
        out[f"verdict {label} [us]"] = (
            timed(lambda a=args, o=(codes, latest): batch_codes(*a, *o), max(repeat // 20, 3)) / 1000 * 1e6
        )
    for label, full in (("full search", True), ("stop at T", False)):
        per_state = swing_verdict_times(stance, target, com, comds[:100, 0], 0.3, full)
        for stat, value in (
            ("median", np.median(per_state)),
            ("p90", np.percentile(per_state, 90)),
            ("max", per_state.max()),
        ):
            out[f"verdict swing 0.3 s, {label}, {stat} [us]"] = float(value)
    data = setup(0.8, LIMITS["lambda_min"], LIMITS["lambda_max"], 0.0, 10, G)
    buffer = np.empty(21)
    for label, foothold, T, speed, latest in (
        ("plan flat kernel", target, 0.0, 1.2, True),
        ("plan stairs kernel", stair, 0.0, 1.0, True),
        ("plan swing 0.3 s not binding kernel", target, 0.3, 0.6, True),
        ("plan swing 0.3 s binding kernel", target, 0.3, 0.9, True),
        ("plan swing 0.3 s binding, cheapest profile (plan_step's) kernel", target, 0.3, 0.9, False),
    ):
        pairs = landing_pairs(stance, [foothold])
        v = np.array([speed, 0.0, 0.0])
        out[f"{label} [us]"] = (
            timed(
                lambda pairs=pairs, v=v, T=T, latest=latest: plan_pair(
                    com,
                    v,
                    verts,
                    len(verts),
                    pairs,
                    data.limits.record,
                    data.limits.grid,
                    T,
                    200,
                    latest,
                    0.0,
                    buffer,
                ),
                repeat if T == 0.0 else repeat // 4,
            )
            * 1e6
        )
    out["plan_step flat (public call) [us]"] = (
        timed(lambda: plan_step(stance, [target], com, [1.2, 0, 0], **LIMITS), repeat) * 1e6
    )
    grid = FootholdGrid(x=np.linspace(-0.8, 0.8, 321), y=np.linspace(-0.6, 0.6, 241))
    fmap = foothold_map(stance, grid, com, [1.0, 0, 0], **LIMITS)
    fmap = foothold_map(stance, grid, com, [1.0, 0, 0], **LIMITS)
    out["foothold map T = 0 [footholds/s]"] = fmap.rate
    small = FootholdGrid(x=np.linspace(-0.8, 0.8, 41), y=np.linspace(-0.6, 0.6, 31))
    threads = numba.get_num_threads()
    out["threads"] = threads
    try:
        for count, suffix in ((threads, ""), (1, ", 1 thread")):
            numba.set_num_threads(count)
            for full in (True, False):
                name = "full search" if full else "stop at T"
                rates = [
                    foothold_map(
                        stance, small, com, [0.8, 0, 0], min_step_time=0.3, full_search=full, **LIMITS
                    ).rate
                    for _ in range(3)
                ]
                out[f"foothold map T = 0.3 s, {name}{suffix} [footholds/s]"] = float(np.median(rates))
    finally:
        numba.set_num_threads(threads)
    return out


def main(argv: list[str] | None = None) -> None:  # pragma: no cover - a study, run by hand
    """``python -m vhip.analysis.stepping [--bench]``: the tables of docs/notes/stepping.md (or timings)."""
    import argparse

    parser = argparse.ArgumentParser(
        prog="python -m vhip.analysis.stepping",
        description="The stepping tables of docs/notes/stepping.md: limits, closed-loop sweeps and "
        "staircases (about 2 min), or with --bench the timings (run it alone on the machine).",
    )
    parser.add_argument("--bench", action="store_true", help="time the kernels instead (a few minutes)")
    args = parser.parse_args(argv)
    if args.bench:
        for key, value in benchmark().items():
            print(f"{key:45s} {value:12.1f}")
        return
    rows = table(show=None)
    print(format_table(rows))
    for name, d, T in (("B", 0.45, 0.0), ("A", 0.30, 0.0), ("B", 0.45, 0.3)):
        lo, hi = (0.3, 2.0) if name == "B" else (0.5, 2.9)
        result = sweep(name, d, T, speeds(lo, hi), show=None)
        print(
            f"sweep {name} d={d} T={T}: {len(result.grid)} runs, mismatches {result.mismatches.tolist()}, "
            f"closed loop {result.closed_loop_limit}, verdict {result.verdict_limit}, "
            f"min CoP margin {result.cop_margin:.2e} m, lambda {result.lambda_range}"
        )
    for name in staircases.NAMES:
        for T in (0.0, 0.3):
            row = walk_staircase(name, T)
            print({k: v for k, v in row.items() if k not in ("result", "controller")})


if __name__ == "__main__":  # pragma: no cover
    main()


__all__ = [
    "LIMITS",
    "NOTES",
    "Sweep",
    "benchmark",
    "closed_loop_limit",
    "format_table",
    "lipm_limit",
    "run",
    "scenario",
    "speeds",
    "sweep",
    "table",
    "timed",
    "verdict_range",
    "verdicts",
    "walk_staircase",
]
