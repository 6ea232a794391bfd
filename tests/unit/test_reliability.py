"""Immutable problems, thread safety, bounded work and validation of what a stabilizer must hold."""

from __future__ import annotations

import threading

import numpy as np
import pytest
from helpers import LMAX, LMIN, G, random_problem

import vhip
from vhip.control import Stabilizer3D


def test_problems_are_immutable_and_with_state_revalidates():
    p = vhip.CaptureProblem(LMIN, LMAX, 0.8, 0.8, 0.0, 2.0, 4.0)
    for name, value in (("nb_steps", 5), ("init_zbar", 1.2), ("lambda_max", 1.0), ("gravity", 1.0)):
        with pytest.raises(AttributeError):
            setattr(p, name, value)
    q = p.with_state(init_zbar=1.2)
    assert q.init_zbar == 1.2 and p.init_zbar == 0.8 and q.limits is p.limits
    # the changed problem is solved as changed (the stale-problem bug of 0.1)
    fresh = vhip.CaptureProblem(LMIN, LMAX, 0.8, 1.2, 0.0, 2.0, 4.0)
    a, b = vhip.solve_capture_problem(q), vhip.solve_capture_problem(fresh)
    assert a.status == b.status
    if a.found:
        assert np.allclose(a.phi, b.phi) and q.constraint_violation(a.phi) <= 1e-9
    for kwargs, field in (
        ({"init_zbar": -1.0}, "init_zbar"),
        ({"init_zbar": float("nan")}, "init_zbar"),
        ({"init_zbar_deriv": "0.1"}, "init_zbar_deriv"),
        ({"init_omega_min": -0.5}, "init_omega_min"),
        ({"init_omega_max": float("inf")}, "init_omega_max"),
        ({"init_omega_max": 1 + 2j}, "init_omega_max"),
    ):
        with pytest.raises(vhip.ProblemError) as info:
            p.with_state(**kwargs)
        assert info.value.field == field
    assert p.with_state(init_zbar=np.float32(0.9)).init_zbar == pytest.approx(0.9)


def _run_threads(function, items, threads=4):
    results = [None] * len(items)
    errors = []

    def work(start):
        try:
            for i in range(start, len(items), threads):
                results[i] = function(items[i])
        except Exception as exc:
            errors.append(exc)

    pool = [threading.Thread(target=work, args=(k,)) for k in range(threads)]
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    assert not errors, errors
    return results


def _summary(solution):
    return (solution.status, None if solution.phi is None else solution.phi.round(12).tobytes())


@pytest.mark.parametrize("solver", vhip.available_solvers)
def test_solvers_give_the_same_results_from_four_threads(solver):
    rng = np.random.default_rng(7)
    problems = [random_problem(rng) for _ in range(60 if solver == "ipopt" else 400)]
    serial = [_summary(vhip.solve_capture_problem(p, solver)) for p in problems]
    threaded = _run_threads(lambda p: _summary(vhip.solve_capture_problem(p, solver)), problems)
    assert threaded == serial


def _controls_summary(controller, state):
    try:
        c = controller.compute(*state)
    except vhip.NoSolutionFound as exc:
        return ("none", exc.solution.status)
    return (c.cop.round(12).tobytes(), round(c.lambda_i, 12), c.cop_gain)


@pytest.mark.parametrize("cop_gain", [2.0, "adaptive"])
def test_one_stabilizer_shared_by_four_threads_gives_the_serial_results(cop_gain):
    rng = np.random.default_rng(3)
    foot = vhip.Contact.from_rpy([0.25, -0.1, 0.02], [-0.2, -0.25, 0.4], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX, cop_gain=cop_gain)
    states = []
    for _ in range(2000):
        com = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.7, 0.95)])
        comd = np.array([rng.uniform(-0.2, 1.2), rng.uniform(-0.5, 0.3), rng.uniform(-0.3, 0.4)])
        states.append((com, comd))
    serial = [_controls_summary(ctrl, s) for s in states]
    threaded = _run_threads(lambda s: _controls_summary(ctrl, s), states)
    assert threaded == serial
    assert any(r[0] == "none" for r in serial) and any(r[0] != "none" for r in serial)


def test_runs_and_grids_are_bounded_with_the_reason():
    foot = vhip.Contact([0.2, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX)
    for kwargs in ({"dt": 1e-300}, {"duration": 1e300}, {"dt": 1e-6, "duration": 10.0}):
        with pytest.raises(vhip.ProblemError, match="max_cycles"):
            vhip.simulate(ctrl, [0, 0, 0.8], [0.5, 0, 0], **kwargs)
    with pytest.raises(vhip.ProblemError, match=r"nb_steps.*<= 1000"):
        vhip.CaptureProblem(LMIN, LMAX, 0.8, 0.8, 0.0, 2.0, 4.0, nb_steps=100_000)
    with pytest.raises(vhip.ProblemError, match="nb_steps"):
        Stabilizer3D(foot, 0.8, LMIN, LMAX, nb_steps=10**8)
    backend = vhip.get_backend("dedicated")
    capped = type(backend)(max_iterations=1)
    p = vhip.CaptureProblem(LMIN, LMAX, 0.8, 0.85, 0.1, 2.5, 4.4)
    sol = capped.solve(p)
    # one Newton step cannot converge: the outcome is a status, never a hang
    assert sol.status in (vhip.SolutionStatus.FEASIBLE, vhip.SolutionStatus.ITERATION_LIMIT)


def test_a_stabilizer_must_be_able_to_hold_its_rest():
    foot = vhip.Contact([0.2, 0.0, 0.0], half_sizes=(0.12, 0.06))
    with pytest.raises(vhip.ProblemError, match=r"g / z_f in \[12\.26") as info:
        Stabilizer3D(foot, 0.8, 0.98, 5.0)
    assert info.value.field == "target_height" and "[1.962, 10.01] m" in str(info.value)
    Stabilizer3D(foot, (0.7, 2.0), 0.98, 5.0)  # a range that reaches 1.962 m works
    with pytest.raises(vhip.ProblemError, match="target_height"):
        vhip.control.DCMController(foot, 0.8, 0.98, 5.0)


def test_numpy_scalars_are_accepted_where_floats_are():
    foot = vhip.Contact(np.array([0.2, 0.0, 0.0], dtype=np.float32), half_sizes=(np.float64(0.12), 0.06))
    ctrl = Stabilizer3D(
        foot, np.float32(0.8), np.float64(LMIN), LMAX, cop_gain=np.float32(2.0), nb_steps=np.int64(10)
    )
    out = ctrl.compute(np.array([0, 0, 0.8], dtype=np.float32), [np.float32(0.5), 0, 0])
    assert np.isfinite(out.lambda_i)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"warm_start": "no"}, "warm_start"),
        ({"rest_tolerance": float("nan")}, "rest_tolerance"),
        ({"rest_tolerance": -1.0}, "rest_tolerance"),
        ({"cop_gain": "2"}, "cop_gain"),
        ({"cop_gain": 1 + 0j}, "cop_gain"),
        ({"cop_gain": True}, "cop_gain"),
        ({"nb_steps": 10.0}, "nb_steps"),
        ({"mass": -3.0}, "mass"),
        ({"cop_margin": 0.07}, "cop_margin"),
        ({"solver": 3}, "solver"),
    ],
)
def test_stabilizer_options_are_checked(kwargs, field):
    foot = vhip.Contact([0.2, 0.0, 0.0], half_sizes=(0.12, 0.06))
    with pytest.raises(vhip.ProblemError) as info:
        Stabilizer3D(foot, 0.8, LMIN, LMAX, **kwargs)
    assert info.value.field == field


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"planar_tolerance": float("nan")}, "planar_tolerance"),
        ({"planar_tolerance": -1e-3}, "planar_tolerance"),
    ],
)
def test_2d_options_are_checked(kwargs, field):
    foot = vhip.Contact([0.2, 0.0, 0.0], half_sizes=(0.12, 0.06))
    with pytest.raises(vhip.ProblemError) as info:
        vhip.Stabilizer2D(foot, 0.8, LMIN, LMAX, **kwargs)
    assert info.value.field == field


def test_batch_reports_ill_posed_rows_and_solves_the_others():
    m = 10_001
    zbar = np.full(m, 0.85)
    zbar[4321] = np.nan
    zbar[17] = -0.2
    lmin = np.full(m, LMIN)
    lmin[99] = 30.0  # above lambda_max
    batch = vhip.solve_capture_problems(lmin, LMAX, 0.8, zbar, 0.1, 2.5, 4.4, gravity=G)
    assert set(batch.invalid) == {17, 99, 4321}
    assert "init_zbar is not finite" in batch.invalid[4321] and "lambda_max" in batch.invalid[99]
    assert batch.status(4321) is vhip.SolutionStatus.INVALID_INPUT
    good = np.ones(m, dtype=bool)
    good[[17, 99, 4321]] = False
    assert batch.found[good].all() and not batch.found[~good].any()
    assert np.isnan(batch.omega_i[~good]).all()
    with pytest.raises(vhip.ProblemError, match="broadcast"):
        vhip.solve_capture_problems(LMIN, LMAX, 0.8, np.ones(3), 0.1, np.ones(4), 4.4)
    with pytest.raises(vhip.ProblemError, match="init_zbar"):
        vhip.solve_capture_problems(LMIN, LMAX, 0.8, "abc", 0.1, 2.5, 4.4)
    ranged = vhip.solve_capture_problems(LMIN, LMAX, [[0.7, 0.9]], [0.85, 0.95], 0.1, 2.5, 4.4)
    single = [
        vhip.solve_capture_problem(vhip.CaptureProblem(LMIN, LMAX, (0.7, 0.9), z, 0.1, 2.5, 4.4))
        for z in (0.85, 0.95)
    ]
    assert [s.found for s in single] == ranged.found.tolist()
    for k, s in enumerate(single):
        if s.found:
            assert np.allclose(ranged.phi[k], s.phi, rtol=1e-9, atol=1e-12)


def _peer_summary(controller, state):
    try:
        c = controller.compute(*state)
    except vhip.VHIPError as exc:
        return ("error", type(exc).__name__)
    return (np.asarray(c.cop).round(12).tobytes(), round(c.lambda_i, 12))


def test_2d_stabilizer_and_peers_shared_by_four_threads_give_the_serial_results():
    from vhip.control.peers import (
        CapturePointController,
        DCMController,
        KoolenController,
        LinearFeedbackController,
    )

    rng = np.random.default_rng(11)
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    controllers = [
        vhip.Stabilizer2D(foot, 0.8, LMIN, LMAX),
        CapturePointController(foot, 0.8, LMIN, LMAX),
        DCMController(foot, 0.8, LMIN, LMAX),
        KoolenController(foot, 0.8, LMIN, LMAX),
        LinearFeedbackController(foot, 0.8, LMIN, LMAX),
    ]
    states = [
        (
            np.array([rng.uniform(-0.1, 0.25), 0.0, rng.uniform(0.7, 0.9)]),
            np.array([rng.uniform(0, 1.5), 0, 0]),
        )
        for _ in range(400)
    ]
    for ctrl in controllers:
        serial = [_peer_summary(ctrl, s) for s in states]
        assert _run_threads(lambda s, c=ctrl: _peer_summary(c, s), states) == serial, type(ctrl).__name__


def test_simulations_and_batches_from_four_threads_give_the_serial_results():
    from vhip.simulation import simulate
    from vhip.solvers.dedicated.batch import solve_capture_problems

    foot = vhip.Contact.from_rpy([0.25, -0.1, 0.02], [-0.2, -0.25, 0.4], half_sizes=(0.12, 0.06))
    ctrl = Stabilizer3D(foot, 0.8, LMIN, LMAX)
    speeds = [0.3 + 0.1 * k for k in range(8)]

    def run(v):
        r = simulate(ctrl, [0, 0, 0.8], [v, -0.2 * v, 0.0], duration=1.5)
        return r.com.round(12).tobytes(), tuple(r.status)

    assert _run_threads(run, speeds) == [run(v) for v in speeds]
    rng = np.random.default_rng(5)
    n = 2000
    args = (
        np.full(n, LMIN), np.full(n, LMAX), np.full(n, 0.8), rng.uniform(0.6, 1.0, n),
        rng.uniform(-0.5, 0.5, n), rng.uniform(0.0, 3.0, n), rng.uniform(3.0, 5.0, n),
    )  # fmt: skip

    def batch(_):
        b = solve_capture_problems(*args)
        return b.phi.round(12).tobytes(), b.codes.tobytes()

    assert _run_threads(batch, [0, 1, 2, 3]) == [batch(0)] * 4


CASADI_FROM_THREADS = """
import threading
import numpy as np
import vhip
from vhip.solvers.ipopt import IpoptBackend
from vhip.stepping.reference import solve_reference

G = 9.81
rng = np.random.default_rng(3)
problems = [
    vhip.CaptureProblem(0.1 * G, 2.0 * G, 0.8, rng.uniform(0.6, 1.1), rng.uniform(-0.6, 0.6), 2.0, 4.5, n, G)
    for n in [10 + r % 20 for r in range(150)]
]
feet = [vhip.Contact([x, 0.0, 0.0], half_sizes=(0.12, 0.06)) for x in (0.0, 0.45)]
kw = {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G, "nb_steps": 4, "starts": 1}


def summary(solution):
    return (solution.status, None if solution.phi is None else solution.phi.round(8).tobytes())


def reference():
    return round(solve_reference(*feet, [0.0, 0.0, 0.8], [0.9, 0.0, 0.0], **kw).step_time, 8)


barrier = threading.Barrier(4)
threaded = {}


def work(k):
    # the four threads start each solve together, each with a new backend (whatever it builds is built again)
    for r, p in enumerate(problems):
        barrier.wait()
        threaded[(k, r)] = summary(IpoptBackend().solve(p))
    barrier.wait()
    threaded[(k, "reference")] = reference()


pool = [threading.Thread(target=work, args=(k,)) for k in range(4)]
for t in pool:
    t.start()
for t in pool:
    t.join()
serial = [summary(vhip.solve_capture_problem(p, "ipopt")) for p in problems]
expected = reference()
assert len(threaded) == 4 * (len(problems) + 1), len(threaded)
for (k, key), value in threaded.items():
    assert value == (expected if key == "reference" else serial[key]), (k, key)
print("same results")
"""


def test_casadi_is_used_from_threads_without_crashing():
    """CasADi is not thread-safe: building its NLPs from four threads at once crashed the process
    (three runs out of three before the lock; once in CI in the four-thread test above).

    Run in a child process, so that a crash is a failed test rather than the end of the test run.
    """
    pytest.importorskip("casadi")
    import subprocess
    import sys

    run = subprocess.run(
        [sys.executable, "-c", CASADI_FROM_THREADS], capture_output=True, text=True, timeout=600
    )
    assert run.returncode == 0, (run.returncode, run.stderr[-2000:])
    assert run.stdout.strip() == "same results"


def test_step_plans_and_verdicts_from_four_threads_give_the_serial_results():
    """plan_step and one_step_codes (with the robot limits, whose checks share per-pair caches) are
    thread-safe: four threads, shared and fresh contacts, the serial results bit for bit."""
    from vhip.stepping import one_step_codes, plan_step

    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    shared = [vhip.Contact([0.45, y, z], half_sizes=(0.12, 0.06)) for y, z in ((0.0, 0.0), (0.1, 0.15))]
    kw = {"target_height": 0.8, "lambda_min": LMIN, "lambda_max": LMAX}
    limits = {"cop_margin": 0.005, "max_leg_length": 1.0, "friction": 0.8, "max_height": 1.1}
    items = [(0.4 + 0.05 * k, 0.3 * (k % 2), k % 3 == 0) for k in range(16)]

    def run(item):
        speed, step_time, fresh = item
        feet = [vhip.Contact(f.position, half_sizes=(0.12, 0.06)) for f in shared] if fresh else shared
        plan = plan_step(stance, feet, [0, 0, 0.8], [speed, 0, 0], min_step_time=step_time, **limits, **kw)
        codes, latest = one_step_codes(
            stance, feet, [0, 0, 0.8], [speed, 0, 0], min_step_time=step_time, cop_margin=0.005, **kw
        )
        found = plan.found and plan.solution is not None
        profile = plan.solution.phi.round(12).tobytes() if found else b""
        return plan.status, plan.index, profile, codes.tobytes(), latest.round(12).tobytes()

    assert _run_threads(run, items) == [run(item) for item in items]
