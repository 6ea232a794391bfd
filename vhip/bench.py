"""Deprecated: moved to :mod:`vhip.analysis.bench` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .analysis.bench import first_call_cost, record_section_v, time_batch, time_compute, time_solvers

moved(__name__, "vhip.analysis.bench")


def run_benchmark(
    quick: bool = False,
    launches: int | None = None,
    seed: int = 0,
    json_path: str | None = None,
    markdown_path: str | None = None,
) -> int:
    """Deprecated: ``vhip bench`` (:mod:`vhip.cli.bench`)."""
    import argparse

    from .cli.bench import run as run_cli

    return run_cli(
        argparse.Namespace(quick=quick, launches=launches, seed=seed, json=json_path, markdown=markdown_path)
    )


__all__ = [
    "first_call_cost",
    "record_section_v",
    "run_benchmark",
    "time_batch",
    "time_compute",
    "time_solvers",
]
