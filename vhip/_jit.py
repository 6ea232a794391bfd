"""Compiled kernels: one decorator, a compile cache that works from any install, and precompilation.

vhip's kernels are compiled by numba on first use and cached on disk, so that
only the first process on a machine pays the compilation (on two cores about
30-45 s for the core kernels, 45-60 s more for the stepping ones, compiled
only when stepping is first used). Where the cache lives:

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
call that needs a group of kernels logs one line (logger ``"vhip"``) saying
it is compiling them, then compiles the whole group.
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

#: Compiled kernels in groups compiled together; each module registers warm-up calls with
#: :func:`warmup`. ``core`` (the capture problem, stabilizers, batch) is compiled on first use of
#: any kernel; ``stepping`` (one-step capture) on first use of :mod:`vhip.stepping`, after ``core``.
KERNEL_GROUPS: dict[str, tuple[str, ...]] = {
    "core": (
        "vhip.model.pendulum",
        "vhip.model.frame",
        "vhip.model.roots",
        "vhip.problem.boundedness",
        "vhip.problem.polytope",
        "vhip.problem.timing",
        "vhip.solvers.dedicated.kernel",
        "vhip.solvers.dedicated.cycle3d",
        "vhip.solvers.dedicated.batch",
    ),
    "stepping": (
        "vhip.stepping.model",
        "vhip.stepping.core",
        "vhip.stepping.timing",
        "vhip.stepping.bound",
        "vhip.stepping.verdict",
        "vhip.solvers.dense_qp",
        "vhip.solvers.box_qp",
        "vhip.stepping.late_cost",
        "vhip.stepping.plan_kernel",
        "vhip.stepping.heights",
    ),
}

#: Every module holding compiled kernels.
KERNEL_MODULES = tuple(name for names in KERNEL_GROUPS.values() for name in names)

#: Typical first compilation on a 2-core machine [s] per group (measured by ``vhip precompile``).
TYPICAL_COMPILE_SECONDS = {"core": "30-45", "stepping": "45-60"}

_WARMUPS: list[tuple[str, str, Callable[[], None]]] = []  # (module, label, function)
_lock = threading.RLock()
_state: dict[str, Any] = {"cache": None, "compiled": set(), "compiling": set(), "fallback_dir": None}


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


def jit_leaf(func: F) -> F:
    """:func:`jit` for a kernel that creates no array: its array arguments are borrowed without
    reference counting.

    Numba counts references to a compiled function's array arguments on every call: two atomic
    updates per array, which in the search loops (a root of a few profile evaluations, called
    thousands of times per plan) cost a third of the time. A function without numba's runtime
    (``_nrt=False``) skips them; it cannot allocate (numba refuses to compile one that does), and
    the caller keeps its arrays alive for the call anyway.
    """
    return jit(func, _nrt=False)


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
        _WARMUPS.append((function.__module__, label, function))
        return function

    return register


def _group_modules(group: str) -> tuple[str, ...]:
    """The modules a group's compiled code depends on (its own and those of the groups before it)."""
    names: list[str] = []
    for key, modules in KERNEL_GROUPS.items():
        names += modules
        if key == group:
            return tuple(names)
    raise KeyError(group)


def _marker(group: str) -> Path | None:
    """File recording that this version of a group's kernels was compiled into the current cache."""
    import numba

    here = Path(__file__).resolve().parent
    digest = hashlib.sha1()
    for name in _group_modules(group):
        path = here.joinpath(*name.split(".")[1:]).with_suffix(".py")
        if path.exists():
            digest.update(path.read_bytes())
    version = f"{numba.__version__}-py{sys.version_info[0]}{sys.version_info[1]}"
    key = f"{group}-{version}-{digest.hexdigest()[:12]}"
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


def precompile(
    progress: Callable[[str, int, int], None] | None = None, groups: tuple[str, ...] | None = None
) -> float:
    """Compile (or load from the cache) vhip's kernels now.

    Args:
        progress: Called as ``progress(label, done, total)`` after each kernel set.
        groups: Groups of :data:`KERNEL_GROUPS` to compile (default: all).

    Returns:
        The time it took [s].
    """
    start = time.perf_counter()
    chosen = tuple(KERNEL_GROUPS) if groups is None else tuple(groups)
    for name in (m for group in chosen for m in KERNEL_GROUPS[group]):
        importlib.import_module(name)
    modules = {m for group in chosen for m in KERNEL_GROUPS[group]}
    total = sum(module in modules for module, _, _ in _WARMUPS)
    done = [0]

    def step(label: str) -> None:
        done[0] += 1
        if progress is not None:
            progress(label, done[0], total)

    for group in chosen:
        _compile_group(group, step)
    return time.perf_counter() - start


def _compile_group(group: str, step: Callable[[str], None] | None) -> None:
    with _lock:
        if group in _state["compiled"]:
            return
        marker = _marker(group)
        if marker is not None and not marker.exists():
            from numba import config

            if not config.CACHE_DIR:
                _purge_stale_cache(KERNEL_GROUPS[group])
        _state["compiling"].add(group)
        try:
            for name in KERNEL_GROUPS[group]:
                importlib.import_module(name)
            for module, label, function in list(_WARMUPS):
                if module in KERNEL_GROUPS[group]:
                    function()
                    if step is not None:
                        step(label)
        finally:
            _state["compiling"].discard(group)
        if marker is not None:
            _replace_marker(group, marker)
        _state["compiled"].add(group)


def _replace_marker(group: str, marker: Path) -> None:
    """Record that the cache now holds this version of ``group``, and no other.

    Markers of other source versions are removed: the cache holds the code of the
    last version compiled, so returning to earlier sources (a revert, a downgrade)
    must find no marker and purge, not the stale marker of that earlier version.
    """
    try:
        marker.parent.mkdir(parents=True, exist_ok=True)
        for other in marker.parent.glob(f"vhip-compiled-{group}-*"):
            if other != marker:
                other.unlink()
        marker.touch()
    except OSError:
        pass


def ensure_compiled(group: str = "core") -> None:
    """Compile a group's kernels (and those before it) on first use, saying so once if not cached yet."""
    if group in _state["compiled"] or group in _state["compiling"]:
        return
    with _lock:
        for key in _group_modules_keys(group):
            if key in _state["compiled"] or key in _state["compiling"]:
                continue
            marker = _marker(key)
            if marker is None or not marker.exists():
                LOGGER.warning(
                    "vhip: compiling the %s kernels for this machine (once; usually %s s). "
                    "Cache: %s. `vhip precompile` does this ahead of time.",
                    key,
                    TYPICAL_COMPILE_SECONDS[key],
                    cache_dir(),
                )
            _compile_group(key, None)


def _group_modules_keys(group: str) -> list[str]:
    keys = list(KERNEL_GROUPS)
    return keys[: keys.index(group) + 1]


def _purge_stale_cache(modules: tuple[str, ...]) -> None:
    """Remove the compiled files of ``modules`` from an in-tree cache when their sources changed.

    numba invalidates a cached function when its own file changes, not when a
    kernel it calls (and inlines) does; the marker's key hashes every module a
    group depends on, so a missing marker means the group's cached code may be
    stale.
    """
    here = Path(__file__).resolve().parent
    if not os.access(here, os.W_OK):
        return
    for name in modules:
        path = here.joinpath(*name.split(".")[1:])
        for cached in path.parent.glob(f"__pycache__/{path.name}.*.nb[ic]"):
            try:
                cached.unlink()
            except OSError:
                pass


__all__ = ["cache_dir", "ensure_compiled", "jit", "jit_leaf", "precompile", "warmup"]
