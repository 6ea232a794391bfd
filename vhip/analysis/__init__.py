"""Layer 6, analysis: capturability (z_crit, Eqs. 23-24, exact verdicts), comparisons and benchmarks."""

from .capturability import (
    is_capturable,
    is_viable_2d,
    physical_limit_2d,
    problem_is_feasible,
    viability_bounds,
    z_crit,
)

__all__ = [
    "is_capturable",
    "is_viable_2d",
    "physical_limit_2d",
    "problem_is_feasible",
    "viability_bounds",
    "z_crit",
]
