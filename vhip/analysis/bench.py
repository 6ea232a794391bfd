"""Benchmark of the capture-problem solvers on the paper's Section V protocol.

``vhip bench`` (or ``python benchmarks/bench_solvers.py``); the paper's settings throughout
(CoP gain k = 2, no CoP margin):

1. draws launches of the Section V sampler, runs the 2D and 3D stabilizers
   in closed loop (dt = 0.03 s, until within 2 mm of rest, as the paper) and
   records the capture problem of every control cycle;
2. solves every recorded problem with every installed backend through the
   public call ``solve_capture_problem(problem, solver)``, timed with
   ``perf_counter`` around the call, interleaved problem by problem so both
   solvers see the same machine load;
3. times ``Stabilizer3D.compute`` on the recorded 3D states (cold and warm
   started; and, alternating state by state, without and with robot limits:
   CoP margin 1 cm, friction 0.7, CoM at most 0.10 m above the target height,
   a mass), the per-cycle problem update ``CaptureProblem.with_state``, the
   batch API, time against N, and the first call in a fresh process.

Results are medians and ratios measured in the same run; the machine is
shared, so absolute numbers vary between runs.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import tempfile
import time
from typing import Any

import numpy as np

from .._progress import progress
from ..control import Stabilizer2D, Stabilizer3D
from ..control.base import Controller
from ..control.controls import Controls
from ..exceptions import NoSolutionFound, ProblemError
from ..model.constants import DEFAULT_GRAVITY
from ..problem.capture_problem import CaptureProblem
from ..scenarios.sampling import sample_state
from ..simulation import simulate
from ..solvers import available_solvers, solve_capture_problem
from ..solvers.dedicated.batch import solve_capture_problems

G = DEFAULT_GRAVITY  # [m s^-2]
LAMBDA_MIN, LAMBDA_MAX = 0.1 * G, 2.0 * G
TARGET_HEIGHT = 0.8


class _Recorder(Controller):
    """Wraps a stabilizer and keeps the problems and states it sees."""

    def __init__(self, inner: Stabilizer2D | Stabilizer3D) -> None:
        self.inner = inner
        self.contact = inner.contact
        self.gravity = inner.gravity
        self.limits = inner.limits
        self.problems: list[CaptureProblem] = []
        self.states: list[tuple[np.ndarray, np.ndarray]] = []

    def compute(self, com: Any, comd: Any) -> Controls:
        out = self.inner.compute(com, comd)
        if out.problem is not None:
            # rebuilt with the public constructor, as a user calling solve_capture_problem would
            self.problems.append(_rebuild(out.problem, out.problem.nb_steps))
            self.states.append((np.array(com), np.array(comd)))
        return out


def _stats(times: list[float]) -> dict[str, float]:
    a = np.asarray(times) * 1e6
    return {
        "mean_us": float(a.mean()),
        "std_us": float(a.std()),
        "median_us": float(np.median(a)),
        "p99_us": float(np.percentile(a, 99)),
        "count": len(a),
    }


def record_section_v(launches: int, seed: int) -> dict[str, Any]:
    """Closed-loop runs of both stabilizers; returns their problems and run outcomes."""
    rng = np.random.default_rng(seed)
    out: dict[str, Any] = {"2d": [], "3d": [], "states3d": [], "contacts3d": [], "rest": {"2d": 0, "3d": 0}}
    for _ in progress(range(launches), desc="closed-loop launches", unit="launch"):
        state = sample_state(rng, gravity=G)
        for mode in ("2d", "3d"):
            if mode == "2d":
                ctrl: Any = Stabilizer2D(state.contact, TARGET_HEIGHT, LAMBDA_MIN, LAMBDA_MAX, gravity=G)
            else:
                ctrl = Stabilizer3D(
                    state.contact, TARGET_HEIGHT, LAMBDA_MIN, LAMBDA_MAX, gravity=G, cop_gain=2.0,
                                    cop_margin=0.0)  # fmt: skip
            rec = _Recorder(ctrl)
            result = simulate(rec, state.com, state.comd, dt=0.03, duration=8.0, stop_at_rest=True)
            out["rest"][mode] += int(result.came_to_rest)
            out[mode].extend(rec.problems)
            if mode == "3d":
                out["states3d"].extend(rec.states)
                out["contacts3d"].extend([state.contact] * len(rec.states))
    return out


def time_solvers(problems: list[CaptureProblem], solvers: list[str], chunk: int = 50) -> dict[str, Any]:
    """Time each solver on the same problems.

    Solvers alternate by chunks of ``chunk`` problems, so that both see the
    same machine load while neither evicts the other's caches at every call
    (as in a control loop, where one solver runs cycle after cycle).
    """
    times: dict[str, list[float]] = {s: [] for s in solvers}
    found = {s: 0 for s in solvers}
    iterations = {s: 0 for s in solvers}
    costs: dict[str, list[float]] = {s: [] for s in solvers}
    for first in progress(
        range(0, len(problems), chunk), desc=f"timing {' vs '.join(solvers)}", unit="chunk"
    ):
        block = problems[first : first + chunk]
        for solver in solvers:
            for problem in block:
                start = time.perf_counter()
                sol = solve_capture_problem(problem, solver)
                times[solver].append(time.perf_counter() - start)
                found[solver] += int(sol.found)
                iterations[solver] += sol.iterations
                costs[solver].append(sol.cost if sol.found else np.nan)
    result: dict[str, Any] = {}
    for solver in solvers:
        result[solver] = {
            **_stats(times[solver]),
            "successes": found[solver],
            "mean_iterations": iterations[solver] / max(1, len(problems)),
        }
    if "ipopt" in solvers and "dedicated" in solvers:
        ratio = np.asarray(times["ipopt"]) / np.asarray(times["dedicated"])
        result["speedup_median_of_ratios"] = float(np.median(ratio))
        result["speedup_ratio_of_medians"] = result["ipopt"]["median_us"] / result["dedicated"]["median_us"]
        c_d, c_i = np.asarray(costs["dedicated"]), np.asarray(costs["ipopt"])
        both = np.isfinite(c_d) & np.isfinite(c_i)
        result["worst_cost_ratio_dedicated_over_ipopt"] = (
            float(np.max((c_d[both] + 1e-12) / (c_i[both] + 1e-12))) if both.any() else None
        )
    return result


def _rebuild(problem: CaptureProblem, nb_steps: int) -> CaptureProblem:
    return CaptureProblem(
        problem.lambda_min,
        problem.lambda_max,
        problem.target_height,
        problem.init_zbar,
        problem.init_zbar_deriv,
        problem.init_omega_min,
        problem.init_omega_max,
        nb_steps,
        problem.gravity,
    )


def time_compute(states: list, contacts: list, warm: bool) -> dict[str, float]:
    """Time Stabilizer3D.compute (frame, bounds, problem, solve, CoP) on recorded states."""
    times = []
    ctrl = None
    last = None
    for (com, comd), contact in zip(states, contacts, strict=True):
        if contact is not last:
            ctrl = Stabilizer3D(contact, TARGET_HEIGHT, LAMBDA_MIN, LAMBDA_MAX, gravity=G, warm_start=warm,
                                cop_gain=2.0, cop_margin=0.0)  # fmt: skip
            last = contact
        start = time.perf_counter()
        ctrl.compute(com, comd)
        times.append(time.perf_counter() - start)
    return _stats(times)


ROBOT_LIMITS = {"cop_margin": 0.01, "friction": 0.7, "max_height": TARGET_HEIGHT + 0.10, "mass": 38.0}
"""The robot limits of ``vhip compare`` (margin [m], friction coefficient, height [m], mass [kg])."""


def time_compute_limits(states: list, contacts: list) -> dict[str, Any]:
    """Time ``compute`` without and with :data:`ROBOT_LIMITS`, alternating on the same states (k = 2).

    A state the limited controller cannot stop raises ``NoSolutionFound``; that
    call is timed too (it is what a control loop pays), and counted. Contacts
    that cannot hold the rest state with friction 0.7 are skipped in both.
    """
    plain_times: list[float] = []
    limited_times: list[float] = []
    refused = 0
    plain = limited = None
    last = None
    for (com, comd), contact in zip(states, contacts, strict=True):
        if contact is not last:
            last = contact
            common = {"gravity": G, "cop_gain": 2.0}
            plain = Stabilizer3D(contact, TARGET_HEIGHT, LAMBDA_MIN, LAMBDA_MAX, cop_margin=0.0, **common)
            try:
                limited = Stabilizer3D(
                    contact, TARGET_HEIGHT, LAMBDA_MIN, LAMBDA_MAX, **common, **ROBOT_LIMITS
                )
            except ProblemError:
                limited = None
        if limited is None or plain is None:
            continue
        for ctrl, times in ((plain, plain_times), (limited, limited_times)):
            start = time.perf_counter()
            try:
                ctrl.compute(com, comd)
            except NoSolutionFound:
                if ctrl is limited:
                    refused += 1
            times.append(time.perf_counter() - start)
    out = {"plain": _stats(plain_times), "limited": _stats(limited_times), "refused": refused}
    out["ratio"] = out["limited"]["median_us"] / out["plain"]["median_us"]
    return out


def time_update(problems: list[CaptureProblem]) -> dict[str, float]:
    """Time the per-cycle update ``CaptureProblem.with_state`` (validated) on recorded states."""
    times = []
    base = problems[0]
    for p in problems:
        zbar, zd, w_lo, w_hi = p.init_zbar, p.init_zbar_deriv, p.init_omega_min, p.init_omega_max
        start = time.perf_counter()
        base.with_state(init_zbar=zbar, init_zbar_deriv=zd, init_omega_min=w_lo, init_omega_max=w_hi)
        times.append(time.perf_counter() - start)
    return _stats(times)


def time_batch(problems: list[CaptureProblem], repeat: int) -> dict[str, float]:
    """Throughput of solve_capture_problems on the recorded 3D problems (tiled)."""

    def column(name: str) -> np.ndarray:
        return np.tile(np.array([getattr(p, name) for p in problems], dtype=float), repeat)

    args = {
        name: column(name)
        for name in (
            "lambda_min",
            "lambda_max",
            "target_height",
            "init_zbar",
            "init_zbar_deriv",
            "init_omega_min",
            "init_omega_max",
        )
    }
    solve_capture_problems(**{k: v[:10] for k, v in args.items()}, gravity=G)  # compile / load
    runs = []
    for _ in range(3):
        start = time.perf_counter()
        batch = solve_capture_problems(**args, gravity=G)
        runs.append(time.perf_counter() - start)
    best = float(np.median(runs))
    return {
        "problems": len(args["lambda_min"]),
        "seconds_median": best,
        "problems_per_second": len(args["lambda_min"]) / best,
        "found": int(batch.found.sum()),
    }


def first_call_cost() -> dict[str, float]:
    """Import + first solve in a fresh process: with the compile cache, and with a cold cache."""
    code = (
        "import time; t0 = time.perf_counter(); import vhip; t1 = time.perf_counter();"
        "p = vhip.CaptureProblem(0.981, 19.62, 0.8, 0.85, 0.1, 2.5, 4.4);"
        "vhip.solve_capture_problem(p); t2 = time.perf_counter();"
        "print(t1 - t0, t2 - t1)"
    )

    def run(env: dict[str, str]) -> tuple[float, float]:
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
        )
        a, b = out.stdout.split()
        return float(a), float(b)

    env = dict(os.environ)
    run(env)  # make sure the cache is populated
    warm_import, warm_first = run(env)
    with tempfile.TemporaryDirectory() as cache:
        cold_import, cold_first = run({**env, "NUMBA_CACHE_DIR": cache})
    return {
        "cached_import_s": warm_import,
        "cached_first_solve_s": warm_first,
        "cold_import_s": cold_import,
        "cold_first_solve_s": cold_first,
    }


def _markdown(results: dict[str, Any]) -> str:
    lines = [
        f"Machine: {results['machine']}; launches: {results['launches']}; "
        f"control cycles: 2D {results['cycles']['2d']}, 3D {results['cycles']['3d']}; "
        f"came to rest: 2D {results['rest']['2d']}/{results['launches']}, "
        f"3D {results['rest']['3d']}/{results['launches']}.",
        "",
        "| problem | solver | mean +- std [us] | median [us] | p99 [us] | successes | iterations"
        " | speed-up (median) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for mode in ("2d", "3d"):
        r = results["solvers"][mode]
        for solver in results["solver_names"]:
            s = r[solver]
            speed = f"{r['speedup_ratio_of_medians']:.0f}x" if solver == "dedicated" and "ipopt" in r else ""
            mean = f"{s['mean_us']:.1f} +- {s['std_us']:.1f}"
            lines.append(
                f"| {mode.upper()} | {solver} | {mean} | {s['median_us']:.1f} | "
                f"{s['p99_us']:.1f} | {s['successes']}/{s['count']} | {s['mean_iterations']:.1f} | {speed} |"
            )
    lines += ["", "| N | " + " | ".join(f"{s} median [us]" for s in results["solver_names"]) + " |"]
    lines.append("| --- |" + " --- |" * len(results["solver_names"]))
    for n, r in results["nb_steps"].items():
        lines.append(
            f"| {n} | " + " | ".join(f"{r[s]['median_us']:.1f}" for s in results["solver_names"]) + " |"
        )
    ratios = [results["solvers"][m].get("worst_cost_ratio_dedicated_over_ipopt") for m in ("2d", "3d")]
    if all(r is not None for r in ratios):
        lines += [
            "",
            f"Worst cost ratio dedicated / IPOPT on the same problems: "
            f"2D {ratios[0]:.9f}, 3D {ratios[1]:.9f}.",
        ]
    c, w = results["compute_cold"], results["compute_warm"]
    b = results["batch"]
    f = results["first_call"]
    lines += [
        "",
        f"Stabilizer3D.compute: median {c['median_us']:.1f} us (cold start), "
        f"{w['median_us']:.1f} us (warm start from the previous cycle).",
    ]
    if "compute_limits" in results:
        lim = results["compute_limits"]
        lines.append(
            f"Stabilizer3D.compute with robot limits (margin 1 cm, mu 0.7, z_max = z_f + 0.10 m, mass), "
            f"alternating with the same controller without: median {lim['limited']['median_us']:.1f} us "
            f"vs {lim['plain']['median_us']:.1f} us (x{lim['ratio']:.2f}) on {lim['plain']['count']} states "
            f"({lim['refused']} of them not stoppable within the limits)."
        )
    lines += [
        f"CaptureProblem.with_state (per-cycle update): median {results['update']['median_us']:.2f} us.",
        f"Batch solve_capture_problems: {b['problems_per_second']:.0f} problems/s "
        f"({b['problems']} problems, N = 10).",
        f"First call in a fresh process: import {f['cached_import_s']:.2f} s + first solve "
        f"{f['cached_first_solve_s']:.2f} s with the compile cache; "
        f"{f['cold_import_s']:.2f} s + {f['cold_first_solve_s']:.2f} s with an empty cache (compilation).",
    ]
    return "\n".join(lines) + "\n"


def run_benchmark(quick: bool = False, launches: int | None = None, seed: int = 0) -> dict[str, Any]:
    """Run the benchmark; returns the results (JSON-friendly), the Markdown table under ``"markdown"``."""
    launches = launches if launches is not None else (12 if quick else 225)
    solvers = [s for s in ("dedicated", "ipopt") if s in available_solvers]
    t0 = time.perf_counter()
    recorded = record_section_v(launches, seed)
    results: dict[str, Any] = {
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}",
        "launches": launches,
        "solver_names": solvers,
        "rest": recorded["rest"],
        "cycles": {m: len(recorded[m]) for m in ("2d", "3d")},
        "solvers": {},
        "nb_steps": {},
    }
    for mode in ("2d", "3d"):
        results["solvers"][mode] = time_solvers(recorded[mode], solvers)
    subset = recorded["3d"][:: max(1, len(recorded["3d"]) // (60 if quick else 300))]
    for n in (10, 20, 50, 100):
        results["nb_steps"][n] = time_solvers([_rebuild(p, n) for p in subset], solvers)
    results["update"] = time_update(recorded["3d"])
    states = recorded["states3d"]
    results["compute_cold"] = time_compute(states, recorded["contacts3d"], warm=False)
    results["compute_warm"] = time_compute(states, recorded["contacts3d"], warm=True)
    results["compute_limits"] = time_compute_limits(states, recorded["contacts3d"])
    results["batch"] = time_batch(recorded["3d"], repeat=5 if quick else 40)
    results["first_call"] = first_call_cost()
    results["seconds"] = time.perf_counter() - t0
    results["markdown"] = _markdown(results)
    return results
