"""Layer 1, the model: contacts, the variable-height inverted pendulum (Eq. 1), the frame of Fig. 1."""

from .constants import DEFAULT_GRAVITY
from .contact import Contact, check_rpy, rotation_from_rpy
from .pendulum import InvertedPendulum, com_acceleration, integrate, lip_capture_point

__all__ = [
    "DEFAULT_GRAVITY",
    "Contact",
    "InvertedPendulum",
    "check_rpy",
    "com_acceleration",
    "integrate",
    "lip_capture_point",
    "rotation_from_rpy",
]
