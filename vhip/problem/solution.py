r"""Solution of a capture problem and its time parameterisation (Appendix B).

On segment :math:`[s_j, s_{j+1}]` the stiffness is :math:`\lambda_j` and
:math:`\varphi(s) = \varphi_j + \lambda_j (s^2 - s_j^2)` (Eq. (26)), so
:math:`\omega(s) = \sqrt{\varphi(s)} / s`. Since :math:`\dot{s} = -\omega s
= -\sqrt{\varphi(s)}`, the time spent from :math:`s_{j+1}` down to :math:`s`
is

.. math::

    t(s) - t_{j+1} = \frac{1}{\sqrt{\lambda_j}} \log \frac{\sqrt{\varphi_{j+1}}
    + \sqrt{\lambda_j} s_{j+1}}{\sqrt{\varphi(s)} + \sqrt{\lambda_j} s}
    \qquad (53)

starting from :math:`t = 0` at :math:`s_N = 1`. The last switch (to
:math:`s_1`) happens at a finite time, after which :math:`s(t) = s_1
e^{-\sqrt{\lambda_0} (t - t_1)}` forever.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..exceptions import PlanError, ProblemError
from .boundedness import lambdas_from_phi, stiffness_variation_cost
from .status import SolutionStatus
from .timing import plan_height_range, switch_times_into

if TYPE_CHECKING:
    from .capture_problem import CaptureProblem


def _argument(name: str, values: ArrayLike, low: float, high: float) -> NDArray[np.float64]:
    """Real values in ``[low, high]`` as a float array (any shape), or a PlanError naming the argument."""
    try:
        arr = check.real_array(name, values)
    except ProblemError as exc:
        raise PlanError(str(exc)) from None
    if not np.all((arr >= low) & (arr <= high)):
        raise PlanError(f"{name}: must be within [{low:g}, {high:g}] (no NaN)")
    return arr


class CaptureSolution:
    r"""Result of :func:`vhip.solve_capture_problem`.

    Attributes:
        problem: The problem that was solved.
        found: Whether ``phi`` satisfies every constraint.
        status: A :class:`SolutionStatus`.
        message: Human-readable detail of the status.
        solver: Name of the backend.
        phi: :math:`\varphi_0 = 0, \dots, \varphi_N` [s^-2] (None if not found).
        lambdas: :math:`\lambda_0, \dots, \lambda_{N-1}` [s^-2] (None if not found).
        omega_i: :math:`\omega_i^* = \sqrt{\varphi_N}` [s^-1], Eq. (47).
        lambda_i: :math:`\lambda_i^* = \lambda_{N-1}` [s^-2], Eqs. (31) and (47).
        cost: Value of the cost (32) [s^-4].
        solve_time: Wall time of the solve [s].
        iterations: Iterations of the backend.
    """

    __slots__ = (
        "_switch_times",
        "cost",
        "found",
        "iterations",
        "lambda_i",
        "lambdas",
        "message",
        "omega_i",
        "phi",
        "problem",
        "solve_time",
        "solver",
        "status",
    )

    def __init__(
        self,
        problem: CaptureProblem,
        status: SolutionStatus,
        message: str = "",
        solver: str = "",
        phi: NDArray[np.float64] | None = None,
        solve_time: float = 0.0,
        iterations: int = 0,
        lambdas: NDArray[np.float64] | None = None,
        cost: float | None = None,
        omega_i: float | None = None,
        lambda_i: float | None = None,
    ) -> None:
        self.problem = problem
        self.status = status
        self.found = status.found and phi is not None
        self.message = message
        self.solver = solver
        self.solve_time = solve_time
        self.iterations = iterations
        self._switch_times: NDArray[np.float64] | None = None
        if self.found:
            assert phi is not None
            delta = np.ascontiguousarray(problem.delta)
            self.phi = phi
            self.lambdas = lambdas_from_phi(phi, delta) if lambdas is None else lambdas
            self.omega_i = math.sqrt(phi[-1]) if omega_i is None else omega_i
            self.lambda_i = float(self.lambdas[-1]) if lambda_i is None else lambda_i
            self.cost = stiffness_variation_cost(phi, delta) if cost is None else cost
        else:
            self.phi = None
            self.lambdas = None
            self.omega_i = None
            self.lambda_i = None
            self.cost = None

    @classmethod
    def _from_kernel(
        cls,
        problem: CaptureProblem,
        status: SolutionStatus,
        message: str,
        solver: str,
        phi: NDArray[np.float64] | None,
        lambdas: NDArray[np.float64] | None,
        solve_time: float,
        iterations: int,
        cost: float,
        omega_i: float,
        lambda_i: float,
    ) -> CaptureSolution:
        """Fast constructor for backends that computed every field (no recomputation, no checks)."""
        self = cls.__new__(cls)
        self.problem = problem
        self.status = status
        self.message = message
        self.solver = solver
        self.solve_time = solve_time
        self.iterations = iterations
        self._switch_times = None
        if phi is not None and status.found:
            self.found = True
            self.phi = phi
            self.lambdas = lambdas
            self.omega_i = omega_i
            self.lambda_i = lambda_i
            self.cost = cost
        else:
            self.found = False
            self.phi = self.lambdas = self.omega_i = self.lambda_i = self.cost = None
        return self

    @property
    def diagnosis(self) -> Any:
        """Why the problem has no solution: numbers and hints (:func:`vhip.problem.diagnosis.diagnose`)."""
        from .diagnosis import diagnose

        return diagnose(self.problem)

    def __repr__(self) -> str:
        return (
            f"CaptureSolution(found={self.found}, status={self.status.value!r}, "
            f"omega_i={self.omega_i}, lambda_i={self.lambda_i}, cost={self.cost}, "
            f"solver={self.solver!r}, solve_time={self.solve_time:.3g})"
        )

    # Appendix B ---------------------------------------------------------------

    def _require(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        if not self.found:
            raise PlanError(f"no solution to parameterise in time (status {self.status.value})")
        assert self.phi is not None and self.lambdas is not None
        return self.problem.s, self.phi, self.lambdas

    @property
    def switch_times(self) -> NDArray[np.float64]:
        r"""Times [s] at which :math:`s = s_N, s_{N-1}, \dots, s_1`, Eq. (53).

        ``switch_times[k]`` is the time of :math:`s = s_{N-k}`, so
        ``switch_times[0] == 0`` and the array increases.
        """
        if self._switch_times is None:
            s, phi, lambdas = self._require()
            times = np.empty(len(lambdas))
            switch_times_into(phi, lambdas, np.ascontiguousarray(s), times)
            times.setflags(write=False)
            self._switch_times = times
        return self._switch_times

    @property
    def height_range(self) -> tuple[float, float]:
        r"""Lowest and highest CoM height :math:`\bar{z}` [m] above the contact surface along the plan."""
        s, phi, lambdas = self._require()
        p = self.problem
        return plan_height_range(
            phi, lambdas, np.ascontiguousarray(s), p.init_zbar, p.init_zbar_deriv, p.gravity
        )

    def _segment_of_s(self, s_val: NDArray[np.float64]) -> NDArray[np.int64]:
        s, _, lambdas = self._require()
        idx = np.searchsorted(s, s_val, side="right") - 1
        return np.clip(idx, 0, len(lambdas) - 1)

    def lambda_from_s(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""Stiffness :math:`\lambda(s)` [s^-2], piecewise constant."""
        _, _, lambdas = self._require()
        return lambdas[self._segment_of_s(_argument("s", s, 0.0, 1.0))]

    def _phi_of_s(self, s_val: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        s, phi, lambdas = self._require()
        j = self._segment_of_s(s_val)
        return phi[j] + lambdas[j] * (s_val**2 - s[j] ** 2), j

    def omega_from_s(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""Damping :math:`\omega(s) = \sqrt{\varphi(s)} / s` [s^-1] (:math:`\sqrt{\lambda_0}` at 0)."""
        s_val = _argument("s", s, 0.0, 1.0)
        phi_s, j = self._phi_of_s(s_val)
        _, _, lambdas = self._require()
        with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
            omega = np.sqrt(np.maximum(phi_s, 0.0)) / s_val
        # first segment: phi(s) = lambda_0 s^2 exactly (phi_0 = 0), so omega = sqrt(lambda_0) for
        # every s in [0, s_1], without the underflow of phi(s) for tiny s
        return np.where((j == 0) | (s_val <= 0.0), np.sqrt(lambdas[0]), omega)

    def t_from_s(self, s: ArrayLike) -> NDArray[np.float64]:
        """Time [s] at which the plan reaches ``s`` in (0, 1] (infinite at 0)."""
        s_grid, phi, lambdas = self._require()
        s_val = _argument("s", s, 0.0, 1.0)
        phi_s, j = self._phi_of_s(s_val)
        n = len(lambdas)
        start = self.switch_times[n - 1 - j]  # time of s_{j+1}
        root = np.sqrt(lambdas[j])
        with np.errstate(divide="ignore"):
            num = np.sqrt(phi[j + 1]) + root * s_grid[j + 1]
            den = np.sqrt(np.maximum(phi_s, 0.0)) + root * s_val
            return start + np.log(num / den) / root

    def _segment_of_t(self, t: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        times = self.switch_times
        k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 1)
        j = len(times) - 1 - k
        return j, t - times[k]

    def s_from_t(self, t: ArrayLike) -> NDArray[np.float64]:
        r""":math:`s(t)` for :math:`t \geq 0`: on each segment :math:`\ddot{s} = \lambda_j s`."""
        s_grid, phi, lambdas = self._require()
        t_val = _argument("t", t, 0.0, math.inf)
        j, tau = self._segment_of_t(t_val)
        root = np.sqrt(lambdas[j])
        s0 = s_grid[j + 1]
        v0 = np.sqrt(phi[j + 1])
        # s(tau) = s0 cosh(w tau) - (v0 / w) sinh(w tau). On the last segment
        # (j = 0) phi(s) = lambda_0 s^2 and s = s_1 exp(-w tau) exactly.
        growing = np.where(j > 0, 0.5 * (s0 - v0 / root), 0.0)
        decaying = 0.5 * (s0 + v0 / root)
        with np.errstate(over="ignore"):
            s_t = growing * np.exp(np.where(j > 0, root * tau, 0.0)) + decaying * np.exp(-root * tau)
        return np.clip(s_t, 0.0, 1.0)

    def omega_from_t(self, t: ArrayLike) -> NDArray[np.float64]:
        r"""Damping :math:`\omega(t)` [s^-1], Eq. (54).

        On a segment entered at time :math:`t_{j+1}` with :math:`\omega_0 =
        \omega(s_{j+1})`, :math:`\omega = \sqrt{\lambda_j} (1 - v
        \tanh(\sqrt{\lambda_j} \tau)) / (v - \tanh(\sqrt{\lambda_j}
        \tau))` with :math:`v = \sqrt{\lambda_j} / \omega_0` (the paper's
        :math:`v_j = \lambda_j / \omega(s_j)` lost a square root).
        """
        t_val = _argument("t", t, 0.0, math.inf)
        j, _ = self._segment_of_t(t_val)
        _, _, lambdas = self._require()
        # after the last switch the plan is on its first segment, where omega = sqrt(lambda_0)
        # exactly (s(t) underflows there for large t)
        return np.where(j == 0, np.sqrt(lambdas[0]), self.omega_from_s(self.s_from_t(t_val)))

    def lambda_from_t(self, t: ArrayLike) -> NDArray[np.float64]:
        r"""Stiffness :math:`\lambda(t)` [s^-2], piecewise constant between switch times."""
        _, _, lambdas = self._require()
        j, _ = self._segment_of_t(_argument("t", t, 0.0, math.inf))
        return lambdas[j]
