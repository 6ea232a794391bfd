"""Contact polygons: halfspaces, margins, heights, horizontal projection."""

from __future__ import annotations

import numpy as np
import pytest

import vhip
from vhip.model import rotation_from_rpy


def test_rectangle_halfspace_and_margin():
    c = vhip.Contact([1.0, 2.0, 0.0], np.eye(3), half_sizes=(0.12, 0.06))
    A, _ = c.halfspace
    assert A.shape == (4, 2) and np.allclose(np.linalg.norm(A, axis=1), 1)
    assert np.isclose(c.margin([1.0, 2.0, 0.0]), 0.06)
    assert c.contains([1.1, 2.0, 0.0]) and not c.contains([1.13, 2.0, 0.0])
    assert c.contains([1.1, 2.0, 0.0], margin=0.015) is True
    assert c.contains([1.1, 2.0, 0.0], margin=0.03) is False


def test_polygon_from_vertices_any_order():
    verts = [[0.1, 0.0], [-0.05, 0.08], [-0.05, -0.08], [0.0, 0.1]]
    c = vhip.Contact([0, 0, 0], shape=None, vertices=verts)
    assert len(c.vertices) == 4
    assert c.contains([0.0, 0.0, 0.0])
    with pytest.raises(vhip.ProblemError, match="convex"):
        vhip.Contact([0, 0, 0], vertices=[[0, 0], [1, 0], [0.1, 0.1], [0, 1]])


def test_tilted_surface_height_and_zbar():
    rot = rotation_from_rpy(0.2, -0.3, 0.5)
    c = vhip.Contact([0.1, 0.2, 0.05], rot, half_sizes=(0.12, 0.06))
    n = c.normal
    for x, y in [(0.1, 0.2), (0.2, 0.1), (-0.1, 0.3)]:
        z = c.surface_height(x, y)
        assert abs((np.array([x, y, z]) - c.position) @ n) < 1e-14
    com = np.array([0.0, 0.0, 0.9])
    zbar = c.height_above(com)
    assert np.isclose(com[2] - c.surface_height(0.0, 0.0), zbar)


def test_horizontal_halfspace_is_vertical_projection(rng):
    rot = rotation_from_rpy(0.3, 0.25, 0.4)
    c = vhip.Contact([0.2, 0.1, 0.0], rot, half_sizes=(0.12, 0.06))
    ex = np.array([np.cos(0.7), np.sin(0.7), 0.0])
    ey = np.array([-ex[1], ex[0], 0.0])
    A, b = c.horizontal_halfspace(ex, ey)
    for _ in range(200):
        p = rng.uniform(-0.2, 0.2, 2)
        h = p[0] * ex + p[1] * ey
        world = c.position + h
        world[2] = c.surface_height(world[0], world[1])
        inside_3d = c.margin(world) > 0
        assert inside_3d == bool(np.all(A @ p < b))


def test_contact_rejects_bad_data():
    with pytest.raises(vhip.ProblemError, match="position"):
        vhip.Contact([0, np.nan, 0], half_sizes=(0.1, 0.1))
    with pytest.raises(vhip.ProblemError, match="rotation"):
        vhip.Contact([0, 0, 0], 2 * np.eye(3), half_sizes=(0.1, 0.1))
    with pytest.raises(vhip.ProblemError, match="half_sizes"):
        vhip.Contact([0, 0, 0], half_sizes=(0.1, -0.1))
    with pytest.raises(vhip.ProblemError, match="normal"):
        vhip.Contact([0, 0, 0], rotation_from_rpy(np.pi / 2, 0, 0), half_sizes=(0.1, 0.1))
