"""Pushes: velocity impulses on the CoM at given times."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .. import _validation as check
from ..exceptions import ProblemError


@dataclass(frozen=True)
class Push:
    """Velocity impulse on the CoM.

    Attributes:
        time: When it happens [s], >= 0.
        delta_velocity: Velocity change in the world frame [m/s].
    """

    time: float
    delta_velocity: tuple[float, float, float]


def as_push(push: Any) -> Push:
    """A validated :class:`Push` from a Push or a ``(time, delta_velocity)`` pair.

    Raises:
        ProblemError: Not a time >= 0 and a finite 3-vector.
    """
    if isinstance(push, Push):
        time_, dv = push.time, push.delta_velocity
    else:
        try:
            time_, dv = push
        except (TypeError, ValueError):
            raise ProblemError(
                "pushes", push, "each push is (time [s], velocity change [m/s] 3-vector)"
            ) from None
    t = check.real("pushes", time_, low=0.0, unit="s")
    vec = check.vector("pushes", dv, 3, error=ProblemError)
    return Push(t, (float(vec[0]), float(vec[1]), float(vec[2])))


__all__ = ["Push", "as_push"]
