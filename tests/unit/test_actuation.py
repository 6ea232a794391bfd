"""Actuation-aware limits (vhip.control.actuation), pure NumPy, no robot model."""

from __future__ import annotations

import numpy as np
import pytest

from vhip.control import actuation as act
from vhip.exceptions import ProblemError
from vhip.model import Contact

G = 9.81
SOLE = Contact([0.0, 0.0, 0.0], half_sizes=(0.11, 0.045))
#: JVRC-like ankle: 3.5 cm behind the sole centre, 10.77 cm above it; roll (x) and pitch (y) axes
ANKLE = act.AnkleGeometry(np.array([-0.035, 0.0, 0.1077]), np.eye(3)[:2], np.array([100.0, 100.0]))


def test_ankle_in_sole_frame():
    yaw = 0.3
    R = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
    origin = np.array([1.0, 2.0, 0.5])
    world = act.ankle_in_sole(origin, R, origin + R @ ANKLE.position, ANKLE.axes @ R.T, [100.0, 100.0])
    assert np.allclose(world.position, ANKLE.position) and np.allclose(world.axes, ANKLE.axes)
    with pytest.raises(ProblemError, match="unit"):
        act.ankle_in_sole(origin, R, origin, [[2.0, 0, 0]], [100.0])
    with pytest.raises(ProblemError, match="positive"):
        act.ankle_in_sole(origin, R, origin, [[1.0, 0, 0]], [0.0])


def test_normal_force_bound():
    assert act.normal_force_bound(62.4, 2 * G, 0.78) == pytest.approx(62.4 * 2 * G * 0.78)
    with pytest.raises(ProblemError):
        act.normal_force_bound(-1.0, G, 0.8)


def test_ankle_torque_caps_the_cop_ahead_of_the_ankle():
    force = 950.0
    region = act.cop_region(SOLE, ANKLE, force)
    xs = region.world_vertices[:, 0]
    # 100 N m at 950 N: 10.5 cm ahead of the ankle, i.e. 7 cm ahead of the sole centre (issue 14)
    assert xs.max() == pytest.approx(-0.035 + 100.0 / force, abs=1e-12)
    assert xs.min() == pytest.approx(-0.11)  # the heel edge binds first
    ys = region.world_vertices[:, 1]
    assert ys.max() == pytest.approx(0.045)  # roll: 10.5 cm > the half-width
    assert np.allclose(region.position, SOLE.position)  # "keep" keeps the sole's origin


def test_every_cop_of_the_region_respects_the_torque_limits():
    rng = np.random.default_rng(0)
    force, ratio = 700.0, 0.2
    region = act.cop_region(SOLE, ANKLE, force, tangential_ratio=ratio, margin=0.01)
    assert min(SOLE.margin(v) for v in region.world_vertices) >= 0.01 - 1e-12
    for vertex in region.world_vertices:
        for _ in range(20):
            angle = rng.uniform(0, 2 * np.pi)
            f = np.array([ratio * force * np.cos(angle), ratio * force * np.sin(angle), force])
            tau = np.cross(vertex - ANKLE.position, f)
            assert np.all(np.abs(tau[:2]) <= 100.0 + 1e-9)


def test_margin_and_centre():
    region = act.cop_region(SOLE, ANKLE, 950.0, margin=0.02, position="centre")
    xs = region.world_vertices[:, 0]
    assert xs.min() == pytest.approx(-0.09) and xs.max() == pytest.approx(-0.035 + 100.0 / 950.0, abs=1e-12)
    assert region.margin(region.position) == pytest.approx(region.inradius, abs=1e-9)


def test_region_errors():
    with pytest.raises(ProblemError, match="cannot hold"):
        act.cop_region(SOLE, ANKLE, 950.0, tangential_ratio=1.0)
    with pytest.raises(ProblemError, match="no CoP region"):
        act.cop_region(SOLE, ANKLE, 950.0, margin=0.05)
    with pytest.raises(ProblemError, match="inside"):
        act.cop_region(SOLE, ANKLE, 4000.0)  # 2.5 cm ahead of the ankle: the sole centre is outside


def test_support_region_two_feet():
    right = Contact([0.0, -0.1, 0.0], half_sizes=(0.11, 0.045))
    left = Contact([0.0, 0.1, 0.0], half_sizes=(0.11, 0.045))
    hull = act.support_region([right, left])
    assert len(hull.vertices) == 4
    assert np.allclose(hull.position, 0.0, atol=1e-12) and hull.inradius == pytest.approx(0.11)
    middle = act.support_region([right, left], position=[0.0, 0.0, 0.0])
    assert np.allclose(middle.position, 0.0) and np.allclose(middle.world_vertices, hull.world_vertices)
    with pytest.raises(ProblemError, match="plane"):
        act.support_region([right, Contact([0.0, 0.1, 0.1], half_sizes=(0.1, 0.04))])


def test_shared_support_region_two_feet():
    right = Contact([0.0, -0.1, 0.0], half_sizes=(0.11, 0.045))
    left = Contact([0.0, 0.1, 0.0], half_sizes=(0.11, 0.045))
    force = 1000.0  # alone, a sole holds its CoP 6.5 cm ahead of its centre; shared, the whole sole
    region = act.shared_support_region([right, left], [ANKLE, ANKLE], force)
    world = region.world_vertices
    front = -0.035 + 100.0 / force
    assert world[:, 0].max() == pytest.approx(0.11)  # between the feet: the even split reaches the toes
    assert np.abs(world[:, 1]).max() == pytest.approx(0.145)  # the outer edges, each sole alone
    for y in (-0.145, 0.145):  # under one sole, its ankle holds the whole force
        outer = world[np.isclose(world[:, 1], y)]
        assert outer[:, 0].max() == pytest.approx(front, abs=1e-9)
    assert region.margin([0.1, 0.0, 0.0]) > 0.0 and region.margin([0.1, 0.1, 0.0]) < 0.0
    # the load-share hull (even split everywhere) is looser at the outer front corners
    loose = act.support_region([right, left])
    assert loose.world_vertices[:, 0].max() == pytest.approx(0.11)
    limits = act.actuation_limits(
        [right, left], [ANKLE, ANKLE], 62.4, 0.1 * G, 2 * G, 0.8, 0.8, G, shared=True
    )
    again = act.shared_support_region([right, left], [ANKLE, ANKLE], limits.normal_force_max)
    assert np.allclose(limits.cop_region.world_vertices, again.world_vertices)


def test_stiffness_bounds_from_leg_torques():
    arm = act.lever_arm([0.05, 0.0, 0.4], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.8])
    assert arm == pytest.approx(0.05)
    lo, hi = act.stiffness_bounds(62.4, 0.1 * G, 2 * G, 0.8, [arm], [100.0], G / 0.78)
    assert lo == pytest.approx(0.1 * G) and hi == pytest.approx(2 * G)  # 40 s^-2 from the knee
    lo, hi = act.stiffness_bounds(62.4, 0.1 * G, 2 * G, 0.8, [arm, 0.15], [100.0, 100.0], G / 0.78)
    assert hi == pytest.approx(100.0 / (62.4 * 0.8 * 0.15))
    with pytest.raises(ProblemError, match="rest stiffness"):
        act.stiffness_bounds(62.4, 0.1 * G, 2 * G, 0.8, [0.5], [30.0], G / 0.78)


def test_actuation_limits_chain():
    limits = act.actuation_limits(
        [SOLE],
        [ANKLE],
        62.4,
        0.1 * G,
        2 * G,
        0.78,
        0.8,
        G,
        leg_lever_arms=[0.15],
        leg_torque_limits=[100.0],
        cop_margin=0.01,
    )
    assert limits.lambda_max == pytest.approx(100.0 / (62.4 * 0.8 * 0.15))
    assert limits.normal_force_max == pytest.approx(62.4 * limits.lambda_max * 0.8)
    front = limits.cop_region.world_vertices[:, 0].max()
    assert front == pytest.approx(min(0.11 - 0.01, -0.035 + 100.0 / limits.normal_force_max))


def test_braking_fallback():
    region = act.cop_region(SOLE, ANKLE, 950.0, margin=0.01)
    controls = act.braking_fallback(
        region, [0.05, 0.0, 0.7], [1.0, 0.0, -0.5], 0.1 * G, 2 * G, 0.78, G, "no capture solution"
    )
    assert controls.fallback == "no capture solution" and controls.status == "fallback"
    assert controls.cop[0] == pytest.approx(region.world_vertices[:, 0].max())  # front edge: braking
    assert controls.lambda_i == pytest.approx(2 * G)  # falling and low: maximal stiffness
    assert region.margin(controls.cop) >= -1e-12
