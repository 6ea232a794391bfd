r"""Capturability analysis: viability bounds and exact capturability verdicts.

* :func:`z_crit` is Koolen et al.'s viability proxy (Eq. 22): with a fixed CoP
  and :math:`\lambda \geq 0` a 2D state is viable iff :math:`z_{crit} \geq 0`.
* :func:`viability_bounds` gives Eqs. (23)-(24): with :math:`\lambda \in
  [\lambda_{\min}, \lambda_{\max}]` and a fixed CoP, a 2D state with
  :math:`\omega_i = -\dot{x}/x` is viable iff :math:`\omega_i^2 \in
  [\lambda_{\min}, \lambda_{\max}]` and the bounds enclose :math:`\dot{z}_i +
  \omega_i z_i`. They are the continuous-time limit (free final height) of the
  discretised problem.
* :func:`is_capturable` decides exactly whether the discretised capture
  problem of a 2D or 3D state is feasible (the dedicated solver's verdict,
  without optimising).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from .. import _validation as check
from ..control.base import Controller
from ..exceptions import NoSolutionFound, ProblemError, StateError
from ..problem.capture_problem import CaptureProblem
from ..problem.polytope import verdict
from ..problem.status import Code


def z_crit(z: float, zd: float, omega: float, gravity: float) -> float:
    r"""Viability proxy (22) :math:`z + \dot{z}/\omega - g / (2 \omega^2)` [m]."""
    return z + zd / omega - gravity / (2.0 * omega * omega)


def viability_bounds(
    omega: float, lambda_min: float, lambda_max: float, gravity: float
) -> tuple[float, float]:
    r"""Bounds of Eqs. (24) and (23) on :math:`\dot{z}_i + \omega_i z_i` [m/s].

    Returns ``(low, high)``; the state is viable iff ``low <= zd + omega z <=
    high``. Requires :math:`\omega^2 \in [\lambda_{\min}, \lambda_{\max}]`
    (otherwise returns an empty interval ``(inf, -inf)``).
    """
    w2 = omega * omega
    if not (lambda_min <= w2 <= lambda_max):
        return math.inf, -math.inf
    spread = lambda_max - lambda_min
    high = gravity / lambda_max * (omega + math.sqrt(spread / lambda_min) * math.sqrt(lambda_max - w2))
    low = gravity / lambda_min * (omega - math.sqrt(spread / lambda_max) * math.sqrt(w2 - lambda_min))
    return low, high


def is_viable_2d(
    x: float, xd: float, z: float, zd: float, lambda_min: float, lambda_max: float, gravity: float
) -> bool:
    """Closed-form viability (23)-(24) of a sagittal state with the CoP fixed at the origin.

    ``x < 0`` is the CoM position relative to the CoP along the direction of motion [m].
    """
    if not (x < 0.0 and xd > 0.0):
        return False
    omega = -xd / x
    low, high = viability_bounds(omega, lambda_min, lambda_max, gravity)
    return low <= zd + omega * z <= high


def problem_is_feasible(problem: CaptureProblem) -> bool:
    """Exact feasibility of a capture problem (no optimisation): the dedicated solver's verdict."""
    if not isinstance(problem, CaptureProblem):
        raise ProblemError("problem", problem, "must be a vhip.CaptureProblem")
    lo, hi = problem.row_bounds()
    n = problem.nb_steps
    g = problem.gravity
    code = verdict(
        np.ascontiguousarray(problem.delta),
        lo,
        hi,
        problem.init_zbar / g,
        problem.init_zbar_deriv / g,
        np.empty(n + 1),
        np.empty(n + 1),
    )
    return code == Code.FEASIBLE_VERDICT


def is_capturable(controller: Controller, com: ArrayLike, comd: ArrayLike) -> bool:
    """Whether a controller's capture problem for a state is feasible.

    Works with :class:`vhip.control.Stabilizer2D` and ``Stabilizer3D``:
    the state is capturable by that controller's model (2D: CoP fixed at the
    contact point; 3D: power-law CoP of gain k) iff its discretised problem
    is feasible, which the dedicated solver decides exactly. States the
    controller cannot act on (not planar in 2D...) are not capturable.

    Raises:
        ProblemError: ``controller`` is not a :class:`vhip.control.Controller`.
        StateError: ``com`` or ``comd`` is not a finite 3-vector (bad input is
            an error, not an uncapturable state).
    """
    if not isinstance(controller, Controller):
        raise ProblemError("controller", controller, "must be a vhip.control.Controller")
    com, comd = check.vector3("com", com), check.vector3("comd", comd)
    try:
        controller.compute(com, comd)
    except (NoSolutionFound, StateError):
        return False
    return True


def physical_limit_2d(
    speed: float,
    distance: float,
    half_length: float,
    height: float,
    lambda_min: float,
    lambda_max: float,
    gravity: float,
    vertical_speed: float = 0.0,
    samples: int = 241,
    friction: float | None = None,
) -> bool:
    r"""Whether some CoP held fixed on the foot's sagittal segment can stop the CoM, Eqs. (23)-(24).

    The CoM is ``distance`` [m] behind the contact point along the direction of
    motion, moving at ``speed`` [m/s] towards it; the CoP may be held anywhere
    in ``[distance - half_length, distance + half_length]`` ahead of the CoM
    (pass the half-length minus a CoP margin to keep one). The final height is
    free (continuous-time bounds). With ``friction``, the CoP must also give an
    initial force within the cone (flat foot: ``p / height <= mu``); that is
    necessary only, so the result is an upper bound on what any controller can
    stop under friction.
    """
    for p in np.linspace(distance - half_length, distance + half_length, samples):
        if friction is not None and p > friction * height:
            continue
        if p > 0 and is_viable_2d(-p, speed, height, vertical_speed, lambda_min, lambda_max, gravity):
            return True
    return False
