"""Exception hierarchy of vhip.

Everything vhip raises derives from :class:`VHIPError`, so a control loop can
guard a cycle with a single ``except vhip.VHIPError``. Errors carry what is
needed to act on them: the offending field and value, the problem and its
solution, the extra to install.

::

    VHIPError
    +-- ProblemError        bad parameter or problem data (also a ValueError)
    +-- StateError          a measured state a controller cannot act on (also a ValueError)
    +-- NoSolutionFound     the capture problem of a cycle has no solution
    +-- SolverNotFound      unknown or uninstalled backend (also a LookupError)
    +-- MissingDependency   an optional dependency is missing (also an ImportError)
    +-- PlanError           a plan cannot be built (no solution, bad time grid...)
    +-- RenderError         an output file (figure, video, JSON...) cannot be written
    +-- HumanoidError       the humanoid demos (IK or physics) failed
"""

from __future__ import annotations

from typing import Any


class VHIPError(Exception):
    """Root of every exception raised by vhip."""


class _FieldError(VHIPError, ValueError):
    """An input that is wrong, naming the field, the value and why."""

    def __init__(self, field: str, value: Any, reason: str) -> None:
        self.field = field
        self.value = value
        self.reason = reason
        super().__init__(f"{field}={_short(value)}: {reason}")


def _short(value: Any, limit: int = 120) -> str:
    text = repr(value.tolist()) if hasattr(value, "tolist") and hasattr(value, "shape") else repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class ProblemError(_FieldError):
    """Ill-posed parameters or problem data (NaN, inf, wrong type or shape, inconsistent bounds...).

    Attributes:
        field: Name of the offending field (or option).
        value: Offending value.
        reason: What is wrong, with the bound it breaks.
    """


class StateError(_FieldError):
    """A measured state the controller cannot act on (NaN, CoM below the surface...).

    Attributes:
        field: Name of the offending input (``"com"``, ``"comd"``...).
        value: Offending value.
        reason: What is wrong.
    """


class NoSolutionFound(VHIPError):
    """The capture problem of a control cycle has no solution.

    The message says which bound failed, by how much, and what would help.

    Attributes:
        problem: The :class:`vhip.CaptureProblem` that was solved (for an
            adaptive CoP gain, the one of the last gain tried).
        solution: Its :class:`vhip.CaptureSolution`, whose ``status`` says why.
        diagnosis: The explanation (see :mod:`vhip.problem.diagnosis`), or None.
    """

    def __init__(self, problem: Any, solution: Any, diagnosis: Any = None) -> None:
        self.problem = problem
        self.solution = solution
        self.diagnosis = diagnosis
        detail = diagnosis.message if diagnosis is not None else solution.message
        super().__init__(f"no capture solution ({solution.status.value}): {detail}")


class SolverNotFound(VHIPError, LookupError):
    """A capture-problem solver was requested that is unknown or not installed.

    Attributes:
        solver: Name that was requested.
        hint: How to install it, or the known names.
    """

    def __init__(self, solver: Any, hint: str = "") -> None:
        self.solver = solver
        self.hint = hint
        msg = f"solver {solver!r} is not available"
        if hint:
            msg += f" ({hint})"
        super().__init__(msg)


class MissingDependency(VHIPError, ImportError):
    """An optional dependency is not installed.

    Attributes:
        package: PyPI name of the missing package.
        extra: The vhip extra that installs it (``pip install "vhip[extra]"``).
    """

    def __init__(self, package: str, extra: str, detail: str = "") -> None:
        self.package = package
        self.extra = extra
        msg = f'this needs the package {package!r}: pip install "vhip[{extra}]"'
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class PlanError(VHIPError, ValueError):
    """A plan in time cannot be built (no solution, bad time grid, missing contact...)."""


class RenderError(VHIPError, RuntimeError):
    """An output file cannot be written: a figure, an animation, a video, JSON or Markdown.

    Raised for a bad path (not a ``str`` / ``os.PathLike``, empty, a folder,
    unwritable...), a bad format or render option (fps, dpi, size...) and
    encoder errors; input faults are caught before any long work.
    """


class HumanoidError(VHIPError):
    """The humanoid demos failed (IK without solution, unreachable pose, bad option...)."""


__all__ = [
    "HumanoidError",
    "MissingDependency",
    "NoSolutionFound",
    "PlanError",
    "ProblemError",
    "RenderError",
    "SolverNotFound",
    "StateError",
    "VHIPError",
]
