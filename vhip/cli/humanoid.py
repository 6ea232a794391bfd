"""``vhip humanoid``: JVRC-1 push recovery, kinematic (IK) or in MuJoCo physics (extra ``humanoid``)."""

from __future__ import annotations

import argparse

DESCRIPTION = """\
Whole-body push recovery of the JVRC-1 humanoid (extra 'humanoid': pip install "vhip[humanoid]").
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of the humanoid demos (defined by :mod:`vhip.humanoid.command`)."""
    from ..humanoid.command import add_arguments as add

    add(parser)


def run(args: argparse.Namespace) -> int:
    """Run the demo."""
    from ..humanoid.command import run as run_humanoid

    return run_humanoid(args)


__all__ = ["DESCRIPTION", "add_arguments", "run"]
