"""Layer 2, the problem: boundedness condition, capture problem, polytope, statuses and solutions."""

from .boundedness import MAX_NB_STEPS, uniform_grid
from .capture_problem import CaptureProblem, ProblemLimits
from .solution import CaptureSolution
from .status import Code, SolutionStatus

__all__ = [
    "MAX_NB_STEPS",
    "CaptureProblem",
    "CaptureSolution",
    "Code",
    "ProblemLimits",
    "SolutionStatus",
    "uniform_grid",
]
