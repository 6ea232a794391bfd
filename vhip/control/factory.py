"""Build a stabilizer by kind (for command lines and studies)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..exceptions import ProblemError
from ..model.contact import Contact
from .stabilizer2d import Stabilizer2D
from .stabilizer3d import Stabilizer3D

KINDS = ("3d", "2d")


def make_stabilizer(
    kind: str,
    contact: Contact,
    target_height: float | Sequence[float],
    lambda_min: float,
    lambda_max: float,
    cop_gain: float | str = "adaptive",
    **kwargs: Any,
) -> Stabilizer2D | Stabilizer3D:
    """``Stabilizer3D`` (``kind="3d"``, with ``cop_gain``) or ``Stabilizer2D`` (``"2d"``, no CoP gain)."""
    if kind == "3d":
        return Stabilizer3D(contact, target_height, lambda_min, lambda_max, cop_gain=cop_gain, **kwargs)
    if kind == "2d":
        kwargs.pop("cop_margin", None)
        return Stabilizer2D(contact, target_height, lambda_min, lambda_max, **kwargs)
    raise ProblemError("kind", kind, f"must be one of {', '.join(KINDS)}")


__all__ = ["KINDS", "make_stabilizer"]
