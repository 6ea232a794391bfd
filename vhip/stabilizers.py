"""Deprecated: moved to :mod:`vhip.control` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .control.controls import Controls
from .control.factory import make_stabilizer
from .control.stabilizer2d import Stabilizer2D
from .control.stabilizer3d import Stabilizer3D

moved(__name__, "vhip.control")

__all__ = ["Controls", "Stabilizer2D", "Stabilizer3D", "make_stabilizer"]
