"""Deprecated: moved to :mod:`vhip.model.contact` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .model.contact import Contact, E_Z, rotation_from_rpy

moved(__name__, "vhip.model.contact")

__all__ = ['Contact', 'E_Z', 'rotation_from_rpy']
