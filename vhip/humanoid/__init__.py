"""Whole-body balance of the JVRC-1 humanoid with vhip (layer above control; needs the ``humanoid`` extra).

* :mod:`~vhip.humanoid.kinematic`: the point-mass stabilizer tracked by whole-body IK (pink);
* :mod:`~vhip.humanoid.stepping_demo`: the point-mass stepping controller (one step) tracked
  the same way;
* :mod:`~vhip.humanoid.physics`: JVRC-1 in MuJoCo, balanced through a whole-body
  inverse-dynamics QP, pushes, push-limit study;
* :mod:`~vhip.humanoid.render_video`, :mod:`~vhip.humanoid.render_html`: offscreen
  video and a self-contained HTML player;
* :mod:`~vhip.humanoid.command`: ``vhip humanoid`` (:func:`add_arguments`, :func:`run`).

Importing this package is light: Pinocchio, pink, qpsolvers and MuJoCo are
imported inside the functions that use them (``pip install "vhip[humanoid]"``).
"""

from __future__ import annotations

import importlib
from typing import Any

#: public name -> module that defines it (loaded on first use)
_EXPORTS: dict[str, str] = {
    "HumanoidError": "vhip.humanoid.errors",
    "HumanoidOptionError": "vhip.humanoid.errors",
    "IKError": "vhip.humanoid.errors",
    "ModelError": "vhip.humanoid.errors",
    "Robot": "vhip.humanoid.robot",
    "load_robot": "vhip.humanoid.robot",
    "SOLE_HALF_SIZES": "vhip.humanoid.robot",
    "SOLE_OFFSET": "vhip.humanoid.robot",
    "STANCE_SOLE": "vhip.humanoid.ik",
    "FREE_SOLE": "vhip.humanoid.ik",
    "HumanoidScenario": "vhip.humanoid.scenario",
    "build_scenario": "vhip.humanoid.scenario",
    "TARGET_HEIGHT": "vhip.humanoid.scenario",
    "HumanoidTrajectory": "vhip.humanoid.kinematic",
    "track": "vhip.humanoid.kinematic",
    "DURATION": "vhip.humanoid.kinematic",
    "run_humanoid_push": "vhip.humanoid.kinematic_run",
    "StepTrajectory": "vhip.humanoid.stepping_demo",
    "track_step": "vhip.humanoid.stepping_demo",
    "run_humanoid_step": "vhip.humanoid.stepping_demo",
    "format_metrics": "vhip.humanoid.kinematic_run",
    "add_arguments": "vhip.humanoid.command",
    "run": "vhip.humanoid.command",
    "main": "vhip.humanoid.command",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'vhip.humanoid' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__
