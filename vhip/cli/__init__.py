"""Layer 8, the command line: ``vhip simulate | plan | compare | bench | step | humanoid | precompile``.

Bad options or values print one line ``vhip: error: ...`` and exit with
status 2 before any work, never a traceback. ``python -m vhip`` works too.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from types import ModuleType

from .._version import __version__
from ..exceptions import VHIPError
from . import bench, compare, humanoid, plan, precompile, simulate, step
from ._common import HelpFormatter, Parser

#: subcommand -> (module, one-line help)
COMMANDS: dict[str, tuple[ModuleType, str]] = {
    "simulate": (simulate, "closed-loop push recovery (default: the paper's scenario)"),
    "plan": (plan, "solve one state and plot its plan beside the closed loop"),
    "compare": (compare, "what height variation buys: vhip against peer controllers"),
    "bench": (bench, "solver benchmark on the paper's Section V protocol"),
    "humanoid": (humanoid, "JVRC-1 push recovery: whole-body IK or MuJoCo physics (extra 'humanoid')"),
    "step": (step, "take a step when balance in place is impossible"),
    "precompile": (precompile, "compile the kernels now (for instance at container build time)"),
}


def parser() -> Parser:
    """The ``vhip`` argument parser."""
    top = Parser(
        prog="vhip",
        description="Balance control of the variable-height inverted pendulum (Caron & Mallein, ICRA 2018).",
        formatter_class=HelpFormatter,
    )
    top.add_argument("--version", action="version", version=f"vhip {__version__}")
    sub = top.add_subparsers(dest="command", required=True, parser_class=Parser, metavar="COMMAND")
    for name, (module, text) in COMMANDS.items():
        cmd = sub.add_parser(name, help=text, description=module.DESCRIPTION, formatter_class=HelpFormatter)
        module.add_arguments(cmd)
    return top


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``vhip`` command; returns the exit status."""
    args = parser().parse_args(argv)
    module, _ = COMMANDS[args.command]
    try:
        return module.run(args)
    except VHIPError as exc:
        sys.stderr.write(f"vhip: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("vhip: interrupted\n")
        return 130


__all__ = ["COMMANDS", "main", "parser"]
