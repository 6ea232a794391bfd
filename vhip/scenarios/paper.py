"""The paper's push-recovery scenario (Section V), as a default for the CLI.

HRP-4-like point mass (38 kg) at 0.8 m, stiffness in [0.1 g, 2 g], CoP gain
k = 2, rectangular foot of half-sizes 0.12 m x 0.06 m on a tilted foothold.
The initial velocity, about 1.4 m/s, is given in the frame of Fig. 1 as
1.3 e_x + 0.2 e_y + 0.5 e_z [m/s]. The foothold (0.35 m ahead, 0.5 rad to the
right, rolled and pitched by -0.3 rad, yawed by 0.8 rad) is one for which
this state is capturable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact, rotation_from_rpy
from ..model.frame import horizontal_axis

MASS = 38.0  # [kg]
TARGET_HEIGHT = 0.8  # [m]
FOOT = (0.12, 0.06)  # [m] half-length, half-width
CONTACT_POSITION = (0.35 * math.cos(-0.5), 0.35 * math.sin(-0.5), 0.0)  # [m]
CONTACT_RPY = (-0.3, -0.3, 0.8)  # [rad]
VELOCITY = (1.3, 0.2, 0.5)  # [m/s] along e_x, e_y, e_z of Fig. 1


@dataclass
class Scenario:
    """Initial state, contact and limits of a push-recovery run."""

    contact: Contact
    com: NDArray[np.float64]
    comd: NDArray[np.float64]
    target_height: float = TARGET_HEIGHT
    mass: float = MASS
    gravity: float = DEFAULT_GRAVITY
    lambda_bounds: tuple[float, float] = field(default=(0.0, 0.0))

    def __post_init__(self) -> None:
        if self.lambda_bounds == (0.0, 0.0):
            self.lambda_bounds = (0.1 * self.gravity, 2.0 * self.gravity)


def sagittal_frame(com: NDArray[np.float64], contact_point: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rows e_x, e_y, e_z of the frame of Fig. 1 (e_x from the CoM towards the contact)."""
    rel = np.asarray(com, dtype=float) - np.asarray(contact_point, dtype=float)
    ex0, ex1 = horizontal_axis(rel[0], rel[1], 0.0, 0.0, 0.0)
    return np.array([[ex0, ex1, 0.0], [-ex1, ex0, 0.0], [0.0, 0.0, 1.0]])


def push_recovery(
    contact_position: tuple[float, float, float] = CONTACT_POSITION,
    contact_rpy: tuple[float, float, float] = CONTACT_RPY,
    velocity: tuple[float, float, float] = VELOCITY,
    target_height: float = TARGET_HEIGHT,
    foot: tuple[float, float] = FOOT,
    gravity: float = DEFAULT_GRAVITY,
) -> Scenario:
    """The default scenario; ``velocity`` is expressed in the frame of Fig. 1."""
    contact = Contact(contact_position, rotation_from_rpy(*contact_rpy), half_sizes=foot)
    com = np.array([0.0, 0.0, target_height])
    frame = sagittal_frame(com, contact.position)
    comd = np.asarray(velocity, dtype=float) @ frame
    return Scenario(contact, com, comd, target_height=target_height, gravity=gravity)
