"""Deprecated: moved to :mod:`vhip.problem.capture_problem` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .problem.capture_problem import CaptureProblem

moved(__name__, "vhip.problem.capture_problem")

__all__ = ["CaptureProblem"]
