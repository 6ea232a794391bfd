"""``vhip precompile``: compile every kernel now (for instance at container build time)."""

from __future__ import annotations

import argparse

DESCRIPTION = """\
Compile vhip's kernels now and store them in numba's cache, so that later processes start at once.
The cache lives next to the installed sources, or in ~/.cache/numba for a read-only install, or in a
temporary folder when neither is writable; set NUMBA_CACHE_DIR to choose it.
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``vhip precompile`` has no options."""


def run(args: argparse.Namespace) -> int:
    """Compile with a progress bar; returns 0."""
    from .._jit import cache_dir, precompile
    from .._progress import progress

    bar = progress(total=None, desc="compiling", unit="kernel group")

    def advance(label: str, done: int, total: int) -> None:
        bar.total = total
        bar.set_postfix_str(label)
        bar.update(1)

    seconds = precompile(advance)
    bar.close()
    print(f"vhip precompile: kernels ready in {seconds:.1f} s (cache: {cache_dir()})")
    return 0


__all__ = ["DESCRIPTION", "add_arguments", "run"]
