"""Deprecated: moved to :mod:`vhip.viz.animation` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .viz.animation import animate_run, frame_states

moved(__name__, "vhip.viz.animation")

__all__ = ["animate_run", "frame_states"]
