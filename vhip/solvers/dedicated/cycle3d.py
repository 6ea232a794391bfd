r"""One ``Stabilizer3D`` control cycle in one compiled call: frame, Eq. (43), solve, CoP (47)-(48).

The cycle reads the stabilizer's fixed data from one :data:`CYCLE_DTYPE`
record and returns a plain tuple whose fields are those of
:class:`CycleResult`, in order (``CycleResult._make`` names them). The maths
is that of :mod:`vhip.model.frame`, :mod:`vhip.problem.polytope` and
:mod:`vhip.solvers.dedicated.kernel`; nothing is re-derived here.

CoP gain: the record holds :math:`k_{\max}` and a number of gains; gain
``i`` is :math:`1 + (k_{\max} - 1) r^i` (``i = 0`` is :math:`k_{\max}`), and
the cycle uses the first whose problem the exact verdict finds feasible and
whose plan keeps the CoM within the height limits (a fixed gain is the case
of one gain).

Robot limits (issue "what a robot needs"): the CoP margin is in ``b``; the
friction cone bounds :math:`\omega_i` like Eq. (43) does
(:func:`vhip.model.frame.friction_omega_bounds`), so the verdict accounts for
it exactly; the CoM height limits are checked on the exact plan
(:func:`vhip.problem.timing.plan_height_range`), and a plan that breaks them
is rejected (``HEIGHT_LIMIT`` when every gain's plan does).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..._jit import jit, warmup
from ...model.frame import (
    from_frame,
    height_above_surface,
    horizontal_axis,
    is_at_rest,
    lift_onto_plane,
    omega_bounds,
    strategy_omega_bounds,
    to_frame,
)
from ...problem.boundedness import packed_grid
from ...problem.polytope import fill_rows
from ...problem.status import Code
from ...problem.timing import plan_height_range
from .kernel import MAX_ITERATIONS, check_rows, optimize_rows, workspace

#: Fixed data of a stabilizer's cycle, as one read-only record.
CYCLE_DTYPE = np.dtype(
    [
        ("origin", np.float64, (3,)),  # contact point r_f [m]
        ("normal", np.float64, (3,)),  # unit contact normal
        ("lambda_min", np.float64),  # [s^-2]
        ("lambda_max", np.float64),  # [s^-2]
        ("gravity", np.float64),  # [m s^-2]
        ("z_low", np.float64),  # target height range [m]
        ("z_high", np.float64),
        ("rest_tolerance", np.float64),  # [m] and [m/s]
        ("max_cop_gain", np.float64),  # k (fixed gain) or k_max (adaptive)
        ("gain_ratio", np.float64),  # r of the adaptive grid
        ("nb_gains", np.int64),  # 1 for a fixed gain
        ("max_iterations", np.int64),  # Newton iterations per phase
        ("friction", np.float64),  # friction coefficient (inf: none)
        ("min_height", np.float64),  # lowest z_bar along the plan [m] (-inf: none)
        ("max_height", np.float64),  # highest z_bar along the plan [m] (inf: none)
    ]
)

HEIGHT_TOLERANCE = 1e-9
"""Slack [m] of the height-limit check of a plan."""


class CycleResult(NamedTuple):
    """What one compiled cycle returns (the kernel's tuple, named)."""

    code: int
    """A :class:`vhip.problem.status.Code`: the solve's, or ``AT_REST``, ``BELOW_SURFACE``,
    ``HEIGHT_LIMIT``, ``FRICTION_LIMIT``."""
    iterations: int
    cost: float
    """Cost (32) [s^-4]."""
    cop_gain: float
    """CoP gain k used (the last one tried when none works)."""
    lambda_i: float
    """Stiffness to apply [s^-2]."""
    omega_i: float
    """Initial damping [s^-1]."""
    init_zbar: float
    """Eq. (7) [m]."""
    init_zbar_deriv: float
    """Its rate [m/s]."""
    omega_min: float
    """Range of omega_i [s^-1] (Eq. 43 and the friction cone)."""
    omega_max: float
    cop_x: float
    """CoP in the world frame [m]."""
    cop_y: float
    cop_z: float
    e_x0: float
    """e_x of Fig. 1 in the world frame."""
    e_x1: float
    acc_x: float
    """CoM acceleration of Eq. (1) [m s^-2], world frame."""
    acc_y: float
    acc_z: float
    height_min: float
    """Lowest z_bar of the plan [m]."""
    height_max: float
    """Highest z_bar of the plan [m]."""


@jit(inline="always")
def _no_plan(code, iters, gain, zbar, zbar_d, w_min, w_max, ex0, ex1):
    """The tuple of a cycle without a plan (:class:`CycleResult` order)."""
    return (code, iters, 0.0, gain, 0.0, 0.0, zbar, zbar_d, w_min, w_max, 0.0, 0.0, 0.0, ex0, ex1,
            0.0, 0.0, 0.0, 0.0, 0.0)  # fmt: skip


@jit
def cycle3d(com, comd, spec, A, b, grid, warm, out):
    """One control cycle of :class:`vhip.control.Stabilizer3D`.

    Args:
        com, comd: CoM position [m] and velocity [m/s] (3-vectors; non-finite ones give ``STATE_NOT_FINITE``).
        spec: One-element :data:`CYCLE_DTYPE` record.
        A, b: Polygon in world-horizontal coordinates (k x 2) and its
            right-hand sides [m], reduced by the CoP margin.
        grid: Packed grid (:func:`vhip.problem.boundedness.packed_grid`).
        warm: Warm start of ``phi`` (N + 1 values) or an empty array.
        out: Output of 2 N + 1 values: ``phi`` then ``lambdas``.

    Returns:
        The fields of :class:`CycleResult`, in order.
    """
    p = spec[0]
    n = grid.shape[1] - 1
    delta, s = grid[1, :n], grid[0]
    phi, lambdas = out[: n + 1], out[n + 1 :]
    origin, nrm = p.origin, p.normal
    for i in range(3):
        if not (math.isfinite(com[i]) and math.isfinite(comd[i])):
            return _no_plan(Code.STATE_NOT_FINITE.value, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    rx, ry, rz = com[0] - origin[0], com[1] - origin[1], com[2] - origin[2]
    vx, vy, vz = comd[0], comd[1], comd[2]
    zbar = height_above_surface(rx, ry, rz, nrm[0], nrm[1], nrm[2])
    ex0, ex1 = horizontal_axis(rx, ry, vx, vy, p.rest_tolerance)
    if not zbar > 0.0:
        return _no_plan(Code.BELOW_SURFACE.value, 0, 0.0, zbar, 0.0, 0.0, 0.0, ex0, ex1)
    if is_at_rest(rx, ry, rz, vx, vy, vz, p.z_low, p.z_high, p.rest_tolerance):
        lam = p.gravity / rz
        return (Code.AT_REST.value, 0, 0.0, 0.0, lam, math.sqrt(lam), zbar, 0.0, 0.0, 0.0,
                origin[0], origin[1], origin[2], ex0, ex1,
                lam * rx, lam * ry, lam * rz - p.gravity, rz, rz)  # fmt: skip
    zbar_d = height_above_surface(vx, vy, vz, nrm[0], nrm[1], nrm[2])
    cx, cy = to_frame(ex0, ex1, rx, ry)
    cvx, cvy = to_frame(ex0, ex1, vx, vy)
    cap = math.sqrt(p.lambda_max)
    alpha, beta = zbar / p.gravity, zbar_d / p.gravity
    lo, hi = np.empty(n + 1), np.empty(n + 1)
    ws, iws = workspace(n)
    code = Code.FAILURE.value
    height_rejected = False
    iters = 0
    w_min = w_max = gain = 0.0
    for i in range(p.nb_gains):
        gain = p.max_cop_gain if i == 0 else 1.0 + (p.max_cop_gain - 1.0) * p.gain_ratio**i
        w_min, w_max = strategy_omega_bounds(
            A, b, nrm[0], nrm[1], nrm[2], ex0, ex1, rx, ry, rz, cx, cy, cvx, cvy, zbar, gain, p.friction, cap
        )
        fill_rows(delta, p.lambda_min, p.lambda_max, p.gravity, p.z_low, p.z_high, w_min, w_max, lo, hi)
        code = check_rows(delta, lo, hi, alpha, beta, ws)
        if code != Code.FEASIBLE_VERDICT.value:
            continue
        code, it, cost, omega, lam = optimize_rows(
            grid,
            lo,
            hi,
            p.lambda_min,
            p.lambda_max,
            alpha,
            beta,
            warm,
            p.max_iterations,
            phi,
            lambdas,
            ws,
            iws,
        )
        iters += it
        if code != Code.OPTIMAL.value and code != Code.FEASIBLE.value:
            continue
        z_lo, z_hi = plan_height_range(phi, lambdas, s, zbar, zbar_d, p.gravity)
        if z_hi > p.max_height + HEIGHT_TOLERANCE or z_lo < p.min_height - HEIGHT_TOLERANCE:
            height_rejected = True
            continue
        # corrected Eq. (48): p_i = k (cbar_i + cbar_dot_i / omega_i), lifted onto the contact plane
        hx, hy = from_frame(ex0, ex1, gain * (cx + cvx / omega), gain * (cy + cvy / omega))
        hz = lift_onto_plane(hx, hy, nrm[0], nrm[1], nrm[2])
        return (code, iters, cost, gain, lam, omega, zbar, zbar_d, w_min, w_max,
                origin[0] + hx, origin[1] + hy, origin[2] + hz, ex0, ex1,
                lam * (rx - hx), lam * (ry - hy), lam * (rz - hz) - p.gravity, z_lo, z_hi)  # fmt: skip
    for j in range(2 * n + 1):
        out[j] = 0.0
    if height_rejected:
        code = Code.HEIGHT_LIMIT.value
    elif p.friction < math.inf:  # would the last gain be feasible without friction?
        c_min, c_max = omega_bounds(A, b, ex0, ex1, cx, cy, cvx, cvy, gain, cap)
        fill_rows(delta, p.lambda_min, p.lambda_max, p.gravity, p.z_low, p.z_high, c_min, c_max, lo, hi)
        if check_rows(delta, lo, hi, alpha, beta, ws) == Code.FEASIBLE_VERDICT.value:
            code = Code.FRICTION_LIMIT.value
    return _no_plan(code, iters, gain, zbar, zbar_d, w_min, w_max, ex0, ex1)


def cycle_spec(
    origin,
    normal,
    lambda_min,
    lambda_max,
    gravity,
    z_low,
    z_high,
    rest_tolerance,
    max_cop_gain,
    gain_ratio,
    nb_gains,
    max_iterations=MAX_ITERATIONS,
    friction=math.inf,
    min_height=-math.inf,
    max_height=math.inf,
):
    """The read-only :data:`CYCLE_DTYPE` record of a stabilizer (values already validated)."""
    spec = np.zeros(1, CYCLE_DTYPE)
    row = spec[0]
    row["origin"] = origin
    row["normal"] = normal
    for name, value in (
        ("lambda_min", lambda_min),
        ("lambda_max", lambda_max),
        ("gravity", gravity),
        ("z_low", z_low),
        ("z_high", z_high),
        ("rest_tolerance", rest_tolerance),
        ("max_cop_gain", max_cop_gain),
        ("gain_ratio", gain_ratio),
        ("nb_gains", nb_gains),
        ("max_iterations", max_iterations),
        ("friction", friction),
        ("min_height", min_height),
        ("max_height", max_height),
    ):
        row[name] = value
    spec.setflags(write=False)
    return spec


@warmup("fused 3D control cycle")
def _warmup() -> None:
    A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    b = np.array([0.12, 0.06, 0.12, 0.06])
    A.setflags(write=False)  # as Stabilizer3D keeps them
    b.setflags(write=False)
    out = np.empty(21)
    com, comd = np.array([0.0, 0.0, 0.8]), np.array([1.0, 0.0, 0.0])
    for friction, max_height in ((math.inf, math.inf), (0.7, 0.85)):
        spec = cycle_spec(
            (0.3, 0.0, 0.0), (0.0, 0.0, 1.0), 0.981, 19.62, 9.81, 0.8, 0.8, 1e-6, 2.0, 0.7, 24,
            friction=friction, max_height=max_height,
        )  # fmt: skip
        cycle3d(com, comd, spec, A, b, packed_grid(10), np.empty(0), out)
        cycle3d(com, comd, spec, A, b, packed_grid(10), out[:11].copy(), out)


__all__ = ["CYCLE_DTYPE", "HEIGHT_TOLERANCE", "CycleResult", "cycle3d", "cycle_spec"]
