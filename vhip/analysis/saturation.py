r"""The saturation behaviour of Fig. 2: CoM paths for a sweep of the CoM-to-contact distance :math:`d`.

The CoM starts at the target height, a horizontal distance :math:`d` [m]
behind the contact point, moving towards it at a fixed speed. For middle
distances the 3D stabilizer stops it with CoP variations alone and the CoM
stays at its height, as a LIPM would; closer (less room to brake) the CoP
saturates on the front edge and the CoM rises for extra braking; further
(the CoM must be pulled in) the CoP saturates on the back edge and the CoM
lowers. Each run is a closed loop of :func:`vhip.simulation.simulate`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..control.stabilizer3d import Stabilizer3D
from ..exceptions import NoSolutionFound, ProblemError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..simulation.result import SimulationResult
from ..simulation.simulate import simulate

#: Sagittal foothold of the figure: 0.24 m x 0.12 m sole pitched by -0.2 rad, at the origin.
FOOTHOLD_PITCH = -0.2  # [rad]
DISTANCES = tuple(np.round(np.arange(0.175, 0.401, 0.025), 3))  # [m]


class SaturationRun(NamedTuple):
    """One distance of the sweep."""

    distance: float  #: horizontal CoM-to-contact distance d [m]
    initial_cop: NDArray[np.float64] | None  #: CoP of the first cycle [m] (None: not capturable)
    result: SimulationResult | None  #: the closed-loop run (None: not capturable)
    failure: str | None  #: why the first cycle has no plan (None: it has one)


def default_foothold(half_sizes: tuple[float, float] = (0.12, 0.06)) -> Contact:
    """The figure's foothold: at the origin, pitched by :data:`FOOTHOLD_PITCH` (n leans backwards)."""
    return Contact.from_rpy([0.0, 0.0, 0.0], rpy=[0.0, FOOTHOLD_PITCH, 0.0], half_sizes=half_sizes)


def saturation_sweep(
    distances: ArrayLike = DISTANCES,
    speed: float = 1.0,
    contact: Contact | None = None,
    target_height: float = 0.8,
    lambda_bounds: Sequence[float] | None = None,
    cop_gain: float | str = "adaptive",
    dt: float = 0.01,
    duration: float = 3.0,
    gravity: float = DEFAULT_GRAVITY,
) -> list[SaturationRun]:
    r"""Closed-loop runs from :math:`\mathbf{c} = \mathbf{r} - d\,\mathbf{e}_x + \bar{z}_f \mathbf{e}_z`.

    Args:
        distances: Horizontal distances :math:`d` [m] from the CoM to the contact point (> 0).
        speed: Initial CoM speed towards the contact [m/s] (horizontal).
        contact: The foothold (default :func:`default_foothold`); the CoM
            approaches it along the world x axis.
        target_height: :math:`\bar{z}_f` [m].
        lambda_bounds: :math:`(\lambda_{\min}, \lambda_{\max})` [s^-2] (default 0.1 g, 2 g).
        cop_gain: The stabilizer's CoP gain (default adaptive; 2.0 is the paper's).
        dt: Control period [s].
        duration: Simulated time per run [s].
        gravity: Gravity [m s^-2].

    Returns:
        One :class:`SaturationRun` per distance, in order.
    """
    ds = check.real_array("distances", distances).reshape(-1)
    if ds.size == 0 or not np.all(np.isfinite(ds)) or np.any(ds <= 0.0):
        raise ProblemError("distances", distances, "must be a non-empty list of distances > 0 [m]")
    speed = check.real("speed", speed, low=0.0, unit="m/s")
    contact = default_foothold() if contact is None else contact
    g = check.positive("gravity", gravity, unit="m/s^2")
    lmin, lmax = (0.1 * g, 2.0 * g) if lambda_bounds is None else lambda_bounds
    runs = []
    for d in ds:
        ctrl = Stabilizer3D(contact, target_height, lmin, lmax, cop_gain=cop_gain, cop_margin=0.0, gravity=g)
        com = contact.position + np.array([-d, 0.0, target_height])
        comd = np.array([speed, 0.0, 0.0])
        try:
            first = ctrl.compute(com, comd)
        except NoSolutionFound as exc:
            runs.append(SaturationRun(float(d), None, None, exc.solution.status.value))
            continue
        result = simulate(ctrl, com, comd, dt=dt, duration=duration)
        runs.append(SaturationRun(float(d), np.array(first.cop), result, None))
    return runs


__all__ = ["DISTANCES", "FOOTHOLD_PITCH", "SaturationRun", "default_foothold", "saturation_sweep"]
