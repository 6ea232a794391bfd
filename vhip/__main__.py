"""``python -m vhip``: the command line."""

from .cli import main

raise SystemExit(main())
