"""Kernels run over the cores: one parallel call at a time, and on one core in a forked child.

A :class:`ParallelKernel` compiles a numba function twice: with ``parallel=True`` (its
``prange`` loops run on numba's threading layer) and as a plain copy (``prange`` is
``range``). Calls go to the parallel version, one at a time under a process-wide lock,
because numba's ``workqueue`` threading layer aborts on concurrent parallel regions and
each call already uses every core. In a child forked after the parent ran a parallel
region they go to the serial copy, because GNU OpenMP kills (or hangs) such a child.

Thread-safe: calls from several threads are serialised (each is still parallel inside).
"""

from __future__ import annotations

import os
import threading
import types
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from ._jit import jit

_lock = threading.Lock()
_state: dict[str, Any] = {"used_in": None, "forked": False}


def _after_fork_in_child() -> None:
    if _state["used_in"] is not None:
        _state["forked"] = True


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_after_fork_in_child)


def _renamed(func: Any, name: str) -> Any:
    """A copy of ``func`` under another name (numba's disk cache is keyed by the function's name)."""
    copy = types.FunctionType(func.__code__, func.__globals__, name, func.__defaults__, func.__closure__)
    copy.__qualname__ = name
    return copy


class ParallelKernel:
    """A numba function compiled for the cores and for one core (module docstring).

    Args:
        func: The Python function, with ``prange`` loops; its serial copy is cached under
            ``func.__name__ + "_serial"``.
        chunksize: numba's ``parallel_chunksize`` for the calls: 0 splits each ``prange`` into
            one block per thread; n > 0 hands out n iterations at a time to the first free
            thread (for iterations of uneven cost).
    """

    def __init__(self, func: Callable[..., None], chunksize: int = 0) -> None:
        self.chunksize = chunksize
        self.parallel = jit(parallel=True)(func)
        self.serial = jit(_renamed(func, func.__name__ + "_serial"))
        self.__doc__ = func.__doc__

    def __call__(self, *args: Any) -> None:
        if _state["forked"]:
            self.serial(*args)
            return
        from numba import parallel_chunksize

        with _lock, parallel_chunksize(self.chunksize):
            _state["used_in"] = os.getpid()
            self.parallel(*args)


@contextmanager
def one_core() -> Iterator[None]:
    """Within: every :class:`ParallelKernel` runs its serial copy (warm-ups compile it this way)."""
    with _lock:
        forked = _state["forked"]
        _state["forked"] = True
    try:
        yield
    finally:
        _state["forked"] = forked


__all__ = ["ParallelKernel", "one_core"]
