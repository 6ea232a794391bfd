"""``vhip compare``: what height variation buys, vhip against peer controllers."""

from __future__ import annotations

import argparse
import json
import os

from .. import _validation as check
from ..viz.video import check_output
from ._common import require_plot_extra, write_text

DESCRIPTION = """\
Run every controller in closed loop on the stepping scenario, a capture-region map and a push sweep;
write compare.md, compare.json and compare*.png in --out (about 20 s with --quick, a few minutes without).
"""


#: Files written in --out (the figures also get one file per panel)
OUTPUTS = (
    "compare.json",
    "compare.md",
    *(
        f"{stem}{panel}.png"
        for stem in ("compare", "compare_robot")
        for panel in ("", "_stepping", "_map", "_pushes")
    ),
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``vhip compare``."""
    parser.add_argument("--quick", action="store_true", help="coarse grids")
    parser.add_argument("--out", default=".", metavar="DIR", help="folder for compare.md/.json/.png")


def run(args: argparse.Namespace) -> int:
    """Run ``vhip compare``; returns 0."""
    from ..analysis.compare import run_comparison
    from ..viz.compare_plots import save_compare_figure

    out = check.output_folder("--out", args.out)
    for name in OUTPUTS:  # every file this command writes, checked before the long run
        check_output(os.path.join(out, name), (os.path.splitext(name)[1],), "--out")
    require_plot_extra()  # the figures come after minutes of runs
    results = run_comparison(quick=args.quick)
    write_text(os.path.join(out, "compare.json"), json.dumps(results))
    write_text(os.path.join(out, "compare.md"), results["markdown"])
    save_compare_figure(results, os.path.join(out, "compare.png"), title="Without robot limits")
    robot = results["robot"]
    save_compare_figure(
        robot, os.path.join(out, "compare_robot.png"), title=robot["limits"]["name"].capitalize()
    )
    print(results["markdown"], end="")
    print(f"wrote {out}/compare.md, compare.json, compare*.png in {results['seconds']:.0f} s")
    return 0


__all__ = ["DESCRIPTION", "OUTPUTS", "add_arguments", "run"]
