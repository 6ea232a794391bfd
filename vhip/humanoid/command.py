"""Placeholder of the humanoid command (replaced by the humanoid branch)."""

import argparse

from ..exceptions import HumanoidError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """No options yet."""


def run(args: argparse.Namespace) -> int:
    """Not available yet."""
    raise HumanoidError("the humanoid demo is being restructured")
