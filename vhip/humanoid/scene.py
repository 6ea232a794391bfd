"""What the video and the HTML player both draw: the robot's meshes and placements, the foothold block.

The meshes are those Pinocchio loaded from the URDF (``robot.visual_model``),
in their geometry frames and scaled; their world placements follow from a
configuration by forward kinematics.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from .._optional import require
from ..model import Contact
from .robot import Robot

#: World height of the floor under the tilted foothold [m] (the foothold is a block standing on it).
FLOOR_HEIGHT = -0.12
BLOCK_RGBA = (0.55, 0.6, 0.7, 1.0)
CONTACT_RGBA = (0.95, 0.8, 0.1, 1.0)
COP_RGBA = (0.9, 0.1, 0.1, 1.0)
COM_RGBA = (0.1, 0.75, 0.2, 1.0)
LEG_RGBA = (0.15, 0.15, 0.15, 1.0)


class VisualMesh(NamedTuple):
    """One triangle mesh of the robot.

    Attributes:
        name: Geometry name (``<LINK>_0``...).
        vertices: Vertices in the geometry frame [m] (scaled), n x 3.
        triangles: Vertex indices, m x 3.
        rgba: Colour.
        parent_joint: Pinocchio joint the geometry is attached to.
        placement: Geometry frame in the joint frame (pin.SE3).
    """

    name: str
    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]
    rgba: NDArray[np.float64]
    parent_joint: int
    placement: Any


def visual_meshes(robot: Robot) -> list[VisualMesh]:
    """The triangle meshes of the robot's visual geometries (others, if any, are skipped)."""
    out = []
    for obj in robot.visual_model.geometryObjects:
        geom = obj.geometry
        if not hasattr(geom, "vertices"):
            continue
        verts = np.array(geom.vertices(), dtype=float) * np.asarray(obj.meshScale, dtype=float)
        tris = np.array([[t[0], t[1], t[2]] for t in (geom.tri_indices(i) for i in range(geom.num_tris))])
        out.append(
            VisualMesh(
                obj.name,
                verts,
                tris.astype(np.int64),
                np.array(obj.meshColor, dtype=float),
                int(obj.parentJoint),
                obj.placement,
            )
        )
    return out


def mesh_placements(robot: Robot, q: NDArray[np.float64]) -> list[Any]:
    """World placements (pin.SE3) of the visual geometries at configuration ``q``."""
    pin = require("pinocchio")
    vdata = pin.GeometryData(robot.visual_model)
    pin.updateGeometryPlacements(robot.model, robot.data, robot.visual_model, vdata, q)
    return [vdata.oMg[i] for i in range(len(robot.visual_model.geometryObjects))]


def foothold_block(contact: Contact, margin: float = 0.05) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Half-sizes [m] and centre [m] of the tilted foothold block whose top face is the contact plane."""
    half = np.abs(contact.vertices).max(axis=0) + margin
    depth = 0.5 * (contact.position[2] - FLOOR_HEIGHT) + 0.3
    center = contact.position - depth * contact.normal
    return np.array([half[0], half[1], depth]), center


def platform(contacts: Sequence[Contact], margin: float = 0.3) -> Contact:
    """A flat contact at z = 0 under flat footholds, ``margin`` [m] around them: the ground block drawn."""
    corners = np.vstack([c.world_vertices for c in contacts])
    low, high = corners.min(axis=0) - margin, corners.max(axis=0) + margin
    return Contact(0.5 * (low + high) * [1.0, 1.0, 0.0], half_sizes=tuple(0.5 * (high - low)[:2]))


def box_mesh(
    half: NDArray, center: NDArray, rotation: NDArray
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Vertices [m] and triangles of a box of half-sizes ``half`` [m]."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    verts = center + (corners * half) @ rotation.T
    faces = np.array(
        [
            [0, 2, 3],
            [0, 3, 1],
            [4, 5, 7],
            [4, 7, 6],
            [0, 1, 5],
            [0, 5, 4],
            [2, 6, 7],
            [2, 7, 3],
            [0, 4, 6],
            [0, 6, 2],
            [1, 3, 7],
            [1, 7, 5],
        ]
    )
    return verts, faces


__all__ = [
    "BLOCK_RGBA",
    "COM_RGBA",
    "CONTACT_RGBA",
    "COP_RGBA",
    "FLOOR_HEIGHT",
    "LEG_RGBA",
    "VisualMesh",
    "box_mesh",
    "foothold_block",
    "mesh_placements",
    "platform",
    "visual_meshes",
]
