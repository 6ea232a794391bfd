"""The version of vhip (one place)."""

__version__ = "0.2.0"
