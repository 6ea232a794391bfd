"""Deprecated: moved to :mod:`vhip.analysis.compare` (this alias is removed in vhip 0.3)."""

from ._deprecated import moved
from .analysis.compare import (
    LIPM,
    METHODS,
    OPEN_LOOP,
    capture_map,
    map_sizes,
    open_loop_map,
    push_sweep,
    run,
    shares,
    stepping,
)

moved(__name__, "vhip.analysis.compare")


def run_compare(out_dir: str = ".", quick: bool = False) -> int:
    """Deprecated: ``vhip compare`` (:mod:`vhip.cli.compare`)."""
    import argparse

    from .cli.compare import run as run_cli

    return run_cli(argparse.Namespace(out=out_dir, quick=quick))


__all__ = [
    "LIPM",
    "METHODS",
    "OPEN_LOOP",
    "capture_map",
    "map_sizes",
    "open_loop_map",
    "push_sweep",
    "run",
    "run_compare",
    "shares",
    "stepping",
]
