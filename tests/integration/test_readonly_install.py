"""vhip from a read-only install: the compile cache finds a writable place, or vhip says it has none.

The package is copied to a folder that is then bind-mounted read-only in a
private mount namespace (``unshare -m``), with a read-only home too, as in a
container whose site-packages and home cannot be written. Skipped where mount
namespaces are not available.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import vhip

pytestmark = pytest.mark.integration

CHILD = textwrap.dedent(
    """
    import sys, warnings
    warnings.simplefilter("always")
    import vhip
    assert vhip.__file__.startswith(sys.argv[1]), vhip.__file__
    foot = vhip.Contact([0.3, 0.0, 0.0], half_sizes=(0.12, 0.06))
    ctrl = vhip.Stabilizer3D(foot, 0.8, 0.98, 19.6)
    u = ctrl.compute([0.0, 0.0, 0.8], [1.0, 0.0, 0.0])
    print("status", u.status, "lambda", round(u.lambda_i, 6))
    from vhip._jit import cache_dir
    print("cache", cache_dir())
    """
)


def _namespace_works() -> bool:
    if shutil.which("unshare") is None or not sys.platform.startswith("linux"):
        return False
    probe = subprocess.run(
        ["unshare", "-r", "-m", "sh", "-c", "mount -t tmpfs none /mnt 2>/dev/null || mount --bind / /mnt"],
        capture_output=True,
    )
    return probe.returncode == 0


@pytest.fixture(scope="module")
def readonly_site(tmp_path_factory):
    if not _namespace_works():
        pytest.skip("mount namespaces (unshare -m) are not available here")
    root = tmp_path_factory.mktemp("ro")
    site, home = root / "site", root / "home"
    shutil.copytree(
        Path(vhip.__file__).parent, site / "vhip", ignore=shutil.ignore_patterns("__pycache__", "*.nb[ic]")
    )
    home.mkdir()
    return root, site, home


def _run_readonly(root: Path, site: Path, home: Path, tmpdir: Path, tmp_readonly: bool):
    tmpdir.mkdir(exist_ok=True)
    script = root / "child.py"
    script.write_text(CHILD)
    # read-only temp: every place tempfile would fall back to is read-only too
    scratch = [tmpdir, *(Path(d) for d in ("/tmp", "/var/tmp", "/usr/tmp") if Path(d).is_dir())]
    mounts = [site, home, *(scratch if tmp_readonly else [])]
    shell = " && ".join(f"mount --bind {p} {p} && mount -o remount,bind,ro {p}" for p in mounts)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_", "VHIP_"))}
    env.update(HOME=str(home), TMPDIR=str(tmpdir), PYTHONPATH=str(site), PYTHONDONTWRITEBYTECODE="1")
    cmd = f'{shell} && exec "{sys.executable}" {script} {site}'
    return subprocess.run(
        ["unshare", "-r", "-m", "sh", "-c", cmd],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        cwd=home,
    )


def test_readonly_install_keeps_its_cache_in_the_temp_directory(readonly_site):
    root, site, home = readonly_site
    tmpdir = root / "tmp-writable"
    proc = _run_readonly(root, site, home, tmpdir, tmp_readonly=False)
    assert proc.returncode == 0, proc.stderr
    assert "status optimal" in proc.stdout or "status feasible" in proc.stdout, proc.stdout
    assert "compiling the core kernels" in proc.stderr  # said once, with where the cache goes
    cache = next(tmpdir.glob("vhip-numba-cache-*"))
    assert f"cache {cache}" in proc.stdout
    assert list(cache.rglob("*.nbi")), "no compiled kernels were cached"
    assert not list((site / "vhip").rglob("*.nbi"))  # nothing written into the read-only install


def test_nothing_writable_still_works_and_warns_once(readonly_site):
    root, site, home = readonly_site
    tmpdir = root / "tmp-readonly"
    proc = _run_readonly(root, site, home, tmpdir, tmp_readonly=True)
    assert proc.returncode == 0, proc.stderr
    assert "status optimal" in proc.stdout or "status feasible" in proc.stdout, proc.stdout
    assert "cache disabled" in proc.stdout
    assert proc.stderr.count("no writable place for numba's compile cache") == 1, proc.stderr
