"""The 2020 peer (VHIP linear feedback) against the published implementation's outputs, and its QP solver."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import LMAX, LMIN

import vhip
from vhip.control import LinearFeedbackController
from vhip.control.peers.small_qp import solve_qp

DATA = json.loads((Path(__file__).resolve().parents[1] / "data" / "vhip_light_reference.json").read_text())


def _controller(case):
    pos = np.array(case["contact"]["position"])
    contact = vhip.Contact(
        pos, np.array(case["contact"]["rotation"]), half_sizes=case["contact"]["half_sizes"]
    )
    z_low, z_high = case["dcm_height_bounds_world_z"]
    ref = np.array(case["reference_com"])
    lmin, lmax = case["lambda_bounds"]
    return LinearFeedbackController(
        contact, ref[2] - pos[2], lmin, lmax, gravity=DATA["gravity"], gain=case["gain"], dt=case["dt"],
        dcm_height_bounds=(z_low - pos[2], z_high - pos[2]), cop_margin=0.0, reference=ref,
    )  # fmt: skip


@pytest.mark.parametrize("case", DATA["cases"], ids=[c["name"] for c in DATA["cases"]])
def test_matches_the_published_implementation(case):
    try:
        ctrl = _controller(case)
    except vhip.ProblemError:  # bounds the peer API rejects (rest stiffness outside them)
        pytest.skip("force bounds below the rest stiffness: not a stabilizer configuration")
    if not case["ok"]:
        with pytest.raises(vhip.StateError, match="infeasible"):
            ctrl.compute(case["com"], case["comd"])
        return
    out = ctrl.compute(case["com"], case["comd"])
    assert np.allclose(out.cop, case["cop"], atol=1e-6), (out.cop, case["cop"])
    assert out.lambda_i == pytest.approx(case["lambda"], abs=1e-5)
    assert out.omega_i == pytest.approx(case["omega"], abs=1e-6)


def test_small_qp_matches_an_enumeration(rng):
    for _ in range(200):
        n, me, mi = 6, 2, 8
        P = np.diag(rng.uniform(0.1, 2.0, n))
        q = rng.normal(size=n)
        A, b = rng.normal(size=(me, n)), rng.normal(size=me)
        G, h = rng.normal(size=(mi, n)), rng.uniform(0.1, 1.0, mi)
        x = solve_qp(P, q, A, b, G, h)
        if x is None:
            continue
        assert np.allclose(A @ x, b, atol=1e-8) and np.all(G @ x <= h + 1e-8)
        # no feasible random perturbation does better
        f = 0.5 * x @ P @ x + q @ x
        _, _, vt = np.linalg.svd(A)
        Z = vt[me:].T
        for _ in range(50):
            y = x + Z @ rng.normal(scale=0.05, size=n - me)
            if np.all(G @ y <= h):
                assert 0.5 * y @ P @ y + q @ y >= f - 1e-9


def test_it_balances_in_closed_loop():
    foot = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = LinearFeedbackController(foot, 0.8, LMIN, LMAX)
    result = vhip.simulate(ctrl, [0.0, 0.0, 0.8], [0.3, 0.1, 0.0], duration=4.0)
    assert result.came_to_rest, result.failure
    assert result.cop_margin >= 0.005 - 1e-9
