"""Whole-body push recovery of the JVRC-1 humanoid with the vhip Stabilizer3D.

Needs the optional dependencies: ``pip install "vhip[humanoid]"``. Renders
offscreen (``MUJOCO_GL=egl``), no display needed::

    python examples/humanoid_push.py --video humanoid_push.mp4 --html humanoid_push.html

Options are those of :func:`vhip.humanoid.command.add_arguments` (``--duration``,
``--fps``, ``--width``, ``--height``, ``--json``, ``--frame-png``,
``--no-progress``...).
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported

from vhip.humanoid.command import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
