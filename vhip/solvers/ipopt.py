"""Backend ``"ipopt"``: IPOPT (with MUMPS) through CasADi, as in the paper (extra ``ipopt``).

One parametric NLP is built per grid size N and reused: its parameters are
:math:`\\bar{z}_i / g` and :math:`\\dot{\\bar{z}}_i / g`, and the linear
rows (:mod:`vhip.problem.polytope`) are passed as bounds. The cost (32) and
the boundedness equality (44) are transcribed into CasADi expressions here
(the only other copy of those equations, checked against
:mod:`vhip.problem.boundedness` by the tests). The initial guess is the
paper's LIPM profile :math:`\\varphi_j = s_j^2 g / z_f`, clipped into the
polytope. Bounds are not relaxed (``bound_relax_factor = 0``) so that a
returned point satisfies them exactly; a solution is reported ``found`` only
after checking every constraint to :data:`FEASIBILITY_TOLERANCE`.

Thread safety: every use of CasADi in vhip holds :data:`CASADI_LOCK`.
CasADi's symbolic expressions share reference-counted nodes without atomic
counts, so building NLPs from two threads at once corrupts the heap (a probe
building them from four threads crashed three runs out of three), and IPOPT's
MUMPS keeps process-wide state. The NLPs are built once per grid size for the
whole process, under the lock, and solves are serialised by it: threads get
correct results, not parallel speed.
"""

from __future__ import annotations

import functools
import threading
import time
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from .._optional import require
from ..problem.capture_problem import CaptureProblem
from ..problem.polytope import extreme_points, linear_status
from ..problem.solution import CaptureSolution
from ..problem.status import STATUS_OF_CODE, Code, SolutionStatus
from .backend import Backend

FEASIBILITY_TOLERANCE = 1e-9
"""Largest constraint violation of a point reported found."""

OPTIONS: dict[str, Any] = {
    "print_time": False,
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-10,
    "ipopt.constr_viol_tol": 1e-12,
    "ipopt.bound_relax_factor": 0.0,
    "ipopt.max_iter": 500,
}

CASADI_LOCK = threading.RLock()
"""Held by every build, call and release of a CasADi object in vhip (CasADi is not thread-safe)."""

_F = TypeVar("_F", bound=Callable[..., Any])


def holding_casadi_lock(function: _F) -> _F:
    """Run ``function`` with :data:`CASADI_LOCK` held (its CasADi locals are released before it returns)."""

    @functools.wraps(function)
    def locked(*args: Any, **kwargs: Any) -> Any:
        with CASADI_LOCK:
            return function(*args, **kwargs)

    return locked  # type: ignore[return-value]


_NLPS: dict[int, Any] = {}
"""The parametric NLP of each grid size N, shared by all threads (built and called under the lock)."""


def _build_nlp(nb_steps: int, delta: NDArray[np.float64]) -> Any:
    """The parametric NLP of Problem 2 for grid size N (variables phi_1..phi_N)."""
    casadi = require("casadi")
    n = nb_steps
    x = casadi.SX.sym("phi", n)
    p = casadi.SX.sym("p", 2)  # (zbar / g, zbar_deriv / g)
    roots = casadi.sqrt(x)
    integral = delta[0] / roots[0]  # Eq. (30) with phi_0 = 0
    for j in range(1, n):
        integral += delta[j] / (roots[j] + roots[j - 1])
    bound = integral - p[0] * roots[n - 1] - p[1]  # Eq. (44)
    lam = [x[0] / delta[0]] + [(x[j] - x[j - 1]) / delta[j] for j in range(1, n)]
    objective = sum((lam[j] - lam[j - 1]) ** 2 for j in range(1, n))  # Eq. (32)
    rows = [x[j] - x[j - 1] for j in range(1, n)]
    g = casadi.vertcat(*rows, bound)
    return casadi.nlpsol("vhip_capture", "ipopt", {"x": x, "p": p, "f": objective, "g": g}, OPTIONS)


class IpoptBackend(Backend):
    """IPOPT through CasADi (the paper's solver)."""

    name = "ipopt"
    supports_warm_start = False
    thread_safe = True

    def __init__(self) -> None:
        require("casadi")

    def __reduce__(self) -> tuple[Any, ...]:
        return (IpoptBackend, ())  # the NLPs are rebuilt in the process where it is loaded

    @staticmethod
    def _nlp(problem: CaptureProblem) -> Any:
        """The shared NLP for the problem's grid size (call with :data:`CASADI_LOCK` held)."""
        n = problem.nb_steps
        if n not in _NLPS:
            _NLPS[n] = _build_nlp(n, np.asarray(problem.delta))
        return _NLPS[n]

    def solve(
        self, problem: CaptureProblem, warm_start: NDArray[np.float64] | None = None
    ) -> CaptureSolution:
        """Solve with IPOPT; linear infeasibility is decided first, the rest is IPOPT's verdict."""
        self._ignore_warm_start(warm_start)
        start = time.perf_counter()
        lo, hi = problem.row_bounds()
        code = linear_status(lo, hi)
        if code != Code.FEASIBLE_VERDICT:
            status, message = STATUS_OF_CODE[code]
            return CaptureSolution(problem, status, message, self.name, None, time.perf_counter() - start)
        n = problem.nb_steps
        phi_min = np.empty(n + 1)
        phi_max = np.empty(n + 1)
        extreme_points(lo, hi, phi_min, phi_max)
        lbx = phi_min[1:].copy()
        ubx = np.maximum(phi_max[1:], lbx)  # rounding can cross a degenerate (single-point) range
        z_f = 0.5 * sum(problem.target_height_range)
        x0 = np.clip(problem.s[1:] ** 2 * problem.gravity / z_f, lbx, ubx)
        g = problem.gravity
        try:
            with CASADI_LOCK:
                nlp = self._nlp(problem)
                result = nlp(
                    x0=x0,
                    p=[problem.init_zbar / g, problem.init_zbar_deriv / g],
                    lbx=lbx,
                    ubx=ubx,
                    lbg=np.concatenate((lo[1:n], [0.0])),
                    ubg=np.concatenate((hi[1:n], [0.0])),
                )
                stats = nlp.stats()
                x_opt = np.array(result["x"], dtype=float).reshape(-1)
                del result  # CasADi objects are released under the lock too
        except RuntimeError as exc:  # CasADi reports bad data or evaluation errors this way
            message = f"IPOPT: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}"
            return CaptureSolution(
                problem, SolutionStatus.SOLVER_FAILURE, message, self.name, None, time.perf_counter() - start
            )
        elapsed = time.perf_counter() - start
        phi = np.concatenate(([0.0], x_opt))
        ipopt_status = str(stats.get("return_status", "unknown"))
        iterations = int(stats.get("iter_count", 0))
        violation = problem.constraint_violation(phi)
        if violation <= FEASIBILITY_TOLERANCE:
            status = SolutionStatus.OPTIMAL if stats.get("success", False) else SolutionStatus.FEASIBLE
            return CaptureSolution(
                problem, status, f"IPOPT: {ipopt_status}", self.name, phi, elapsed, iterations
            )
        if ipopt_status in ("Infeasible_Problem_Detected", "Restoration_Failed"):
            status = SolutionStatus.BOUNDEDNESS_INFEASIBLE
        elif ipopt_status == "Maximum_Iterations_Exceeded":
            status = SolutionStatus.ITERATION_LIMIT
        else:
            status = SolutionStatus.SOLVER_FAILURE
        message = f"IPOPT: {ipopt_status} (constraint violation {violation:.2e})"
        return CaptureSolution(problem, status, message, self.name, None, elapsed, iterations)


__all__ = ["CASADI_LOCK", "FEASIBILITY_TOLERANCE", "IpoptBackend", "holding_casadi_lock"]
