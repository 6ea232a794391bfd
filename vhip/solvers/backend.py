"""The contract every capture-problem backend implements.

A backend is a class deriving from :class:`Backend`, registered by name in
:mod:`vhip.solvers` (its module is imported only when it is first used).
Every backend takes the same arguments: a :class:`~vhip.CaptureProblem` and
an optional warm start (ignored, with a warning, by backends that cannot use
one). A backend may also provide a fused control cycle for
:class:`~vhip.control.Stabilizer3D` (:meth:`Backend.cycle3d`); the
stabilizer asks for it instead of checking names.
"""

from __future__ import annotations

import warnings
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..problem.capture_problem import CaptureProblem
from ..problem.solution import CaptureSolution


class Backend(ABC):
    """A capture-problem solver.

    Class attributes:
        name: Registry name.
        supports_warm_start: Whether :meth:`solve` uses a warm start.
        thread_safe: Whether :meth:`solve` may be called from several threads at once.
    """

    name: ClassVar[str] = ""
    supports_warm_start: ClassVar[bool] = False
    thread_safe: ClassVar[bool] = True

    @abstractmethod
    def solve(
        self, problem: CaptureProblem, warm_start: NDArray[np.float64] | None = None
    ) -> CaptureSolution:
        """Solve a capture problem.

        Args:
            problem: The problem (validated and immutable).
            warm_start: Optional initial guess of ``phi`` (N + 1 values), for
                instance the previous control cycle's solution.

        Returns:
            The solution; an infeasible problem gives ``found == False`` with
            the reason in ``status``. It never raises for that.
        """

    def cycle3d(self) -> Callable[..., Any] | None:
        """The fused 3D control cycle, if this backend has one (see :mod:`vhip.solvers.dedicated.cycle3d`)."""
        return None

    def _ignore_warm_start(self, warm_start: Any) -> None:
        if warm_start is not None:
            warnings.warn(
                f"solver {self.name!r} does not use a warm start; it is ignored",
                RuntimeWarning,
                stacklevel=3,
            )


__all__ = ["Backend"]
