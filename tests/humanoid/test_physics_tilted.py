"""The paper's tilted-foothold scenario under physics: foothold, pose, contact-consistent velocity."""

from __future__ import annotations

import numpy as np
import pytest
from humanoid_support import PHYSICS, require_modules

pytestmark = pytest.mark.integration
require_modules(PHYSICS)

from vhip.humanoid.physics import simulate  # noqa: E402


@pytest.fixture(scope="module")
def tilted():
    return simulate.setup(simulate.RunOptions(scenario="tilted", torque_limit=150.0))


def test_foothold_in_the_model(tilted):
    model = tilted.physics.model
    assert tilted.physics.foothold and model.geom("foothold").id >= 0
    assert tilted.physics.torque_limits.max() == 150.0


def test_initial_state_is_the_papers(tilted):
    pin = pytest.importorskip("pinocchio")
    robot = tilted.physics.robot
    q, v = tilted.q0, tilted.v0
    contact = tilted.limits.limits.cop_region
    p, R = robot.frame_pose(q, "r_sole")
    assert np.allclose(p, contact.position, atol=1e-5) and np.allclose(R, contact.rotation, atol=1e-4)
    pin.computeJointJacobians(robot.model, robot.data, q)
    pin.updateFramePlacements(robot.model, robot.data)
    J = pin.getFrameJacobian(
        robot.model, robot.data, robot.model.getFrameId("r_sole"), pin.LOCAL_WORLD_ALIGNED
    )
    assert np.abs(J @ v).max() < 1e-8  # the stance sole starts at rest on the foothold
    comd = pin.jacobianCenterOfMass(robot.model, robot.data, q) @ v
    assert 1.3 < np.linalg.norm(comd) < 1.5 and comd[2] == pytest.approx(0.5, abs=1e-6)
    momentum = pin.computeCentroidalMap(robot.model, robot.data, q) @ v
    assert momentum[:3] == pytest.approx(robot.mass * comd, abs=1e-8)
    assert np.abs(momentum[3:]).max() < 1e-8  # no angular momentum about the CoM, as the point mass


def test_tilted_plans_with_the_papers_limits_by_default(tilted):
    limits = tilted.limits.limits
    g = 9.81
    assert limits.lambda_min == pytest.approx(0.1 * g) and limits.lambda_max == pytest.approx(2.0 * g)
    assert tilted.limits.max_height < 1.0  # still bounded by the legs' reach
    assert simulate.RunOptions(scenario="tilted").plan_source == "sole"
    assert simulate.RunOptions().plan_source == "actuation"


def test_papers_push_recovered_at_150_nm(tilted):
    options = simulate.RunOptions(scenario="tilted", torque_limit=150.0, duration=2.5)
    m = simulate.run(options, progress=False, prepared=tilted).metrics
    assert not m["fell"] and m["came_to_rest"], m
    assert m["fallback_cycles"] == 0
    assert m["com_deviation_max"] < 0.010  # CoM within 10 mm of the point-mass plan
    assert m["sole_slip_max"] < 0.005 and m["sole_tilt_max"] < np.radians(2.0)
    assert m["peak_torque_ratio"] <= 1.0


def test_short_run_reports(tilted):
    options = simulate.RunOptions(scenario="tilted", torque_limit=150.0, duration=0.2)
    m = simulate.run(options, progress=False, prepared=tilted).metrics
    assert m["duration"] > 0.0 and "sole_tilt_max" in m and m["torque_limit"] == 150.0
