"""Deprecated: moved to :mod:`vhip.solvers.dedicated.batch` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .solvers.dedicated.batch import BatchSolution, solve_capture_problems

moved(__name__, "vhip.solvers.dedicated.batch")

__all__ = ["BatchSolution", "solve_capture_problems"]
