"""Normalisation of inputs at the public entry points.

Every public constructor and call turns its inputs into plain floats, ints,
bools and float64 arrays through these helpers, so that bad input always
raises a :class:`~vhip.exceptions.ProblemError` (parameters) or
:class:`~vhip.exceptions.StateError` (measured states) naming the field, and
nothing else:

* numbers: Python ``int``/``float`` and NumPy integer/floating scalars (or
  0-d arrays) are accepted; ``bool``, ``complex``, strings and anything else
  are rejected (a numeric string is not a number here);
* vectors and arrays: real-valued, of the stated shape (a column or row of 3
  is a 3-vector), finite unless stated otherwise;
* booleans: ``True``/``False`` (or NumPy booleans) only, never ``"no"`` or ``1``.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .exceptions import ProblemError, StateError

_REAL_KINDS = "iuf"


def _numeric(field: str, value: Any, error: Any) -> NDArray[Any]:
    """The input as a real-valued NumPy array (not copied), or the error naming the field."""
    if isinstance(value, (str, bytes)):
        raise error(field, value, "must be numbers, not a string")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise error(field, value, f"must be an array of numbers ({str(exc).split('.')[0]})") from None
    if raw.dtype.kind not in _REAL_KINDS:
        kind = "complex" if raw.dtype.kind == "c" else "non-numeric"
        raise error(field, value, f"must be real numbers, got {kind} data")
    return raw


def real(
    field: str,
    value: Any,
    *,
    error: type[ProblemError] | type[StateError] = ProblemError,
    finite: bool = True,
    low: float | None = None,
    high: float | None = None,
    strict_low: bool = False,
    strict_high: bool = False,
    unit: str = "",
) -> float:
    """A real number as a ``float``, checked against optional bounds.

    Args:
        field: Name reported in the error.
        value: The input.
        error: Exception class raised (``ProblemError`` or ``StateError``).
        finite: Reject NaN and infinities.
        low, high: Bounds (inclusive unless ``strict_low`` / ``strict_high``).
        unit: Unit shown in the error message, e.g. ``"m"``.

    Raises:
        ProblemError: (or ``error``) naming the field and the bound.
    """
    if type(value) is float:
        x = value
    elif isinstance(value, bool) or isinstance(value, np.bool_):
        raise error(field, value, "must be a number, not a boolean")
    elif isinstance(value, (np.timedelta64, np.datetime64)):
        raise error(field, value, "must be a plain number, not a time value")
    elif isinstance(value, (int, float, np.integer, np.floating)) or (
        isinstance(value, np.ndarray) and value.shape == () and value.dtype.kind in _REAL_KINDS
    ):
        try:
            x = float(value)
        except OverflowError:
            raise error(field, value if not isinstance(value, int) else "<huge integer>",
                        "must be a finite number (this integer does not fit a float)") from None  # fmt: skip
    else:
        raise error(field, value, "must be a real number")
    suffix = f" [{unit}]" if unit else ""
    if x != x:
        raise error(field, value, "must be a number, not NaN")
    if finite and (x == math.inf or x == -math.inf):
        raise error(field, value, "must be finite")
    if low is not None and (x < low or (strict_low and x == low)):
        raise error(field, value, f"must be {'>' if strict_low else '>='} {low:g}{suffix}")
    if high is not None and (x > high or (strict_high and x == high)):
        raise error(field, value, f"must be {'<' if strict_high else '<='} {high:g}{suffix}")
    return x


def positive(field: str, value: Any, *, unit: str = "", error: Any = ProblemError) -> float:
    """A finite number > 0."""
    return real(field, value, low=0.0, strict_low=True, unit=unit, error=error)


def nonnegative(field: str, value: Any, *, unit: str = "", error: Any = ProblemError) -> float:
    """A finite number >= 0."""
    return real(field, value, low=0.0, unit=unit, error=error)


def integer(field: str, value: Any, *, low: int | None = None, high: int | None = None, why: str = "") -> int:
    """An integer (Python or NumPy), within optional inclusive bounds.

    Args:
        why: Reason appended when the value exceeds ``high`` (what the limit protects).
    """
    if isinstance(value, bool) or isinstance(value, np.bool_):
        raise ProblemError(field, value, "must be an integer, not a boolean")
    try:
        n = operator.index(value)
    except TypeError:
        raise ProblemError(field, value, "must be an integer") from None
    if low is not None and n < low:
        raise ProblemError(field, value, f"must be >= {low}")
    if high is not None and n > high:
        raise ProblemError(field, value, f"must be <= {high}" + (f": {why}" if why else ""))
    return n


def boolean(field: str, value: Any) -> bool:
    """``True`` or ``False`` (NumPy booleans accepted); nothing else."""
    if value is True or value is False:
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    raise ProblemError(field, value, "must be True or False")


def choice(field: str, value: Any, options: Iterable[str]) -> str:
    """One of the given strings."""
    names = tuple(options)
    if not isinstance(value, str) or value not in names:
        raise ProblemError(field, value, f"must be one of {', '.join(repr(o) for o in names)}")
    return value


def array(
    field: str,
    value: Any,
    shape: tuple[int | None, ...],
    *,
    error: Any = ProblemError,
    finite: bool = True,
) -> NDArray[np.float64]:
    """A real float64 array of the given shape (``None`` = any length), C-contiguous, a copy.

    Raises:
        ProblemError: (or ``error``) on a non-numeric, complex or object input,
            a wrong shape or (with ``finite``) a NaN or infinity.
    """
    raw = _numeric(field, value, error)
    arr = np.array(raw, dtype=np.float64, order="C")
    if arr.ndim != len(shape) or any(
        w is not None and a != w for a, w in zip(arr.shape, shape, strict=False)
    ):
        want = " x ".join("n" if w is None else str(w) for w in shape) or "a scalar"
        raise error(field, value, f"must have shape {want}, got {arr.shape}")
    if finite and not np.all(np.isfinite(arr)):
        raise error(field, value, "must be finite (no NaN or inf)")
    return arr


def real_array(field: str, value: Any, *, error: Any = ProblemError) -> NDArray[np.float64]:
    """Real numbers of any shape as a float64 array (NaN and inf kept: the caller checks them)."""
    return np.asarray(_numeric(field, value, error), dtype=np.float64)


#: Largest magnitude accepted in a position or velocity vector [m, m/s]: far beyond any robot, small
#: enough that squares and products of states stay finite.
MAX_VECTOR_ENTRY = 1e9


def vector(field: str, value: Any, size: int = 3, *, error: Any = StateError) -> NDArray[np.float64]:
    """A finite float64 vector of ``size`` entries (a copy); a column or a row of ``size`` is flattened.

    Entries must lie within :data:`MAX_VECTOR_ENTRY` in magnitude.
    """
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (size,):
        if bool((np.abs(value) <= MAX_VECTOR_ENTRY).all()):
            return value.copy()
    arr = _numeric(field, value, error)
    if arr.size != size or (arr.ndim > 1 and max(arr.shape) != size) or arr.ndim > 2:
        raise error(field, value, f"must be a {size}-vector")
    with np.errstate(over="ignore", invalid="ignore"):
        arr = np.array(arr.reshape(size), dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        raise error(field, value, "must be finite (no NaN or inf)")
    if not np.all(np.abs(arr) <= MAX_VECTOR_ENTRY):
        raise error(field, value, f"entries must be within +-{MAX_VECTOR_ENTRY:g} (metres or m/s)")
    return arr


def vector3(field: str, value: Any, *, error: Any = StateError) -> NDArray[np.float64]:
    """A finite 3-vector (see :func:`vector`)."""
    return vector(field, value, 3, error=error)


__all__ = [
    "array",
    "boolean",
    "choice",
    "integer",
    "nonnegative",
    "positive",
    "real",
    "real_array",
    "vector",
    "vector3",
]


# --- output paths and figure options ---
#
# Output files (figures, videos, JSON and Markdown) raise RenderError, never
# ProblemError: a bad output is a file that cannot be written, whatever the
# format. Render options (fps, dpi, sizes...) raise RenderError too.


def output_path(option: str, value: Any, suffixes: Iterable[str] | None = None) -> str:
    """An output file path, checked for real before any work; returns it as a ``str``.

    Accepted: a ``str`` or an ``os.PathLike`` whose ``__fspath__`` gives a
    ``str``. Rejected: anything else (``None``, numbers, booleans, ``bytes``;
    an integer is never taken as a file descriptor), an empty path, a NUL
    character, a suffix not in ``suffixes`` (compared in lower case), a path
    that names a folder (``x.png/`` or an existing folder ``x.png``), a
    missing folder, and a file that cannot be opened for writing (a name too
    long, no permission, a read-only or virtual file system such as
    ``/proc``, even as root). The check opens the file for appending
    (created if absent, never truncated) and removes it again if it did not
    exist before.

    Args:
        option: Name of the option or argument, shown in the error.
        value: The path.
        suffixes: Allowed suffixes with their dot (``(".png", ".pdf")``), or None for any.

    Raises:
        RenderError: Naming the option, the path and what is wrong.
    """
    import os

    from .exceptions import RenderError

    if isinstance(value, str):
        text = value
    elif isinstance(value, os.PathLike):
        try:
            text = os.fspath(value)
        except Exception as exc:  # a user-defined __fspath__ that fails
            raise RenderError(f"{option}={value!r:.120}: not a usable path ({exc})") from None
        if not isinstance(text, str):
            raise RenderError(f"{option}={value!r:.120}: must be a text path, not {type(text).__name__}")
    else:
        kind = type(value).__name__
        number = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
        extra = " (an integer is not taken as a file descriptor)" if number else ""
        raise RenderError(
            f"{option}={value!r:.120}: must be a file path (str or os.PathLike), not {kind}{extra}"
        )
    if not text:
        raise RenderError(f"{option} {text!r}: the path is empty")
    if "\x00" in text:
        raise RenderError(f"{option} {text!r:.120}: the path contains a NUL character")
    seps = tuple(s for s in (os.sep, os.altsep) if s)
    name = os.path.basename(text)
    if text.endswith(seps) or name in ("", ".", ".."):
        raise RenderError(f"{option} {text!r:.120}: names a folder, not a file")
    if suffixes is not None:
        allowed = tuple(suffixes)
        if os.path.splitext(name)[1].lower() not in allowed:
            raise RenderError(f"{option} {text!r:.120}: must end with one of {', '.join(allowed)}")
    if os.path.isdir(text):
        raise RenderError(f"{option} {text!r:.120}: is an existing folder, not a file")
    folder = os.path.dirname(os.path.abspath(text))
    if not os.path.isdir(folder):
        raise RenderError(f"{option} {text!r:.120}: folder {folder!r:.120} does not exist")
    existed = os.path.lexists(text)
    flags = (
        os.O_WRONLY | os.O_APPEND | os.O_CREAT | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    )
    try:
        handle = os.open(text, flags, 0o666)
    except OSError as exc:
        raise RenderError(f"{option} {text!r:.120}: cannot be written ({exc.strerror or exc})") from None
    os.close(handle)
    if not existed:
        try:
            os.remove(text)
        except OSError:
            pass
    return text


def output_folder(option: str, value: Any) -> str:
    """An output folder (created if needed) where files can be written; returns it as a ``str``.

    The same type rules as :func:`output_path`; the folder is created with
    its parents, then a probe file is created in it and removed.

    Raises:
        RenderError: Naming the option, the folder and what is wrong.
    """
    import os
    import tempfile

    from .exceptions import RenderError

    if isinstance(value, os.PathLike) and not isinstance(value, str):
        try:
            value = os.fspath(value)
        except Exception as exc:
            raise RenderError(f"{option}={value!r:.120}: not a usable path ({exc})") from None
    if not isinstance(value, str):
        kind = type(value).__name__
        raise RenderError(f"{option}={value!r:.120}: must be a folder path (str or os.PathLike), not {kind}")
    if not value:
        raise RenderError(f"{option} {value!r}: the path is empty")
    if "\x00" in value:
        raise RenderError(f"{option} {value!r:.120}: the path contains a NUL character")
    try:
        os.makedirs(value, exist_ok=True)
        with tempfile.TemporaryFile(dir=value):
            pass
    except OSError as exc:
        raise RenderError(
            f"{option} {value!r:.120}: cannot write in this folder ({exc.strerror or exc})"
        ) from None
    return value


def render_real(
    option: str, value: Any, low: float, high: float, *, strict_low: bool = False, unit: str = ""
) -> float:
    """A finite real render option within ``[low, high]`` (``(low, high]`` with ``strict_low``).

    NumPy scalars and 0-d arrays are accepted; booleans, strings and
    anything else are not.

    Raises:
        RenderError: Naming the option, the value and the bounds.
    """
    from .exceptions import RenderError

    try:
        return real(option, value, low=low, high=high, strict_low=strict_low, unit=unit)
    except ProblemError as exc:
        raise RenderError(str(exc)) from None
    except (OverflowError, TypeError, ValueError):  # integers beyond the float range, odd NumPy types
        bounds = f"{'(' if strict_low else '['}{low:g}, {high:g}]"
        raise RenderError(f"{option}={value!r:.120}: must be a real number in {bounds}") from None


def render_integer(option: str, value: Any, low: int, high: int, *, why: str = "") -> int:
    """An integer render option within ``[low, high]`` (no booleans, floats or strings).

    Raises:
        RenderError: Naming the option, the value and the bounds.
    """
    from .exceptions import RenderError

    try:
        return integer(option, value, low=low, high=high, why=why)
    except ProblemError as exc:
        raise RenderError(str(exc)) from None


def render_flag(option: str, value: Any) -> bool:
    """``True`` or ``False`` (NumPy booleans accepted) as a render option.

    Raises:
        RenderError: Anything else (``"no"``, ``0``, ``None``...).
    """
    from .exceptions import RenderError

    try:
        return boolean(option, value)
    except ProblemError as exc:
        raise RenderError(str(exc)) from None


__all__ += ["output_folder", "output_path", "render_flag", "render_integer", "render_real"]
