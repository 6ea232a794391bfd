"""Every module with compiled kernels belongs to a kernel group (its cache is then purged when stale)."""

from __future__ import annotations

import re
from pathlib import Path

from vhip import _jit

PACKAGE = Path(__file__).resolve().parents[2] / "vhip"


def test_every_module_with_kernels_is_in_a_group():
    with_kernels = set()
    for path in PACKAGE.rglob("*.py"):
        if re.search(r"^@jit\b", path.read_text(encoding="utf-8"), re.MULTILINE):
            parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
            with_kernels.add(".".join(parts))
    assert with_kernels, "no kernel found: the scan is broken"
    missing = sorted(with_kernels - set(_jit.KERNEL_MODULES))
    assert not missing, f"modules with @jit kernels missing from vhip._jit.KERNEL_GROUPS: {missing}"


def test_one_marker_per_group_so_returning_to_old_sources_purges(tmp_path):
    """The cache holds the last compiled version: an earlier version's marker must not survive it."""
    old = tmp_path / "vhip-compiled-core-x-aaaaaaaaaaaa"
    other_group = tmp_path / "vhip-compiled-stepping-x-bbbbbbbbbbbb"
    old.touch()
    other_group.touch()
    new = tmp_path / "vhip-compiled-core-x-cccccccccccc"
    _jit._replace_marker("core", new)
    assert new.exists() and not old.exists()
    assert other_group.exists()  # another group's marker is left alone
