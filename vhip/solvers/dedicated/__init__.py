"""Backend ``"dedicated"`` (the default): structure-exploiting solver compiled with numba.

It decides feasibility exactly (:func:`vhip.problem.polytope.verdict`) and
solves feasible problems with an active-set Newton-Lagrange method whose
steps cost O(N) (:mod:`.kernel`). It also provides the fused 3D control cycle
(:mod:`.cycle3d`) and the batch API (:mod:`.batch`). Thread-safe: every call
allocates its own workspace.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ... import _validation as check
from ..._jit import ensure_compiled
from ...problem.capture_problem import CaptureProblem
from ...problem.solution import CaptureSolution
from ...problem.status import STATUS_OF_CODE
from ..backend import Backend
from .batch import BatchSolution, solve_capture_problems
from .cycle3d import cycle3d
from .kernel import MAX_ITERATIONS, solve_problem

_EMPTY = np.empty(0)  # writable, like the arrays users pass: one compiled signature


class DedicatedBackend(Backend):
    """The dedicated solver (exact verdict, O(N) Newton steps).

    Args:
        max_iterations: Newton iteration cap per phase (outcome
            ``iteration_limit`` past it).
    """

    name = "dedicated"
    supports_warm_start = True
    thread_safe = True

    def __init__(self, max_iterations: int = MAX_ITERATIONS) -> None:
        self.max_iterations = check.integer("max_iterations", max_iterations, low=1, high=100_000)
        ensure_compiled()

    def solve(
        self, problem: CaptureProblem, warm_start: NDArray[np.float64] | None = None
    ) -> CaptureSolution:
        """Solve a capture problem (see :meth:`Backend.solve`)."""
        start = time.perf_counter()
        lim = problem.limits
        n = lim.nb_steps
        if warm_start is None:
            warm = _EMPTY
        else:
            warm = check.array("warm_start", warm_start, (n + 1,))
        out = np.empty(2 * n + 1)
        code, iterations, cost, omega_i, lambda_i = solve_problem(
            lim.grid,
            lim.record,
            problem.init_zbar,
            problem.init_zbar_deriv,
            problem.init_omega_min,
            problem.init_omega_max,
            warm,
            self.max_iterations,
            out,
        )
        elapsed = time.perf_counter() - start
        status, message = STATUS_OF_CODE[code]
        return CaptureSolution._from_kernel(
            problem,
            status,
            message,
            self.name,
            out[: n + 1],
            out[n + 1 :],
            elapsed,
            iterations,
            cost,
            omega_i,
            lambda_i,
        )

    def cycle3d(self) -> Callable[..., Any]:
        """The fused 3D control cycle kernel."""
        return cycle3d


__all__ = ["BatchSolution", "DedicatedBackend", "solve_capture_problems"]
