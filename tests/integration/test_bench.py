"""The benchmark's pieces on one Section V launch: every recorded state timed, same states both ways."""

from __future__ import annotations

import math

import pytest

from vhip.analysis import bench

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def recorded():
    return bench.record_section_v(launches=2, seed=0)


def test_recording_keeps_every_cycle(recorded):
    assert len(recorded["states3d"]) == len(recorded["contacts3d"]) == len(recorded["3d"]) > 0
    assert recorded["rest"]["3d"] == 2


def test_limits_timing_uses_the_same_states_both_ways(recorded):
    out = bench.time_compute_limits(recorded["states3d"], recorded["contacts3d"])
    assert out["plain"]["count"] == out["limited"]["count"] > 0
    assert 0 <= out["refused"] <= out["limited"]["count"]
    assert math.isfinite(out["ratio"]) and out["ratio"] > 0
    text = bench._markdown({**_minimal_results(recorded), "compute_limits": out})
    assert "with robot limits" in text and f"on {out['plain']['count']} states" in text


def _minimal_results(recorded):
    stats = bench._stats([1e-6, 2e-6])
    return {
        "machine": "test",
        "launches": 2,
        "solver_names": ["dedicated"],
        "rest": recorded["rest"],
        "cycles": {m: len(recorded[m]) for m in ("2d", "3d")},
        "solvers": {m: bench.time_solvers(recorded[m][:20], ["dedicated"]) for m in ("2d", "3d")},
        "nb_steps": {},
        "compute_cold": stats,
        "compute_warm": stats,
        "update": stats,
        "batch": {"problems_per_second": 1.0, "problems": 1},
        "first_call": dict.fromkeys(
            ("cached_import_s", "cached_first_solve_s", "cold_import_s", "cold_first_solve_s"), 0.0
        ),
    }
