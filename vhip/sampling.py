"""Deprecated: moved to :mod:`vhip.scenarios.sampling` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .scenarios.sampling import FOOT_HALF_SIZES, SampledState, sagittal_speed, sample_state

moved(__name__, "vhip.scenarios.sampling")

__all__ = ["FOOT_HALF_SIZES", "SampledState", "sagittal_speed", "sample_state"]
