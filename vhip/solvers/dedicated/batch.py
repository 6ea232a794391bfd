"""Batch API: many capture problems in one call, in parallel over the cores.

For sweeps over millions of states (capture regions, parameter studies).
Problem data are arrays (broadcast together); the dedicated kernel runs in a
numba ``prange`` loop over chunks of rows, with one workspace per chunk, so
no Python object is built per problem. Ill-posed rows are not solved: they
get the status ``invalid_input`` and the reason, and the other rows are
solved as usual.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import prange
from numpy.typing import ArrayLike, NDArray

from ... import _validation as check
from ..._jit import ensure_compiled, warmup
from ..._parallel import ParallelKernel, one_core
from ...exceptions import ProblemError
from ...model.constants import DEFAULT_GRAVITY
from ...problem.boundedness import MAX_NB_STEPS, packed_grid
from ...problem.polytope import fill_rows
from ...problem.status import FOUND_CODES, STATUS_OF_CODE, Code, SolutionStatus
from .kernel import MAX_ITERATIONS, check_rows, optimize_rows, workspace

CHUNK = 256
"""Rows solved by one thread with one workspace."""


def _solve_rows(
    grid,
    lmin,
    lmax,
    gravity,
    z_low,
    z_high,
    w_min,
    w_max,
    zbar,
    zbar_d,
    valid,
    max_iter,
    out_phi,
    out_lambdas,
    out_code,
    out_cost,
    out_iters,
):
    m = lmin.shape[0]
    n = grid.shape[1] - 1
    delta = grid[1, :n]
    nb_chunks = (m + CHUNK - 1) // CHUNK
    warm = np.empty(0)
    for c in prange(nb_chunks):
        ws, iws = workspace(n)
        lo = np.empty(n + 1)
        hi = np.empty(n + 1)
        for i in range(c * CHUNK, min(m, (c + 1) * CHUNK)):
            if not valid[i]:
                out_code[i] = Code.INVALID_INPUT.value
                continue
            fill_rows(delta, lmin[i], lmax[i], gravity, z_low[i], z_high[i], w_min[i], w_max[i], lo, hi)
            alpha = zbar[i] / gravity
            beta = zbar_d[i] / gravity
            code = check_rows(delta, lo, hi, alpha, beta, ws)
            if code != Code.FEASIBLE_VERDICT.value:
                out_code[i] = code
                continue
            code, it, cost, _, _ = optimize_rows(
                grid,
                lo,
                hi,
                lmin[i],
                lmax[i],
                alpha,
                beta,
                warm,
                max_iter,
                out_phi[i],
                out_lambdas[i],
                ws,
                iws,
            )
            out_code[i] = code
            out_cost[i] = cost
            out_iters[i] = it


#: The batch kernel over the cores, one call at a time (a serial copy in forked children).
_run_kernel = ParallelKernel(_solve_rows)


@dataclass
class BatchSolution:
    """Results of :func:`solve_capture_problems`, one row per problem.

    Attributes:
        found: Whether each problem has a solution.
        codes: Kernel status codes (:class:`vhip.problem.status.Code`);
            :meth:`status` maps them to :class:`SolutionStatus`.
        phi: (M, N + 1) array of :math:`\\varphi` [s^-2] (zeros where not found).
        lambdas: (M, N) stiffness profiles [s^-2] (zeros where not found).
        omega_i: Initial dampings [s^-1] (NaN where not found).
        lambda_i: Initial stiffnesses [s^-2] (NaN where not found).
        cost: Costs (32) [s^-4] (NaN where not found).
        iterations: Newton iterations per problem.
        invalid: Reason per ill-posed row (row index -> message); those rows
            have the status ``invalid_input``.
    """

    found: NDArray[np.bool_]
    codes: NDArray[np.int64]
    phi: NDArray[np.float64]
    lambdas: NDArray[np.float64]
    omega_i: NDArray[np.float64]
    lambda_i: NDArray[np.float64]
    cost: NDArray[np.float64]
    iterations: NDArray[np.int64]
    invalid: dict[int, str] = field(default_factory=dict)

    def status(self, index: int) -> SolutionStatus:
        """Status of problem ``index`` (an integer in ``[-len, len)``)."""
        i = check.integer("index", index, low=-len(self.codes), high=len(self.codes) - 1)
        return STATUS_OF_CODE[int(self.codes[i])][0]

    def __len__(self) -> int:
        return len(self.codes)

    def __repr__(self) -> str:
        return (
            f"BatchSolution({len(self)} problems, {int(self.found.sum())} found, {len(self.invalid)} invalid)"
        )


_FIELDS = ("lambda_min", "lambda_max", "init_zbar", "init_zbar_deriv", "init_omega_min", "init_omega_max")


def _column(name: str, value: ArrayLike) -> NDArray[np.float64]:
    return check.real_array(name, value).reshape(-1)


def solve_capture_problems(
    lambda_min: ArrayLike,
    lambda_max: ArrayLike,
    target_height: ArrayLike,
    init_zbar: ArrayLike,
    init_zbar_deriv: ArrayLike,
    init_omega_min: ArrayLike,
    init_omega_max: ArrayLike,
    nb_steps: int = 10,
    gravity: float = DEFAULT_GRAVITY,
    max_iterations: int = MAX_ITERATIONS,
) -> BatchSolution:
    """Solve M capture problems (the fields of :class:`vhip.CaptureProblem`, as arrays).

    Args:
        lambda_min, lambda_max, init_zbar, init_zbar_deriv, init_omega_min,
            init_omega_max: Scalars or arrays, broadcast together (units of
            :class:`vhip.CaptureProblem`).
        target_height: Fixed heights (scalar or shape (M,)) [m], or ranges
            ``(z_min, z_max)`` as an array of shape (M, 2) (``[[z_min, z_max]]``
            applies one range to every problem).
        nb_steps: Grid size N (2 to 1000).
        gravity: :math:`g` [m s^-2].
        max_iterations: Newton iteration cap per phase.

    Returns:
        A :class:`BatchSolution`. Ill-posed rows (NaN, lambda_min <= 0,
        lambda_min >= lambda_max, a target height <= 0 or an inverted range,
        init_zbar <= 0, a negative omega bound) are reported per row with the
        status ``invalid_input`` and their reason in ``invalid``; the other
        rows are solved.

    Raises:
        ProblemError: Arrays that do not broadcast together, non-numeric
            data, or a bad ``nb_steps``, ``gravity`` or ``max_iterations``.
    """
    n = check.integer("nb_steps", nb_steps, low=2, high=MAX_NB_STEPS)
    g = check.positive("gravity", gravity, unit="m s^-2")
    max_iter = check.integer("max_iterations", max_iterations, low=1, high=100_000)
    columns = {
        name: _column(name, value)
        for name, value in zip(
            _FIELDS,
            (lambda_min, lambda_max, init_zbar, init_zbar_deriv, init_omega_min, init_omega_max),
            strict=True,
        )
    }
    heights = check.real_array("target_height", target_height)
    if heights.ndim == 2 and heights.shape[1] == 2:
        z_low, z_high = heights[:, 0], heights[:, 1]
    elif heights.ndim <= 1:
        z_low = z_high = heights.reshape(-1)
    else:
        raise ProblemError("target_height", heights.shape, "must have shape (M,) or (M, 2) [m]")
    try:
        arrays = np.broadcast_arrays(*columns.values(), z_low, z_high)
    except ValueError:
        shapes = {name: col.shape for name, col in columns.items()} | {"target_height": heights.shape}
        raise ProblemError("arrays", shapes, "shapes do not broadcast together") from None
    data = {
        name: np.ascontiguousarray(a) for name, a in zip((*_FIELDS, "z_low", "z_high"), arrays, strict=True)
    }
    m = len(data["lambda_min"])
    invalid = _invalid_rows(data)
    valid = np.ones(m, dtype=np.bool_)
    if invalid:
        valid[list(invalid)] = False
    phi = np.zeros((m, n + 1))
    lambdas = np.zeros((m, n))
    codes = np.empty(m, dtype=np.int64)
    cost = np.zeros(m)
    iters = np.zeros(m, dtype=np.int64)
    ensure_compiled()
    clean = {k: np.where(valid, v, 1.0) for k, v in data.items()}  # keep NaN out of the kernel
    _run_kernel(
        packed_grid(n),
        clean["lambda_min"],
        np.where(valid, data["lambda_max"], 2.0),
        g,
        clean["z_low"],
        clean["z_high"],
        np.where(valid, data["init_omega_min"], 0.0),
        np.where(valid, data["init_omega_max"], 0.0),
        clean["init_zbar"],
        np.where(valid, data["init_zbar_deriv"], 0.0),
        valid,
        max_iter,
        phi,
        lambdas,
        codes,
        cost,
        iters,
    )
    found = np.isin(codes, FOUND_CODES)
    omega_i = np.full(m, np.nan)
    lambda_i = np.full(m, np.nan)
    omega_i[found] = np.sqrt(phi[found, -1])
    lambda_i[found] = lambdas[found, -1]
    return BatchSolution(
        found=found,
        codes=codes,
        phi=phi,
        lambdas=lambdas,
        omega_i=omega_i,
        lambda_i=lambda_i,
        cost=np.where(found, cost, np.nan),
        iterations=iters,
        invalid=invalid,
    )


def _invalid_rows(data: dict[str, NDArray[np.float64]]) -> dict[int, str]:
    """Row index -> reason, for rows the scalar CaptureProblem would reject (same rules)."""
    reasons: dict[int, str] = {}
    public = {"z_low": "target_height (z_min)", "z_high": "target_height (z_max)"}
    checks = [
        (f"{public.get(name, name)} is not finite", ~np.isfinite(values)) for name, values in data.items()
    ]
    checks += [
        ("lambda_min must be > 0", data["lambda_min"] <= 0),
        ("lambda_max must be > lambda_min", data["lambda_min"] >= data["lambda_max"]),
        ("target_height must be > 0", data["z_low"] <= 0),
        ("target_height range must have z_min <= z_max", data["z_low"] > data["z_high"]),
        ("init_zbar must be > 0 (CoM above the contact surface)", data["init_zbar"] <= 0),
        ("init_omega_min must be >= 0", data["init_omega_min"] < 0),
        ("init_omega_max must be >= 0", data["init_omega_max"] < 0),
    ]
    for reason, bad in checks:
        for i in np.flatnonzero(bad).tolist():
            reasons.setdefault(int(i), reason)
    return dict(sorted(reasons.items()))


@warmup("batch solver (parallel)")
def _warmup() -> None:
    solve_capture_problems(0.981, 19.62, 0.8, [0.85, 0.9], 0.1, 2.5, 4.4)
    with one_core():  # compile the one-core version too (used in forked children)
        solve_capture_problems(0.981, 19.62, 0.8, [0.85, 0.9], 0.1, 2.5, 4.4)


__all__ = ["BatchSolution", "solve_capture_problems"]
