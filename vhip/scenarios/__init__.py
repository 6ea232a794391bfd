"""Layer 5, scenarios: the paper's push-recovery scenario and the Section V benchmark sampler."""

from .paper import (
    CONTACT_POSITION,
    CONTACT_RPY,
    FOOT,
    MASS,
    TARGET_HEIGHT,
    VELOCITY,
    Scenario,
    push_recovery,
    sagittal_frame,
)
from .sampling import FOOT_HALF_SIZES, SampledState, sagittal_speed, sample_state

__all__ = [
    "CONTACT_POSITION",
    "CONTACT_RPY",
    "FOOT",
    "FOOT_HALF_SIZES",
    "MASS",
    "TARGET_HEIGHT",
    "VELOCITY",
    "SampledState",
    "Scenario",
    "push_recovery",
    "sagittal_frame",
    "sagittal_speed",
    "sample_state",
]
