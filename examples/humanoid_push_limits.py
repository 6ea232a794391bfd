"""Push-limit study of JVRC-1 in MuJoCo: largest push recovered per direction and support, vhip vs DCM.

Needs the optional dependencies (``pip install "vhip[humanoid]"``)::

    python examples/humanoid_push_limits.py results/      # same as: vhip humanoid --study results/

Writes ``push_limits.md``, ``push_limits.json`` and ``push_limits.png`` in the folder.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")

from vhip.humanoid.command import main

if __name__ == "__main__":
    folder = sys.argv[1] if len(sys.argv) > 1 else "push_limits"
    sys.exit(main(["--study", folder, *sys.argv[2:]]))
