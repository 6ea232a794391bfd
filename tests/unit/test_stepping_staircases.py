"""The capture-walkgen staircases generated from their published poses."""

from __future__ import annotations

import numpy as np

from vhip.stepping import staircases


def test_regular_staircase_geometry():
    stairs = staircases.regular()
    assert len(stairs) == 12
    z = np.array([c.position[2] for c in stairs])
    x = np.array([c.position[0] for c in stairs])
    assert np.allclose(np.diff(z[1:]), 0.15) and np.allclose(np.diff(x[1:]), 0.3)
    assert all(np.allclose(c.normal, [0, 0, 1]) for c in stairs)


def test_elliptic_staircase_geometry():
    stairs = staircases.elliptic()
    assert len(stairs) == 26
    z = np.array([c.position[2] for c in stairs])
    assert 0.79 < z.min() < 0.81 and 1.99 < z.max() < 2.01
    tilt = np.array([np.arccos(c.normal[2]) for c in stairs])
    assert tilt.max() > 0.2 and np.all(tilt < 0.35)
