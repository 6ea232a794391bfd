"""Which footholds can a robot step to? A foothold map and a step within the robot's limits.

The CoM, 0.8 m above the stance foot, moves forward at 1.0 m/s: too fast to stop in place. The
one-step verdict says which footholds could bring it to rest; the robot's limits say which of
those plans it can follow: a 5 mm CoP margin, legs of at most 0.9 m from the CoM to the sole's
point, friction mu = 0.6 (stiffness in [0.1 g, 2 g] [s^-2]). The map greys the capturable footholds
whose plan breaks a limit; then ``StepStabilizer`` with the same limits chooses among a 5 x 5 grid
of candidates and steps (dt = 0.03 s)::

    python examples/step_limits.py                          # writes ./step_limits.png
    python examples/step_limits.py --output map.svg --speed 1.2
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import vhip
from vhip.stepping import FootholdGrid, foothold_map
from vhip.viz.step_plots import save_foothold_map
from vhip.viz.style import FIGURE_FORMATS
from vhip.viz.video import check_output

G = 9.81
PENDULUM = {"target_height": 0.8, "lambda_min": 0.1 * G, "lambda_max": 2.0 * G}
ROBOT = {"cop_margin": 0.005, "max_leg_length": 0.9, "friction": 0.6}


def main(argv: list[str] | None = None) -> str | None:
    """Save the map, run the step; returns the figure's path, or None if the CoM did not come to rest."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", "-o", default="step_limits.png", help="figure file (.png, .pdf, .svg)")
    parser.add_argument("--speed", type=float, default=1.0, help="initial forward CoM speed [m/s]")
    args = parser.parse_args(argv)
    check_output(args.output, FIGURE_FORMATS, "--output")  # before the work
    stance = vhip.Contact([0.0, 0.0, 0.0], half_sizes=(0.12, 0.06))
    com, comd = [0.0, 0.0, 0.8], [args.speed, 0.0, 0.0]
    grid = FootholdGrid(x=np.linspace(-0.4, 1.0, 71), y=np.linspace(-0.5, 0.5, 51))
    fmap = foothold_map(stance, grid, com, comd, **ROBOT, **PENDULUM)
    path = save_foothold_map(fmap, stance, args.output, com=com)
    assert fmap.within_limits is not None
    print(
        f"saved {path}: {int(fmap.capturable.sum())} capturable footholds, "
        f"{int(fmap.within_limits.sum())} within the robot's limits"
    )
    candidates = FootholdGrid(x=np.linspace(0.3, 0.7, 5), y=np.linspace(-0.2, 0.2, 5)).contacts()
    controller = vhip.StepStabilizer(stance, candidates, **ROBOT, **PENDULUM)
    result = vhip.simulate(controller, com, comd, dt=0.03, duration=4.0)
    if not result.came_to_rest:
        print(f"not at rest: {result.failure}")
        return None
    landed = result.final_contact.position
    print(
        f"stepped to ({landed[0]:.2f}, {landed[1]:.2f}) m of {len(candidates)} candidates, "
        f"at rest after {result.metrics['time_to_rest']:.2f} s, CoP margin {result.cop_margin * 1e3:.1f} mm"
    )
    return path


if __name__ == "__main__":
    try:
        found = main()
    except vhip.VHIPError as exc:  # bad input: one line and exit status 2, as the vhip command
        print(f"step_limits.py: error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    raise SystemExit(0 if found else 1)  # 1: not at rest
