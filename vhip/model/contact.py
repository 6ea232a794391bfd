r"""Contact surface: a convex polygon on a (possibly tilted) plane.

The contact frame has its origin at ``position`` (the stationary CoP
:math:`\mathbf{r}_f` of the paper), its x-axis along ``rotation[:, 0]``, its
y-axis along ``rotation[:, 1]`` and the contact normal :math:`\mathbf{n}`
along ``rotation[:, 2]``. The polygon is given in the contact frame, either
as a rectangle of half-sizes ``(half_length, half_width)`` or by its
vertices.

The paper's Eq. (38) writes the polygon in the horizontal coordinates
:math:`\mathbf{p} = [r_x\ r_y]` of the CoP. For a tilted contact the exact
counterpart is the vertical projection of the polygon onto the horizontal
plane, which :meth:`Contact.horizontal_halfspace` returns (Eq. (39) is its
first-order approximation in the tilt).

Contacts are immutable: their arrays are read-only.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..exceptions import ProblemError
from .polygon import shrink

E_Z = np.array([0.0, 0.0, 1.0])
E_Z.setflags(write=False)

#: Largest roll or pitch accepted by :meth:`Contact.from_rpy` [rad]: a steeper plane's normal points down.
MAX_TILT = math.pi / 2


#: Tolerance on the horizontal unit axes passed to :meth:`Contact.horizontal_halfspace`.
AXIS_TOLERANCE = 1e-6


def rotation_from_rpy(roll: float, pitch: float, yaw: float) -> NDArray[np.float64]:
    r"""Rotation matrix :math:`R = R_z(\text{yaw}) R_y(\text{pitch}) R_x(\text{roll})`.

    Args:
        roll: Rotation about x [rad].
        pitch: Rotation about y [rad].
        yaw: Rotation about z [rad].

    Returns:
        The 3x3 rotation matrix.
    """
    roll = check.real("roll", roll, unit="rad")
    pitch = check.real("pitch", pitch, unit="rad")
    yaw = check.real("yaw", yaw, unit="rad")
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def check_rpy(rpy: Any, field: str = "rpy") -> tuple[float, float, float]:
    """Roll, pitch, yaw [rad], rejecting angles that look like degrees.

    Raises:
        ProblemError: Not three finite numbers, ``|roll|`` or ``|pitch|`` above
            pi/2, or ``|yaw|`` above 2 pi (the message mentions degrees).
    """
    values = check.array(field, rpy, (3,))
    roll, pitch, yaw = (float(v) for v in values)
    for name, value, limit in (
        ("roll", roll, MAX_TILT),
        ("pitch", pitch, MAX_TILT),
        ("yaw", yaw, 2 * math.pi),
    ):
        if abs(value) > limit:
            raise ProblemError(
                field,
                values.tolist(),
                f"{name} {value:g} rad ({math.degrees(value):.0f} deg) is beyond {limit:.3g} rad: "
                "angles are in radians (did you give degrees?)",
            )
    return roll, pitch, yaw


def _convex_ccw(vertices: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sort polygon vertices counter-clockwise and check strict convexity."""
    if vertices.ndim != 2 or vertices.shape[1] != 2 or vertices.shape[0] < 3:
        raise ProblemError("vertices", vertices.tolist(), "need at least 3 points of shape (2,)")
    center = vertices.mean(axis=0)
    angles = np.arctan2(vertices[:, 1] - center[1], vertices[:, 0] - center[0])
    ccw = vertices[np.argsort(angles)]
    edges = np.roll(ccw, -1, axis=0) - ccw
    nxt = np.roll(edges, -1, axis=0)
    cross = edges[:, 0] * nxt[:, 1] - edges[:, 1] * nxt[:, 0]
    scale = np.max(np.abs(vertices - center)) ** 2
    if not scale > 0.0 or np.any(cross <= 1e-12 * scale):
        raise ProblemError("vertices", vertices.tolist(), "polygon must be strictly convex")
    return ccw


def _frozen(array: NDArray[np.float64]) -> NDArray[np.float64]:
    array.setflags(write=False)
    return array


class Contact:
    r"""Convex contact polygon in a tilted plane (immutable).

    Args:
        position: Origin of the contact frame in the world frame [m]: the
            stationary CoP :math:`\mathbf{r}_f`.
        rotation: 3x3 rotation matrix whose columns are the contact frame's
            axes in the world frame; ``rotation[:, 2]`` is the normal. Default
            identity (flat ground).
        half_sizes: Half-length and half-width [m] of a rectangle centred at
            the origin of the contact frame (a foot of 0.24 m x 0.12 m has
            half-sizes ``(0.12, 0.06)``).
        vertices: Alternatively, the vertices (k x 2) of a convex polygon in
            the contact frame [m], in any order.
        shape: Deprecated name of ``half_sizes``.

    Raises:
        ProblemError: On non-finite data, a non-rotation matrix, a normal that
            is not pointing up, or a degenerate polygon.
    """

    __slots__ = ("_A", "_b", "_inradius", "position", "rotation", "vertices")

    def __init__(
        self,
        position: ArrayLike,
        rotation: ArrayLike | None = None,
        shape: Sequence[float] | None = None,
        vertices: ArrayLike | None = None,
        *,
        half_sizes: Sequence[float] | None = None,
    ) -> None:
        pos = check.vector("position", position, 3, error=ProblemError)
        rot = np.eye(3) if rotation is None else check.array("rotation", rotation, (3, 3))
        if np.max(np.abs(rot.T @ rot - np.eye(3))) > 1e-6 or np.linalg.det(rot) < 0:
            raise ProblemError("rotation", rot.tolist(), "must be a rotation matrix")
        if rot[2, 2] < 1e-3:
            raise ProblemError("rotation", rot.tolist(), "contact normal must point upwards")
        if shape is not None:
            if half_sizes is not None:
                raise ProblemError("shape", shape, "give half_sizes only (shape is its deprecated name)")
            warnings.warn(
                "Contact(shape=...) is deprecated: use half_sizes=(half_length, half_width)",
                DeprecationWarning,
                stacklevel=2,
            )
            half_sizes = shape
        if (half_sizes is None) == (vertices is None):
            raise ProblemError("half_sizes", half_sizes, "give exactly one of half_sizes or vertices")
        if half_sizes is not None:
            half = check.array("half_sizes", half_sizes, (2,))
            if np.any(half <= 0):
                raise ProblemError("half_sizes", half.tolist(), "must be two positive half-sizes [m]")
            length, width = half
            verts = np.array([[length, width], [-length, width], [-length, -width], [length, -width]])
        else:
            verts = check.array("vertices", vertices, (None, 2))
        ccw = _convex_ccw(verts)
        edges = np.roll(ccw, -1, axis=0) - ccw
        normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1)[:, None]
        set_ = object.__setattr__
        set_(self, "position", _frozen(pos))
        set_(self, "rotation", _frozen(np.array(rot)))
        set_(self, "vertices", _frozen(ccw))
        set_(self, "_A", _frozen(normals))
        set_(self, "_b", _frozen(np.einsum("ij,ij->i", normals, ccw)))
        set_(self, "_inradius", None)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Contact is immutable: build a new one instead of setting {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError("Contact is immutable")

    def __reduce__(self) -> tuple[Any, ...]:
        # pickled as its constructor call (an immutable value: the copy is validated again)
        return (Contact, (self.position.copy(), self.rotation.copy(), None, self.vertices.copy()))

    def __copy__(self) -> Contact:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> Contact:
        return self

    @classmethod
    def from_rpy(
        cls,
        position: ArrayLike,
        rpy: Sequence[float],
        shape: Sequence[float] | None = None,
        vertices: ArrayLike | None = None,
        *,
        half_sizes: Sequence[float] | None = None,
    ) -> Contact:
        """Contact whose orientation is given by roll, pitch and yaw [rad] (see :func:`check_rpy`)."""
        if shape is not None and half_sizes is None:
            warnings.warn(
                "Contact.from_rpy(shape=...) is deprecated: use half_sizes=(half_length, half_width)",
                DeprecationWarning,
                stacklevel=2,
            )
            half_sizes, shape = shape, None
        return cls(position, rotation_from_rpy(*check_rpy(rpy)), vertices=vertices, half_sizes=half_sizes)

    @property
    def normal(self) -> NDArray[np.float64]:
        r"""Unit contact normal :math:`\mathbf{n}` in the world frame."""
        return self.rotation[:, 2]

    @property
    def halfspace(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        r"""Halfspace representation :math:`A \mathbf{q} \leq \mathbf{b}` in the contact frame.

        Rows of ``A`` are unit outward edge normals, so ``b - A q`` are the
        distances [m] of a point ``q`` of the contact frame to the edges.
        """
        return self._A, self._b

    @property
    def inradius(self) -> float:
        """Largest distance [m] a point of the polygon can keep to every edge (Chebyshev radius).

        A CoP margin must stay below it, or the shrunk polygon is empty.
        """
        if self._inradius is None:
            from scipy.optimize import linprog

            k = len(self._b)
            # maximise r subject to A q + r <= b (unit rows)
            res = linprog(
                c=[0.0, 0.0, -1.0],
                A_ub=np.hstack([self._A, np.ones((k, 1))]),
                b_ub=self._b,
                bounds=[(None, None), (None, None), (0.0, None)],
                method="highs",
            )
            object.__setattr__(self, "_inradius", float(res.x[2]) if res.success else 0.0)
        return self._inradius

    def check_margin(self, margin: float, field: str = "cop_margin") -> float:
        """Validate a CoP margin [m] for this polygon: finite, >= 0, and keeping the contact point inside.

        Raises:
            ProblemError: Negative or non-finite, or so large that the shrunk
                polygon is empty or excludes the contact point (the message
                gives the largest margin allowed).
        """
        value = check.nonnegative(field, margin, unit="m")
        largest = self.margin(self.position)
        if value >= largest:
            raise ProblemError(
                field,
                margin,
                f"must be < {largest * 1e3:.1f} mm, the distance from the contact point to the nearest "
                f"edge (the polygon shrunk by the margin must keep it inside; inradius "
                f"{self.inradius * 1e3:.1f} mm)",
            )
        return value

    def shrunk(self, margin: float, field: str = "cop_margin") -> Contact:
        """This contact with its polygon shrunk by ``margin`` [m] in its plane (every edge moved inwards).

        The CoP region that keeps ``margin`` to the sole's edges; the position (the contact
        point) and the orientation are kept. ``margin = 0`` returns the contact itself.

        Raises:
            ProblemError: A negative or non-finite margin, or one that empties the polygon
                (naming ``field`` and the inradius, the largest margin possible).
        """
        value = check.nonnegative(field, margin, unit="m")
        if value == 0.0:
            return self
        verts = shrink(self.vertices, value)
        if len(verts) < 3 or _area(verts) <= 1e-12:
            raise ProblemError(
                field, margin, f"must be < {self.inradius * 1e3:.1f} mm, the inradius: the polygon shrunk "
                "by it is empty",
            )  # fmt: skip
        return Contact(self.position, self.rotation, vertices=verts)

    @property
    def world_vertices(self) -> NDArray[np.float64]:
        """Polygon vertices in the world frame (k x 3) [m]."""
        return self.position + self.vertices @ self.rotation[:, :2].T

    def local_coordinates(self, point: ArrayLike) -> NDArray[np.float64]:
        """Coordinates (x, y) in the contact frame of the orthogonal projection of a point [m]."""
        delta = check.vector("point", point, 3, error=ProblemError) - self.position
        return self.rotation[:, :2].T @ delta

    def margin(self, point: ArrayLike) -> float:
        """Smallest distance [m] from a point of the surface to the polygon's edges.

        Positive inside, negative outside. The point is first projected
        orthogonally onto the contact plane.
        """
        return float(np.min(self._b - self._A @ self.local_coordinates(point)))

    def margin_unchecked(self, point: NDArray[np.float64]) -> float:
        """:meth:`margin` of a point known to be a finite 3-vector (no validation: a control loop's path)."""
        q = self.rotation[:, :2].T @ (point - self.position)
        return float(np.min(self._b - self._A @ q))

    def contains(self, point: ArrayLike, margin: float = 0.0) -> bool:
        """Whether a point's projection is inside the polygon by at least ``margin`` [m] (may be < 0)."""
        return self.margin(point) >= check.real("margin", margin, unit="m", error=ProblemError)

    def surface_height(self, x: float, y: float) -> float:
        """World height [m] of the contact plane at the horizontal position (x, y)."""
        n = self.normal
        dx, dy = check.real("x", x) - self.position[0], check.real("y", y) - self.position[1]
        return float(self.position[2] - (n[0] * dx + n[1] * dy) / n[2])

    def height_above(self, point: ArrayLike) -> float:
        r"""Height :math:`\bar{z} = (\mathbf{c} \cdot \mathbf{n}) / (\mathbf{e}_z \cdot \mathbf{n})` [m] (7).

        Height of a point above the contact plane measured along the vertical,
        with ``point`` relative to the contact position.
        """
        n = self.normal
        rel = check.vector("point", point, 3, error=ProblemError) - self.position
        return float(rel @ n / n[2])

    def horizontal_halfspace(
        self, e_x: ArrayLike = (1.0, 0.0, 0.0), e_y: ArrayLike = (0.0, 1.0, 0.0)
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        r"""Polygon in the horizontal coordinates of the CoP, Eq. (38).

        For horizontal unit vectors ``e_x``, ``e_y``, a CoP on the contact
        plane is :math:`\mathbf{r} = \mathbf{r}_f + p_x \mathbf{e}_x + p_y
        \mathbf{e}_y + h \mathbf{e}_z` with :math:`h = -(p_x \mathbf{e}_x +
        p_y \mathbf{e}_y) \cdot \mathbf{n} / (\mathbf{e}_z \cdot \mathbf{n})`.
        Its contact-frame coordinates are :math:`M \mathbf{p}`, so the polygon
        reads :math:`(A M) \mathbf{p} \leq \mathbf{b}`.

        Returns:
            ``(A @ M, b)``.
        """
        M = self.horizontal_to_local(e_x, e_y)
        return self._A @ M, self._b

    def horizontal_to_local(self, e_x: ArrayLike, e_y: ArrayLike) -> NDArray[np.float64]:
        """2x2 matrix from horizontal CoP coordinates (in e_x, e_y) to contact-frame coordinates."""
        ex = check.vector("e_x", e_x, 3, error=ProblemError)
        ey = check.vector("e_y", e_y, 3, error=ProblemError)
        for field, axis, value in (("e_x", ex, e_x), ("e_y", ey, e_y)):
            if abs(axis[2]) > AXIS_TOLERANCE or abs(axis @ axis - 1.0) > AXIS_TOLERANCE:
                raise ProblemError(field, value, "must be a horizontal unit vector")
        if abs(ex @ ey) > AXIS_TOLERANCE:
            raise ProblemError("e_y", e_y, "must be orthogonal to e_x")
        n = self.normal
        lift_x = ex - (ex @ n / n[2]) * E_Z
        lift_y = ey - (ey @ n / n[2]) * E_Z
        axes = self.rotation[:, :2]
        return np.stack([axes.T @ lift_x, axes.T @ lift_y], axis=1)

    def project_inside(self, point: ArrayLike, margin: float = 0.0) -> NDArray[np.float64]:
        """Closest point [m] (world frame, on the plane) of the polygon shrunk by ``margin`` to a point.

        The point is first projected orthogonally onto the contact plane.
        """
        margin = check.nonnegative("margin", margin, unit="m")
        if margin >= self.inradius:
            raise ProblemError("margin", margin, f"must be < the inradius {self.inradius * 1e3:.1f} mm: "
                               "the polygon shrunk by it is empty")  # fmt: skip
        q = self.local_coordinates(point)
        b = self._b - margin
        if np.all(self._A @ q <= b):
            best = q
        else:
            best, best_d = None, math.inf
            verts = _offset_vertices(self._A, b)
            for a, nxt in zip(verts, np.roll(verts, -1, axis=0), strict=True):
                edge = nxt - a
                length2 = float(edge @ edge)
                t = 0.0 if length2 == 0.0 else min(max(float((q - a) @ edge) / length2, 0.0), 1.0)
                cand = a + t * edge
                d = float((q - cand) @ (q - cand))
                if d < best_d:
                    best, best_d = cand, d
        return self.position + self.rotation[:, :2] @ best

    def __repr__(self) -> str:
        return (
            f"Contact(position={self.position.tolist()}, "
            f"normal={np.round(self.normal, 4).tolist()}, vertices={self.vertices.tolist()})"
        )


def _area(vertices: NDArray[np.float64]) -> float:
    """Area [m^2] of a polygon (k x 2, counter-clockwise)."""
    x, y = vertices[:, 0], vertices[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _offset_vertices(A: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Vertices of the polygon {A q <= b} whose edges are the rows, in order (consecutive rows meet)."""
    k = len(b)
    out = np.empty((k, 2))
    for i in range(k):
        j = (i - 1) % k
        M = np.array([A[j], A[i]])
        out[i] = np.linalg.solve(M, [b[j], b[i]])
    return out


__all__ = ["E_Z", "MAX_TILT", "Contact", "check_rpy", "rotation_from_rpy"]
