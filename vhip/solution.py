"""Deprecated: moved to :mod:`vhip.problem.solution` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .problem.solution import CaptureSolution

moved(__name__, "vhip.problem.solution")

__all__ = ["CaptureSolution"]
