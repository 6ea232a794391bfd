"""Stepping: exact one-step capture of the VHIP, foothold choice and walking (issue 13).

* :mod:`vhip.stepping.model`: the one-step model of Caron, Escande, Lanari and
  Mallein (T-RO 2019) and its geometry (hull rows, height change);
* :func:`one_step_capturable` (exact verdicts, compiled, batched in
  :func:`vhip.stepping.capturable.one_step_codes`);
* :func:`plan_step` / :class:`StepPlan`: foothold choice and the plan;
* :class:`StepStabilizer`: balance in place, else step; walks contact sequences;
* :mod:`vhip.stepping.maps`: foothold maps; :mod:`vhip.stepping.staircases`: the
  capture-walkgen staircases.
"""

from __future__ import annotations

from .capturable import one_step_capturable, one_step_codes
from .controller import NoStepFound, StepStabilizer
from .maps import FootholdGrid, FootholdMap, foothold_map
from .plan import StepPlan, StepStatus, plan_step

__all__ = [
    "FootholdGrid",
    "FootholdMap",
    "NoStepFound",
    "StepPlan",
    "StepStabilizer",
    "StepStatus",
    "foothold_map",
    "one_step_capturable",
    "one_step_codes",
    "plan_step",
]
