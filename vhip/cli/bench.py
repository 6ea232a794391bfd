"""``vhip bench``: the solver benchmark on the paper's Section V protocol."""

from __future__ import annotations

import argparse
import json

from ..viz.video import check_output
from ._common import count, write_text

DESCRIPTION = """\
Benchmark the capture-problem solvers on the paper's Section V protocol (225 launches; --quick: 12):
every backend on the same recorded problems, alternating, plus Stabilizer3D.compute, the per-cycle
problem update, the batch API, time against N and the first call in a fresh process. Reports medians
and ratios measured in the same run (the machine is shared: absolute times vary between runs).
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``vhip bench``."""
    parser.add_argument("--quick", action="store_true", help="12 launches, about half a minute")
    parser.add_argument(
        "--launches", type=count(1, 100_000), default=None, help="sampler launches (default 225)"
    )
    parser.add_argument(
        "--seed", type=count(0), default=0, help="seed of the sampler, an integer >= 0 (default 0)"
    )
    parser.add_argument("--json", metavar="FILE.json", help="save the results as JSON")
    parser.add_argument("--markdown", metavar="FILE.md", help="save the table as Markdown")


def run(args: argparse.Namespace) -> int:
    """Run ``vhip bench``; returns 0."""
    from ..analysis.bench import run_benchmark

    if args.json is not None:
        check_output(args.json, (".json",), "--json")
    if args.markdown is not None:
        check_output(args.markdown, (".md",), "--markdown")
    results = run_benchmark(quick=args.quick, launches=args.launches, seed=args.seed)
    print(results["markdown"], end="")
    if args.json is not None:
        write_text(args.json, json.dumps(results, indent=1))
    if args.markdown is not None:
        write_text(args.markdown, results["markdown"])
    return 0


__all__ = ["DESCRIPTION", "add_arguments", "run"]
