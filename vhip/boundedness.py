"""Deprecated: moved to :mod:`vhip.problem.boundedness` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .problem.boundedness import (
    boundedness_integral,
    boundedness_residual,
    lambdas_from_phi,
    packed_grid,
    phi_from_lambdas,
    stiffness_variation_cost,
    uniform_grid,
)

moved(__name__, "vhip.problem.boundedness")

__all__ = [
    "boundedness_integral",
    "boundedness_residual",
    "lambdas_from_phi",
    "packed_grid",
    "phi_from_lambdas",
    "stiffness_variation_cost",
    "uniform_grid",
]
