"""Reproduce Fig. 2 of the paper: CoP variations first, then CoM height variations.

The CoM starts 0.8 m above a foothold pitched by -0.2 rad, at a horizontal
distance d behind it, moving towards it at 1 m/s. The 3D stabilizer runs in
closed loop (dt = 10 ms, 3 s) for each d: middle distances are stopped by the
CoP alone at constant height (a LIPM); closer, the CoP saturates on the
front edge and the CoM rises to brake harder; further, it saturates on the
back edge and the CoM lowers. Red discs: each run's initial CoP.

    python examples/fig2_saturation.py                      # writes ./fig2_saturation.png
    python examples/fig2_saturation.py --output out.svg --cop-gain 2
"""

from __future__ import annotations

import argparse

from vhip.analysis.saturation import DISTANCES, default_foothold, saturation_sweep
from vhip.viz.saturation_plots import save_saturation_figure


def main(argv: list[str] | None = None) -> str:
    """Run the sweep and save the figure; returns the path written."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--output", "-o", default="fig2_saturation.png", help="figure file (.png, .pdf, .svg)"
    )
    parser.add_argument("--speed", type=float, default=1.0, help="initial speed towards the foot [m/s]")
    parser.add_argument(
        "--cop-gain", default="adaptive", help="'adaptive' (default) or a number k > 1 (2: paper)"
    )
    parser.add_argument("--distances", type=float, nargs="+", default=list(DISTANCES), help="d values [m]")
    args = parser.parse_args(argv)
    gain = args.cop_gain if args.cop_gain == "adaptive" else float(args.cop_gain)
    contact = default_foothold()
    runs = saturation_sweep(args.distances, speed=args.speed, contact=contact, cop_gain=gain)
    for run in runs:
        if run.result is None:
            print(f"d = {run.distance:.3f} m: no capture plan ({run.failure})")
        else:
            z = run.result.com[:, 2]
            print(
                f"d = {run.distance:.3f} m: initial CoP x = {run.initial_cop[0]:+.3f} m, CoM height "
                f"{z.min():.3f} .. {z.max():.3f} m, at rest: {run.result.metrics['came_to_rest']}"
            )
    path = save_saturation_figure(runs, contact, args.output)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main()
