"""Physical constants and their defaults."""

DEFAULT_GRAVITY = 9.81
"""Default gravity :math:`g` [m s^-2], as in the paper's code (the peer solver's tests use 9.80665)."""

__all__ = ["DEFAULT_GRAVITY"]
