r"""The one-step model of Caron, Escande, Lanari and Mallein (T-RO 2019) and its geometry.

Model. The CoM :math:`\mathbf{c}` follows the pendulum (1) with a stiffness
:math:`\lambda(s)` piecewise constant on the grid of Problem 2. The CoP is
held at a point :math:`\mathbf{r}_i` of the *stance* polygon until the
switch, then at the contact point :math:`\mathbf{r}_f` of the *landing*
contact, above which the CoM comes to rest at the height :math:`z_f`. The
switch happens at the path parameter :math:`s_{sw}` where
:math:`\sqrt{\varphi(s_{sw})} = \beta = \alpha \omega_i`, with the switch
ratio :math:`\alpha \in [0, 1]` (:math:`\alpha = 1`: step now; :math:`\alpha
\to 0`: never).

Boundedness, horizontal. With the frame's origin at :math:`\mathbf{r}_f`,
:math:`\int \lambda \mathbf{p} / \omega\, ds` over :math:`[s_{sw}, 1]` is
:math:`\mathbf{r}_i (\omega_i - \beta)`, so the DCM is a convex combination

.. math::

    \boldsymbol{\xi} = \mathbf{c} + \dot{\mathbf{c}} / \omega_i = (1 - \alpha) \mathbf{r}_i
    + \alpha \mathbf{r}_f,

and with the stance rows :math:`A \mathbf{r} \leq \mathbf{b}` (relative to
:math:`\mathbf{r}_f`, world-horizontal) the CoP condition is linear in
:math:`(\omega_i, \beta)`:

.. math:: (\mathbf{b} - A \mathbf{c})\, \omega_i - \mathbf{b}\, \beta \geq A \dot{\mathbf{c}}.

At a fixed :math:`\alpha` it is Eq. (43) with the right-hand sides
:math:`(1 - \alpha) \mathbf{b}` and the gain :math:`k = 1`; over
:math:`\alpha \in [0, 1]` it says that :math:`\boldsymbol{\xi}` lies in the
convex hull of the stance polygon and :math:`\mathbf{r}_f`
(:func:`hull_rows`).

Boundedness, vertical. The CoP height enters as :math:`(1 - \alpha)\,
r_{i,z}` and, the CoP lying on the stance plane, Eq. (44) holds with
:math:`\bar{z}` measured above the plane through :math:`(1 - \alpha)
\mathbf{p}_s + \alpha \mathbf{r}_f`:

.. math::

    \tilde{h}(\varphi, \beta) = h(\varphi) + \frac{\Delta_h\, \beta}{g} = 0, \qquad
    \bar{z}_\alpha = \bar{z}_s - \alpha \Delta_h,

where :math:`\bar{z}_s` is the CoM height above the stance plane (7) and
:math:`\Delta_h = ((\mathbf{r}_f - \mathbf{p}_s) \cdot \mathbf{n}_s) / n_{s,z}`
the height of :math:`\mathbf{r}_f` above the stance plane, measured along the
vertical (:func:`height_change`). On flat ground (:math:`\Delta_h = 0`,
landing point on the stance plane, whatever the landing contact's tilt)
:math:`\tilde{h} = h` does not depend on :math:`\alpha`.

This module holds the geometry as compiled helpers and the records the
kernels read; :mod:`vhip.stepping.verdict` has the verdicts.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._jit import jit, warmup
from ..exceptions import ProblemError
from ..model.contact import Contact
from ..model.frame import height_above_surface

#: Data of one (stance, landing) pair as the kernels read it (one element per pair).
PAIR_DTYPE = np.dtype(
    [
        ("landing", np.float64, (3,)),  # landing contact point r_f, world [m]
        ("stance_point", np.float64, (3,)),  # stance contact point p_s, world [m]
        ("stance_normal", np.float64, (3,)),  # unit normal of the stance plane
        ("height_change", np.float64),  # Delta_h: r_f above the stance plane, along the vertical [m]
    ]
)

MAX_VERTICES = 16
"""Largest number of stance-polygon vertices the compiled kernels accept (scratch sizes)."""

OVERLAP_TOLERANCE = 1e-9
"""Two contacts whose horizontal polygons overlap by more than this [m] are rejected as a step."""


@jit(inline="always")
def height_change(rf, ps, ns) -> float:
    r""":math:`\Delta_h = ((\mathbf{r}_f - \mathbf{p}_s) \cdot \mathbf{n}_s) / n_{s,z}` [m], Eq. (7)."""
    return height_above_surface(rf[0] - ps[0], rf[1] - ps[1], rf[2] - ps[2], ns[0], ns[1], ns[2])


@jit(inline="always")
def stance_rows(verts, nv, ox, oy, A, b) -> None:
    r"""Edge rows :math:`A \mathbf{q} \leq \mathbf{b}` of a CCW polygon, relative to the point ``(ox, oy)``.

    Args:
        verts: World-horizontal vertices (counter-clockwise), at least ``nv`` rows [m].
        nv: Number of vertices.
        ox, oy: Origin of the coordinates (the landing point :math:`\mathbf{r}_f`) [m].
        A, b: Outputs: unit outward normals (nv x 2) and distances [m].
    """
    for i in range(nv):
        j = i + 1 if i + 1 < nv else 0
        ex = verts[j, 0] - verts[i, 0]
        ey = verts[j, 1] - verts[i, 1]
        norm = math.hypot(ex, ey)
        A[i, 0] = ey / norm
        A[i, 1] = -ex / norm
        b[i] = A[i, 0] * (verts[i, 0] - ox) + A[i, 1] * (verts[i, 1] - oy)


@jit
def hull_rows(verts, nv, ox, oy, A, b) -> int:
    r"""Rows of :math:`\mathrm{conv}(S \cup \{\mathbf{r}_f\})` relative to :math:`(o_x, o_y) = \mathbf{r}_f`.

    The edges of the CCW polygon :math:`S` that :math:`\mathbf{r}_f` sees
    (:math:`b_i < 0`: outside their half-plane) form one chain; the hull keeps
    the other edges and adds the two tangents through :math:`\mathbf{r}_f`
    (their right-hand side is 0). When :math:`\mathbf{r}_f \in S` the hull is
    :math:`S`.

    Args:
        verts, nv, ox, oy: As :func:`stance_rows`.
        A, b: Outputs, at least nv + 2 rows.

    Returns:
        The number of rows written.
    """
    stance_rows(verts, nv, ox, oy, A, b)
    first = -1  # first visible edge of the chain (its predecessor is not visible)
    nvis = 0
    for i in range(nv):
        if b[i] < 0.0:
            nvis += 1
            prev = i - 1 if i > 0 else nv - 1
            if b[prev] >= 0.0:
                first = i
    if nvis == 0 or first < 0:
        return nv  # r_f inside (or every edge visible: impossible for a bounded polygon)
    last = (first + nvis - 1) % nv
    # copy the hidden edges, in order, after the chain
    tmp_count = 0
    ax = np.empty(nv + 2)
    ay = np.empty(nv + 2)
    bb = np.empty(nv + 2)
    for k in range(nv - nvis):
        i = (last + 1 + k) % nv
        ax[tmp_count] = A[i, 0]
        ay[tmp_count] = A[i, 1]
        bb[tmp_count] = b[i]
        tmp_count += 1
    # tangent from the start vertex of the chain (v_first) to r_f, then from r_f to the end vertex
    for vi, to_rf in ((first, True), ((last + 1) % nv, False)):
        px = verts[vi, 0] - ox
        py = verts[vi, 1] - oy
        ex, ey = (-px, -py) if to_rf else (px, py)
        norm = math.hypot(ex, ey)
        if norm > 0.0:
            ax[tmp_count] = ey / norm
            ay[tmp_count] = -ex / norm
            bb[tmp_count] = 0.0
            tmp_count += 1
    for r in range(tmp_count):
        A[r, 0] = ax[r]
        A[r, 1] = ay[r]
        b[r] = bb[r]
    return tmp_count


# Python side ---------------------------------------------------------------------------------------


def horizontal_vertices(contact: Contact) -> NDArray[np.float64]:
    """World-horizontal vertices (k x 2, counter-clockwise) of a contact polygon's vertical projection [m]."""
    verts = np.ascontiguousarray(contact.world_vertices[:, :2])
    verts.setflags(write=False)
    return verts


@functools.lru_cache(maxsize=256)
def cop_vertices(stance: Contact, cop_margin: float = 0.0) -> NDArray[np.float64]:
    """:func:`horizontal_vertices` of the stance polygon shrunk by ``cop_margin`` [m] in its plane
    (:meth:`vhip.Contact.shrunk`): where the takeoff CoP may go.

    Contacts are immutable, so the result is cached per contact and margin (thread-safe).

    Raises:
        ProblemError: A margin that empties the polygon.
    """
    return horizontal_vertices(stance.shrunk(cop_margin))


def check_point_margin(contact: Contact, cop_margin: float, field: str) -> None:
    """Raise unless a landing contact's point (the CoP after the step) keeps ``cop_margin`` > 0 [m] to its
    edges (a margin of 0 asks nothing: the T-RO model)."""
    if cop_margin <= 0.0:
        return
    room = contact.margin(contact.position)
    if cop_margin >= room:
        raise ProblemError(
            "cop_margin", cop_margin, f"must be < {room * 1e3:.1f} mm, the distance from the contact point "
            f"of {field} (the CoP after the step) to its nearest edge",
        )  # fmt: skip


def pair_record(stance: Contact, landing: Contact) -> NDArray[Any]:
    """The read-only :data:`PAIR_DTYPE` record of a (stance, landing) pair."""
    record = np.zeros(1, PAIR_DTYPE)
    row = record[0]
    row["landing"] = landing.position
    row["stance_point"] = stance.position
    row["stance_normal"] = stance.normal
    row["height_change"] = height_change(landing.position, stance.position, stance.normal)
    record.setflags(write=False)
    return record


def polygons_overlap(a: NDArray[np.float64], b: NDArray[np.float64], tolerance: float) -> bool:
    """Whether two convex CCW polygons overlap by more than ``tolerance`` (separating axis test)."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1)[:, None]
        for n in normals:
            pa, pb = a @ n, b @ n
            if pa.max() <= pb.min() + tolerance or pb.max() <= pa.min() + tolerance:
                return False
    return True


def check_landing(stance: Contact, landing: Any, field: str = "target") -> Contact:
    """Validate a landing contact for a step from ``stance``.

    Raises:
        ProblemError: ``landing`` is not a :class:`vhip.Contact`, has more
            than :data:`MAX_VERTICES` vertices, or its horizontal polygon
            overlaps the stance foot's (naming ``field``).
    """
    if not isinstance(landing, Contact):
        raise ProblemError(field, landing, "must be a vhip.Contact (a foothold)")
    if len(landing.vertices) > MAX_VERTICES:
        raise ProblemError(field, landing, f"at most {MAX_VERTICES} polygon vertices")
    if polygons_overlap(horizontal_vertices(stance), horizontal_vertices(landing), OVERLAP_TOLERANCE):
        raise ProblemError(
            field,
            landing.position.tolist(),
            "the landing contact overlaps the stance foot: a step needs a foothold beside it",
        )
    return landing


def check_stance(stance: Any, field: str = "stance") -> Contact:
    """Validate the stance contact (a :class:`vhip.Contact` of at most :data:`MAX_VERTICES` vertices)."""
    if not isinstance(stance, Contact):
        raise ProblemError(field, stance, "must be a vhip.Contact")
    if len(stance.vertices) > MAX_VERTICES:
        raise ProblemError(field, stance, f"at most {MAX_VERTICES} polygon vertices")
    return stance


@warmup("one-step geometry")
def _warmup() -> None:
    verts = np.array([[0.12, 0.06], [-0.12, 0.06], [-0.12, -0.06], [0.12, -0.06]])
    A = np.empty((6, 2))
    b = np.empty(6)
    hull_rows(verts, 4, 0.45, 0.0, A, b)
    height_change(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, 1.0]))


__all__ = [
    "MAX_VERTICES",
    "OVERLAP_TOLERANCE",
    "PAIR_DTYPE",
    "check_landing",
    "check_point_margin",
    "check_stance",
    "cop_vertices",
    "height_change",
    "horizontal_vertices",
    "hull_rows",
    "pair_record",
    "polygons_overlap",
    "stance_rows",
]
