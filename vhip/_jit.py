"""Compiled kernels: one decorator, a compile cache that works from any install, and precompilation.

vhip's kernels are compiled by numba on first use and cached on disk, so that
only the first process on a machine pays the compilation (about 15-30 s on
two cores). Where the cache lives:

1. ``NUMBA_CACHE_DIR`` when set (numba's own setting; set it to move the cache);
2. otherwise next to the installed sources (``vhip/**/__pycache__``), or
   numba's user-wide cache directory (``~/.cache/numba``) when the install is
   read-only;
3. when neither is writable (read-only site-packages and home, as in some
   containers), ``$TMPDIR/vhip-numba-cache-<uid>``;
4. when nothing is writable, no cache: every process compiles, and one
   warning says so.

:func:`precompile` (``vhip precompile`` on the command line, for instance at
container build time) compiles every kernel up front. Otherwise the first
call that needs a kernel logs one line (logger ``"vhip"``) saying it is
compiling, then compiles them all.
"""

from __future__ import annotations

import hashlib
import importlib
import logging
import os
import sys
import tempfile
import threading
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

LOGGER = logging.getLogger("vhip")

#: Modules holding compiled kernels; each registers warm-up calls with :func:`warmup`.
KERNEL_MODULES = (
    "vhip.model.pendulum",
    "vhip.model.frame",
    "vhip.problem.boundedness",
    "vhip.problem.polytope",
    "vhip.problem.timing",
    "vhip.solvers.dedicated.kernel",
    "vhip.solvers.dedicated.cycle3d",
    "vhip.solvers.dedicated.batch",
    "vhip.stepping.model",
    "vhip.stepping.core",
    "vhip.stepping.timing",
    "vhip.stepping.verdict",
    "vhip.stepping.plan_kernel",
)

#: Typical first compilation on a 2-core machine [s] (measured by ``vhip precompile``).
TYPICAL_COMPILE_SECONDS = "15-30"

_WARMUPS: list[tuple[str, Callable[[], None]]] = []
_lock = threading.RLock()
_state: dict[str, Any] = {"cache": None, "compiled": False, "compiling": False, "fallback_dir": None}


def _fallback_cache_dir() -> str | None:
    """A writable directory for the compile cache when the defaults are not writable."""
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    try:
        candidate = Path(tempfile.gettempdir()) / f"vhip-numba-cache-{uid}"
        candidate.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=candidate).close()
    except OSError:
        return None
    return str(candidate)


def jit(func: F | None = None, **options: Any) -> Any:
    """``numba.njit`` with the disk cache on wherever a writable place exists (see the module docstring).

    Args:
        func: The function (when used as ``@jit``).
        options: Further ``numba.njit`` options (``parallel=True``...).
    """
    if func is None:
        return lambda f: jit(f, **options)
    from numba import config, njit

    if _state["cache"] is False:
        return njit(cache=False, **options)(func)
    try:
        compiled = njit(cache=True, **options)(func)
    except RuntimeError as exc:  # "cannot cache function ...: no locator available"
        if "cache" not in str(exc) or config.CACHE_DIR:
            raise
        fallback = _fallback_cache_dir()
        if fallback is not None:
            config.CACHE_DIR = fallback
            _state["fallback_dir"] = fallback
            LOGGER.info("vhip: read-only install; compile cache in %s", fallback)
            return jit(func, **options)
        _state["cache"] = False
        warnings.warn(
            "vhip: no writable place for numba's compile cache (read-only install, home and temp "
            "directory); kernels will be compiled in every process. Set NUMBA_CACHE_DIR to a "
            "writable directory to keep them.",
            RuntimeWarning,
            stacklevel=2,
        )
        return njit(cache=False, **options)(func)
    _state["cache"] = True
    return compiled


def cache_dir() -> str:
    """Where the compile cache lives (or ``"disabled"``)."""
    from numba import config

    if _state["cache"] is False:
        return "disabled"
    if config.CACHE_DIR:
        return str(config.CACHE_DIR)
    here = Path(__file__).resolve().parent
    if os.access(here, os.W_OK):
        return str(here / "**" / "__pycache__")
    from numba.misc.appdirs import AppDirs

    return AppDirs(appname="numba", appauthor=False).user_cache_dir


def warmup(label: str) -> Callable[[Callable[[], None]], Callable[[], None]]:
    """Register a function that calls a module's kernels once, on tiny inputs, to compile them."""

    def register(function: Callable[[], None]) -> Callable[[], None]:
        _WARMUPS.append((label, function))
        return function

    return register


def _marker() -> Path | None:
    """File recording that this version's kernels were compiled into the current cache."""
    import numba

    here = Path(__file__).resolve().parent
    digest = hashlib.sha1()
    for name in KERNEL_MODULES:
        path = here.joinpath(*name.split(".")[1:]).with_suffix(".py")
        if path.exists():
            digest.update(path.read_bytes())
    key = f"{numba.__version__}-py{sys.version_info[0]}{sys.version_info[1]}-{digest.hexdigest()[:12]}"
    from numba import config

    if _state["cache"] is False:
        return None
    if config.CACHE_DIR:
        base = Path(config.CACHE_DIR)
    elif os.access(here, os.W_OK):
        base = here / "__pycache__"
    else:
        from numba.misc.appdirs import AppDirs

        base = Path(AppDirs(appname="numba", appauthor=False).user_cache_dir)
    return base / f"vhip-compiled-{key}"


def precompile(progress: Callable[[str, int, int], None] | None = None) -> float:
    """Compile (or load from the cache) every vhip kernel now.

    Args:
        progress: Called as ``progress(label, done, total)`` after each kernel group.

    Returns:
        The time it took [s].
    """
    start = time.perf_counter()
    with _lock:
        marker = _marker()
        if marker is not None and not marker.exists():
            from numba import config

            if not config.CACHE_DIR:
                _purge_stale_cache()
        _state["compiling"] = True
        try:
            for name in KERNEL_MODULES:
                importlib.import_module(name)
            total = len(_WARMUPS)
            for done, (label, function) in enumerate(list(_WARMUPS), start=1):
                function()
                if progress is not None:
                    progress(label, done, total)
        finally:
            _state["compiling"] = False
        if marker is not None:
            try:
                marker.parent.mkdir(parents=True, exist_ok=True)
                marker.touch()
            except OSError:
                pass
        _state["compiled"] = True
    return time.perf_counter() - start


def ensure_compiled() -> None:
    """Compile every kernel on first use in a process, saying so once if it was not cached yet."""
    if _state["compiled"] or _state["compiling"]:
        return
    with _lock:
        if _state["compiled"] or _state["compiling"]:
            return
        _compile_once()


def _purge_stale_cache() -> None:
    """Remove vhip's compiled files from an in-tree cache when the kernel sources changed.

    numba invalidates a cached function when its own file changes, not when a
    kernel it calls (and inlines) does; the marker's key hashes every kernel
    module, so a missing marker means the cached code may be stale.
    """
    here = Path(__file__).resolve().parent
    if not os.access(here, os.W_OK):
        return
    for path in here.rglob("__pycache__/*.nb[ic]"):
        try:
            path.unlink()
        except OSError:
            pass


def _compile_once() -> None:
    marker = _marker()
    if marker is None or not marker.exists():
        where = cache_dir()
        LOGGER.warning(
            "vhip: compiling the solver kernels for this machine (once; usually %s s). "
            "Cache: %s. `vhip precompile` does this ahead of time.",
            TYPICAL_COMPILE_SECONDS,
            where,
        )
    precompile()


__all__ = ["cache_dir", "ensure_compiled", "jit", "precompile", "warmup"]
