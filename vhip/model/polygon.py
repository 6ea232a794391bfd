"""Convex polygons in a plane (k x 2 vertices, in order): clipping by a half-plane, shrinking by a margin."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def clip_polygon(
    vertices: NDArray[np.float64], normal: NDArray[np.float64], offset: float
) -> NDArray[np.float64]:
    """The part of a convex polygon (k x 2, in order) where ``normal . p <= offset`` (Sutherland-Hodgman)."""
    out = []
    k = len(vertices)
    for i in range(k):
        p, q = vertices[i], vertices[(i + 1) % k]
        sp, sq = float(normal @ p) - offset, float(normal @ q) - offset
        if sp <= 0.0:
            out.append(p)
        if sp * sq < 0.0:
            out.append(p + (sp / (sp - sq)) * (q - p))
    return np.array(out).reshape(-1, 2)


def shrink(vertices: NDArray[np.float64], margin: float) -> NDArray[np.float64]:
    """A convex polygon (k x 2, counter-clockwise) with every edge moved inwards by ``margin`` [m].

    Edges shorter than the offset disappear (each edge's half-plane clips the polygon in turn);
    fewer than 3 vertices back means the shrunk polygon is empty.
    """
    if margin == 0.0:
        return vertices
    out = vertices
    k = len(vertices)
    for i in range(k):
        p, q = vertices[i], vertices[(i + 1) % k]
        edge = q - p
        outward = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
        out = clip_polygon(out, outward, float(outward @ p) - margin)
        if len(out) < 3:
            break
    return out


__all__ = ["clip_polygon", "shrink"]
