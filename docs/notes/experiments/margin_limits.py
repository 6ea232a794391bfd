"""Experiment: what a CoP margin costs one-step capture (the notes' cells, docs/notes/stepping.md).

For scenarios A and B with footholds 0.30 / 0.45 / 0.60 m ahead and minimum swing times T = 0 and
0.3 s, the range of initial speeds [m/s] (on a 0.01 m/s grid) whose one-step verdict is yes, with
``cop_margin`` 0 (the notes' model) and 5 mm (:class:`vhip.StepStabilizer`'s default)::

    python docs/notes/experiments/margin_limits.py [--margin 0.005]

About 10 s.
"""

from __future__ import annotations

import argparse

import numpy as np

from vhip.analysis.stepping import LIMITS, scenario, speeds
from vhip.stepping import one_step_codes


def capturable_range(name: str, distance: float, step_time: float, margin: float) -> tuple[float, float]:
    """Smallest and largest speed [m/s] of the grid that one step can bring to rest."""
    stance, target, com = scenario(name, distance)
    grid = speeds(0.3, 4.2)
    comds = np.zeros((len(grid), 3))
    comds[:, 0] = grid
    codes, _ = one_step_codes(
        stance, [target], np.tile(com, (len(grid), 1)), comds, min_step_time=step_time,
        cop_margin=margin, full_search=False, **LIMITS,
    )  # fmt: skip
    ok = grid[codes[:, 0] == -1]
    return float(ok.min()), float(ok.max())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--margin", type=float, default=0.005, help="CoP margin compared with none [m]")
    args = parser.parse_args()
    print(f"| scenario, d, T | no margin | margin {args.margin * 1e3:g} mm |")
    print("| --- | --- | --- |")
    for step_time in (0.0, 0.3):
        for name in ("B", "A"):
            for distance in (0.30, 0.45, 0.60):
                cells = [capturable_range(name, distance, step_time, m) for m in (0.0, args.margin)]
                shown = " | ".join(f"{lo:.2f}-{hi:.2f}" for lo, hi in cells)
                print(f"| {name}, {distance:.2f} m, {step_time:g} s | {shown} |")


if __name__ == "__main__":
    main()
