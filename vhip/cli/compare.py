"""``vhip compare``: what height variation buys, vhip against peer controllers."""

from __future__ import annotations

import argparse
import json
import os

DESCRIPTION = """\
Run every controller in closed loop on the stepping scenario, a capture-region map and a push sweep;
write compare.md, compare.json and compare*.png in --out (about 20 s with --quick, a few minutes without).
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``vhip compare``."""
    parser.add_argument("--quick", action="store_true", help="coarse grids")
    parser.add_argument("--out", default=".", metavar="DIR", help="folder for compare.md/.json/.png")


def run(args: argparse.Namespace) -> int:
    """Run ``vhip compare``; returns 0."""
    from ..analysis.compare import run_comparison
    from ..exceptions import RenderError
    from ..viz.compare_plots import save_compare_figure

    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as exc:
        raise RenderError(f"--out {args.out!r}: cannot create the folder ({exc.strerror})") from None
    if not os.access(args.out, os.W_OK):
        raise RenderError(f"--out {args.out!r}: folder is not writable")
    results = run_comparison(quick=args.quick)
    with open(os.path.join(args.out, "compare.json"), "w", encoding="utf-8") as handle:
        json.dump(results, handle)
    with open(os.path.join(args.out, "compare.md"), "w", encoding="utf-8") as handle:
        handle.write(results["markdown"])
    save_compare_figure(results, os.path.join(args.out, "compare.png"), title="Without robot limits")
    robot = results["robot"]
    save_compare_figure(
        robot, os.path.join(args.out, "compare_robot.png"), title=robot["limits"]["name"].capitalize()
    )
    print(results["markdown"], end="")
    print(f"wrote {args.out}/compare.md, compare.json, compare*.png in {results['seconds']:.0f} s")
    return 0


__all__ = ["DESCRIPTION", "add_arguments", "run"]
