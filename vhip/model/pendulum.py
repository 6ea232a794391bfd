r"""Variable-height inverted pendulum (VHIP) and its exact integration.

Equation of motion, Eq. (1):

.. math::

    \ddot{\mathbf{c}} = \lambda (\mathbf{c} - \mathbf{r}) + \mathbf{g},
    \qquad \mathbf{g} = -g \mathbf{e}_z

with :math:`\mathbf{c}` the CoM [m], :math:`\mathbf{r}` the CoP [m] and
:math:`\lambda \geq 0` the leg stiffness [s^-2]. For constant
:math:`\lambda` and :math:`\mathbf{r}` over a step of duration :math:`t`,
the solution is closed-form: with :math:`\omega = \sqrt{\lambda}`,
:math:`C(t) = (\cosh \omega t - 1) / \lambda` and
:math:`S(t) = \sinh(\omega t) / \omega`,

.. math::

    \mathbf{c}(t) &= \mathbf{c}_0 + \lambda C (\mathbf{c}_0 - \mathbf{r})
                   + C \mathbf{g} + S \dot{\mathbf{c}}_0 \\
    \dot{\mathbf{c}}(t) &= \lambda S (\mathbf{c}_0 - \mathbf{r}) + S \mathbf{g}
                   + (1 + \lambda C) \dot{\mathbf{c}}_0

which tends to the ballistic motion :math:`C = t^2/2`, :math:`S = t` as
:math:`\lambda \to 0` (series used for small :math:`\lambda t^2`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from .._jit import jit, warmup
from ..exceptions import StateError
from .constants import DEFAULT_GRAVITY


def com_acceleration(
    com: NDArray[np.float64], cop: NDArray[np.float64], lambda_: float, gravity: float
) -> NDArray[np.float64]:
    r"""CoM acceleration of Eq. (1), :math:`\lambda (\mathbf{c} - \mathbf{r}) + \mathbf{g}` [m s^-2].

    Args:
        com: CoM position [m].
        cop: CoP [m].
        lambda_: Stiffness [s^-2].
        gravity: Gravity :math:`g` [m s^-2].
    """
    acc = lambda_ * (np.asarray(com, dtype=float) - np.asarray(cop, dtype=float))
    acc[2] -= gravity
    return acc


@jit
def step_coefficients(lambda_: float, t: float) -> tuple[float, float]:
    r"""Closed-form coefficients :math:`C(t) = (\cosh \omega t - 1) / \lambda` [s^2], :math:`S(t)` [s].

    :math:`S(t) = \sinh(\omega t) / \omega`; :math:`\omega = \sqrt{\lambda}`.

    Args:
        lambda_: Constant stiffness :math:`\lambda \geq 0` [s^-2] (0: ballistic).
        t: Duration [s].
    """
    x = lambda_ * t * t
    if x < 1e-4:
        # Taylor series to O(x^4): relative error below 1e-18
        c = t * t * (0.5 + x * (1.0 / 24.0 + x * (1.0 / 720.0 + x / 40320.0)))
        s = t * (1.0 + x * (1.0 / 6.0 + x * (1.0 / 120.0 + x / 5040.0)))
        return c, s
    w = math.sqrt(lambda_)
    return (math.cosh(w * t) - 1.0) / lambda_, math.sinh(w * t) / w


@jit
def vertical_step(z: float, zd: float, lambda_: float, gravity: float, t: float) -> tuple[float, float]:
    r"""Exact motion :math:`\ddot{\bar{z}} = \lambda \bar{z} - g` over ``t`` [s] from (z [m], zd [m/s]).

    The projection of Eq. (1) on the contact normal (divided by :math:`n_z`): the
    height :math:`\bar{z}` above the contact surface (Eq. 7) moves like a 1-D
    pendulum whatever the CoP on the surface.
    """
    c, s = step_coefficients(lambda_, t)
    return z + lambda_ * c * z + s * zd - c * gravity, lambda_ * s * z + (
        1.0 + lambda_ * c
    ) * zd - s * gravity


def integrate_unchecked(
    com: NDArray[np.float64],
    comd: NDArray[np.float64],
    cop: NDArray[np.float64],
    lambda_: float,
    duration: float,
    gravity: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`integrate` on inputs the caller has already validated (float64 3-vectors, floats)."""
    c, s = step_coefficients(lambda_, duration)
    offset = com - cop
    new_com = com + lambda_ * c * offset + s * comd
    new_comd = lambda_ * s * offset + (1.0 + lambda_ * c) * comd
    new_com[2] -= c * gravity
    new_comd[2] -= s * gravity
    return new_com, new_comd


def integrate(
    com: ArrayLike,
    comd: ArrayLike,
    cop: ArrayLike,
    lambda_: float,
    duration: float,
    gravity: float = DEFAULT_GRAVITY,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Exact state after ``duration`` [s] with constant stiffness and CoP.

    Args:
        com: CoM position :math:`\mathbf{c}_0` [m] (any 3-vector: list, array, column).
        comd: CoM velocity :math:`\dot{\mathbf{c}}_0` [m/s].
        cop: CoP :math:`\mathbf{r}` [m].
        lambda_: Stiffness :math:`\lambda \geq 0` [s^-2]; 0 is ballistic.
        duration: Integration time [s], >= 0.
        gravity: Gravity :math:`g` [m s^-2].

    Returns:
        CoM position and velocity at the end of the step (new arrays).

    Raises:
        StateError: A state vector that is not a finite 3-vector, or a
            negative or non-finite stiffness.
        ProblemError: A negative or non-finite duration, or gravity <= 0.
    """
    c = check.vector3("com", com)
    v = check.vector3("comd", comd)
    r = check.vector3("cop", cop)
    lam = check.real("lambda_", lambda_, error=StateError, low=0.0, unit="s^-2")
    t = check.real("duration", duration, low=0.0, unit="s")
    g = check.positive("gravity", gravity, unit="m s^-2")
    try:
        new_com, new_comd = integrate_unchecked(c, v, r, lam, t, g)
    except OverflowError:
        new_com = new_comd = np.full(3, np.inf)
    if not (np.all(np.isfinite(new_com)) and np.all(np.isfinite(new_comd))):
        raise StateError(
            "lambda_",
            lambda_,
            f"the motion leaves floating-point range over {t:g} s (lambda t^2 = {lam * t * t:.3g})",
        )
    return new_com, new_comd


@dataclass
class InvertedPendulum:
    """State of the point-mass pendulum: CoM position [m] and velocity [m/s].

    Attributes:
        com: CoM position in the world frame [m].
        comd: CoM velocity in the world frame [m/s].
        gravity: Gravity [m s^-2].
    """

    com: NDArray[np.float64]
    comd: NDArray[np.float64]
    gravity: float = DEFAULT_GRAVITY

    def __post_init__(self) -> None:
        self.com = check.vector3("com", self.com)
        self.comd = check.vector3("comd", self.comd)
        self.gravity = check.positive("gravity", self.gravity, unit="m s^-2")

    def step(self, cop: ArrayLike, lambda_: float, duration: float) -> None:
        """Integrate exactly over ``duration`` [s] with constant CoP [m] and stiffness [s^-2]."""
        self.com, self.comd = integrate(self.com, self.comd, cop, lambda_, duration, self.gravity)

    def copy(self) -> InvertedPendulum:
        """Independent copy of the state."""
        return InvertedPendulum(self.com.copy(), self.comd.copy(), self.gravity)


def lip_capture_point(
    com: NDArray[np.float64], comd: NDArray[np.float64], height: float, gravity: float = DEFAULT_GRAVITY
) -> NDArray[np.float64]:
    r"""Capture point of the linear inverted pendulum at height ``height`` [m] above its ground [m].

    .. math::

        \boldsymbol{\xi} = \mathbf{c} + \dot{\mathbf{c}} / \omega, \qquad \omega = \sqrt{g / h}

    (the point where a constant-height pendulum comes to rest with its CoP held there), of the
    components given (pass x, y for the horizontal point). A guide for the VHIP, whose capturable
    set is larger; ``height <= 0`` gives the CoM itself.
    """
    c = np.asarray(com, dtype=float)
    if not height > 0.0:
        return c.copy()
    return c + np.asarray(comd, dtype=float) / math.sqrt(gravity / height)


__all__ = [
    "DEFAULT_GRAVITY",
    "InvertedPendulum",
    "com_acceleration",
    "integrate",
    "integrate_unchecked",
    "lip_capture_point",
    "step_coefficients",
    "vertical_step",
]


@warmup("pendulum")
def _warmup() -> None:
    step_coefficients(10.0, 0.03)
    step_coefficients(0.0, 0.03)
    vertical_step(0.8, 0.1, 12.0, 9.81, 0.03)
