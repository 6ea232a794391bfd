"""Outcomes of a capture-problem solve: the statuses users see and the codes kernels return.

Kernels return a :class:`Code` (an ``IntEnum``, usable in compiled code as
``Code.OPTIMAL.value``); :data:`STATUS_OF_CODE` maps each to its
:class:`SolutionStatus` and a one-line message. Every backend uses this one
table, so statuses mean the same whoever solved the problem.
"""

from __future__ import annotations

import enum


class SolutionStatus(str, enum.Enum):
    """Outcome of a capture-problem solve."""

    OPTIMAL = "optimal"
    """Found: a KKT point that satisfies every constraint."""
    FEASIBLE = "feasible"
    """Found: every constraint holds, optimality not certified."""
    EMPTY_OMEGA_RANGE = "empty_omega_range"
    """Infeasible: no initial damping satisfies Eq. (45) and the stiffness bounds."""
    TARGET_HEIGHT_UNREACHABLE = "target_height_unreachable"
    r"""Infeasible: :math:`g / z_f` lies outside :math:`[\lambda_{\min}, \lambda_{\max}]`."""
    LINEAR_INFEASIBLE = "linear_infeasible"
    """Infeasible: no stiffness profile links the target height to the omega range."""
    BOUNDEDNESS_INFEASIBLE = "boundedness_infeasible"
    """Infeasible: no point of the linear polytope satisfies the boundedness equality (44)."""
    HEIGHT_LIMIT = "height_limit"
    """Infeasible for a stabilizer: every plan found takes the CoM beyond its height limits."""
    FRICTION_LIMIT = "friction_limit"
    """Infeasible for a stabilizer: no CoP of the strategy keeps the initial force in the friction cone."""
    INVALID_INPUT = "invalid_input"
    """Not solved: the problem data are ill-posed (batch rows; single problems raise ProblemError)."""
    ITERATION_LIMIT = "iteration_limit"
    """Not found: the iteration cap was reached before a point satisfying every constraint."""
    SOLVER_FAILURE = "solver_failure"
    """Not found: the numerical solver failed (the problem may be feasible)."""

    @property
    def found(self) -> bool:
        """Whether the status comes with a solution (OPTIMAL or FEASIBLE, the codes of :func:`is_found`)."""
        return self in _FOUND

    @property
    def infeasible(self) -> bool:
        """Whether the status proves that the problem has no solution."""
        return self in _INFEASIBLE


_FOUND = frozenset((SolutionStatus.OPTIMAL, SolutionStatus.FEASIBLE))
_INFEASIBLE = frozenset(
    (
        SolutionStatus.EMPTY_OMEGA_RANGE,
        SolutionStatus.TARGET_HEIGHT_UNREACHABLE,
        SolutionStatus.LINEAR_INFEASIBLE,
        SolutionStatus.BOUNDEDNESS_INFEASIBLE,
        SolutionStatus.FRICTION_LIMIT,
    )
)


class Code(enum.IntEnum):
    """Status codes returned by the compiled kernels."""

    OPTIMAL = 0
    FEASIBLE = 1
    EMPTY_OMEGA_RANGE = 2
    TARGET_HEIGHT_UNREACHABLE = 3
    LINEAR_INFEASIBLE = 4
    NEEDS_MORE_STIFFNESS = 5
    """min h > 0 over the polytope: even the stiffest admissible profile leaves h > 0."""
    NEEDS_LESS_STIFFNESS = 6
    """max h < 0 over the polytope: even the softest admissible profile leaves h < 0."""
    FAILURE = 7
    ITERATION_LIMIT = 8
    INVALID_INPUT = 9
    HEIGHT_LIMIT = 10
    FRICTION_LIMIT = 11
    FEASIBLE_VERDICT = -1
    """The exact verdict found the problem feasible (not a final status)."""
    AT_REST = 20
    """Control cycle: the CoM is at rest; the rest controls apply (no problem solved)."""
    BELOW_SURFACE = 21
    """Control cycle: the CoM is not above the contact surface."""
    STATE_NOT_FINITE = 22
    """Control cycle: the CoM position or velocity has a NaN or an infinity."""


#: kernel code -> (status, message)
STATUS_OF_CODE: dict[int, tuple[SolutionStatus, str]] = {
    Code.OPTIMAL: (SolutionStatus.OPTIMAL, "KKT point satisfying every constraint"),
    Code.FEASIBLE: (
        SolutionStatus.FEASIBLE,
        "feasible point satisfying every constraint; optimality not certified",
    ),
    Code.EMPTY_OMEGA_RANGE: (
        SolutionStatus.EMPTY_OMEGA_RANGE,
        "omega range [omega_min, omega_max] is empty or misses [sqrt(lambda_min), sqrt(lambda_max)]",
    ),
    Code.TARGET_HEIGHT_UNREACHABLE: (
        SolutionStatus.TARGET_HEIGHT_UNREACHABLE,
        "g / z_f lies outside [lambda_min, lambda_max]",
    ),
    Code.LINEAR_INFEASIBLE: (
        SolutionStatus.LINEAR_INFEASIBLE,
        "no stiffness profile in [lambda_min, lambda_max] links the target height to the omega range",
    ),
    Code.NEEDS_MORE_STIFFNESS: (
        SolutionStatus.BOUNDEDNESS_INFEASIBLE,
        "boundedness (44) unreachable: even the stiffest admissible profile leaves h > 0 "
        "(CoM too low or falling too fast for lambda_max)",
    ),
    Code.NEEDS_LESS_STIFFNESS: (
        SolutionStatus.BOUNDEDNESS_INFEASIBLE,
        "boundedness (44) unreachable: even the softest admissible profile leaves h < 0 "
        "(CoM too high or rising too fast for lambda_min)",
    ),
    Code.FAILURE: (SolutionStatus.SOLVER_FAILURE, "active-set Newton iterations failed"),
    Code.INVALID_INPUT: (SolutionStatus.INVALID_INPUT, "ill-posed problem data"),
    Code.HEIGHT_LIMIT: (
        SolutionStatus.HEIGHT_LIMIT,
        "every plan found takes the CoM above max_height or below min_height",
    ),
    Code.FRICTION_LIMIT: (
        SolutionStatus.FRICTION_LIMIT,
        "no CoP of the strategy keeps the initial contact force within the friction cone",
    ),
    Code.ITERATION_LIMIT: (
        SolutionStatus.ITERATION_LIMIT,
        "iteration cap reached before a point satisfying every constraint",
    ),
}


FOUND_CODES = (int(Code.OPTIMAL), int(Code.FEASIBLE))
"""Kernel codes that come with a solution."""


def is_found(code: int) -> bool:
    """Whether a kernel code comes with a solution (the one "found" predicate).

    Vectorised: ``np.isin(codes, FOUND_CODES)``.
    """
    return code in FOUND_CODES


__all__ = ["FOUND_CODES", "STATUS_OF_CODE", "Code", "SolutionStatus", "is_found"]
