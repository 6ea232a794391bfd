"""Deprecated: moved to :mod:`vhip.control.peers` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .control.peers import HEIGHT_GAINS, CapturePointController, DCMController, KoolenController

moved(__name__, "vhip.control.peers")

__all__ = ["HEIGHT_GAINS", "CapturePointController", "DCMController", "KoolenController"]
