"""The README figure ``docs/push_recovery.png``: the paper's push recovery in closed loop.

Runs the paper's push-recovery scenario (Section V: 1.4 m/s push on a tilted
foothold, target height 0.8 m, stiffness in [0.1 g, 2 g] [s^-2], the
paper's CoP gain k = 2 and no CoP margin) with the 3D stabilizer in closed
loop (dt = 0.03 s, 4 s) and saves the multi-panel run figure::

    python examples/plot_push_recovery.py                          # writes ./push_recovery.png
    python examples/plot_push_recovery.py --output docs/push_recovery.png
"""

from __future__ import annotations

import argparse

from vhip import Stabilizer3D, precompile
from vhip.scenarios import push_recovery
from vhip.simulation import simulate
from vhip.viz import save_run_figure


def main(argv: list[str] | None = None) -> str:
    """Simulate the default scenario and save its figure; returns the path written."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", "-o", default="push_recovery.png", help="figure file (.png, .pdf, .svg)")
    args = parser.parse_args(argv)
    scenario = push_recovery()
    controller = Stabilizer3D(
        scenario.contact, scenario.target_height, *scenario.lambda_bounds, cop_gain=2.0, cop_margin=0.0
    )
    precompile()  # compilation (first run on a machine) kept out of the solve times
    result = simulate(controller, scenario.com, scenario.comd, dt=0.03, duration=4.0)
    path = save_run_figure(result, args.output)
    print(f"saved {path}: at rest after {result.metrics['time_to_rest']:.2f} s")
    return path


if __name__ == "__main__":
    main()
