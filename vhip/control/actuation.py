r"""Actuation-aware limits of the capture problem: plan only what the robot's motors can do.

The point-mass stabilizer plans a CoP :math:`\mathbf{r}` anywhere in the
contact polygon and a stiffness :math:`\lambda` anywhere in its bounds. A
robot with torque-limited joints cannot: at a normal force :math:`f_n` the
ankle, :math:`\tau_{\max}` away from its limit, holds the CoP within
:math:`\tau_{\max} / f_n` of the ankle's axis, and the legs' joints bound the
force :math:`m \lambda \|\mathbf{c} - \mathbf{r}\|` they transmit. This module
derives, in pure NumPy, from the geometry and torque limits the humanoid code
measures on its robot model:

* :func:`ankle_in_sole`: the ankle joint centre and axes in the sole frame;
* :func:`normal_force_bound`: the largest normal force the plan can ask for,
  :math:`f_{n,\max} = m \lambda_{\max} z_{\max}`;
* :func:`cop_region`: the sole polygon cut by the ankle-torque half-planes and
  shrunk by a safety margin, as a :class:`~vhip.model.Contact`;
* :func:`support_region`: the convex hull of such regions (two feet on flat ground);
* :func:`stiffness_bounds`: the stiffness bounds the leg joints can hold;
* :func:`actuation_limits`: all of it, for :class:`vhip.control.Stabilizer3D`;
* :func:`braking_fallback`: the action to take when no plan exists.

Torque about a unit joint axis :math:`\mathbf{u}` through :math:`\mathbf{a}` of
a contact force :math:`\mathbf{f} = f_n \mathbf{n} + \mathbf{f}_t` applied at
:math:`\mathbf{p}` (each equation once):

.. math::

    \tau = ((\mathbf{p} - \mathbf{a}) \times \mathbf{f}) \cdot \mathbf{u}
         = f_n (\mathbf{n} \times \mathbf{u}) \cdot (\mathbf{p} - \mathbf{a})
           + ((\mathbf{p} - \mathbf{a}) \times \mathbf{f}_t) \cdot \mathbf{u}

With :math:`\|\mathbf{f}_t\| \leq \mu_t f_n` the second term is at most
:math:`\mu_t f_n (a_z \|\mathbf{u}_h\| + |u_z| d_h)` (ankle height :math:`a_z`
above the sole, :math:`d_h` the largest horizontal distance from the ankle to
the sole's vertices), so :math:`|\tau| \leq \tau_{\max}` for every such force
when

.. math::

    |(\mathbf{n} \times \mathbf{u}) \cdot (\mathbf{p} - \mathbf{a})| \leq
    \tau_{\max} / f_{n,\max} - \mu_t (a_z \|\mathbf{u}_h\| + |u_z| d_h).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..exceptions import ProblemError
from ..model.contact import Contact
from ..model.pendulum import lip_capture_point
from ..model.polygon import clip_polygon, shrink
from .controls import Controls

#: Relative size under which a half-plane normal counts as zero (a vertical joint axis gives no CoP bound).
_TINY = 1e-9


class AnkleGeometry(NamedTuple):
    """The ankle joints of a foot, in its sole frame (x forward, z along the sole normal).

    Attributes:
        position: Centre of the ankle joints (where their axes meet) [m]; z > 0 above the sole.
        axes: Unit joint axes, k x 3.
        torque_limits: Torque limit of each joint [N m], k.
    """

    position: NDArray[np.float64]
    axes: NDArray[np.float64]
    torque_limits: NDArray[np.float64]


class ActuationLimits(NamedTuple):
    """Limits a stabilizer can plan within on a torque-limited robot.

    Attributes:
        cop_region: The polygon the CoP may use (sole(s) cut by the ankle torques, shrunk by the margin).
        lambda_min: Smallest stiffness [s^-2].
        lambda_max: Largest stiffness the legs can hold [s^-2].
        normal_force_max: Normal force bound the CoP region was derived for [N].
        cop_margin: Safety margin kept to the sole edges [m].
    """

    cop_region: Contact
    lambda_min: float
    lambda_max: float
    normal_force_max: float
    cop_margin: float


def ankle_in_sole(
    sole_position: ArrayLike,
    sole_rotation: ArrayLike,
    ankle_position: ArrayLike,
    ankle_axes: ArrayLike,
    torque_limits: ArrayLike,
) -> AnkleGeometry:
    """Express world-frame ankle data in the sole frame.

    Args:
        sole_position: Sole frame origin, world frame [m].
        sole_rotation: Sole frame axes (columns), world frame.
        ankle_position: Ankle joint centre, world frame [m].
        ankle_axes: Ankle joint axes (k x 3), world frame.
        torque_limits: Their torque limits [N m] (k).

    Raises:
        ProblemError: Bad shapes, non-unit axes, non-positive limits.
    """
    origin = check.vector("sole_position", sole_position, 3, error=ProblemError)
    R = check.array("sole_rotation", sole_rotation, (3, 3))
    ankle = check.vector("ankle_position", ankle_position, 3, error=ProblemError)
    axes = check.array("ankle_axes", ankle_axes, (None, 3))
    limits = check.array("torque_limits", torque_limits, (len(axes),))
    if np.any(np.abs(np.linalg.norm(axes, axis=1) - 1.0) > 1e-6):
        raise ProblemError("ankle_axes", axes.tolist(), "must be unit vectors")
    if np.any(limits <= 0.0):
        raise ProblemError("torque_limits", limits.tolist(), "must be positive [N m]")
    return AnkleGeometry(R.T @ (ankle - origin), axes @ R, limits)


def normal_force_bound(mass: float, lambda_max: float, height: float) -> float:
    r"""Largest normal force a plan can ask for [N]: :math:`m \lambda_{\max} z_{\max}`.

    The pendulum's contact force is :math:`m \lambda (\mathbf{c} - \mathbf{r})`; its
    component along the normal is :math:`m \lambda\, (\mathbf{c} - \mathbf{r}) \cdot \mathbf{n}`.

    Args:
        mass: Robot mass [kg].
        lambda_max: Stiffness bound [s^-2].
        height: Largest CoM height above the sole along the normal [m].
    """
    m = check.positive("mass", mass, unit="kg")
    lam = check.positive("lambda_max", lambda_max, unit="s^-2")
    z = check.positive("height", height, unit="m")
    return m * lam * z


def ankle_halfplanes(
    ankle: AnkleGeometry, normal_force: float, tangential_ratio: float, reach: float
) -> list[tuple[NDArray[np.float64], float]]:
    r"""Half-planes ``(w, beta)`` of the ankle torques, each :math:`w \cdot \mathbf{p}_{xy} \leq \beta`.

    Two per joint axis (module docstring), in the sole frame's xy-coordinates.

    Args:
        ankle: Ankle geometry in the sole frame.
        normal_force: Normal force bound [N].
        tangential_ratio: Bound :math:`\mu_t` on tangential / normal force.
        reach: Largest horizontal distance from the ankle to the sole's vertices [m].

    Raises:
        ProblemError: A torque limit too small to hold the normal force anywhere.
    """
    planes = []
    a = ankle.position
    for axis, limit in zip(ankle.axes, ankle.torque_limits, strict=True):
        w = np.array([-axis[1], axis[0]])  # (n x u)_xy with n = e_z of the sole frame
        norm = float(np.linalg.norm(w))
        if norm < _TINY:
            continue  # a joint axis along the normal: the normal force gives it no torque
        tangential = tangential_ratio * (a[2] * norm + abs(axis[2]) * reach)
        beta = limit / normal_force - tangential
        if not beta > 0.0:
            raise ProblemError(
                "torque_limits",
                ankle.torque_limits.tolist(),
                f"an ankle torque of {limit:g} N m cannot hold a normal force of {normal_force:.4g} N with "
                f"tangential ratio {tangential_ratio:g}: lower the stiffness bound or the tangential ratio",
            )
        centre = float(w @ a[:2])
        planes.append((w, centre + beta))
        planes.append((-w, -centre + beta))
    return planes


def _polygon(vertices: NDArray[np.float64], tolerance: float = 1e-9) -> NDArray[np.float64]:
    """Drop repeated and collinear vertices (within ``tolerance`` [m]) of a convex polygon in order."""
    out = [v for i, v in enumerate(vertices) if np.linalg.norm(v - vertices[i - 1]) > tolerance]
    changed = True
    while changed and len(out) >= 3:
        changed = False
        for i in range(len(out)):
            a, b, c = out[i - 1], out[i], out[(i + 1) % len(out)]
            ab, ac = b - a, c - a
            if abs(ab[0] * ac[1] - ab[1] * ac[0]) <= tolerance * max(np.linalg.norm(ac), tolerance):
                del out[i]
                changed = True
                break
    return np.array(out).reshape(-1, 2)


def centroid(vertices: NDArray[np.float64]) -> NDArray[np.float64]:
    """Area centroid of a convex polygon (k x 2, in order): inside it, away from its edges."""
    x, y = vertices[:, 0], vertices[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * float(cross.sum())
    return np.array([float(((x + xn) * cross).sum()), float(((y + yn) * cross).sum())]) / (6.0 * area)


def cop_region(
    sole: Contact,
    ankle: AnkleGeometry,
    normal_force: float,
    tangential_ratio: float = 0.0,
    margin: float = 0.0,
    position: str | ArrayLike = "keep",
) -> Contact:
    """The CoP region of one sole: its polygon cut by the ankle-torque half-planes, shrunk by ``margin``.

    Args:
        sole: The sole's contact (polygon in its frame).
        ankle: The ankle in the sole frame (:func:`ankle_in_sole`).
        normal_force: Normal force bound [N] (:func:`normal_force_bound`).
        tangential_ratio: Bound on tangential / normal force (e.g. the friction
            the plan can ask for, horizontal distance / height of the CoM) [-].
        margin: Distance kept to the sole's edges [m].
        position: Stationary CoP of the returned contact: ``"keep"`` the sole's
            origin (it must stay inside), ``"centre"`` the region's Chebyshev
            centre, or a point of the sole's plane [m], world frame.

    Returns:
        A :class:`Contact` on the sole's plane whose polygon is the region.

    Raises:
        ProblemError: The region is empty, or does not contain the requested position.
    """
    force = check.positive("normal_force", normal_force, unit="N")
    ratio = check.nonnegative("tangential_ratio", tangential_ratio)
    gap = check.nonnegative("margin", margin, unit="m")
    verts = np.array(sole.vertices)
    reach = float(np.max(np.linalg.norm(verts - ankle.position[:2], axis=1)))
    region = shrink(verts, gap)
    for w, beta in ankle_halfplanes(ankle, force, ratio, reach):
        if len(region) < 3:
            break
        region = clip_polygon(region, w, beta)
    region = _polygon(region)
    if len(region) < 3:
        raise ProblemError(
            "normal_force", force, "the ankle torques and the margin leave no CoP region on the sole"
        )
    return _region_contact(sole, region, position)


def _region_contact(sole: Contact, region: NDArray[np.float64], position: str | ArrayLike) -> Contact:
    """A contact on the sole's plane with the given polygon (sole-frame xy) and stationary CoP."""
    axes = sole.rotation[:, :2]
    if isinstance(position, str):
        choice = check.choice("position", position, ("keep", "centre"))
        origin = np.zeros(2) if choice == "keep" else centroid(region)
    else:
        origin = axes.T @ (check.vector("position", position, 3, error=ProblemError) - sole.position)
    world = sole.position + axes @ origin
    contact = Contact(world, sole.rotation, vertices=region - origin)
    if not contact.margin(world) > 0.0:
        raise ProblemError("position", world.tolist(), "the stationary CoP must lie inside the CoP region")
    return contact


def support_region(regions: Sequence[Contact], position: str | ArrayLike = "centre") -> Contact:
    """Convex hull of coplanar CoP regions (two feet on flat ground), as one contact.

    Args:
        regions: Contacts on one plane (their frames' normals must agree).
        position: ``"centre"`` (centroid of the hull) or a point [m], world frame.

    Raises:
        ProblemError: Regions on different planes.
    """
    from scipy.spatial import ConvexHull

    if not regions:
        raise ProblemError("regions", regions, "give at least one region")
    base = regions[0]
    for other in regions[1:]:
        if (
            abs(float(other.normal @ base.normal) - 1.0) > 1e-6
            or abs(base.height_above(other.position)) > 1e-6
        ):
            raise ProblemError("regions", [r.position.tolist() for r in regions], "must lie on one plane")
    points = np.vstack([(base.rotation[:, :2].T @ (r.world_vertices - base.position).T).T for r in regions])
    hull = _polygon(points[ConvexHull(points).vertices])
    return _region_contact(base, hull, position)


def shared_support_region(
    soles: Sequence[Contact],
    ankles: Sequence[AnkleGeometry],
    normal_force: float,
    tangential_ratio: float = 0.0,
    position: str | ArrayLike = "centre",
) -> Contact:
    r"""CoP region of coplanar soles whose normal force ``normal_force`` [N] they share in any split.

    A CoP under one sole only is held by that sole alone, at the whole force:
    its region :func:`cop_region` at ``normal_force``. A CoP between the soles
    splits the force; with an even split each sole holds ``normal_force / n``,
    and the total CoP is the mean of the soles' CoPs: the Minkowski mean of the
    regions at ``normal_force / n``. For a given total force the ankle-torque
    constraints are linear in the soles' forces and moments, so every convex
    combination of achievable CoPs is achievable: the region is the convex
    hull of the single-sole regions and of that mean.

    Args:
        soles: Stance soles on one plane.
        ankles: Their ankles (:func:`ankle_in_sole`).
        normal_force: Bound on the total normal force [N].
        tangential_ratio: Bound on tangential / normal force [-].
        position: ``"centre"`` (centroid of the hull) or a point [m], world frame.
    """
    from itertools import product

    from scipy.spatial import ConvexHull

    if len(soles) != len(ankles) or not soles:
        raise ProblemError("ankles", len(ankles), f"give one ankle per sole ({len(soles)} soles)")
    force = check.positive("normal_force", normal_force, unit="N")
    alone = [
        cop_region(s, a, force, tangential_ratio, 0.0, "centre") for s, a in zip(soles, ankles, strict=True)
    ]
    shared = [
        cop_region(s, a, force / len(soles), tangential_ratio, 0.0, "centre").world_vertices
        for s, a in zip(soles, ankles, strict=True)
    ]
    means = np.array([np.mean(combo, axis=0) for combo in product(*shared)])
    base = soles[0]
    world = np.vstack([r.world_vertices for r in alone] + [means])
    points = (base.rotation[:, :2].T @ (world - base.position).T).T
    hull = _polygon(points[ConvexHull(points).vertices])
    return _region_contact(base, hull, position)


def lever_arm(joint_position: ArrayLike, joint_axis: ArrayLike, cop: ArrayLike, com: ArrayLike) -> float:
    r"""Moment arm [m] about a joint axis of a unit force along the leg line from the CoP to the CoM.

    :math:`|((\mathbf{r} - \mathbf{x}_j) \times \mathbf{e}) \cdot \mathbf{u}|` with
    :math:`\mathbf{e} = (\mathbf{c} - \mathbf{r}) / \|\mathbf{c} - \mathbf{r}\|`.
    """
    x = check.vector("joint_position", joint_position, 3, error=ProblemError)
    u = check.vector("joint_axis", joint_axis, 3, error=ProblemError)
    r = check.vector("cop", cop, 3, error=ProblemError)
    c = check.vector("com", com, 3, error=ProblemError)
    leg = c - r
    length = float(np.linalg.norm(leg))
    if not length > 0.0:
        raise ProblemError("com", c.tolist(), "must differ from the CoP")
    return abs(float(np.cross(r - x, leg / length) @ u))


def stiffness_bounds(
    mass: float,
    lambda_min: float,
    lambda_max: float,
    leg_length: float,
    lever_arms: ArrayLike,
    torque_limits: ArrayLike,
    rest_stiffness: float,
) -> tuple[float, float]:
    r"""Stiffness bounds [s^-2] the leg joints can hold.

    The leg force :math:`m \lambda \|\mathbf{c} - \mathbf{r}\|`, at most
    :math:`m \lambda L` with :math:`L` the leg length, loads joint j with
    :math:`m \lambda L d_j` (moment arm :math:`d_j`, :func:`lever_arm`), so
    :math:`\lambda \leq \tau_j / (m L d_j)`.

    Args:
        mass: Robot mass [kg].
        lambda_min, lambda_max: The point-mass bounds [s^-2].
        leg_length: Largest CoP-CoM distance [m].
        lever_arms: Moment arms of the leg joints [m].
        torque_limits: Their torque limits [N m].
        rest_stiffness: :math:`g / z_f` [s^-2], which the bounds must keep.

    Raises:
        ProblemError: The legs cannot even hold the rest stiffness.
    """
    m = check.positive("mass", mass, unit="kg")
    lo = check.nonnegative("lambda_min", lambda_min, unit="s^-2")
    hi = check.positive("lambda_max", lambda_max, unit="s^-2")
    length = check.positive("leg_length", leg_length, unit="m")
    arms = check.array("lever_arms", lever_arms, (None,))
    limits = check.array("torque_limits", torque_limits, (len(arms),))
    rest = check.positive("rest_stiffness", rest_stiffness, unit="s^-2")
    for arm, limit in zip(arms, limits, strict=True):
        if arm > _TINY:
            hi = min(hi, float(limit) / (m * length * float(arm)))
    if not lo <= rest <= hi:
        raise ProblemError(
            "torque_limits",
            limits.tolist(),
            f"the legs hold lambda <= {hi:.4g} s^-2, below the rest stiffness {rest:.4g} s^-2",
        )
    return lo, hi


def actuation_limits(
    soles: Sequence[Contact],
    ankles: Sequence[AnkleGeometry],
    mass: float,
    lambda_min: float,
    lambda_max: float,
    target_height: float,
    max_height: float,
    gravity: float,
    leg_lever_arms: ArrayLike = (),
    leg_torque_limits: ArrayLike = (),
    cop_margin: float = 0.0,
    tangential_ratio: float = 0.0,
    position: str | ArrayLike = "centre",
    load_share: float | None = None,
    shared: bool = False,
) -> ActuationLimits:
    r"""Stiffness bounds from the legs, then the CoP region from the ankles at the resulting force bound.

    Args:
        soles: Stance soles (one, or several on one plane: their CoP regions' hull is returned).
        ankles: Their ankles (:func:`ankle_in_sole`).
        mass: Robot mass [kg].
        lambda_min, lambda_max: Point-mass stiffness bounds [s^-2].
        target_height: Stationary CoM height :math:`z_f` [m].
        max_height: Largest CoM height above the soles [m] (and leg length).
        gravity: :math:`g` [m s^-2].
        leg_lever_arms, leg_torque_limits: Leg joints' moment arms [m] and limits [N m]
            (:func:`stiffness_bounds`; empty: no bound from the legs).
        cop_margin: Distance kept to the sole edges [m].
        tangential_ratio: Bound on tangential / normal force [-].
        position: Stationary CoP (see :func:`cop_region`, :func:`support_region`).
        load_share: Fraction of the normal force bound each sole carries (default
            ``1 / len(soles)``: soles side by side share a sagittal load evenly).
        shared: Several soles: the region of :func:`shared_support_region` (a CoP under
            one sole loads it with the whole force) instead of ``load_share``'s hull.
    """
    g = check.positive("gravity", gravity, unit="m s^-2")
    z_f = check.positive("target_height", target_height, unit="m")
    if len(np.atleast_1d(leg_lever_arms)):
        lo, hi = stiffness_bounds(
            mass, lambda_min, lambda_max, max_height, leg_lever_arms, leg_torque_limits, g / z_f
        )
    else:
        lo, hi = float(lambda_min), float(lambda_max)
    force = normal_force_bound(mass, hi, max_height)
    share = 1.0 / max(len(soles), 1) if load_share is None else check.positive("load_share", load_share)
    if len(soles) != len(ankles) or not soles:
        raise ProblemError("ankles", len(ankles), f"give one ankle per sole ({len(soles)} soles)")
    if shared and len(soles) > 1:
        region = shared_support_region(soles, ankles, force, tangential_ratio, position)
        if cop_margin > 0.0:
            region = region.shrunk(cop_margin)
        return ActuationLimits(region, lo, hi, force, float(cop_margin))
    regions = [
        cop_region(sole, ankle, share * force, tangential_ratio, cop_margin, "centre")
        for sole, ankle in zip(soles, ankles, strict=True)
    ]
    single = len(regions) == 1 and isinstance(position, str) and position == "centre"
    region = regions[0] if single else support_region(regions, position)
    return ActuationLimits(region, lo, hi, force, float(cop_margin))


def braking_fallback(
    region: Contact,
    com: ArrayLike,
    comd: ArrayLike,
    lambda_min: float,
    lambda_max: float,
    target_height: float,
    gravity: float,
    reason: str,
    mass: float | None = None,
    height_gains: tuple[float, float] = (40.0, 12.0),
    margin: float = 0.0,
) -> Controls:
    r"""The best available action when no capture plan exists: brake as hard as the region allows.

    CoP: the point of ``region`` closest to the instantaneous capture point
    :math:`\boldsymbol{\xi} = \mathbf{c} + \dot{\mathbf{c}} / \omega` with
    :math:`\omega = \sqrt{g / z_f}` (on the edge the state runs towards, the
    largest horizontal braking). Stiffness: a height PD towards :math:`z_f`
    (gains [s^-2], [s^-1]), clamped to the bounds (maximal when falling fast).
    ``margin`` [m] shrinks the region first (the stabilizer's CoP margin).

    Returns:
        :class:`Controls` with ``fallback=reason``.
    """
    c = check.vector3("com", com)
    v = check.vector3("comd", comd)
    z_f = check.positive("target_height", target_height, unit="m")
    g = check.positive("gravity", gravity, unit="m s^-2")
    cop = region.project_inside(lip_capture_point(c, v, z_f, g), margin)
    height = region.height_above(c)
    kp, kd = height_gains
    accel = -kp * (height - z_f) - kd * float(v @ region.normal)
    lam = min(max((g + accel) / max(height, 1e-3), float(lambda_min)), float(lambda_max))
    ex = -(c - cop)[:2]
    norm = float(np.linalg.norm(ex))
    e_x = (float(ex[0] / norm), float(ex[1] / norm)) if norm > 0.0 else (1.0, 0.0)
    return Controls(
        cop=cop,
        lambda_i=lam,
        omega_i=math.sqrt(lam),
        com=c,
        contact=region,
        gravity=g,
        mass=mass,
        e_x=e_x,
        fallback=reason,
    )


__all__ = [
    "ActuationLimits",
    "AnkleGeometry",
    "actuation_limits",
    "ankle_halfplanes",
    "ankle_in_sole",
    "braking_fallback",
    "centroid",
    "clip_polygon",
    "cop_region",
    "lever_arm",
    "normal_force_bound",
    "shared_support_region",
    "shrink",
    "stiffness_bounds",
    "support_region",
]
