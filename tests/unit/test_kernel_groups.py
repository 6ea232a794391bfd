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
