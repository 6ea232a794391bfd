"""Deprecated: moved to :mod:`vhip.model.pendulum` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .model.pendulum import DEFAULT_GRAVITY, InvertedPendulum, integrate

moved(__name__, "vhip.model.pendulum")

__all__ = ["DEFAULT_GRAVITY", "InvertedPendulum", "integrate"]
