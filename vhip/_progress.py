"""One progress bar for the whole package (tqdm), shown on a terminal and silent otherwise."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Iterator
from typing import Any, TypeVar

T = TypeVar("T")


def progress(
    iterable: Iterable[T] | None = None,
    *,
    total: int | None = None,
    desc: str = "",
    unit: str = "it",
    enabled: bool | None = None,
    stream: Any = None,
) -> Any:
    """A tqdm progress bar over ``iterable`` (or a manual one with ``total``), written to stderr.

    Args:
        enabled: Show it (default: when stderr is a terminal, or when
            ``VHIP_PROGRESS=1``; ``VHIP_PROGRESS=0`` turns every bar off).
        stream: File to write to (default stderr).
    """
    from tqdm.auto import tqdm

    if enabled is None:
        env = os.environ.get("VHIP_PROGRESS")
        out = stream if stream is not None else sys.stderr
        enabled = env == "1" or (env != "0" and hasattr(out, "isatty") and out.isatty())
    return tqdm(
        iterable,
        total=total,
        desc=desc,
        unit=unit,
        disable=not enabled,
        file=stream if stream is not None else sys.stderr,
        dynamic_ncols=True,
        leave=True,
    )


def track(iterable: Iterable[T], desc: str, total: int | None = None, **kwargs: Any) -> Iterator[T]:
    """Iterate with a progress bar (see :func:`progress`)."""
    yield from progress(iterable, total=total, desc=desc, **kwargs)


__all__ = ["progress", "track"]
