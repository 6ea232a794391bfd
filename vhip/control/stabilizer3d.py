r"""3D balance with CoP and CoM-height variations (Problem 2, Section IV-B).

CoP strategy :math:`\mathbf{p}(s) = \mathbf{p}_i (s \omega / \omega_i)^{k-1}`
(42), omega bounds from the contact polygon (43), controls from (47) with the
corrected (48): :math:`\mathbf{p}_i^* = k (\bar{\mathbf{c}}_i +
\dot{\bar{\mathbf{c}}}_i / \omega_i^*)`.

With the ``"dedicated"`` backend the whole cycle runs in one compiled call
(:mod:`vhip.solvers.dedicated.cycle3d`); other backends use
:meth:`Stabilizer3D.compute_reference`, which calls the same compiled frame
functions from Python. Both give the same controls (tested).

Thread safety: :meth:`Stabilizer3D.compute` keeps no state between calls
(each call allocates its outputs), so one stabilizer may serve several
threads; with ``warm_start=True`` the previous solution is kept per thread.
"""

from __future__ import annotations

import logging
import math
import threading
import time
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..exceptions import NoSolutionFound, ProblemError, StateError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..model.frame import (
    from_frame,
    height_above_surface,
    horizontal_axis,
    is_at_rest,
    lift_onto_plane,
    omega_bounds,
    strategy_omega_bounds,
    to_frame,
)
from ..problem.capture_problem import CaptureProblem
from ..problem.diagnosis import Context, Diagnosis, diagnose
from ..problem.solution import CaptureSolution
from ..problem.status import FOUND_CODES, STATUS_OF_CODE, Code, SolutionStatus
from ..solvers.dedicated.cycle3d import HEIGHT_TOLERANCE, CycleResult, cycle_spec
from .actuation import braking_fallback
from .controls import Controls
from .stabilizer import DEFAULT_COP_MARGIN, DEFAULT_REST_TOLERANCE, StabilizerBase

LOGGER = logging.getLogger("vhip")

ADAPTIVE_GAIN_RATIO = 0.7
"""Ratio r of the adaptive gain grid :math:`k_i = 1 + (k_{\\max} - 1) r^i`."""

ADAPTIVE_GAIN_COUNT = 24
"""Number of gains of the adaptive grid (down to about 1.0003 for k_max = 2)."""

_EMPTY = np.empty(0)  # writable (size 0): the compiled cycle sees one signature


def _gain(field: str, value: Any) -> float:
    gain = check.real(field, value)
    if not gain > 1.0:
        raise ProblemError(field, value, "must be a finite number > 1 (or 'adaptive' for cop_gain)")
    return gain


class Stabilizer3D(StabilizerBase):
    r"""3D balance with CoP and CoM-height variations (Problem 2).

    Args:
        contact: Stance contact (any convex polygon, possibly tilted).
        target_height: Stationary CoM height :math:`z_f` above the contact
            point [m], or a range ``(z_min, z_max)`` (Section III-B).
        lambda_min: Minimum stiffness [s^-2].
        lambda_max: Maximum stiffness [s^-2].
        nb_steps: Grid size N (2 to 1000).
        gravity: Gravity [m s^-2].
        solver: Capture-problem backend (default ``"dedicated"``).
        cop_gain: ``"adaptive"`` (default): per cycle, the largest k of the
            geometric grid :math:`1 + (k_{\max} - 1)\, 0.7^i` (i = 0..23) whose
            problem is feasible. It is the paper's :math:`k_{\max} = 2` wherever
            that works, and a smaller k otherwise: the initial CoP :math:`k
            \boldsymbol{\xi}` then reaches further, up to the capture point
            itself as k -> 1, so that the whole foot is used. Or a fixed
            power-law gain :math:`k > 1` of Eq. (42): ``cop_gain=2.0`` is the
            paper's controller exactly.
        rest_tolerance: Distance [m] and speed [m/s] below which the CoM is
            at rest at its target.
        warm_start: Start each solve from the previous cycle's solution (per
            thread; backends that cannot use it ignore it with one warning).
        max_cop_gain: :math:`k_{\max}` of the adaptive gain.
        cop_margin: Distance [m] kept between the planned CoP and the polygon's
            edges (default 5 mm: a CoP planned exactly on the edge is the onset
            of tipping on a real foot; 0 reproduces the paper).
        friction: Friction coefficient :math:`\mu` of the contact (None: not
            constrained). The initial contact force :math:`m \lambda_i
            (\mathbf{c} - \mathbf{r})` of every cycle lies in the exact (circular)
            friction cone: a constraint on :math:`\omega_i` like Eq. (43), so
            the exact verdict and the adaptive gain account for it.
        mass: Mass [kg]; with it the controls give the contact force.
        max_height: Highest CoM height :math:`\bar{z}` [m] above the contact
            (measured like ``target_height``) anywhere along the plan (None: no
            limit), e.g. the leg's reach. Checked on the exact plan
            (:func:`vhip.problem.timing.plan_height_range`): a plan that breaks
            it is rejected and the next CoP gain tried.
        min_height: Lowest CoM height along the plan [m] (None: no limit).
        fallback: When no plan exists, return the best available action
            instead of raising :class:`vhip.NoSolutionFound`: the CoP of the
            (shrunk) polygon nearest the capture point (maximal braking) and a
            height PD stiffness (:func:`vhip.control.actuation.braking_fallback`);
            ``Controls.fallback`` says why, and the logger ``"vhip"`` warns
            when a run of fallback cycles starts.

    Raises:
        ProblemError: A bad parameter (naming it and the bound), a contact
            point outside the polygon shrunk by the margin (or a margin that
            empties it), a target height whose rest stiffness g / z_f lies
            outside the stiffness bounds, or height limits that exclude the
            target height.
    """

    def __init__(
        self,
        contact: Contact,
        target_height: float | Sequence[float],
        lambda_min: float,
        lambda_max: float,
        nb_steps: int = 10,
        gravity: float = DEFAULT_GRAVITY,
        solver: str | None = None,
        cop_gain: float | str = "adaptive",
        rest_tolerance: float = DEFAULT_REST_TOLERANCE,
        warm_start: bool = False,
        max_cop_gain: float = 2.0,
        cop_margin: float = DEFAULT_COP_MARGIN,
        friction: float | None = None,
        mass: float | None = None,
        max_height: float | None = None,
        min_height: float | None = None,
        fallback: bool = False,
    ) -> None:
        super().__init__(
            contact, target_height, lambda_min, lambda_max, nb_steps, gravity, solver, rest_tolerance,
            cop_margin, mass, friction=friction, max_height=max_height, min_height=min_height,
        )  # fmt: skip
        self.adaptive = isinstance(cop_gain, str) and cop_gain == "adaptive"
        top_gain = _gain("max_cop_gain", max_cop_gain)  # checked always, used by the adaptive gain
        if self.adaptive:
            self.cop_gain = top_gain
            nb_gains = ADAPTIVE_GAIN_COUNT
        else:
            if isinstance(cop_gain, str):
                raise ProblemError("cop_gain", cop_gain, "must be a finite number > 1 or 'adaptive'")
            self.cop_gain = _gain("cop_gain", cop_gain)
            nb_gains = 1
        self.warm_start = check.boolean("warm_start", warm_start)
        self.fallback = check.boolean("fallback", fallback)
        self._gains = tuple(
            self.cop_gain if i == 0 else 1.0 + (self.cop_gain - 1.0) * ADAPTIVE_GAIN_RATIO**i
            for i in range(nb_gains)
        )
        A_world, b = contact.horizontal_halfspace()
        self._A_world = np.ascontiguousarray(A_world)
        self._b = np.ascontiguousarray(b - self.cop_margin)
        self._A_world.setflags(write=False)
        self._b.setflags(write=False)  # read-only, as in the compiled cycle's warm-up
        z_lo, z_hi = self.problem_limits.target_height_range
        lim = self.limits
        self._friction = math.inf if lim.friction is None else lim.friction
        self._height_bounds = (
            -math.inf if lim.min_height is None else lim.min_height,
            math.inf if lim.max_height is None else lim.max_height,
        )
        self._spec = cycle_spec(
            contact.position, contact.normal, self.lambda_min, self.lambda_max, self.gravity, z_lo, z_hi,
            self.rest_tolerance, self.cop_gain, ADAPTIVE_GAIN_RATIO, nb_gains, friction=self._friction,
            min_height=self._height_bounds[0], max_height=self._height_bounds[1],
        )  # fmt: skip
        self._grid = self.problem_limits.grid
        self._cycle = self.backend.cycle3d()
        if self.warm_start and not self.backend.supports_warm_start:
            warnings.warn(
                f"solver {self.backend.name!r} does not use a warm start; warm_start ignored",
                RuntimeWarning,
                stacklevel=2,
            )
        self._local = threading.local()

    # The control cycle --------------------------------------------------------

    def __getstate__(self) -> dict[str, Any]:
        # the per-thread warm starts are not part of the controller: a copy starts cold
        return {k: v for k, v in self.__dict__.items() if k != "_local"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._local = threading.local()

    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """Controls for the measured CoM position [m] and velocity [m/s] (world frame).

        Raises:
            StateError: A state that is not two finite 3-vectors, or a CoM not
                above the contact surface.
            NoSolutionFound: The capture problem is infeasible (for every gain
                tried); the message says which bound failed and what would help.
        """
        if self._cycle is None:
            return self.compute_reference(com, comd)
        c = com
        if type(c) is not np.ndarray or c.dtype != np.float64 or c.shape != (3,) or not c.flags.c_contiguous:
            c = check.vector3("com", com)
        v = comd
        if type(v) is not np.ndarray or v.dtype != np.float64 or v.shape != (3,) or not v.flags.c_contiguous:
            v = check.vector3("comd", comd)
        out = np.empty(2 * self.nb_steps + 1)
        warm = self._warm()
        start = time.perf_counter()
        cycle = CycleResult._make(
            self._cycle(c, v, self._spec, self._A_world, self._b, self._grid, warm, out)
        )
        elapsed = time.perf_counter() - start
        code = cycle.code
        if code in FOUND_CODES:
            if self.fallback:
                self._local.falling_back = False
            if self.warm_start:
                self._local.previous = out[: self.nb_steps + 1]
            return Controls._from_cycle(self, cycle, out, False, elapsed)
        if code == Code.AT_REST:
            return Controls._from_cycle(self, cycle, None, True)
        self._forget()
        if code == Code.STATE_NOT_FINITE:
            check.vector3("com", com)
            check.vector3("comd", comd)
        if code == Code.BELOW_SURFACE:
            raise StateError(
                "com", c.tolist(), f"CoM must be above the contact surface (z_bar = {cycle.init_zbar:.4g} m)"
            )
        problem = self._cycle_problem(cycle)
        solution = self._cycle_solution(problem, cycle, None, elapsed)
        error = NoSolutionFound(problem, solution, self._diagnose(problem, cycle.cop_gain, solution.status))
        if self.fallback:
            return self._fallback(c, v, error)
        raise error

    def _fallback(
        self, com: NDArray[np.float64], comd: NDArray[np.float64], error: NoSolutionFound
    ) -> Controls:
        """The best available action when no plan exists (``fallback=True``), logged once per run."""
        if not getattr(self._local, "falling_back", False):
            LOGGER.warning("vhip: no capture plan, braking fallback (%s)", error)
        self._local.falling_back = True
        return braking_fallback(
            self.contact, com, comd, self.lambda_min, self.lambda_max, self.target_height, self.gravity,
            reason=str(error), mass=self.mass, margin=self.cop_margin,
        )  # fmt: skip

    def _warm(self) -> NDArray[np.float64]:
        if self.warm_start:
            previous = getattr(self._local, "previous", None)
            if previous is not None:
                return previous
        return _EMPTY

    def _forget(self) -> None:
        if self.warm_start:
            self._local.previous = None

    def reset(self) -> None:
        """Forget the warm start of the previous cycle (this thread's)."""
        self._forget()

    def _diagnose(self, problem: CaptureProblem, gain: float, status: SolutionStatus) -> Diagnosis:
        z_lo, z_hi = self.target_height_range
        context = Context(
            cop_gain=gain, adaptive=self.adaptive, height_range=z_lo < z_hi, friction=self.limits.friction,
            min_height=self.limits.min_height, max_height=self.limits.max_height,
        )  # fmt: skip
        return diagnose(problem, context, status)

    def _cycle_problem(self, cycle: CycleResult) -> CaptureProblem:
        """The capture problem a compiled cycle solved (built on demand)."""
        return self.problem_limits.problem(
            cycle.init_zbar, cycle.init_zbar_deriv, cycle.omega_min, cycle.omega_max
        )

    def _cycle_solution(
        self,
        problem: CaptureProblem,
        cycle: CycleResult,
        plan: NDArray[np.float64] | None,
        elapsed: float = 0.0,
    ) -> CaptureSolution:
        """The solution of a compiled cycle (built on demand)."""
        status, message = STATUS_OF_CODE[cycle.code]
        n = self.nb_steps
        return CaptureSolution._from_kernel(
            problem,
            status,
            message,
            self.backend.name,
            None if plan is None else plan[: n + 1],
            None if plan is None else plan[n + 1 :],
            elapsed,
            cycle.iterations,
            cycle.cost,
            cycle.omega_i,
            cycle.lambda_i,
        )

    # Reference path (any backend) ---------------------------------------------

    def omega_bounds(
        self,
        cbar: ArrayLike,
        cbar_deriv: ArrayLike,
        frame: ArrayLike,
        cop_gain: float | None = None,
    ) -> tuple[float, float]:
        r"""Bounds on :math:`\omega_i` from Eq. (43) (:func:`vhip.model.frame.omega_bounds`).

        Args:
            cbar: :math:`\bar{\mathbf{c}}_i` in the frame of Fig. 1 [m].
            cbar_deriv: :math:`\dot{\bar{\mathbf{c}}}_i` [m/s].
            frame: Rows of the frame (only :math:`\mathbf{e}_x` is read).
            cop_gain: Gain k (default the stabilizer's).

        Returns:
            ``(omega_min, omega_max)``; empty when ``omega_min > omega_max``.
        """
        cb = check.vector("cbar", cbar, 2, error=ProblemError)
        cd = check.vector("cbar_deriv", cbar_deriv, 2, error=ProblemError)
        fr = check.array("frame", frame, (3, 3))
        k = self.cop_gain if cop_gain is None else _gain("cop_gain", cop_gain)
        return omega_bounds(
            self._A_world,
            self._b,
            fr[0, 0],
            fr[0, 1],
            cb[0],
            cb[1],
            cd[0],
            cd[1],
            k,
            math.sqrt(self.lambda_max),
        )

    def compute_reference(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """:meth:`compute` step by step from Python, with any backend (same maths, same controls)."""
        c = check.vector3("com", com)
        v = check.vector3("comd", comd)
        o = self.contact.position
        n = self.contact.normal
        rx, ry, rz = (float(x) for x in c - o)
        vx, vy, vz = (float(x) for x in v)
        zbar = height_above_surface(rx, ry, rz, n[0], n[1], n[2])
        if not zbar > 0.0:
            raise StateError(
                "com", c.tolist(), f"CoM must be above the contact surface (z_bar = {zbar:.4g} m)"
            )
        ex0, ex1 = horizontal_axis(rx, ry, vx, vy, self.rest_tolerance)
        z_lo, z_hi = self.target_height_range
        if is_at_rest(rx, ry, rz, vx, vy, vz, z_lo, z_hi, self.rest_tolerance):
            lam = self._rest_lambda(rz)
            return Controls(
                cop=o,
                lambda_i=lam,
                omega_i=math.sqrt(lam),
                com=c,
                contact=self.contact,
                gravity=self.gravity,
                mass=self.mass,
                at_rest=True,
                e_x=(ex0, ex1),
            )
        zbar_d = height_above_surface(vx, vy, vz, n[0], n[1], n[2])
        cx, cy = to_frame(ex0, ex1, rx, ry)
        cvx, cvy = to_frame(ex0, ex1, vx, vy)
        cap = math.sqrt(self.lambda_max)
        warm = self._warm() if self.backend.supports_warm_start and self.warm_start else None
        if warm is not None and warm.size == 0:
            warm = None
        z_min, z_max = self._height_bounds
        rejected = None
        for gain in self._gains:
            w_min, w_max = strategy_omega_bounds(
                self._A_world, self._b, n[0], n[1], n[2], ex0, ex1, rx, ry, rz, cx, cy, cvx, cvy, zbar, gain,
                self._friction, cap,
            )  # fmt: skip
            problem = self.problem_limits.problem(zbar, zbar_d, w_min, w_max)
            solution = self.backend.solve(problem, warm)
            if not solution.found:
                continue
            low, high = solution.height_range
            if high > z_max + HEIGHT_TOLERANCE or low < z_min - HEIGHT_TOLERANCE:
                rejected = solution
                continue
            break
        else:
            self._forget()
            if rejected is not None:
                status, message = STATUS_OF_CODE[Code.HEIGHT_LIMIT]
                solution = CaptureSolution(problem, status, message, self.backend.name)
            error = NoSolutionFound(problem, solution, self._diagnose(problem, gain, solution.status))
            if self.fallback:
                return self._fallback(c, v, error)
            raise error
        if self.warm_start:
            self._local.previous = solution.phi
        omega = solution.omega_i
        hx, hy = from_frame(ex0, ex1, gain * (cx + cvx / omega), gain * (cy + cvy / omega))
        hz = lift_onto_plane(hx, hy, n[0], n[1], n[2])
        return Controls(
            cop=o + np.array([hx, hy, hz]),
            lambda_i=solution.lambda_i,
            omega_i=omega,
            com=c,
            contact=self.contact,
            gravity=self.gravity,
            mass=self.mass,
            cop_gain=gain,
            problem=problem,
            solution=solution,
            e_x=(ex0, ex1),
        )


__all__ = ["ADAPTIVE_GAIN_COUNT", "ADAPTIVE_GAIN_RATIO", "Stabilizer3D"]
