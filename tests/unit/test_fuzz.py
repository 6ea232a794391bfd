"""Fuzzing the public API: bad input only ever raises a VHIPError, and controls keep their invariants."""

from __future__ import annotations

import math
import zlib

import numpy as np
import pytest
from helpers import LMAX, LMIN

import vhip
from vhip.control import CapturePointController, DCMController, KoolenController, Stabilizer2D, Stabilizer3D

JUNK = [
    float("nan"),
    float("inf"),
    -float("inf"),
    0.0,
    -1.0,
    1e300,
    1e-300,
    -1e-300,
    "abc",
    "1.0",
    1 + 2j,
    None,
    [],
    [1.0, 2.0],
    [[1.0, 2.0, 3.0]],
    np.float32(2.0),
    True,
    object(),
    np.full(3, np.nan),
    np.ones(5),
    (0.1, "x", 0.3),
    {"a": 1},
]


def _good_args():
    foot = vhip.Contact([0.2, 0.0, 0.0], half_sizes=(0.12, 0.06))
    return {
        "contact": (
            lambda position, rotation, half: vhip.Contact(position, rotation, half_sizes=half),
            [[0.2, 0.0, 0.0], np.eye(3), (0.12, 0.06)],
        ),
        "problem": (
            vhip.CaptureProblem,
            [LMIN, LMAX, 0.8, 0.8, 0.1, 2.0, 4.0, 10, 9.81],
        ),
        "stabilizer3d": (
            lambda c, z, lo, hi, n, g, k, m: Stabilizer3D(
                c, z, lo, hi, nb_steps=n, gravity=g, cop_gain=k, mass=m
            ),
            [foot, 0.8, LMIN, LMAX, 10, 9.81, "adaptive", 40.0],
        ),
        "stabilizer2d": (
            lambda c, z, lo, hi, tol: Stabilizer2D(c, z, lo, hi, planar_tolerance=tol),
            [foot, 0.8, LMIN, LMAX, 1e-6],
        ),
        "compute3d": (
            lambda com, comd: Stabilizer3D(foot, 0.8, LMIN, LMAX).compute(com, comd),
            [[0, 0, 0.8], [0.5, 0, 0]],
        ),
        "compute2d": (
            lambda com, comd: Stabilizer2D(foot, 0.8, LMIN, LMAX).compute(com, comd),
            [[0, 0, 0.8], [0.7, 0, 0]],
        ),
        "capture_point": (lambda z, gain: CapturePointController(foot, z, LMIN, LMAX, gain=gain), [0.8, 2.0]),
        "dcm": (
            lambda z, gain, com: DCMController(foot, z, LMIN, LMAX, gain=gain).compute(com, [0.3, 0, 0]),
            [0.8, 3.0, [0, 0, 0.8]],
        ),
        "koolen": (
            lambda z, comd: KoolenController(foot, z, LMIN, LMAX).compute([0, 0, 0.8], comd),
            [0.8, [0.5, 0, 0]],
        ),
        "integrate": (vhip.integrate, [[0, 0, 0.8], [0.5, 0, 0], [0.2, 0, 0], 12.0, 0.03, 9.81]),
        "simulate": (
            lambda com, comd, dt, duration, pushes: vhip.simulate(
                Stabilizer3D(foot, 0.8, LMIN, LMAX), com, comd, dt=dt, duration=duration, pushes=pushes
            ),
            [[0, 0, 0.8], [0.5, 0, 0], 0.03, 0.09, [(0.01, (0.1, 0.0, 0.0))]],
        ),
        "solve": (
            lambda problem, solver, warm: vhip.solve_capture_problem(problem, solver, warm),
            [vhip.CaptureProblem(LMIN, LMAX, 0.8, 0.8, 0.1, 2.0, 4.0), None, None],
        ),
        "batch": (vhip.solve_capture_problems, [LMIN, LMAX, 0.8, [0.8, 0.9], 0.1, 2.0, 4.0]),
        "is_capturable": (
            lambda com, comd: vhip.is_capturable(Stabilizer3D(foot, 0.8, LMIN, LMAX), com, comd),
            [[0, 0, 0.8], [0.5, 0, 0]],
        ),
        "from_rpy": (
            lambda pos, rpy: vhip.Contact.from_rpy(pos, rpy, half_sizes=(0.1, 0.05)),
            [[0, 0, 0], [0.1, 0.1, 0.1]],
        ),
    }


CALLS = _good_args()


@pytest.mark.parametrize("name", sorted(CALLS))
def test_bad_input_raises_only_vhip_errors(name):
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    call, good = CALLS[name]
    call(*good)  # the good arguments work
    failures = []
    for _ in range(80):
        args = list(good)
        for k in rng.choice(len(args), size=rng.integers(1, min(3, len(args)) + 1), replace=False):
            args[k] = JUNK[rng.integers(len(JUNK))]
        try:
            result = call(*args)
        except vhip.VHIPError:
            continue
        except Exception as exc:
            failures.append(f"{name}{tuple(args)!r:.200} raised {type(exc).__name__}: {exc}")
            continue
        _no_nan(result)
    assert not failures, "\n".join(failures)


def _no_nan(result) -> None:
    if isinstance(result, vhip.BatchSolution):  # NaN marks problems without a solution there
        assert np.all(np.isfinite(result.phi))
        return
    for attr in ("cop", "lambda_i", "omega_i", "com", "comd"):
        value = getattr(result, attr, None)
        if value is not None:
            assert np.all(np.isfinite(value)), (attr, value)
    if isinstance(result, tuple):
        for part in result:
            assert np.all(np.isfinite(part))


def _random_contact(rng):
    rpy = rng.uniform(-0.35, 0.35, 3)
    position = [rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-0.1, 0.1)]
    if rng.uniform() < 0.5:
        return vhip.Contact.from_rpy(position, rpy, half_sizes=rng.uniform(0.03, 0.15, 2))
    k = int(rng.integers(3, 8))
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    while np.max(np.diff(np.append(angles, angles[0] + 2 * np.pi))) >= 0.9 * np.pi:  # keep the origin inside
        angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    radius = rng.uniform(0.04, 0.15)
    verts = radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    try:
        return vhip.Contact.from_rpy(position, rpy, vertices=verts)
    except vhip.ProblemError:  # nearly degenerate random polygon
        return vhip.Contact.from_rpy(position, rpy, half_sizes=(0.1, 0.05))


def test_fuzzed_states_keep_every_invariant_of_the_controls():
    """CoP on the plane and in the (shrunk) polygon, lambda in bounds, boundedness (44) satisfied, no NaN."""
    rng = np.random.default_rng(2024)
    checked = 0
    for _ in range(60):
        contact = _random_contact(rng)
        margin = 0.0 if rng.uniform() < 0.5 else 0.5 * rng.uniform() * contact.margin(contact.position)
        gain = ("adaptive", 2.0)[rng.integers(2)]
        ctrl = Stabilizer3D(
            contact, 0.8, LMIN, LMAX, nb_steps=int(rng.integers(2, 61)), cop_gain=gain,
            warm_start=bool(rng.integers(2)), cop_margin=margin, mass=40.0,
        )  # fmt: skip
        for _ in range(60):
            offset = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.5, 1.1)])
            com = contact.position + offset
            towards = -offset[:2] * rng.uniform(0.0, 4.0)  # mostly moving towards the contact, some not
            comd = np.array([*towards, 0.0]) + rng.normal(0.0, 0.3, 3)
            try:
                out = ctrl.compute(com, comd)
            except (vhip.NoSolutionFound, vhip.StateError):
                continue
            checked += 1
            assert np.all(np.isfinite(out.cop)) and math.isfinite(out.lambda_i) and math.isfinite(out.omega_i)
            assert abs((out.cop - contact.position) @ contact.normal) < 1e-12
            assert contact.margin(out.cop) >= margin - 1e-9
            assert LMIN * (1 - 1e-12) <= out.lambda_i <= LMAX * (1 + 1e-12)
            assert np.all(np.isfinite(out.contact_force)) and np.all(np.isfinite(out.com_acceleration))
            if out.solution is not None:
                assert abs(out.problem.boundedness(out.solution.phi)) <= 1e-9
                assert out.problem.constraint_violation(out.solution.phi) <= 1e-9
    assert checked > 500
