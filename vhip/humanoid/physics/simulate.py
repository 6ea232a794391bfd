r"""One physics run of JVRC-1: stand, settle, get pushed, recover (or fall), with its metrics.

Rates: physics :data:`~vhip.humanoid.physics.model.TIMESTEP` (1 kHz), the
whole-body QP every :data:`QP_PERIOD` (500 Hz, torques held in between), the
balance controller every :data:`CONTROL_PERIOD` (100 Hz) on the CoM measured
from the simulator's state. Between balance cycles the QP's CoM task applies
the pendulum's law :math:`\ddot{\mathbf{c}} = \lambda (\mathbf{c} - \mathbf{r})
+ \mathbf{g}` at the measured CoM.

A push is an external force pulse on the pelvis of :data:`PUSH_DURATION`
whose impulse changes the robot's CoM velocity by the given (VX, VY) [m/s]
(impulse = mass x velocity change). The point-mass plan it is compared with
starts from the CoM state measured when the pulse ends and runs the same
controller on the exact pendulum (:func:`vhip.model.integrate`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..._optional import require
from ..._progress import progress as progress_bar
from ...model import DEFAULT_GRAVITY, integrate
from ..errors import IKError
from .balance import BalanceController, planning_limits
from .model import JOINT_DAMPING, TIMESTEP, PhysicsModel, build_model
from .stance import REACH_MARGIN, Support, make_support, reach_height, standing_pose
from .wbc import Targets, WholeBodyQP

QP_PERIOD = 0.002
CONTROL_PERIOD = 0.01
PUSH_DURATION = 0.01
#: Without a push, the plan (and so the CoM drift) starts this late [s]: the soles first sink
#: into MuJoCo's soft contacts (about 1 mm).
SETTLE_TIME = 0.2
PUSH_TIME = 1.0
DURATION = 4.0
#: Rest CoM height above the soles [m]: the push-limit optimum of the actuation-limited plan
#: (lower: the knee cannot hold the rest stiffness; higher: smaller CoP region; docs/notes/humanoid.md).
TARGET_HEIGHT = 0.83
#: Pelvis and chest roll of the one-foot pose [rad]: leaning over the stance leg unloads its hip roll.
ONE_FOOT_ROLLS = (0.1, 0.3)
#: Pelvis and chest forward pitch of the standing poses [rad]: leaning the trunk forward moves the
#: hips back and the knees closer to the leg line, which unloads the knees (the hips take more).
PITCHES = {"one": (0.0, 0.0), "two": (0.0, 0.0)}
#: Rest: CoM within this distance [m] of the rest point, and speed below REST_SPEED [m/s].
REST_DISTANCE = 0.01
REST_SPEED = 0.02
#: Fell: CoM below FALL_HEIGHT [m], or pelvis or stance sole tilted beyond FALL_TILT [rad].
FALL_HEIGHT = 0.5
FALL_TILT = 0.5
#: Frames recorded per second for the video and the HTML player.
RECORD_FPS = 50.0


@dataclass
class RunOptions:
    """Options of one physics run.

    Attributes:
        support: ``"one"`` (right foot, left lifted) or ``"two"``.
        push: CoM velocity change of the push (VX, VY) [m/s], world frame; None: no push.
        push_time: Time of the push [s].
        torque_limit: Joint torque limit [N m] (None: the URDF's 100 N m).
        controller: ``"vhip"`` or ``"dcm"``.
        duration: Simulated time [s].
        target_height: Rest CoM height [m].
        record: Keep frames for a video or an HTML player.
        cop_margin: CoP margin to the CoP region's edges [m] (None: :data:`~.balance.COP_MARGIN`).
        max_height: Highest CoM height of the plan above the soles [m] (None: the legs' reach
            minus :data:`~.stance.REACH_MARGIN`).
        plan_limits: ``"actuation"``: the CoP region and stiffness bounds derived from the
            torque limits (:func:`~.balance.planning_limits`); ``"sole"``: the paper's point-mass
            limits (the whole sole, [0.1 g, 2 g]), the QP then finds what the torques allow.
            None: ``"actuation"`` on flat ground, ``"sole"`` in the tilted scenario, where the
            static moment-arm bound of a leg reaching to the foothold is below the rest
            stiffness at 100 N m (the robot then peaks at 94% of that torque).
        scenario: ``"flat"``, or ``"tilted"``: the paper's push-recovery scenario
            (:func:`tilted_setup`; ``support``, ``push`` and ``target_height`` are then ignored).
    """

    support: str = "one"
    push: tuple[float, float] | None = None
    push_time: float = PUSH_TIME
    torque_limit: float | None = None
    controller: str = "vhip"
    duration: float = DURATION
    target_height: float = TARGET_HEIGHT
    record: bool = False
    cop_margin: float | None = None
    max_height: float | None = None
    scenario: str = "flat"
    plan_limits: str | None = None

    @property
    def plan_source(self) -> str:
        """``plan_limits`` resolved (see the attribute)."""
        if self.plan_limits is not None:
            return self.plan_limits
        return "sole" if self.scenario == "tilted" else "actuation"


class Frame(NamedTuple):
    """A recorded frame: time [s], MuJoCo qpos, CoM [m], reference CoM [m], CoP [m]."""

    t: float
    qpos: NDArray[np.float64]
    com: NDArray[np.float64]
    com_ref: NDArray[np.float64]
    cop: NDArray[np.float64]


@dataclass
class RunResult:
    """Metrics (JSON-ready) and recorded frames of a run."""

    metrics: dict[str, Any]
    frames: list[Frame] = field(default_factory=list)
    polygon: NDArray[np.float64] | None = None
    physics: PhysicsModel | None = None


@dataclass
class Setup:
    """Everything a run needs, built once (the study reuses it across pushes)."""

    physics: PhysicsModel
    support: Support
    q0: NDArray[np.float64]
    limits: Any
    options: RunOptions
    gravity: float = DEFAULT_GRAVITY
    v0: NDArray[np.float64] | None = None


def setup(options: RunOptions, physics: PhysicsModel | None = None) -> Setup:
    """Model, support, standing pose, the legs' reach and the planning limits of a run."""
    if options.scenario == "tilted":
        return tilted_setup(options, physics)
    if physics is None:
        physics = build_model(options.torque_limit)
    robot = physics.robot
    support = make_support(options.support)
    feet = np.mean([support.poses[s][0] for s in support.stance], axis=0)
    rolls = ONE_FOOT_ROLLS if options.support == "one" else (0.0, 0.0)
    lean = {
        "pelvis_roll": rolls[0],
        "torso_roll": rolls[1],
        "pelvis_pitch": PITCHES[options.support][0],
        "torso_pitch": PITCHES[options.support][1],
    }
    if options.max_height is None:
        max_height = reach_height(robot, support, feet[:2], lean) - REACH_MARGIN
    else:
        max_height = options.max_height
    if not max_height >= options.target_height:
        raise IKError(
            f"target height {options.target_height:g} m above the legs' reach {max_height:.3f} m "
            "(minus the margin)"
        )
    kwargs = {} if options.cop_margin is None else {"cop_margin": options.cop_margin}
    rest = feet if options.support == "two" else None
    limits = None
    for _ in range(2):  # the rest CoP depends on the pose, the pose on the rest CoP: iterate once
        com = (feet if rest is None else rest) + np.array([0.0, 0.0, options.target_height])
        q = standing_pose(robot, support, com, **lean)
        limits = planning_limits(
            robot,
            q,
            support.stance,
            physics.torque_limits,
            options.target_height,
            max_height,
            DEFAULT_GRAVITY,
            rest,
            source=options.plan_source,
            **kwargs,
        )
        rest = limits.limits.cop_region.position
    return Setup(physics, support, q, limits, options)


#: Height [m] the tilted scenario is lifted by, so that the tilted foothold clears the floor.
TILTED_LIFT = 0.15


class Foothold(NamedTuple):
    """A tilted contact surface: position [m], rotation, half sizes [m] (of the sole it holds)."""

    position: NDArray[np.float64]
    rotation: NDArray[np.float64]
    half_sizes: tuple[float, float]


def contact_velocity(robot: Any, q: NDArray, sole: str, com_velocity: NDArray) -> NDArray[np.float64]:
    """Smallest joint-space velocity that puts the robot in the point mass's initial state.

    The sole is at rest, the CoM moves at ``com_velocity`` [m/s] and the angular momentum about
    the CoM is zero: the pendulum has none, and a velocity without that row carried 15.8 N m s in
    the tilted scenario, enough to make JVRC-1 fall at 0.8 s whatever the torque limit.
    """
    pin = require("pinocchio")
    model, data = robot.model, robot.data
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J_sole = pin.getFrameJacobian(model, data, model.getFrameId(sole), pin.LOCAL_WORLD_ALIGNED)
    J_com = pin.jacobianCenterOfMass(model, data, q)
    A_momentum = pin.computeCentroidalMap(model, data, q)[3:]  # angular momentum about the CoM
    A = np.vstack([J_sole, J_com, A_momentum])
    b = np.concatenate([np.zeros(6), com_velocity, np.zeros(3)])
    return np.linalg.lstsq(A, b, rcond=None)[0]


def tilted_setup(options: RunOptions, physics: PhysicsModel | None = None) -> Setup:
    """The paper's push-recovery scenario under physics (:func:`vhip.scenarios.push_recovery`).

    The right sole on the foothold rolled and pitched -0.3 rad and yawed 0.8 rad,
    0.35 m from the CoM, which starts 0.8 m high at 1.3 e_x + 0.2 e_y + 0.5 e_z m/s
    (frame of Fig. 1, about 1.4 m/s), the left foot lifted. The whole scene is
    lifted :data:`TILTED_LIFT` so that the foothold box clears the floor. The
    initial pose is the kinematic demo's (:func:`vhip.humanoid.scenario.build_scenario`),
    the initial velocity the smallest joint velocity with the stance sole at rest
    and the CoM at that velocity (:func:`contact_velocity`). The plan's
    ``max_height`` is JVRC-1's reach on the foothold
    (:func:`vhip.humanoid.kinematic.foothold_reach`).
    """
    from ...model import Contact
    from ..ik import STANCE_SOLE
    from ..kinematic import foothold_reach
    from ..robot import SOLE_HALF_SIZES
    from ..scenario import build_scenario

    robot = physics.robot if physics is not None else None
    if robot is None:
        from ..robot import load_robot
        from .model import ARMATURE

        robot = load_robot(armature=ARMATURE)
    scenario, _tasks, _offset = build_scenario(robot)
    lift = np.array([0.0, 0.0, TILTED_LIFT])
    base = scenario.contact
    contact = Contact(base.position + lift, base.rotation, half_sizes=SOLE_HALF_SIZES)
    if physics is None or not physics.foothold:
        physics = build_model(
            options.torque_limit, robot, Foothold(contact.position, contact.rotation, SOLE_HALF_SIZES)
        )
    q0 = scenario.q0.copy()
    q0[2] += TILTED_LIFT
    free = "l_sole" if STANCE_SOLE == "r_sole" else "r_sole"
    poses = {STANCE_SOLE: (contact.position, contact.rotation), free: robot.frame_pose(q0, free)}
    support = Support("tilted", (STANCE_SOLE,), (free,), poses)
    com0 = robot.com(q0)
    _leg, max_height = foothold_reach(robot, contact, com0)
    if options.max_height is not None:
        max_height = options.max_height
    limits = planning_limits(
        robot,
        q0,
        support.stance,
        physics.torque_limits,
        scenario.target_height,
        max_height,
        DEFAULT_GRAVITY,
        contact.position,
        source=options.plan_source,
        **({} if options.cop_margin is None else {"cop_margin": options.cop_margin}),
    )
    v0 = contact_velocity(robot, q0, STANCE_SOLE, scenario.comd)
    ready = replace(options, support="one", push=None, target_height=scenario.target_height)
    return Setup(physics, support, q0, limits, ready, DEFAULT_GRAVITY, v0)


def tilt(R: NDArray[np.float64]) -> float:
    """Angle [rad] between a frame's z-axis and the vertical."""
    return math.acos(max(-1.0, min(1.0, float(R[2, 2]))))


def point_mass_plan(
    controller: BalanceController, com: NDArray, comd: NDArray, steps: int, gravity: float
) -> NDArray[np.float64]:
    """CoM of the point mass under the same controller, one row per control period from (com, comd)."""
    out = np.zeros((steps + 1, 3))
    c, v = com.copy(), comd.copy()
    out[0] = c
    ground = float(controller.region.position[2])
    for k in range(steps):
        controls = controller.compute(c, v)
        c, v = integrate(c, v, controls.cop, controls.lambda_i, CONTROL_PERIOD, gravity)
        out[k + 1] = c
        if c[2] - ground < FALL_HEIGHT or np.linalg.norm(c - com) > 1.0:  # it fell: keep its last point
            out[k + 2 :] = c
            break
    return out


def run(
    options: RunOptions,
    progress: bool | None = None,
    prepared: Setup | None = None,
    trace: list[dict[str, Any]] | None = None,
) -> RunResult:
    """Simulate one run (module docstring); a fall ends the run early and is a result, not an error.

    ``trace``: a list that receives one dict per balance cycle (time, CoM state, plan, controls, the
    QP's CoM acceleration), for diagnosis.
    """
    mujoco = require("mujoco")
    ready = prepared if prepared is not None else setup(options)
    if ready.options.scenario == "tilted":
        options = replace(options, support="one", push=None, target_height=ready.options.target_height)
    physics, support, q0 = ready.physics, ready.support, ready.q0
    robot, m = physics.robot, physics.model
    g = ready.gravity
    d = mujoco.MjData(m)
    v0 = ready.v0 if ready.v0 is not None else np.zeros(robot.model.nv)
    physics.state.to_mujoco(q0, v0, d.qpos, d.qvel)
    mujoco.mj_forward(m, d)
    balance = BalanceController(options.controller, ready.limits, options.target_height, g, robot.mass)
    planner = BalanceController(options.controller, ready.limits, options.target_height, g, robot.mass)
    qp = WholeBodyQP(robot, physics.torque_limits, JOINT_DAMPING, (0.11, 0.045))
    pelvis = m.body("PELVIS_S").id
    sole_ids = {name: m.geom(name).id for name in ("r_sole", "l_sole")}
    swing = {name: support.poses[name] for name in support.swing}
    orientations = {name: robot.frame_pose(q0, name)[1] for name in ("PELVIS_S", "WAIST_R_S")}
    steps = round(options.duration / TIMESTEP)
    qp_every = round(QP_PERIOD / TIMESTEP)
    control_every = round(CONTROL_PERIOD / TIMESTEP)
    record_every = max(1, round(1.0 / (RECORD_FPS * TIMESTEP)))
    push_start = round(options.push_time / TIMESTEP) if options.push else -1
    push_steps = round(PUSH_DURATION / TIMESTEP)
    # a run that starts moving (the tilted scenario) is planned from its first step
    settle_steps = 0 if ready.v0 is not None else min(round(SETTLE_TIME / TIMESTEP), steps - 1)
    push_force = np.zeros(3)
    if options.push:
        push_force[:2] = robot.mass * np.asarray(options.push, dtype=float) / PUSH_DURATION
    initial_soles = {}
    controls = None
    tau = np.zeros(robot.model.nv - 6)
    rec = _Recorder(steps)
    frames: list[Frame] = []
    plan: NDArray | None = None
    plan_start = 0
    fell_at: float | None = None
    ground = float(balance.region.position[2])
    balance.compute(balance.rest_point(), np.zeros(3))  # load the compiled solver before timing
    wall = time.perf_counter()
    cpu = time.process_time()
    velocity_before = np.zeros(3)
    for k in progress_bar(range(steps), total=steps, desc="physics", enabled=progress):
        t = k * TIMESTEP
        if k % qp_every == 0:
            q, v = physics.state.to_pinocchio(d.qpos, d.qvel)
            state = qp.update(q, v)
            if k % control_every == 0:
                start = time.perf_counter()
                controls = balance.compute(state.com, state.com_velocity, t)
                rec.stabilizer_times.append(time.perf_counter() - start)
            com_acc = controls.lambda_i * (state.com - controls.cop)
            com_acc[2] -= g
            result = qp.solve(Targets(com_acc, support.stance, swing, orientations, q0))
            rec.qp_times.append(result.solve_time)
            rec.qp_failures += not result.solved
            tau = result.tau
            physics.state.controls(tau, d.ctrl)
        if plan is None and (
            (push_start < 0 and k == settle_steps) or (push_start >= 0 and k == push_start + push_steps)
        ):
            plan_start = k
            if push_start >= 0:
                rec.push_velocity = (state.com_velocity - velocity_before).tolist()
            planning, planning_cpu = time.perf_counter(), time.process_time()
            plan = point_mass_plan(
                planner, state.com, state.com_velocity, (steps - k) // control_every + 1, g
            )
            wall += time.perf_counter() - planning  # the plan is a metric, not part of the control loop
            cpu += time.process_time() - planning_cpu
        if k == push_start:
            velocity_before = state.com_velocity.copy()
        d.xfrc_applied[pelvis, :3] = push_force if push_start <= k < push_start + push_steps else 0.0
        if k == 0:
            initial_soles = {
                name: (d.geom_xpos[i].copy(), d.geom_xmat[i].reshape(3, 3).copy())
                for name, i in sole_ids.items()
            }
        if trace is not None and k % control_every == 0:
            trace.append(
                {
                    "t": t,
                    "com": state.com.copy(),
                    "comd": state.com_velocity.copy(),
                    "plan": None if plan is None else plan[(k - plan_start) // control_every].copy(),
                    "cop": np.array(controls.cop),
                    "lambda": controls.lambda_i,
                    "fallback": controls.fallback is not None,
                    "com_acc_target": com_acc.copy(),
                    "com_acc_qp": result.com_acceleration.copy(),
                    "tau_ratio": float(np.max(np.abs(tau) / physics.torque_limits)),
                }
            )
        if k % control_every == 0 and plan is not None:
            ref = plan[(k - plan_start) // control_every]
            rec.deviation = max(rec.deviation, float(np.linalg.norm(state.com - ref)))
            rec.com_height_max = max(rec.com_height_max, float(state.com[2] - ground))
            rec.plan_height_max = max(rec.plan_height_max, float(ref[2] - ground))
        rec.step(d, m, physics, support, sole_ids, initial_soles, pelvis)
        if k % record_every == 0 and options.record:
            ref = (
                plan[min(len(plan) - 1, (k - plan_start) // control_every)] if plan is not None else state.com
            )
            frames.append(Frame(t, d.qpos.copy(), state.com.copy(), ref.copy(), np.array(controls.cop)))
        if k % control_every == 0:
            rec.rest(t, state.com, state.com_velocity, balance.rest_point(), k >= push_start + push_steps)
            if state.com[2] < FALL_HEIGHT or rec.pelvis_tilt > FALL_TILT or rec.sole_tilt > FALL_TILT:
                fell_at = t
                break
        mujoco.mj_step(m, d)
    elapsed = time.perf_counter() - wall
    cpu_time = time.process_time() - cpu
    simulated = (k + 1) * TIMESTEP
    metrics = rec.metrics(options, physics, balance, fell_at, simulated, elapsed, ready)
    metrics["real_time_factor_cpu"] = simulated / cpu_time if cpu_time > 0 else None
    polygon = ready.limits.point_mass_region.world_vertices
    return RunResult(metrics, frames, polygon, physics)


class _Recorder:
    """Running maxima and timings of a run."""

    def __init__(self, steps: int) -> None:
        self.qp_times: list[float] = []
        self.stabilizer_times: list[float] = []
        self.qp_failures = 0
        self.deviation = 0.0
        self.push_velocity: list[float] | None = None
        self.com_height_max = 0.0
        self.plan_height_max = 0.0
        self.torque_ratio = 0.0
        self.slip = 0.0
        self.sole_tilt = 0.0
        self.sole_tilt_max = 0.0
        self.pelvis_tilt = 0.0
        self.self_collision = False
        self.collision_pairs: set[tuple[str, str]] = set()
        self.rest_since: float | None = None

    def step(
        self,
        d: Any,
        m: Any,
        physics: PhysicsModel,
        support: Support,
        sole_ids: dict,
        initial: dict,
        pelvis: int,
    ) -> None:
        limits = physics.torque_limits
        force = d.actuator_force[physics.state.actuator]
        self.torque_ratio = max(self.torque_ratio, float(np.max(np.abs(force) / limits)))
        self.sole_tilt = 0.0
        for name in support.stance:
            i = sole_ids[name]
            p0, R0 = initial[name]
            shift = d.geom_xpos[i] - p0
            shift -= (shift @ R0[:, 2]) * R0[:, 2]  # in the sole's initial plane
            self.slip = max(self.slip, float(np.linalg.norm(shift)))
            self.sole_tilt = max(self.sole_tilt, tilt(R0.T @ d.geom_xmat[i].reshape(3, 3)))
        self.sole_tilt_max = max(self.sole_tilt_max, self.sole_tilt)
        self.pelvis_tilt = tilt(d.xmat[pelvis].reshape(3, 3))
        if d.ncon:
            geoms = d.contact.geom[: d.ncon]
            bodies = m.geom_bodyid[geoms]
            robot = np.all(bodies > 0, axis=1)  # two robot bodies in contact: a self-collision
            for b1, b2 in bodies[robot]:
                self.self_collision = True
                self.collision_pairs.add(tuple(sorted((m.body(b1).name, m.body(b2).name))))

    def rest(self, t: float, com: NDArray, comd: NDArray, rest_point: NDArray, after_push: bool) -> None:
        at_rest = np.linalg.norm(com - rest_point) <= REST_DISTANCE and np.linalg.norm(comd) <= REST_SPEED
        if not (at_rest and after_push):
            self.rest_since = None
        elif self.rest_since is None:
            self.rest_since = t

    def metrics(
        self,
        options: RunOptions,
        physics: PhysicsModel,
        balance: BalanceController,
        fell_at: float | None,
        simulated: float,
        elapsed: float,
        ready: Setup,
    ) -> dict[str, Any]:
        qp = np.array(self.qp_times)
        stab = np.array(self.stabilizer_times)
        fell = fell_at is not None
        limits = ready.limits.limits
        comd0 = None
        if ready.v0 is not None:
            robot = physics.robot
            require("pinocchio").centerOfMass(robot.model, robot.data, ready.q0, ready.v0)
            comd0 = np.array(robot.data.vcom[0]).round(6).tolist()
        return {
            "scenario": options.scenario,
            "initial_com_velocity": comd0,
            "plan_limits": options.plan_source,
            "support": options.support,
            "controller": options.controller,
            "push": list(options.push) if options.push else None,
            "push_time": options.push_time if options.push else None,
            "push_velocity_measured": self.push_velocity,
            "torque_limit": float(physics.torque_limits.max()),
            "duration": simulated,
            "fell": fell,
            "fall_time": fell_at,
            "came_to_rest": (not fell) and self.rest_since is not None,
            "time_to_rest": None
            if fell or self.rest_since is None
            else (self.rest_since - (options.push_time if options.push else 0.0)),
            "com_deviation_max": self.deviation,
            "peak_torque_ratio": self.torque_ratio,
            "sole_slip_max": self.slip,
            "sole_tilt_max": self.sole_tilt_max,
            "real_time_factor": simulated / elapsed,
            "self_collision": self.self_collision,
            "self_collision_pairs": sorted(["/".join(p) for p in self.collision_pairs]),
            "fallback_cycles": len(balance.fallback_times),
            "fallback_first_time": balance.fallback_times[0] if balance.fallback_times else None,
            "fallback_reason": balance.fallback_reason,
            "qp_failures": self.qp_failures,
            "stabilizer_solve_time_mean": float(stab.mean()) if stab.size else None,
            "stabilizer_solve_time_max": float(stab.max()) if stab.size else None,
            "qp_solve_time_mean": float(qp.mean()) if qp.size else None,
            "qp_solve_time_max": float(qp.max()) if qp.size else None,
            "lambda_bounds": [limits.lambda_min, limits.lambda_max],
            "normal_force_max": limits.normal_force_max if math.isfinite(limits.normal_force_max) else None,
            "cop_region": limits.cop_region.world_vertices.round(5).tolist(),
            "rest_cop": limits.cop_region.position.round(5).tolist(),
            "target_height": options.target_height,
            "max_height": ready.limits.max_height,
            "cop_margin": ready.limits.cop_margin,
            "com_height_max": self.com_height_max,
            "plan_height_max": self.plan_height_max,
            "mass": physics.robot.mass,
        }


__all__ = [
    "CONTROL_PERIOD",
    "DURATION",
    "PUSH_DURATION",
    "PUSH_TIME",
    "QP_PERIOD",
    "TARGET_HEIGHT",
    "Frame",
    "RunOptions",
    "RunResult",
    "Setup",
    "point_mass_plan",
    "run",
    "setup",
    "tilt",
]
