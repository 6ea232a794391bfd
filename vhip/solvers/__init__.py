"""Layer 3, the solvers: a registry of capture-problem backends, chosen by name.

Backends are imported lazily and guarded: a backend whose dependencies are
missing is absent from :data:`available_solvers`, and asking for it raises
:class:`~vhip.exceptions.SolverNotFound` with the extra to install.

* ``"dedicated"`` (default): exact verdict and O(N) active-set Newton,
  compiled with numba (core dependency). Thread-safe.
* ``"ipopt"``: IPOPT through CasADi, as in the paper (extra ``ipopt``).
  Thread-safe (one CasADi solver per thread and grid size).
"""

from __future__ import annotations

import importlib
import importlib.util
import threading
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ProblemError, SolverNotFound
from ..problem.capture_problem import CaptureProblem
from ..problem.solution import CaptureSolution
from .backend import Backend


@dataclass(frozen=True)
class BackendSpec:
    """Where a backend lives and what it needs."""

    module: str
    cls: str
    requires: str
    install: str


#: name -> spec; the first installed one is the default
REGISTRY: dict[str, BackendSpec] = {
    "dedicated": BackendSpec("vhip.solvers.dedicated", "DedicatedBackend", "numba", "pip install numba"),
    "ipopt": BackendSpec("vhip.solvers.ipopt", "IpoptBackend", "casadi", 'pip install "vhip[ipopt]"'),
}

#: Names of the installed backends, default first.
available_solvers: list[str] = [
    name for name, spec in REGISTRY.items() if importlib.util.find_spec(spec.requires) is not None
]

DEFAULT_SOLVER = "dedicated"

_instances: dict[str, Backend] = {}
_lock = threading.Lock()


def get_backend(name: str | None = None) -> Backend:
    """The (shared) instance of a backend.

    Raises:
        SolverNotFound: Unknown name, or backend not installed (with an install hint).
    """
    key = DEFAULT_SOLVER if name is None else name
    backend = _instances.get(key) if isinstance(key, str) else None
    if backend is not None:
        return backend
    if not isinstance(key, str) or key not in REGISTRY:
        raise SolverNotFound(key, f"known solvers: {', '.join(REGISTRY)}")
    spec = REGISTRY[key]
    if key not in available_solvers:
        raise SolverNotFound(key, spec.install)
    with _lock:
        if key not in _instances:
            module = importlib.import_module(spec.module)
            _instances[key] = getattr(module, spec.cls)()
    return _instances[key]


def solve_capture_problem(
    problem: CaptureProblem,
    solver: str | None = None,
    warm_start: NDArray[np.float64] | None = None,
) -> CaptureSolution:
    """Solve a capture problem (Problem 1 or 2).

    Args:
        problem: The problem.
        solver: Backend name (see :data:`available_solvers`); default ``"dedicated"``.
        warm_start: Optional initial guess of ``phi`` (N + 1 values); backends
            that cannot use one ignore it with a warning.

    Returns:
        A :class:`vhip.CaptureSolution`. An infeasible problem gives
        ``found == False`` with the reason in ``status``; it never raises for that.

    Raises:
        ProblemError: ``problem`` is not a :class:`vhip.CaptureProblem`, or a bad warm start.
        SolverNotFound: Unknown or uninstalled solver.
    """
    if type(problem) is not CaptureProblem and not isinstance(problem, CaptureProblem):
        raise ProblemError("problem", problem, "must be a vhip.CaptureProblem")
    backend = (
        _instances.get(DEFAULT_SOLVER if solver is None else solver)
        if (solver is None or type(solver) is str)
        else None
    )
    if backend is None:
        backend = get_backend(solver)
    return backend.solve(problem, warm_start)


def get_solver(name: str | None = None) -> Callable[..., CaptureSolution]:
    """Deprecated: the solve method of a backend (use :func:`get_backend`)."""
    warnings.warn("get_solver() is deprecated: use get_backend(name).solve", DeprecationWarning, stacklevel=2)
    return get_backend(name).solve


__all__ = [
    "DEFAULT_SOLVER",
    "REGISTRY",
    "Backend",
    "BackendSpec",
    "available_solvers",
    "get_backend",
    "get_solver",
    "solve_capture_problem",
]
