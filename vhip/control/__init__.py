"""Layer 4, control: the controller contract, the stabilizers of the paper, and peer controllers."""

from .base import Controller, ControllerLimits
from .controls import Controls, Touchdown
from .peers import CapturePointController, DCMController, KoolenController, LinearFeedbackController
from .stabilizer2d import Stabilizer2D
from .stabilizer3d import Stabilizer3D

__all__ = [
    "CapturePointController",
    "Controller",
    "ControllerLimits",
    "Controls",
    "DCMController",
    "KoolenController",
    "LinearFeedbackController",
    "Stabilizer2D",
    "Stabilizer3D",
    "Touchdown",
]
