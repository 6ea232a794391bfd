"""Names and bounds of the physics options (no heavy import: the CLI checks them before any work)."""

SUPPORTS = ("one", "two")
CONTROLLERS = ("vhip", "dcm")
SCENARIOS = ("flat", "tilted")
#: Where the plan's limits come from: the robot's actuators, or the paper's point mass (whole sole).
PLAN_LIMITS = ("actuation", "sole")
#: Largest push accepted [m/s] (beyond, no humanoid recovers without stepping).
MAX_PUSH = 3.0
#: Largest torque limit accepted [N m].
MAX_TORQUE = 1000.0

__all__ = ["CONTROLLERS", "MAX_PUSH", "MAX_TORQUE", "PLAN_LIMITS", "SCENARIOS", "SUPPORTS"]
