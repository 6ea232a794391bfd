"""Support for the module paths of vhip 0.1, kept for one release with a DeprecationWarning."""

from __future__ import annotations

import warnings


def moved(old: str, new: str) -> None:
    """Warn that module ``old`` is now ``new`` (called at the import of the old module)."""
    warnings.warn(
        f"module {old} is deprecated and will be removed in vhip 0.3: import from {new} instead",
        DeprecationWarning,
        stacklevel=3,
    )
