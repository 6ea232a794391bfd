"""The MuJoCo model of JVRC-1 built from the URDF equals the Pinocchio model."""

from __future__ import annotations

import numpy as np
import pytest
from humanoid_support import PHYSICS, require_modules

pytestmark = pytest.mark.integration
require_modules(PHYSICS)

import mujoco  # noqa: E402
import pinocchio as pin  # noqa: E402

from vhip.humanoid.physics.model import SOLE_HALF_THICKNESS, build_model, quat_matrix  # noqa: E402


@pytest.fixture(scope="module")
def physics():
    return build_model()


@pytest.fixture(scope="module")
def states(physics):
    """Random configurations and velocities of the Pinocchio model, and the same states in MuJoCo."""
    rng = np.random.default_rng(3)
    model = physics.robot.model
    out = []
    for _ in range(3):
        q = pin.randomConfiguration(
            model, np.maximum(model.lowerPositionLimit, -2), np.minimum(model.upperPositionLimit, 2)
        )
        q[:3] = rng.normal(size=3)
        v = rng.normal(size=model.nv)
        data = mujoco.MjData(physics.model)
        physics.state.to_mujoco(q, v, data.qpos, data.qvel)
        mujoco.mj_forward(physics.model, data)
        out.append((q, v, data))
    return out


def test_structure(physics):
    m = physics.model
    assert (m.nq, m.nv, m.nu, m.neq) == (39, 38, 32, 0)  # free base, fingers welded, no mimic equality
    assert sum(m.body_mass) == pytest.approx(physics.robot.mass, abs=1e-10)
    floor_bits = [
        m.geom(i).name for i in range(m.ngeom) if m.geom_contype[i] & 1 or m.geom_conaffinity[i] & 1
    ]
    assert sorted(floor_bits) == ["floor", "l_sole", "r_sole"]  # the only contact with the ground
    capsules = [m.geom(i).name for i in range(m.ngeom) if m.geom_contype[i] & ~1]
    assert len(capsules) == 5  # thighs, shanks, torso: leg-to-leg and leg-to-torso collisions
    assert np.all(physics.torque_limits == 100.0)  # the URDF's effort limits
    for i in range(m.nu):  # the joint's actuator-force clamp is the motor's range, not a silent clip
        joint = m.actuator_trnid[i, 0]
        assert np.allclose(m.jnt_actfrcrange[joint], m.actuator_ctrlrange[i])


def test_torque_limit_option():
    physics = build_model(torque_limit=150.0)
    m = physics.model
    assert np.allclose(m.actuator_ctrlrange, [[-150.0, 150.0]] * m.nu)
    assert np.allclose(m.jnt_actfrcrange[1:], [[-150.0, 150.0]] * (m.njnt - 1))


def test_round_trip(physics, states):
    for q, v, data in states:
        q2, v2 = physics.state.to_pinocchio(data.qpos, data.qvel)
        assert np.allclose(q2, q, atol=1e-14) and np.allclose(v2, v, atol=1e-14)


def test_com_and_soles(physics, states):
    model, pdata = physics.robot.model, physics.robot.data
    for q, _v, data in states:
        assert np.allclose(pin.centerOfMass(model, pdata, q), data.subtree_com[1], atol=1e-10)
        pin.framesForwardKinematics(model, pdata, q)
        for sole in ("r_sole", "l_sole"):
            geom = physics.model.geom(sole).id
            R = data.geom_xmat[geom].reshape(3, 3)
            bottom = data.geom_xpos[geom] - SOLE_HALF_THICKNESS * R[:, 2]
            frame = pdata.oMf[model.getFrameId(sole)]
            assert np.allclose(bottom, frame.translation, atol=1e-10)
            assert np.allclose(R, frame.rotation, atol=1e-10)


def test_mass_matrix_and_bias_forces(physics, states):
    model, pdata = physics.robot.model, physics.robot.data
    m = physics.model
    for q, v, data in states:
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, data, M)
        T = physics.state.velocity_jacobian(data.qpos)
        M_pin = pin.crba(model, pdata, q)
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
        assert np.max(np.abs(T.T @ M @ T - M_pin)) < 1e-10
        # qvel = T v, so qacc = T a + Tdot v with Tdot v = [R (w x v_lin), 0...]
        Tdot_v = np.zeros(m.nv)
        Tdot_v[:3] = quat_matrix(data.qpos[3:7]) @ np.cross(v[3:6], v[:3])
        bias = T.T @ (data.qfrc_bias + M @ Tdot_v)
        assert np.max(np.abs(bias - pin.nonLinearEffects(model, pdata, q, v))) < 1e-10


def test_actuator_torque_not_clipped_below_limit(physics):
    m = physics.model
    data = mujoco.MjData(m)
    data.qpos[2] = 1.0
    data.ctrl[:] = 90.0
    mujoco.mj_forward(m, data)
    assert np.allclose(data.actuator_force, 90.0)
    data.ctrl[:] = 250.0
    mujoco.mj_forward(m, data)
    assert np.allclose(data.actuator_force, 100.0)
