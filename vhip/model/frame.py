r"""The frame of Fig. 1 and the quantities expressed in it, each written once.

Compiled (numba) functions, callable from Python and from other kernels:

* :func:`height_above_surface`: :math:`\bar{z} = (\mathbf{c} \cdot
  \mathbf{n}) / (\mathbf{e}_z \cdot \mathbf{n})`, Eq. (7), and likewise its rate;
* :func:`horizontal_axis`: :math:`\mathbf{e}_x`, the horizontal unit vector
  from the CoM towards the contact point :math:`\mathbf{r}_f` (reading notes:
  along the horizontal velocity when the CoM is right above :math:`\mathbf{r}_f`);
* :func:`to_frame` / :func:`from_frame`: horizontal coordinates in
  :math:`(\mathbf{e}_x, \mathbf{e}_y)`, with :math:`\mathbf{e}_y =
  \mathbf{e}_z \times \mathbf{e}_x`;
* :func:`lift_onto_plane`: the vertical offset that puts a horizontal CoP
  offset on the (tilted) contact plane;
* :func:`omega_bounds`: the bounds on :math:`\omega_i` of Eq. (43);
* :func:`friction_omega_bounds`: those that keep the initial contact force in
  the friction cone;
* :func:`is_at_rest`: the rest test of the stabilizers.

Positions are relative to the contact point :math:`\mathbf{r}_f` (the
frame's origin); ``n`` is the unit contact normal in the world frame.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit, jit_leaf, warmup

EMPTY_OMEGA_FACTOR = 2.0
r"""An omega range made empty by a row with a zero factor and a positive right-hand side is
returned as :math:`[2 \omega_{cap}, \omega_{cap}]`: the lower bound beyond the cap."""


@jit_leaf
def height_above_surface(rx: float, ry: float, rz: float, nx: float, ny: float, nz: float) -> float:
    r"""Eq. (7): :math:`\bar{z} = (\mathbf{r} \cdot \mathbf{n}) / n_z` [m] (``r`` from the contact point).

    The same formula gives :math:`\dot{\bar{z}}` [m/s] from the CoM velocity.
    """
    return (rx * nx + ry * ny + rz * nz) / nz


@jit_leaf
def friction_ratio(fx: float, fy: float, fz: float, nx: float, ny: float, nz: float) -> float:
    r"""Friction coefficient a contact force needs: :math:`\|\mathbf{f}_t\| / f_n` [-], ``inf`` when it pulls.

    :math:`f_n = \mathbf{f} \cdot \mathbf{n}` and :math:`\|\mathbf{f}_t\|^2 = \|\mathbf{f}\|^2 - f_n^2`
    (unit normal); any positive multiple of the force gives the same ratio, e.g. :math:`\mathbf{c} -
    \mathbf{r}` for the VHIP's :math:`m \lambda (\mathbf{c} - \mathbf{r})`.
    """
    normal = fx * nx + fy * ny + fz * nz
    if not normal > 0.0:
        return math.inf
    return math.sqrt(max(fx * fx + fy * fy + fz * fz - normal * normal, 0.0)) / normal


@jit_leaf
def horizontal_axis(rx: float, ry: float, vx: float, vy: float, tolerance: float) -> tuple[float, float]:
    r"""Components (x, y) of :math:`\mathbf{e}_x` in the world frame.

    Args:
        rx, ry: Horizontal CoM position relative to the contact point [m].
        vx, vy: Horizontal CoM velocity [m/s].
        tolerance: Horizontal distance [m] under which the CoM counts as
            right above the contact point; :math:`\mathbf{e}_x` is then along
            the horizontal velocity (Problem 2 is invariant by rotation about
            :math:`\mathbf{e}_z`), or the world x-axis when it is zero too.
    """
    dist = math.hypot(rx, ry)
    if dist > tolerance:
        return -rx / dist, -ry / dist
    speed = math.hypot(vx, vy)
    if speed > 0.0:
        return vx / speed, vy / speed
    return 1.0, 0.0


@jit_leaf
def to_frame(ex0: float, ex1: float, ux: float, uy: float) -> tuple[float, float]:
    r"""Coordinates :math:`(\mathbf{u} \cdot \mathbf{e}_x, \mathbf{u} \cdot \mathbf{e}_y)` of a vector."""
    return ux * ex0 + uy * ex1, -ux * ex1 + uy * ex0


@jit_leaf
def from_frame(ex0: float, ex1: float, px: float, py: float) -> tuple[float, float]:
    r"""World components (x, y) of :math:`p_x \mathbf{e}_x + p_y \mathbf{e}_y`."""
    return px * ex0 - py * ex1, px * ex1 + py * ex0


@jit_leaf
def lift_onto_plane(hx: float, hy: float, nx: float, ny: float, nz: float) -> float:
    r"""Height [m] that puts the horizontal offset :math:`(h_x, h_y)` from the contact point on its plane.

    :math:`h_z = -(h_x n_x + h_y n_y) / n_z`, so that :math:`(h_x, h_y, h_z) \cdot \mathbf{n} = 0`.
    """
    return -(hx * nx + hy * ny) / nz


@jit_leaf
def tighten_omega_range(
    factor: float, rhs: float, w_min: float, w_max: float, cap: float
) -> tuple[float, float]:
    r"""Apply one inequality :math:`a\, \omega_i \geq d` to the range :math:`[\omega_{\min}, \omega_{\max}]`.

    A positive factor gives a lower bound, a negative one an upper bound; a
    zero factor gives no bound but empties the range when :math:`d > 0`
    (see :data:`EMPTY_OMEGA_FACTOR`).
    """
    if factor > 0.0:
        w_min = max(w_min, rhs / factor)
    elif factor < 0.0:
        w_max = min(w_max, rhs / factor)
    elif rhs > 0.0:
        w_min = max(w_min, EMPTY_OMEGA_FACTOR * cap)
    return w_min, w_max


@jit_leaf
def omega_bounds(
    A: np.ndarray,
    b: np.ndarray,
    ex0: float,
    ex1: float,
    cx: float,
    cy: float,
    vx: float,
    vy: float,
    gain: float,
    cap: float,
) -> tuple[float, float]:
    r"""Bounds on :math:`\omega_i` from Eq. (43), one row per polygon edge.

    Each row :math:`(\mathbf{b}/k - A \bar{\mathbf{c}}_i)_r\, \omega_i \geq (A
    \dot{\bar{\mathbf{c}}}_i)_r` (the CoP strategy (42) keeps the initial CoP
    :math:`k (\bar{\mathbf{c}}_i + \dot{\bar{\mathbf{c}}}_i / \omega_i)` in the
    polygon) bounds :math:`\omega_i` from below (positive factor) or above
    (negative factor), see :func:`tighten_omega_range`.

    Args:
        A: Polygon rows in world-horizontal CoP coordinates (k x 2), the
            vertical projection of the contact polygon (``Contact.horizontal_halfspace()``).
        b: Right-hand sides [m] (already reduced by any CoP margin).
        ex0, ex1: :math:`\mathbf{e}_x` in the world frame.
        cx, cy: :math:`\bar{\mathbf{c}}_i` in the frame [m].
        vx, vy: :math:`\dot{\bar{\mathbf{c}}}_i` in the frame [m/s].
        gain: CoP gain :math:`k > 0` of Eq. (42) (k = 1: the CoP held at the capture point).
        cap: Upper bound before the rows [s^-1], :math:`\sqrt{\lambda_{\max}}`.

    Returns:
        ``(omega_min, omega_max)`` [s^-1]; empty when ``omega_min > omega_max``
        (a negative upper bound is returned as 0).
    """
    w_min = 0.0
    w_max = cap
    for r in range(A.shape[0]):
        ax, ay = to_frame(ex0, ex1, A[r, 0], A[r, 1])
        w_min, w_max = tighten_omega_range(
            b[r] / gain - (ax * cx + ay * cy), ax * vx + ay * vy, w_min, w_max, cap
        )
    return w_min, max(w_max, 0.0)


@jit_leaf
def friction_omega_bounds(
    ax: float,
    ay: float,
    az: float,
    bx: float,
    by: float,
    bz: float,
    nx: float,
    ny: float,
    nz: float,
    normal: float,
    friction: float,
    w_min: float,
    w_max: float,
    cap: float,
) -> tuple[float, float]:
    r"""Tighten the :math:`\omega_i` range so that the initial contact force lies in the friction cone.

    The force :math:`m \lambda (\mathbf{c} - \mathbf{r})` is along :math:`\mathbf{c} - \mathbf{r}
    = \mathbf{a} + \mathbf{b} / \omega_i`, affine in :math:`1 / \omega_i` since the CoP of the
    strategy (48) is :math:`k (\bar{\mathbf{c}}_i + \dot{\bar{\mathbf{c}}}_i / \omega_i)` lifted
    onto the plane. Its normal part :math:`\mathbf{n} \cdot (\mathbf{c} - \mathbf{r}) = n_z
    \bar{z}_i` does not depend on the CoP (on the plane). The exact (circular) cone
    :math:`\|T(\mathbf{a}) + w T(\mathbf{b})\| \leq \mu n_z \bar{z}_i`, with :math:`T` the
    tangential projection and :math:`w = 1 / \omega_i`, is a quadratic inequality in
    :math:`w`: an interval :math:`[w_1, w_2]`, i.e. :math:`\omega_i \in [1 / w_2, 1 / w_1]`.

    Args:
        ax, ay, az: :math:`\mathbf{a} = \mathbf{c}_i - \mathbf{r}_f - k\, \mathrm{lift}(\bar{\mathbf{c}})`.
        bx, by, bz: :math:`\mathbf{b} = -k\, \mathrm{lift}(\dot{\bar{\mathbf{c}}}_i)` [m/s].
        nx, ny, nz: Unit contact normal.
        normal: :math:`\mathbf{n} \cdot (\mathbf{c}_i - \mathbf{r}_f)` [m] (> 0).
        friction: Friction coefficient :math:`\mu > 0` (``inf``: no constraint).
        w_min, w_max: Range to tighten [s^-1].
        cap: :math:`\sqrt{\lambda_{\max}}` [s^-1] (empty ranges: :data:`EMPTY_OMEGA_FACTOR`).
    """
    if not friction < math.inf:
        return w_min, w_max
    ta = ax * nx + ay * ny + az * nz
    tb = bx * nx + by * ny + bz * nz
    ax, ay, az = ax - ta * nx, ay - ta * ny, az - ta * nz  # tangential parts
    bx, by, bz = bx - tb * nx, by - tb * ny, bz - tb * nz
    aa = ax * ax + ay * ay + az * az
    ab = ax * bx + ay * by + az * bz
    bb = bx * bx + by * by + bz * bz
    slack = aa - (friction * normal) ** 2
    if bb <= 1e-300:
        return (w_min, w_max) if slack <= 0.0 else (max(w_min, EMPTY_OMEGA_FACTOR * cap), w_max)
    disc = ab * ab - bb * slack
    if disc < 0.0:
        return max(w_min, EMPTY_OMEGA_FACTOR * cap), w_max
    root = math.sqrt(disc)
    w_lo = (-ab - root) / bb
    w_hi = (-ab + root) / bb
    if not w_hi > 0.0:
        return max(w_min, EMPTY_OMEGA_FACTOR * cap), w_max
    w_min = max(w_min, 1.0 / w_hi)
    if w_lo > 0.0:
        w_max = min(w_max, 1.0 / w_lo)
    return w_min, w_max


@jit_leaf
def strategy_omega_bounds(
    A: np.ndarray,
    b: np.ndarray,
    nx: float,
    ny: float,
    nz: float,
    ex0: float,
    ex1: float,
    rx: float,
    ry: float,
    rz: float,
    cx: float,
    cy: float,
    vx: float,
    vy: float,
    zbar: float,
    gain: float,
    friction: float,
    cap: float,
) -> tuple[float, float]:
    r"""The :math:`\omega_i` range of the CoP strategy of gain k: Eq. (43), then the friction cone.

    Args:
        A, b: Polygon rows (world-horizontal) and right-hand sides [m] (:func:`omega_bounds`).
        nx, ny, nz: Unit contact normal.
        ex0, ex1: :math:`\mathbf{e}_x`.
        rx, ry, rz: CoM relative to the contact point [m] (world frame).
        cx, cy: :math:`\bar{\mathbf{c}}_i` in the frame [m].
        vx, vy: :math:`\dot{\bar{\mathbf{c}}}_i` in the frame [m/s].
        zbar: :math:`\bar{z}_i` [m].
        gain: CoP gain k.
        friction: Friction coefficient (``inf``: none).
        cap: :math:`\sqrt{\lambda_{\max}}` [s^-1].
    """
    w_min, w_max = omega_bounds(A, b, ex0, ex1, cx, cy, vx, vy, gain, cap)
    if not friction < math.inf:
        return w_min, w_max
    hx, hy = from_frame(ex0, ex1, gain * cx, gain * cy)  # k lift(cbar): the part of the CoP without 1 / omega
    ux, uy = from_frame(ex0, ex1, gain * vx, gain * vy)  # k lift(cbar_dot): the part along 1 / omega
    hz = lift_onto_plane(hx, hy, nx, ny, nz)
    uz = lift_onto_plane(ux, uy, nx, ny, nz)
    return friction_omega_bounds(
        rx - hx, ry - hy, rz - hz, -ux, -uy, -uz, nx, ny, nz, nz * zbar, friction, w_min, w_max, cap
    )


@jit
def is_at_rest(
    rx: float, ry: float, rz: float, vx: float, vy: float, vz: float, z_low: float, z_high: float, tol: float
) -> bool:
    """Whether the CoM is at rest: above the contact point, at a target height, not moving (within ``tol``).

    Args:
        rx, ry, rz: CoM relative to the contact point [m].
        vx, vy, vz: CoM velocity [m/s].
        z_low, z_high: Target height range [m] (equal for a fixed height).
        tol: Distance [m] and speed [m/s] tolerance.
    """
    return (
        math.hypot(rx, ry) <= tol
        and z_low - tol <= rz <= z_high + tol
        and math.sqrt(vx * vx + vy * vy + vz * vz) <= tol
    )


@warmup("frame of Fig. 1")
def _warmup() -> None:
    A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    b = np.full(4, 0.1)
    height_above_surface(0.1, 0.0, 0.8, 0.0, 0.0, 1.0)
    horizontal_axis(0.1, 0.0, 0.0, 0.0, 1e-6)
    to_frame(1.0, 0.0, 0.1, 0.2)
    from_frame(1.0, 0.0, 0.1, 0.2)
    lift_onto_plane(0.1, 0.0, 0.0, 0.0, 1.0)
    omega_bounds(A, b, 1.0, 0.0, -0.3, 0.0, 1.0, 0.0, 2.0, 4.4)
    strategy_omega_bounds(
        A, b, 0.0, 0.0, 1.0, 1.0, 0.0, -0.3, 0.0, 0.8, -0.3, 0.0, 1.0, 0.0, 0.8, 2.0, 0.7, 4.4
    )
    is_at_rest(0.0, 0.0, 0.8, 0.0, 0.0, 0.0, 0.8, 0.8, 1e-6)


__all__ = [
    "EMPTY_OMEGA_FACTOR",
    "friction_omega_bounds",
    "friction_ratio",
    "from_frame",
    "height_above_surface",
    "horizontal_axis",
    "is_at_rest",
    "lift_onto_plane",
    "omega_bounds",
    "strategy_omega_bounds",
    "tighten_omega_range",
    "to_frame",
]
