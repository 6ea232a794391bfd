"""``python -m vhip.humanoid``: the ``vhip humanoid`` command on its own."""

from .command import main

raise SystemExit(main())
