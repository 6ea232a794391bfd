"""Deprecated: moved to :mod:`vhip.control.plan` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .control.plan import (
    MAX_STEP,
    Plan,
    convergent_manifold_residuals,
    cop_fraction,
    plan_from_solution,
    plan_stabilizer,
    plan_trajectory,
)

moved(__name__, "vhip.control.plan")

__all__ = [
    "MAX_STEP",
    "Plan",
    "convergent_manifold_residuals",
    "cop_fraction",
    "plan_from_solution",
    "plan_stabilizer",
    "plan_trajectory",
]
