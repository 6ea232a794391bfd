r"""Random initial states of the paper's benchmark (Section V).

Following the paper's benchmark: the contact is placed at
:math:`U([0, 0.3]^2)` on the ground with roll, pitch and yaw in
:math:`U([0, 0.3]^3)` [rad]; the CoM starts at the rest height above the
origin; its vertical velocity is :math:`0.5\,U` [m/s] and its sagittal
velocity (towards the contact) is chosen so that the 2D viability proxy
(22) :math:`z_{crit} = z + \dot{z} / \omega - g / (2 \omega^2)`, with
:math:`\omega = -\dot{x} / x`, equals :math:`z_f / 2 + 0.1\,U`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ProblemError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact, rotation_from_rpy
from ..model.frame import horizontal_axis

FOOT_HALF_SIZES = (0.12, 0.06)  # [m], the paper's rectangular foot


@dataclass
class SampledState:
    """A contact and an initial CoM state."""

    contact: Contact
    com: NDArray[np.float64]
    comd: NDArray[np.float64]


def sagittal_speed(distance: float, height: float, zd: float, z_crit: float, gravity: float) -> float:
    r"""Speed towards the contact [m/s] that gives the viability proxy ``z_crit``.

    Solves :math:`(z - z_{crit}) \omega^2 + \dot{z} \omega - g / 2 = 0` for
    :math:`\omega > 0` and returns :math:`\omega d`.
    """
    gap = height - z_crit
    if gap <= 0:
        raise ProblemError("z_crit", z_crit, f"must be below the CoM height {height:g} m")
    omega = (-zd + math.sqrt(zd * zd + 2.0 * gravity * gap)) / (2.0 * gap)
    return omega * distance


def sample_state(
    rng: np.random.Generator,
    target_height: float = 0.8,
    contact_distance: float = 0.3,
    contact_rpy: float = 0.3,
    z_crit_spread: float = 0.1,
    max_vertical_speed: float = 0.5,
    foot: tuple[float, float] = FOOT_HALF_SIZES,
    gravity: float = DEFAULT_GRAVITY,
) -> SampledState:
    """Draw one initial state of the Section V benchmark."""
    position = np.array([*rng.uniform(0.0, contact_distance, 2), 0.0])
    rpy = rng.uniform(0.0, contact_rpy, 3)
    contact = Contact(position, rotation_from_rpy(*rpy), half_sizes=foot)
    com = np.array([0.0, 0.0, target_height])
    zd = max_vertical_speed * rng.uniform()
    z_crit = 0.5 * target_height + z_crit_spread * rng.uniform()
    rel = com - position
    distance = math.hypot(rel[0], rel[1])
    ex0, ex1 = horizontal_axis(rel[0], rel[1], 0.0, 0.0, 0.0)
    speed = sagittal_speed(distance, com[2] - position[2], zd, z_crit, gravity)
    comd = np.array([speed * ex0, speed * ex1, zd])
    return SampledState(contact, com, comd)
