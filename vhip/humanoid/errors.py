"""Errors of the humanoid demos: all derive from :class:`vhip.exceptions.HumanoidError`."""

from __future__ import annotations

from ..exceptions import HumanoidError


class HumanoidOptionError(HumanoidError, ValueError):
    """A bad option of a humanoid demo (the CLI prints it on one line and exits with status 2)."""


class IKError(HumanoidError):
    """The whole-body inverse kinematics found no solution or did not reach a pose."""


class ModelError(HumanoidError):
    """The robot model could not be built (URDF, meshes, MuJoCo compilation)."""


__all__ = ["HumanoidError", "HumanoidOptionError", "IKError", "ModelError"]
