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
