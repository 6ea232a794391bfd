"""Upper bound of the latest step time (vhip.stepping.bound): closed forms, validity against the search,
and the verdicts it decides."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import LMAX, LMIN, STEP_LIMITS, G, foot

from vhip.stepping.bound import SWITCH_PIECES, dual, envelopes, interval_bound, rejects, upper_bound
from vhip.stepping.capturable import landing_pairs, one_step_codes, setup
from vhip.stepping.core import prepare_rows, scratch, state_of
from vhip.stepping.model import horizontal_vertices
from vhip.stepping.timing import latest_at_omega, latest_step
from vhip.stepping.verdict import SWING_TIME_TOO_LONG, hull_omega_range

KW = STEP_LIMITS


def relaxed_dual(mu, beta, height, w_a, w_b, sigma_a, sigma_b, points=400_000):
    """The dual function of the module docstring by midpoint quadrature of its pointwise maximum."""
    s = (np.arange(points) + 0.5) / points
    u, b2 = s**2, beta**2
    through_lo = np.minimum(b2 - LMAX * (sigma_b**2 - u), b2 + LMIN * (u - sigma_b**2))
    through_hi = np.maximum(b2 - LMIN * (sigma_a**2 - u), b2 + LMAX * (u - sigma_a**2))
    phi_lo = np.maximum.reduce([LMIN * u, w_a**2 - LMAX * (1 - u), through_lo])
    phi_hi = np.minimum.reduce([LMAX * u, w_b**2 - LMIN * (1 - u), through_hi])
    y_lo, y_hi = 1 / np.sqrt(phi_hi), 1 / np.sqrt(phi_lo)
    c = 1 / beta
    candidates = [y_lo, y_hi, np.clip(c, y_lo, y_hi)]
    values = [y * ((y <= c) - mu * s) for y in candidates]
    return mu * height + np.max(values, axis=0).mean()


@pytest.mark.parametrize(
    ("mu", "beta", "height", "w_a", "w_b", "sigma"),
    [
        (0.0, 1.5, 0.3, 3.0, 3.0, (0.0, 1.0)),
        (1.7, 1.5, 0.3, 3.0, 3.2, (0.0, 1.0)),
        (3.5, 0.8, 0.25, 2.5, 3.9, (0.0, 1.0)),
        (12.0, 2.9, 0.4, 3.1, 3.3, (0.0, 1.0)),
        (2.5, 1.5, 0.3, 3.0, 3.2, (0.5, 0.6)),
        (0.5, 2.0, 0.3, 3.5, 3.6, (0.6, 0.65)),
    ],
)
def test_dual_closed_form_matches_quadrature(mu, beta, height, w_a, w_b, sigma):
    lo_env, hi_env = np.empty((3, 9)), np.empty((3, 9))
    count_lo, count_hi, feasible = envelopes(LMIN, LMAX, w_a, w_b, beta, *sigma, lo_env, hi_env)
    assert feasible
    value, slope = dual(mu, beta, height, lo_env, count_lo, hi_env, count_hi)
    assert value == pytest.approx(relaxed_dual(mu, beta, height, w_a, w_b, *sigma), abs=2e-4)
    step = 1e-5  # the slope is the derivative (the dual is piecewise smooth in mu)
    ahead, _ = dual(mu + step, beta, height, lo_env, count_lo, hi_env, count_hi)
    assert slope == pytest.approx((ahead - value) / step, abs=1e-3)


def test_upper_bound_special_cases():
    lo_env, hi_env = np.empty((3, 9)), np.empty((3, 9))
    count_lo, count_hi, _ = envelopes(LMIN, LMAX, 3.0, 3.0, 1.5, 0.0, 1.0, lo_env, hi_env)
    env = (lo_env, count_lo, hi_env, count_hi)
    assert upper_bound(0.0, 0.3, *env, 0.3) == math.inf  # beta = 0: may never step
    # no profile reaches H < 0: unbounded below, and decided at once against a threshold
    assert upper_bound(1.5, -1.0, *env, -math.inf) == -math.inf
    assert upper_bound(1.5, -1.0, *env, 0.3) < 0.3
    # a switch interval that no profile can reach: the envelopes cross
    assert not envelopes(LMIN, LMAX, 3.0, 3.0, 1.5, 0.05, 0.1, lo_env, hi_env)[2]


def _cases(rng, count, lmin=LMIN, lmax=LMAX):
    stance = foot(0.0)
    targets = [foot(0.45), foot(0.3, 0.1, 0.15), foot(0.35, -0.1, -0.12), foot(0.0, 0.3)]
    pairs = landing_pairs(stance, targets)
    verts = np.ascontiguousarray(horizontal_vertices(stance))
    for _ in range(count):
        k = int(rng.integers(len(targets)))
        com = np.array([rng.uniform(-0.3, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.7, 0.9)])
        comd = np.array([rng.uniform(0.2, 2.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3)])
        if k == 3:  # the lateral foothold: push sideways
            comd[:2] = comd[1], comd[0]
        pair = pairs[k]
        st = state_of(com, comd, pair)
        rows = scratch()
        prepare_rows(verts, len(verts), pair, rows)
        w_lo, w_hi = hull_omega_range(verts, len(verts), st, pair, math.sqrt(lmax))
        yield rows, len(verts), st, max(w_lo, math.sqrt(lmin)), min(w_hi, math.sqrt(lmax))


@pytest.mark.parametrize(
    ("lmin", "lmax", "height", "nb_steps"), [(LMIN, LMAX, 0.8, 10), (0.3 * G, 1.5 * G, 1.0, 16)]
)
def test_bound_is_above_every_latest_step_the_search_finds(lmin, lmax, height, nb_steps):
    """Bounds over intervals of omega_i never fall below a plan the search finds in them (stairs too)."""
    data = setup(height, lmin, lmax, 0.3, nb_steps, G)
    lim, grid = data.limits.record[0], data.limits.grid
    n = grid.shape[1] - 1
    lo, hi, work, cand = np.empty(n + 1), np.empty(n + 1), np.empty((6, n + 1)), np.empty(n + 1)
    rng = np.random.default_rng(1)
    scratch_env = (np.empty((3, 9)), np.empty((3, 9)))
    checked = 0
    for rows, nv, st, w_lo, w_hi in _cases(rng, 150, lmin, lmax):
        if not w_lo < w_hi:
            continue
        for w in np.linspace(w_lo, w_hi, 13):
            t, _ = latest_at_omega(w, rows, nv, st, lim, grid, lo, hi, work, cand, math.inf)
            if not 0.0 < t < math.inf:
                continue
            for width in (0.0, 0.05, 1.0):
                a, b = max(w_lo, w - width * rng.uniform()), min(w_hi, w + width * rng.uniform())
                # threshold = t: the bound tries to go below the plan, and must not
                for pieces in (1, SWITCH_PIECES):
                    assert interval_bound(rows, nv, st, lim, a, b, t, pieces, *scratch_env) >= t - 1e-9
                checked += 1
    assert checked > 200


def test_rejections_are_below_the_searched_latest_step():
    data = setup(0.8, LMIN, LMAX, 0.3, 10, G)
    lim, grid = data.limits.record[0], data.limits.grid
    best = np.empty(grid.shape[1])
    rng = np.random.default_rng(2)
    decided = 0
    for rows, nv, st, w_lo, w_hi in _cases(rng, 60):
        rejected, bound = rejects(rows, nv, st, lim, w_lo, w_hi, 0.3)
        t, _, _ = latest_step(rows, nv, st, lim, grid, w_lo, w_hi, best, math.inf)
        if rejected:
            decided += 1
            assert bound < 0.3
            assert t <= bound + 1e-9 or bound == t == -1.0  # -1: no plan at all
    assert decided > 5


def test_fast_states_are_rejected_by_the_bound_and_slow_ones_are_not():
    """Scenario B, d = 0.45, T = 0.3 s (limit 0.96 m/s): far above, the bound decides; below, it gives up."""
    stance, target = foot(0.0), foot(0.45)
    codes, latest = one_step_codes(
        stance, [target], [0, 0, 0.8], [1.3, 0, 0], min_step_time=0.3, full_search=False, **KW
    )
    full_codes, full_latest = one_step_codes(
        stance, [target], [0, 0, 0.8], [1.3, 0, 0], min_step_time=0.3, **KW
    )
    assert codes[0, 0] == full_codes[0, 0] == SWING_TIME_TOO_LONG
    assert full_latest[0, 0] <= latest[0, 0] < 0.3  # the bound, above the search's latest step
    pairs = landing_pairs(stance, [target])
    verts = np.ascontiguousarray(horizontal_vertices(stance))
    rows = scratch()
    prepare_rows(verts, 4, pairs[0], rows)
    lim = setup(0.8, LMIN, LMAX, 0.3, 10, G).limits.record[0]
    for speed, expected in ((1.3, True), (0.8, False)):
        st = state_of(np.array([0.0, 0.0, 0.8]), np.array([speed, 0.0, 0.0]), pairs[0])
        w_lo, w_hi = hull_omega_range(verts, 4, st, pairs[0], math.sqrt(LMAX))
        rejected, _ = rejects(rows, 4, st, lim, max(w_lo, math.sqrt(LMIN)), w_hi, 0.3)
        assert rejected is expected
