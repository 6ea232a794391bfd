"""vhip: balance control of the variable-height inverted pendulum.

Implements Caron & Mallein, "Balance control using both ZMP and COM height
variations: a convex boundedness approach" (ICRA 2018), with a dedicated
capture-problem solver, and goes beyond it (robot limits, stepping,
rigid-body physics).

The package is layered; imports only point down the chain::

    model <- problem <- solvers <- control <- {simulation, scenarios, analysis} <- {viz, humanoid, cli}

The names below are loaded on first use (``import vhip`` itself is light).
"""

from __future__ import annotations

import importlib
from typing import Any

from ._version import __version__ as __version__

#: public name -> module that defines it
_EXPORTS: dict[str, str] = {
    "VHIPError": "vhip.exceptions",
    "ProblemError": "vhip.exceptions",
    "StateError": "vhip.exceptions",
    "NoSolutionFound": "vhip.exceptions",
    "SolverNotFound": "vhip.exceptions",
    "MissingDependency": "vhip.exceptions",
    "PlanError": "vhip.exceptions",
    "RenderError": "vhip.exceptions",
    "HumanoidError": "vhip.exceptions",
    "Contact": "vhip.model.contact",
    "rotation_from_rpy": "vhip.model.contact",
    "InvertedPendulum": "vhip.model.pendulum",
    "integrate": "vhip.model.pendulum",
    "DEFAULT_GRAVITY": "vhip.model.constants",
    "CaptureProblem": "vhip.problem.capture_problem",
    "ProblemLimits": "vhip.problem.capture_problem",
    "CaptureSolution": "vhip.problem.solution",
    "SolutionStatus": "vhip.problem.status",
    "available_solvers": "vhip.solvers",
    "solve_capture_problem": "vhip.solvers",
    "get_backend": "vhip.solvers",
    "Backend": "vhip.solvers.backend",
    "BatchSolution": "vhip.solvers.dedicated.batch",
    "solve_capture_problems": "vhip.solvers.dedicated.batch",
    "Controller": "vhip.control.base",
    "ControllerLimits": "vhip.control.base",
    "Controls": "vhip.control.controls",
    "Stabilizer2D": "vhip.control.stabilizer2d",
    "Stabilizer3D": "vhip.control.stabilizer3d",
    "Push": "vhip.simulation.push",
    "SimulationResult": "vhip.simulation.result",
    "simulate": "vhip.simulation.simulate",
    "is_capturable": "vhip.analysis.capturability",
    "one_step_capturable": "vhip.stepping.capturable",
    "plan_step": "vhip.stepping.plan",
    "StepPlan": "vhip.stepping.plan",
    "StepStabilizer": "vhip.stepping.controller",
}

__all__ = sorted([*_EXPORTS, "precompile", "__version__"])


def precompile(verbose: bool = False) -> float:
    """Compile every kernel now (once per machine; later processes load them from the cache).

    For instance at container build time. Returns the time it took [s].
    """
    from . import _jit

    def say(label: str, done: int, total: int) -> None:
        print(f"vhip: compiled {label} ({done}/{total})", flush=True)

    return _jit.precompile(say if verbose else None)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'vhip' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
