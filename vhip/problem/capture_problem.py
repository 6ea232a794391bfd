r"""The capture problem: Optimization Problems 1 (2D) and 2 (3D) of the paper.

Variables :math:`\varphi_1, \dots, \varphi_N` (with :math:`\varphi_0 = 0`):

.. math::

    \min_{\varphi} \ & \sum_{j=1}^{N-1} \left[ \frac{\varphi_{j+1} -
        \varphi_j}{\Delta_j} - \frac{\varphi_j - \varphi_{j-1}}{\Delta_{j-1}}
        \right]^2 & (32) \\
    \text{s.t.} \ & \sum_{j=0}^{N-1} \frac{\Delta_j}{\sqrt{\varphi_{j+1}} +
        \sqrt{\varphi_j}} - \frac{\bar{z}_i}{g} \sqrt{\varphi_N} =
        \frac{\dot{\bar{z}}_i}{g} & (44) \\
    & \omega_{i,\min}^2 \leq \varphi_N \leq \omega_{i,\max}^2 & (45) \\
    & \lambda_{\min} \Delta_j \leq \varphi_{j+1} - \varphi_j \leq
        \lambda_{\max} \Delta_j \quad (j = 0, \dots, N-1) & (35) \\
    & \varphi_1 = \Delta_0 g / z_f & (36)

Problem 1 (2D, CoP fixed) is the case :math:`\omega_{i,\min} =
\omega_{i,\max} = \omega_i` of Eqs. (33)-(34). A target height range
:math:`z_{\min} \leq z_f \leq z_{\max}` (Section III-B) replaces (36) by
:math:`\Delta_0 g / z_{\max} \leq \varphi_1 \leq \Delta_0 g / z_{\min}`.
The linear constraints are the N + 1 rows of :mod:`vhip.problem.polytope`.

A problem is immutable. It has two parts: its :class:`ProblemLimits`
(stiffness bounds, target height, grid, gravity), fixed for a controller,
and its initial state (:math:`\bar{z}_i, \dot{\bar{z}}_i` and the
:math:`\omega_i` range), which :meth:`CaptureProblem.with_state` replaces,
validated, once per control cycle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _validation as check
from ..exceptions import ProblemError
from ..model.constants import DEFAULT_GRAVITY
from .boundedness import (
    MAX_NB_STEPS,
    boundedness_residual,
    lambdas_from_phi,
    packed_grid,
    stiffness_variation_cost,
    uniform_grid,
)
from .polytope import fill_rows, rows_of

#: Record of the problem's fixed data as the compiled kernels read it (one read-only element).
LIMITS_DTYPE = np.dtype(
    [
        ("lambda_min", np.float64),  # [s^-2]
        ("lambda_max", np.float64),  # [s^-2]
        ("gravity", np.float64),  # [m s^-2]
        ("z_low", np.float64),  # lowest target height [m]
        ("z_high", np.float64),  # highest target height [m] (= z_low for a fixed height)
    ]
)

_INF = math.inf


def target_height_spec(
    value: Any, field: str = "target_height"
) -> tuple[float | tuple[float, float], float, float]:
    """A target height (a number or a ``(z_min, z_max)`` pair) [m]: ``(spec, z_low, z_high)``.

    Raises:
        ProblemError: Not a positive finite height or an ordered pair of them.
    """
    if isinstance(value, (str, bytes)):
        raise ProblemError(field, value, "must be a height [m] or a (z_min, z_max) pair, not a string")
    if not isinstance(value, (list, tuple, np.ndarray)) or np.ndim(value) == 0:
        z = check.positive(field, value, unit="m")
        return z, z, z
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise ProblemError(field, value, "must be a height [m] or a (z_min, z_max) pair") from None
    z_lo = check.positive(field, lo, unit="m")
    z_hi = check.positive(field, hi, unit="m")
    if z_lo > z_hi:
        raise ProblemError(field, value, "z_min must be <= z_max")
    return (z_lo, z_hi), z_lo, z_hi


class ProblemLimits:
    r"""The fixed part of capture problems: stiffness bounds, target height, grid and gravity (immutable).

    Args:
        lambda_min: Minimum leg stiffness :math:`\lambda_{\min} > 0` [s^-2].
        lambda_max: Maximum leg stiffness :math:`\lambda_{\max} > \lambda_{\min}` [s^-2].
        target_height: Stationary CoM height :math:`z_f` [m] above the
            contact point, or a range ``(z_min, z_max)`` [m].
        nb_steps: Number N of segments of the grid :math:`s_j = j / N`,
            2 <= N <= :data:`~vhip.problem.boundedness.MAX_NB_STEPS`.
        gravity: Gravity :math:`g > 0` [m s^-2].

    Raises:
        ProblemError: Naming the field and the bound it breaks.
    """

    __slots__ = (
        "_record",
        "delta",
        "gravity",
        "grid",
        "lambda_max",
        "lambda_min",
        "nb_steps",
        "s",
        "target_height",
        "target_height_range",
    )

    def __init__(
        self,
        lambda_min: float,
        lambda_max: float,
        target_height: float | Sequence[float],
        nb_steps: int = 10,
        gravity: float = DEFAULT_GRAVITY,
    ) -> None:
        lmin = check.positive("lambda_min", lambda_min, unit="s^-2")
        lmax = check.real("lambda_max", lambda_max, unit="s^-2")
        if not lmax > lmin:
            raise ProblemError("lambda_max", lambda_max, f"must be > lambda_min = {lmin:g} [s^-2]")
        spec, z_lo, z_hi = target_height_spec(target_height)
        n = check.integer(
            "nb_steps",
            nb_steps,
            low=2,
            high=MAX_NB_STEPS,
            why="the solve time grows with N; a few hundred "
            "steps already resolve the plan far below measurement noise",
        )
        g = check.positive("gravity", gravity, unit="m s^-2")
        record = np.zeros(1, LIMITS_DTYPE)
        record[0] = (lmin, lmax, g, z_lo, z_hi)
        record.setflags(write=False)
        s, delta = uniform_grid(n)
        set_ = object.__setattr__
        for name, value in (
            ("lambda_min", lmin),
            ("lambda_max", lmax),
            ("target_height", spec),
            ("target_height_range", (z_lo, z_hi)),
            ("nb_steps", n),
            ("gravity", g),
            ("s", s),
            ("delta", delta),
            ("grid", packed_grid(n)),
            ("_record", record),
        ):
            set_(self, name, value)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"ProblemLimits is immutable (cannot set {name!r})")

    def __reduce__(self) -> tuple[Any, ...]:
        # pickled as its constructor call (validated again when loaded)
        args = (self.lambda_min, self.lambda_max, self.target_height, self.nb_steps, self.gravity)
        return (ProblemLimits, args)

    def __copy__(self) -> ProblemLimits:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> ProblemLimits:
        return self

    @property
    def record(self) -> NDArray[Any]:
        """The read-only :data:`LIMITS_DTYPE` record the kernels read."""
        return self._record

    @property
    def nominal_target_height(self) -> float:
        """Middle of the target height range [m] (the fixed height when there is no range)."""
        z_lo, z_hi = self.target_height_range
        return 0.5 * (z_lo + z_hi)

    def problem(
        self, init_zbar: float, init_zbar_deriv: float, init_omega_min: float, init_omega_max: float
    ) -> CaptureProblem:
        """A capture problem with these limits and the given initial state (validated)."""
        return CaptureProblem._with_limits(self, init_zbar, init_zbar_deriv, init_omega_min, init_omega_max)

    def __repr__(self) -> str:
        return (
            f"ProblemLimits(lambda_min={self.lambda_min!r}, lambda_max={self.lambda_max!r}, "
            f"target_height={self.target_height!r}, nb_steps={self.nb_steps!r}, gravity={self.gravity!r})"
        )


def _bad_state(field: str, value: Any) -> float:
    """Slow path of the state validation: the checked value, or the ProblemError naming the field."""
    if field == "init_zbar":
        x = check.real(field, value, unit="m")
        if not x > 0.0:
            raise ProblemError(field, value, "CoM must be above the contact surface (init_zbar > 0) [m]")
        return x
    if field == "init_zbar_deriv":
        return check.real(field, value, unit="m/s")
    return check.nonnegative(field, value, unit="s^-1")


class CaptureProblem:
    r"""Data of one capture problem (Problem 1 or 2), immutable.

    Args:
        lambda_min: Minimum leg stiffness :math:`\lambda_{\min} > 0` [s^-2].
        lambda_max: Maximum leg stiffness :math:`\lambda_{\max} > \lambda_{\min}` [s^-2].
        target_height: Stationary CoM height :math:`z_f` [m] above the
            contact point, or a range ``(z_min, z_max)`` [m].
        init_zbar: Initial CoM height above the contact surface
            :math:`\bar{z}_i > 0` [m], Eq. (7).
        init_zbar_deriv: Its rate :math:`\dot{\bar{z}}_i` [m/s].
        init_omega_min: Lower bound :math:`\omega_{i,\min} \geq 0` [s^-1] on
            the initial damping (Eq. (43); 2D: :math:`\omega_i`).
        init_omega_max: Upper bound :math:`\omega_{i,\max}` [s^-1] (2D:
            :math:`\omega_i`). An empty range makes the problem infeasible, not an error.
        nb_steps: Number N of segments of the grid :math:`s_j = j / N` (2 to 1000).
        gravity: Gravity :math:`g` [m s^-2].

    Raises:
        ProblemError: On NaN or inf, :math:`\lambda_{\min} \leq 0`,
            :math:`\lambda_{\min} \geq \lambda_{\max}`, a target height
            :math:`\leq 0` (or an inverted range), :math:`\bar{z}_i \leq 0`,
            a negative omega bound, N outside [2, 1000], gravity <= 0, or a
            value that is not a real number. The message names the field.

    Attributes are read-only; :meth:`with_state` makes the problem of a new
    state with the same limits.
    """

    __slots__ = ("_limits", "_omega_max", "_omega_min", "_zbar", "_zbar_deriv")

    def __init__(
        self,
        lambda_min: float,
        lambda_max: float,
        target_height: float | Sequence[float],
        init_zbar: float,
        init_zbar_deriv: float,
        init_omega_min: float,
        init_omega_max: float,
        nb_steps: int = 10,
        gravity: float = DEFAULT_GRAVITY,
    ) -> None:
        self._limits = ProblemLimits(lambda_min, lambda_max, target_height, nb_steps, gravity)
        self._zbar = _bad_state("init_zbar", init_zbar)
        self._zbar_deriv = _bad_state("init_zbar_deriv", init_zbar_deriv)
        self._omega_min = _bad_state("init_omega_min", init_omega_min)
        self._omega_max = _bad_state("init_omega_max", init_omega_max)

    @classmethod
    def _with_limits(
        cls, limits: ProblemLimits, zbar: Any, zbar_deriv: Any, omega_min: Any, omega_max: Any
    ) -> CaptureProblem:
        new = cls.__new__(cls)
        new._limits = limits
        new._zbar = zbar if type(zbar) is float and 0.0 < zbar < _INF else _bad_state("init_zbar", zbar)
        new._zbar_deriv = (
            zbar_deriv
            if type(zbar_deriv) is float and -_INF < zbar_deriv < _INF
            else _bad_state("init_zbar_deriv", zbar_deriv)
        )
        new._omega_min = (
            omega_min
            if type(omega_min) is float and 0.0 <= omega_min < _INF
            else _bad_state("init_omega_min", omega_min)
        )
        new._omega_max = (
            omega_max
            if type(omega_max) is float and 0.0 <= omega_max < _INF
            else _bad_state("init_omega_max", omega_max)
        )
        return new

    def with_state(
        self,
        init_zbar: float | None = None,
        init_zbar_deriv: float | None = None,
        init_omega_min: float | None = None,
        init_omega_max: float | None = None,
    ) -> CaptureProblem:
        """The problem of another initial state with the same limits (validated; about 0.5 us).

        Fields left to None keep this problem's value.

        Raises:
            ProblemError: A value that is not a finite real number, a CoM not
                above the surface, or a negative omega bound.
        """
        return CaptureProblem._with_limits(
            self._limits,
            self._zbar if init_zbar is None else init_zbar,
            self._zbar_deriv if init_zbar_deriv is None else init_zbar_deriv,
            self._omega_min if init_omega_min is None else init_omega_min,
            self._omega_max if init_omega_max is None else init_omega_max,
        )

    # Read-only fields ---------------------------------------------------------

    @property
    def limits(self) -> ProblemLimits:
        """The fixed part: stiffness bounds, target height, grid and gravity."""
        return self._limits

    @property
    def init_zbar(self) -> float:
        r""":math:`\bar{z}_i` [m]."""
        return self._zbar

    @property
    def init_zbar_deriv(self) -> float:
        r""":math:`\dot{\bar{z}}_i` [m/s]."""
        return self._zbar_deriv

    @property
    def init_omega_min(self) -> float:
        r""":math:`\omega_{i,\min}` [s^-1]."""
        return self._omega_min

    @property
    def init_omega_max(self) -> float:
        r""":math:`\omega_{i,\max}` [s^-1]."""
        return self._omega_max

    @property
    def lambda_min(self) -> float:
        """Minimum stiffness [s^-2]."""
        return self._limits.lambda_min

    @property
    def lambda_max(self) -> float:
        """Maximum stiffness [s^-2]."""
        return self._limits.lambda_max

    @property
    def target_height(self) -> float | tuple[float, float]:
        """Target height [m], or the ``(z_min, z_max)`` range."""
        return self._limits.target_height

    @property
    def target_height_range(self) -> tuple[float, float]:
        """``(z_min, z_max)`` [m] (equal for a fixed height)."""
        return self._limits.target_height_range

    @property
    def nb_steps(self) -> int:
        """Grid size N."""
        return self._limits.nb_steps

    @property
    def gravity(self) -> float:
        """Gravity [m s^-2]."""
        return self._limits.gravity

    @property
    def s(self) -> NDArray[np.float64]:
        r"""Grid :math:`s_0 = 0, \dots, s_N = 1` (read-only)."""
        return self._limits.s

    @property
    def delta(self) -> NDArray[np.float64]:
        r""":math:`\Delta_j = s_{j+1}^2 - s_j^2` (read-only)."""
        return self._limits.delta

    # Bounds of the linear rows ------------------------------------------------

    def row_bounds(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Lower and upper bounds of the N + 1 linear rows (:mod:`vhip.problem.polytope`).

        Computed by the same kernel function the dedicated solver uses.
        """
        n = self.nb_steps
        lo = np.empty(n + 1)
        hi = np.empty(n + 1)
        lim = self._limits
        z_lo, z_hi = lim.target_height_range
        fill_rows(
            np.ascontiguousarray(lim.delta),
            lim.lambda_min,
            lim.lambda_max,
            lim.gravity,
            z_lo,
            z_hi,
            self._omega_min,
            self._omega_max,
            lo,
            hi,
        )
        return lo, hi

    @property
    def phi1_bounds(self) -> tuple[float, float]:
        r"""Bounds on :math:`\varphi_1`: Eq. (36) (or the height range) and (35) at j = 0."""
        lo, hi = self.row_bounds()
        return float(lo[0]), float(hi[0])

    @property
    def phi_n_bounds(self) -> tuple[float, float]:
        r"""Bounds on :math:`\varphi_N = \omega_i^2`: Eq. (45) intersected with the stiffness bounds."""
        lo, hi = self.row_bounds()
        return float(lo[-1]), float(hi[-1])

    # Functions of a candidate phi = (phi_0 = 0, ..., phi_N) ------------------

    def _phi(self, phi: Any) -> NDArray[np.float64]:
        return check.array("phi", phi, (self.nb_steps + 1,), finite=False)

    def _candidate(self, phi: Any) -> NDArray[np.float64]:
        """``phi`` checked as a point where Eqs. (30)-(32) are defined: finite, phi_0 = 0, phi_j > 0."""
        x = self._phi(phi)
        if not np.all(np.isfinite(x)):
            raise ProblemError("phi", phi, "must be finite")
        if x[0] != 0.0 or not np.all(x[1:] > 0.0):
            raise ProblemError("phi", phi, "must have phi_0 = 0 and phi_j > 0 for j >= 1 [s^-2]")
        return x

    def boundedness(self, phi: Any) -> float:
        """Residual of the boundedness equality (44) [s]; zero when satisfied."""
        return boundedness_residual(
            self._candidate(phi), np.ascontiguousarray(self.delta), self._zbar, self._zbar_deriv, self.gravity
        )

    def cost(self, phi: Any) -> float:
        """Cost (32) [s^-4]."""
        return stiffness_variation_cost(self._candidate(phi), np.ascontiguousarray(self.delta))

    def lambdas(self, phi: Any) -> NDArray[np.float64]:
        r"""Stiffnesses :math:`\lambda_0, \dots, \lambda_{N-1}` [s^-2]."""
        return lambdas_from_phi(self._candidate(phi), np.ascontiguousarray(self.delta))

    def constraint_violation(self, phi: Any) -> float:
        """Largest violation of any constraint: linear rows [s^-2] and |h| [s] (inf if not a candidate)."""
        try:
            x = self._phi(phi)
        except ProblemError:
            return math.inf
        if not np.all(np.isfinite(x)) or x[0] != 0.0 or np.any(x[1:] <= 0.0):
            return math.inf
        lo, hi = self.row_bounds()
        rows = np.empty(self.nb_steps + 1)
        rows_of(x, rows)
        linear = float(np.max(np.maximum(lo - rows, rows - hi)))
        return max(linear, abs(self.boundedness(x)), 0.0)

    def __repr__(self) -> str:
        return (
            "CaptureProblem("
            f"lambda_min={self.lambda_min!r}, lambda_max={self.lambda_max!r}, "
            f"target_height={self.target_height!r}, init_zbar={self._zbar!r}, "
            f"init_zbar_deriv={self._zbar_deriv!r}, init_omega_min={self._omega_min!r}, "
            f"init_omega_max={self._omega_max!r}, nb_steps={self.nb_steps!r}, "
            f"gravity={self.gravity!r})"
        )

    def __reduce__(self) -> tuple[Any, ...]:
        lim = self._limits
        return (
            CaptureProblem,
            (
                lim.lambda_min,
                lim.lambda_max,
                lim.target_height,
                self._zbar,
                self._zbar_deriv,
                self._omega_min,
                self._omega_max,
                lim.nb_steps,
                lim.gravity,
            ),
        )


__all__ = ["LIMITS_DTYPE", "CaptureProblem", "ProblemLimits", "target_height_spec"]
