"""One control cycle of the pendulum, integrated exactly: held stiffness, CoP segments, pushes."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ..model.pendulum import integrate_unchecked


def integrate_cycle(
    com: NDArray[np.float64],
    comd: NDArray[np.float64],
    segments: Sequence[tuple[float, NDArray[np.float64]]],
    lambda_i: float,
    pushes: Sequence[tuple[float, Sequence[float]]],
    duration: float,
    gravity: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    r"""CoM [m], velocity [m/s] and CoP [m] ``duration`` [s] into a control cycle.

    The stiffness :math:`\lambda_i` [s^-2] is held over the cycle; the CoP is
    ``segments[k][1]`` from ``segments[k][0]`` [s] after the cycle's start (the
    first segment starts at 0; a second one is a touchdown within the cycle);
    ``pushes`` are ``(offset [s], velocity change [m/s])`` impulses, applied at
    their offsets. Between events the pendulum is integrated in closed form
    (:func:`vhip.integrate`). Used by :func:`vhip.simulate` (whole cycles) and
    :meth:`vhip.simulation.SimulationResult.states_at` (any time within one).
    """
    events = [(offset, None, np.asarray(dv, dtype=float)) for offset, dv in pushes if offset < duration]
    events += [(start, cop, None) for start, cop in segments[1:] if start < duration]
    events.sort(key=lambda event: event[0])
    c, v = com, comd
    now, cop = 0.0, segments[0][1]
    for offset, new_cop, dv in events:
        c, v = integrate_unchecked(c, v, cop, lambda_i, offset - now, gravity)
        now = offset
        if dv is not None:
            v = v + dv
        else:
            cop = new_cop
    c, v = integrate_unchecked(c, v, cop, lambda_i, duration - now, gravity)
    return c, v, cop


__all__ = ["integrate_cycle"]
