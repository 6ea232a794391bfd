"""Fixtures of the test suite, and the one-time kernel compilation with a visible message."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))  # tests/helpers.py


def pytest_sessionstart(session: pytest.Session) -> None:
    """Compile (or load) vhip's kernels before the first test, saying so (a cold cache takes minutes)."""
    from vhip import _jit

    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    start = time.perf_counter()
    if reporter is not None:
        reporter.write_line(
            f"vhip: loading or compiling kernels (cache: {_jit.cache_dir()}; "
            "a cold cache takes 1-2 min on two cores)"
        )
    _jit.precompile()
    if reporter is not None:
        reporter.write_line(f"vhip: kernels ready in {time.perf_counter() - start:.1f} s")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(42)
