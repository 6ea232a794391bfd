"""Deprecated: moved to :mod:`vhip.model.contact` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .model.contact import E_Z, Contact, rotation_from_rpy

moved(__name__, "vhip.model.contact")

__all__ = ["E_Z", "Contact", "rotation_from_rpy"]
