"""A push too fast to stop in place: the stepping controller takes one step, then stops.

The CoM, 0.8 m above the stance foot, moves forward at 0.9 m/s: more than
the stance foot alone can stop (0.4 m/s still stops in place, 0.5 m/s
needs the step). ``StepStabilizer`` balances in place while it can; here it
commits at once to a foothold 0.45 m ahead, re-plans every cycle, switches support
at touchdown and comes to rest above the new foot (stiffness in
[0.1 g, 2 g] [s^-2], shortest swing 0.3 s, dt = 0.03 s)::

    python examples/step_recovery.py                        # writes ./step_recovery.png
    python examples/step_recovery.py --output run.svg --speed 0.4   # stops in place
"""

from __future__ import annotations

import argparse
import sys

import vhip
from vhip.viz.step_plots import save_step_figure, touchdowns
from vhip.viz.style import FIGURE_FORMATS
from vhip.viz.video import check_output

G = 9.81


def main(argv: list[str] | None = None) -> str | None:
    """Simulate the step and save its figure; returns the path written, or None if not at rest."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", "-o", default="step_recovery.png", help="figure file (.png, .pdf, .svg)")
    parser.add_argument("--speed", type=float, default=0.9, help="initial forward CoM speed [m/s]")
    args = parser.parse_args(argv)
    check_output(args.output, FIGURE_FORMATS, "--output")  # before the run
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    foothold = vhip.Contact([0.45, 0.0, 0.0], half_sizes=(0.12, 0.06))
    controller = vhip.StepStabilizer(
        stance, [foothold], target_height=0.8, lambda_min=0.1 * G, lambda_max=2.0 * G, min_step_time=0.3
    )
    result = vhip.simulate(controller, [0.0, 0.0, 0.8], [args.speed, 0.0, 0.0], dt=0.03, duration=4.0)
    path = save_step_figure(result, args.output)
    landed = ", ".join(f"{t:.2f} s" for t in touchdowns(result))
    rest = result.metrics["time_to_rest"]
    print(
        f"saved {path}: "
        + (f"touchdown at {landed}, " if landed else "no step, ")
        + (f"at rest after {rest:.2f} s" if rest else "not at rest")
    )
    return path if rest else None


if __name__ == "__main__":
    try:
        found = main()
    except vhip.VHIPError as exc:  # bad input: one line and exit status 2, as the vhip command
        print(f"step_recovery.py: error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    raise SystemExit(0 if found else 1)  # 1: not at rest
