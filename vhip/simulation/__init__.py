"""Layer 5, simulation: closed loops of a controller on the inverted pendulum, with pushes."""

from .push import Push
from .result import RunMetrics, SimulationResult
from .simulate import MAX_CYCLES, simulate

__all__ = ["MAX_CYCLES", "Push", "RunMetrics", "SimulationResult", "simulate"]
