"""``python -m vhip.cli`` (same as ``python -m vhip``)."""

from . import main

raise SystemExit(main())
