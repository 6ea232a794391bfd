r"""What a stabilizer plans: its solution as trajectories in time (Appendix B).

A capture solution is a stiffness profile :math:`\lambda(s)`, piecewise
constant on the grid :math:`s_0 = 0 < s_1 < \dots < s_N = 1`, and a damping
:math:`\omega(s) = \sqrt{\varphi(s)} / s`. Appendix B turns it into time
trajectories: the switch times :math:`t_j` at which :math:`s(t_j) = s_j`
(53), the map :math:`s(t)` and :math:`\omega(t)` (54), and
:math:`\lambda(t)`, piecewise constant between switch times. After the last
switch (:math:`s = s_1`, at a finite time) the plan is the LIPM
:math:`\lambda = \lambda_0 = g / z_f` forever.

The 3D stabilizer also plans a CoP path, the power law (42)

.. math::

    \mathbf{p}(s) = \mathbf{p}_i \left( \frac{s \omega(s)}{\omega_i} \right)^{k-1}
    = \mathbf{p}_i \left( \frac{-\dot{s}(t)}{\omega_i} \right)^{k-1},

in the horizontal coordinates :math:`(\mathbf{e}_x, \mathbf{e}_y)` of the
frame of Fig. 1 (origin at the contact point :math:`\mathbf{r}_f`). The CoP
is lifted onto the contact plane as :class:`vhip.control.Stabilizer3D`
does; the lift is linear in :math:`\mathbf{p}`, so the world CoP moves on the
straight segment :math:`\mathbf{r}(t) = \mathbf{r}_f + f(t) (\mathbf{r}_i -
\mathbf{r}_f)` with :math:`f = (-\dot{s} / \omega_i)^{k-1}` decreasing from
1 to 0. In 2D the CoP stays at :math:`\mathbf{r}_f`.

Planned CoM: how it is integrated
---------------------------------

The planned CoM is the open-loop response of the pendulum (1)
:math:`\ddot{\mathbf{c}} = \lambda(t) (\mathbf{c} - \mathbf{r}(t)) +
\mathbf{g}` to the planned :math:`\lambda(t)` and :math:`\mathbf{r}(t)`.
Between two breakpoints :math:`a < b` lying in one segment (constant
:math:`\lambda`, :math:`w = \sqrt{\lambda}`), write :math:`\mathbf{r}(u) =
\mathbf{r}(a) + \boldsymbol{\delta}(u)`. The constant part is integrated in
closed form by :func:`vhip.integrate`, and Duhamel's formula adds the exact
response to :math:`\boldsymbol{\delta}`:

.. math::

    \Delta \mathbf{c}(b) = -w \int_a^b \sinh(w (b - u)) \boldsymbol{\delta}(u) du,
    \qquad
    \Delta \dot{\mathbf{c}}(b) = -\lambda \int_a^b \cosh(w (b - u)) \boldsymbol{\delta}(u) du.

The integrands are analytic on the interval (the CoP is a power of
:math:`-\dot{s}(t) > 0`, a sum of two exponentials within a segment), and
intervals are at most :data:`MAX_STEP` long, so 16-point Gauss-Legendre
quadrature evaluates them to machine precision. The result is exact up to
round-off (about 1e-13 m per interval, checked in ``tests/test_plans.py``
against fine zero-order-hold substeps of :func:`vhip.integrate`). The plan
switches :math:`\lambda` exactly at the switch times. In 2D the CoP is
constant and only :func:`vhip.integrate` is used.

After the last switch :math:`t_1` the plan is a single segment (constant
:math:`\lambda_0`, CoP decaying exponentially to :math:`\mathbf{r}_f`), whose
response is evaluated in closed form at every requested time
(:func:`_after_last_switch`), so the cost does not grow with the horizon.
Grids hold at most :data:`MAX_SAMPLES` times within ``[0, MAX_HORIZON]``.

The open-loop plan is unstable after the last switch: an error
:math:`\epsilon` at time :math:`t` grows like :math:`\epsilon e^{\omega_f t}`.
The solver satisfies the boundedness condition (44) to its tolerance, so a
plan drifts off its rest point after a few seconds past the last switch;
plot it over a horizon of :math:`t_1` plus 1-3 s. A plan whose CoM leaves the
float range (hundreds of seconds past :math:`t_1`) raises a :class:`~vhip.PlanError`.

Convergent manifold at :math:`s = s_1`
--------------------------------------

From the last switch time :math:`t_1` on, :math:`\lambda = \omega_f^2 =
g / z_f` and :math:`\omega(s) = \omega_f`. In the frame of Fig. 1 relative
to :math:`\mathbf{r}_f` (horizontal coordinates :math:`\bar{\mathbf{c}}`,
height above the contact surface :math:`\bar{z} = (\mathbf{c} \cdot
\mathbf{n}) / (\mathbf{e}_z \cdot \mathbf{n})`, Eq. (7)), the plan is bounded
if and only if, at :math:`s = s_1`:

* vertical (:math:`\ddot{\bar{z}} = \lambda \bar{z} - g`, whatever the CoP on
  the surface): :math:`\dot{\bar{z}} + \omega_f (\bar{z} - z_f) = 0`;
* horizontal (:math:`\ddot{\bar{\mathbf{c}}} = \lambda (\bar{\mathbf{c}} -
  \mathbf{p})`): the CoP is not yet at :math:`\mathbf{r}_f` but still on its
  way, :math:`\mathbf{p}(t) = \mathbf{p}(s_1) e^{-(k-1) \omega_f (t - t_1)}`
  with :math:`\mathbf{p}(s_1) = \mathbf{p}_i (s_1 \omega_f / \omega_i)^{k-1}`.
  The boundedness condition (10) of this remainder, :math:`\int_0^\infty
  \omega_f^2 \mathbf{p}(s_1) e^{-k \omega_f \tau} d\tau`, gives
  :math:`\dot{\bar{\mathbf{c}}} + \omega_f \bar{\mathbf{c}} = \omega_f
  \mathbf{p}(s_1) / k`, the capture-point law (48) at :math:`s_1`.

More generally :math:`\mathbf{e} = \dot{\bar{\mathbf{c}}} + \omega
\bar{\mathbf{c}} - \omega \mathbf{p} / k` obeys :math:`\dot{\mathbf{e}} =
\omega \mathbf{e}` along the plan (use :math:`\dot{\mathbf{p}} = -(k-1)
\lambda \mathbf{p} / \omega`), and :math:`\mathbf{e}(0) = 0` by (48). So
:math:`\mathbf{p} = k (\bar{\mathbf{c}} + \dot{\bar{\mathbf{c}}} / \omega)`
all along the plan, and in terms of :math:`s` (:math:`dt = -ds / (s \omega)`)

.. math::

    \bar{\mathbf{c}}(s) = s \left[ \bar{\mathbf{c}}_i + \frac{1}{k} \int_s^1
    \frac{\mathbf{p}(u)}{u^2} du \right],

which reduces to :math:`x = s x_i` in 2D (:math:`\mathbf{p} = 0`).
:func:`convergent_manifold_residuals` evaluates these conditions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..exceptions import PlanError, ProblemError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..model.pendulum import integrate_unchecked as integrate
from ..problem.solution import CaptureSolution
from .controls import Controls
from .stabilizer import StabilizerBase

MAX_STEP = 0.02
"""Longest interval [s] over which the CoP response is computed by one quadrature."""

MAX_HORIZON = 600.0
"""Latest time [s] of a plan's grid. The open-loop plan diverges after its last switch (module
docstring): a few seconds past it, it is meaningless; far beyond, it leaves the float range."""

MAX_SAMPLES = 100_000
"""Most times in a plan's grid."""

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(16)


@dataclass
class Plan:
    r"""A plan sampled over a time grid.

    Attributes:
        t: Times from the start of the plan [s], increasing, >= 0.
        s: :math:`s(t) = e^{-\Omega(t)}` (dimensionless, from 1 to 0).
        omega: Damping :math:`\omega(t)` [s^-1].
        lambda_: Stiffness :math:`\lambda(t)` [s^-2] applied from ``t`` on.
        com: Planned CoM positions (len(t) x 3) [m] in the world frame
            (None for a bare solution).
        comd: Planned CoM velocities (len(t) x 3) [m/s] (None for a bare solution).
        cop: Planned CoP (len(t) x 3) [m] in the world frame, on the contact
            surface (None for a bare solution).
        switch_times: Times [s] of :math:`s = s_N, \dots, s_1` (53).
        frame: Rows :math:`\mathbf{e}_x, \mathbf{e}_y, \mathbf{e}_z` of the frame of Fig. 1.
        contact_point: Origin :math:`\mathbf{r}_f` of that frame [m] (None if unknown).
        cop_gain: CoP gain :math:`k` of the power law (None in 2D).
        target_height: Stationary CoM height :math:`z_f` [m] (None if unknown).
    """

    t: NDArray[np.float64]
    s: NDArray[np.float64]
    omega: NDArray[np.float64]
    lambda_: NDArray[np.float64]
    com: NDArray[np.float64] | None = None
    comd: NDArray[np.float64] | None = None
    cop: NDArray[np.float64] | None = None
    switch_times: NDArray[np.float64] | None = None
    frame: NDArray[np.float64] | None = None
    contact_point: NDArray[np.float64] | None = None
    cop_gain: float | None = None
    target_height: float | None = None

    @property
    def omega_squared(self) -> NDArray[np.float64]:
        r""":math:`\omega^2(t)` [s^-2], to compare with :math:`\lambda(t)`."""
        return self.omega**2

    def local(self, points: ArrayLike) -> NDArray[np.float64]:
        """World points or vectors (n x 3) [m] in the frame of Fig. 1, relative to ``contact_point``."""
        if self.frame is None or self.contact_point is None:
            raise PlanError("plan has no frame: build it with plan_trajectory")
        return (np.asarray(points, dtype=float) - self.contact_point) @ self.frame.T


def _time_grid(times: ArrayLike) -> NDArray[np.float64]:
    """The time grid [s] as a float64 vector: 1 to MAX_SAMPLES times in [0, MAX_HORIZON], non-decreasing."""
    size = np.size(times) if isinstance(times, np.ndarray) else None
    if size is not None and size > MAX_SAMPLES:  # before any copy of a huge array
        raise PlanError(f"times: {size} samples, more than MAX_SAMPLES = {MAX_SAMPLES}")
    try:
        t = check.real_array("times", times).reshape(-1)
    except ProblemError as exc:
        raise PlanError(str(exc)) from None
    if t.size == 0:
        raise PlanError("times: need at least one time")
    if t.size > MAX_SAMPLES:
        raise PlanError(f"times: {t.size} samples, more than MAX_SAMPLES = {MAX_SAMPLES}")
    if not np.all(np.isfinite(t)) or np.any(t < 0.0):
        raise PlanError("times: must be finite and >= 0 [s]")
    if np.any(t > MAX_HORIZON):
        raise PlanError(
            f"times: {float(np.max(t)):g} s is beyond MAX_HORIZON = {MAX_HORIZON:g} s (the open-loop "
            "plan diverges after its last switch: plot a few seconds past it)"
        )
    if np.any(np.diff(t) < 0.0):
        raise PlanError("times: must be non-decreasing")
    return t


def plan_from_solution(solution: CaptureSolution, t: ArrayLike) -> Plan:
    r"""Stiffness and damping plans of a solution over a time grid (Appendix B).

    Args:
        solution: A found :class:`vhip.CaptureSolution`.
        t: Times [s], non-decreasing, >= 0 (0 is the present, :math:`s = 1`).

    Returns:
        A :class:`Plan` with ``s`` from :meth:`CaptureSolution.s_from_t`,
        ``omega`` [s^-1] from :meth:`CaptureSolution.omega_from_t` (54) and
        ``lambda_`` [s^-2] from :meth:`CaptureSolution.lambda_from_t`;
        ``com``, ``comd`` and ``cop`` are None.

    Raises:
        PlanError: No solution, or a bad time grid.
    """
    if not solution.found:
        raise PlanError(f"no solution to plan (status {solution.status.value})")
    grid = _time_grid(t)
    return Plan(
        t=grid,
        s=solution.s_from_t(grid),
        omega=solution.omega_from_t(grid),
        lambda_=solution.lambda_from_t(grid),
        switch_times=solution.switch_times.copy(),
        target_height=_target_height(solution),
    )


def _target_height(solution: CaptureSolution) -> float:
    problem = solution.problem
    return float(problem.gravity / solution.lambdas[0]) if solution.lambdas is not None else math.nan


def cop_fraction(solution: CaptureSolution, t: ArrayLike, cop_gain: float) -> NDArray[np.float64]:
    r"""Fraction :math:`f(t) = (s \omega / \omega_i)^{k-1}` of the initial CoP offset left at ``t`` [s].

    Args:
        solution: A found capture solution.
        t: Times [s] >= 0.
        cop_gain: Power-law gain :math:`k > 1` of Eq. (42).

    Returns:
        :math:`f(t)`, from 1 at :math:`t = 0` down to 0 as :math:`t \to \infty`.
    """
    s = solution.s_from_t(t)
    sigma = s * solution.omega_from_s(s)  # s omega = sqrt(phi(s)) = -ds/dt
    assert solution.omega_i is not None
    return np.maximum(sigma / solution.omega_i, 0.0) ** (cop_gain - 1.0)


def plan_trajectory(
    controls: object,
    com: ArrayLike,
    comd: ArrayLike,
    times: ArrayLike,
    gravity: float = DEFAULT_GRAVITY,
    cop_gain: float | None = None,
    contact: Contact | None = None,
) -> Plan:
    r"""Planned CoM and CoP of one control cycle over a time grid.

    Args:
        controls: Output (:class:`vhip.control.Controls`) of
            ``Stabilizer2D.compute`` or ``Stabilizer3D.compute``.
        com: CoM position [m] (world frame) the controls were computed from.
        comd: CoM velocity [m/s] (world frame) the controls were computed from.
        times: Times [s] from the cycle's start, non-decreasing, >= 0.
        gravity: Gravity :math:`g` [m s^-2] (the stabilizer's).
        cop_gain: CoP gain :math:`k > 1` of the 3D plan; default the one the
            cycle used (``controls.cop_gain``; None for a 2D plan, whose CoP
            stays at ``controls.cop``).
        contact: The contact whose position is the contact point
            :math:`\mathbf{r}_f` the CoP converges to; default ``controls.contact``.

    Returns:
        A :class:`Plan` with ``com``, ``comd`` and ``cop`` in the world frame.
        See the module docstring for how the CoM is integrated (exact up to
        round-off) and for the convergent-manifold conditions it satisfies.

    Raises:
        PlanError: ``controls`` not a :class:`~vhip.control.Controls`, ``contact``
            not a :class:`~vhip.Contact`, a bad gain, a bad grid (more than
            :data:`MAX_SAMPLES` times, or beyond :data:`MAX_HORIZON`), or a
            plan that leaves the float range (it diverges after its last switch).
        ProblemError: A gravity that is not a finite number > 0.
        StateError: ``com`` or ``comd`` not a finite 3-vector.
    """
    if not isinstance(controls, Controls):
        raise PlanError(
            f"controls={controls!r:.80}: must be vhip.control.Controls (a stabilizer's compute output)"
        )
    if contact is not None and not isinstance(contact, Contact):
        raise PlanError(f"contact={contact!r:.80}: must be a vhip.Contact or None")
    c0 = check.vector3("com", com)
    v0 = check.vector3("comd", comd)
    grid = _time_grid(times)
    gravity = check.positive("gravity", gravity, unit="m s^-2")
    cop_i = np.asarray(controls.cop, dtype=float)
    frame = np.asarray(controls.frame, dtype=float)
    solution: CaptureSolution | None = controls.solution
    if cop_gain is None:
        cop_gain = controls.cop_gain
    if contact is None:
        contact = controls.contact
    if cop_gain is not None:
        cop_gain = check.real("cop_gain", cop_gain)
        if not cop_gain > 1.0:
            raise PlanError(f"cop_gain={cop_gain!r}: must be finite and > 1")
        if contact is None:
            raise PlanError("a 3D plan (cop_gain given) needs the stabilizer's contact")
        r_f = contact.position.astype(float)
    else:
        r_f = contact.position.astype(float) if contact is not None else cop_i.copy()
    if solution is None:  # rest controls: LIPM at the current height, CoP at r_f
        lam = float(controls.lambda_i)
        if not (math.isfinite(lam) and lam > 0.0):
            raise PlanError(f"rest controls with lambda_i = {lam!r}: need a finite stiffness > 0 [s^-2]")
        omega = math.sqrt(lam)
        n = len(grid)
        com_plan, comd_plan = _after_last_switch(c0, v0, cop_i, np.zeros(3), 0.0, lam, grid, gravity)
        _check_finite(grid, com_plan, comd_plan)
        return Plan(
            t=grid,
            s=np.exp(-omega * grid),
            omega=np.full(n, omega),
            lambda_=np.full(n, lam),
            com=com_plan,
            comd=comd_plan,
            cop=np.tile(cop_i, (n, 1)),
            switch_times=np.zeros(1),
            frame=frame,
            contact_point=r_f,
            cop_gain=cop_gain,
            target_height=gravity / lam,
        )
    plan = plan_from_solution(solution, grid)
    offset = cop_i - r_f
    moving = cop_gain is not None and float(np.linalg.norm(offset)) > 0.0

    def cop_at(t: NDArray[np.float64]) -> NDArray[np.float64]:
        if not moving:
            return np.broadcast_to(cop_i, (*np.shape(t), 3))
        assert cop_gain is not None
        return r_f + cop_fraction(solution, t, cop_gain)[..., None] * offset

    switches = solution.switch_times
    lambdas = solution.lambdas
    assert lambdas is not None
    nb = len(lambdas)
    t1 = float(switches[-1])
    head = grid[grid <= t1]  # before the last switch: segment by segment
    tail = grid[grid > t1]  # after it: one closed-form segment (LIPM with a decaying CoP)
    end = t1 if len(tail) else float(grid[-1])
    # breakpoints: the requested grid, the switch times, and at most MAX_STEP apart
    marks = np.union1d(head, switches[switches <= end])
    if len(marks) == 0:  # no grid time before the last switch: start at 0
        marks = np.zeros(1)
    gaps = np.diff(marks)
    pieces = [marks[:1]]
    for a, b, gap in zip(marks[:-1], marks[1:], gaps, strict=True):
        count = max(1, math.ceil(gap / MAX_STEP - 1e-9))
        # interior nodes, then the mark itself (a + gap may round away from it)
        pieces.append(np.append(a + gap * np.arange(1, count) / count, b))
    nodes_t = np.concatenate(pieces)
    com_at = np.empty((len(nodes_t), 3))
    comd_at = np.empty((len(nodes_t), 3))
    com_at[0], comd_at[0] = c0, v0
    c, v = c0, v0
    for i in range(1, len(nodes_t)):
        a, b = nodes_t[i - 1], nodes_t[i]
        h = b - a
        if h > 0.0:
            # segment index from the interval's midpoint (switch times are breakpoints)
            k = int(np.clip(np.searchsorted(switches, 0.5 * (a + b), side="right") - 1, 0, nb - 1))
            lam = float(lambdas[nb - 1 - k])
            r_a = cop_at(np.array(a))
            c_new, v_new = integrate(c, v, r_a, lam, h, gravity)
            if moving:
                u = a + 0.5 * h * (_GL_NODES + 1.0)
                delta = cop_at(u) - r_a
                w = math.sqrt(lam)
                weights = 0.5 * h * _GL_WEIGHTS
                c_new = c_new - w * (weights * np.sinh(w * (b - u))) @ delta
                v_new = v_new - lam * (weights * np.cosh(w * (b - u))) @ delta
            c, v = c_new, v_new
        com_at[i], comd_at[i] = c, v
    com_plan = np.empty((len(grid), 3))
    comd_plan = np.empty((len(grid), 3))
    idx = np.searchsorted(nodes_t, head)
    com_plan[: len(head)] = com_at[idx]
    comd_plan[: len(head)] = comd_at[idx]
    if len(tail):
        # state at t1 (the last node), then the closed form of _after_last_switch
        lam0 = float(lambdas[0])
        if moving:
            assert cop_gain is not None
            fraction = float(cop_fraction(solution, np.array(t1), cop_gain))
            decay = (cop_gain - 1.0) * math.sqrt(lam0)
            com_plan[len(head) :], comd_plan[len(head) :] = _after_last_switch(
                com_at[-1], comd_at[-1], r_f, fraction * offset, decay, lam0, tail - t1, gravity
            )
        else:
            com_plan[len(head) :], comd_plan[len(head) :] = _after_last_switch(
                com_at[-1], comd_at[-1], cop_i, np.zeros(3), 0.0, lam0, tail - t1, gravity
            )
    _check_finite(grid, com_plan, comd_plan)
    plan.com = com_plan
    plan.comd = comd_plan
    plan.cop = np.array(cop_at(grid), dtype=float)
    plan.frame = frame
    plan.contact_point = r_f
    plan.cop_gain = cop_gain
    return plan


def _after_last_switch(
    c1: NDArray[np.float64],
    v1: NDArray[np.float64],
    r_ref: NDArray[np.float64],
    d: NDArray[np.float64],
    alpha: float,
    lam: float,
    tau: NDArray[np.float64],
    gravity: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Exact CoM [m] and velocity [m/s] at times ``tau`` [s] after the last switch, in one piece.

    After the last switch :math:`\lambda = \lambda_0 = w^2` is constant and the
    CoP is :math:`\mathbf{r}_{ref} + \mathbf{d} e^{-\alpha \tau}` (3D:
    :math:`\alpha = (k - 1) w`, :math:`\mathbf{d}` the CoP offset left at the
    switch; 2D: :math:`\mathbf{d} = 0`). With :math:`\mathbf{x} = \mathbf{c} -
    \mathbf{r}_{ref} + \mathbf{g} / \lambda`, :math:`\ddot{\mathbf{x}} =
    \lambda \mathbf{x} - \lambda \mathbf{d} e^{-\alpha \tau}`, whose solution is

    .. math::

        \mathbf{x}(\tau) = \mathbf{P} e^{w \tau} + \mathbf{Q} e^{-w \tau}
        + \frac{w \mathbf{d}}{2 (w + \alpha)} e^{-\alpha \tau} + \frac{w \mathbf{d}}{2} E(\tau),
        \qquad E(\tau) = \frac{e^{-\alpha \tau} - e^{-w \tau}}{w - \alpha}

    (:math:`E = \tau e^{-w \tau}` at :math:`\alpha = w`, the paper's k = 2), with
    :math:`\mathbf{P} = (\mathbf{x}_1 + \dot{\mathbf{x}}_1 / w - w \mathbf{d} / (w + \alpha)) / 2`
    the diverging part (zero up to round-off on a bounded plan) and
    :math:`\mathbf{Q} = (\mathbf{x}_1 - \dot{\mathbf{x}}_1 / w) / 2`. :math:`E` is
    evaluated with ``expm1``, so there is no cancellation near :math:`\alpha = w`.
    The cost is one evaluation per time, whatever the horizon.
    """
    w = math.sqrt(lam)
    g_vec = np.array([0.0, 0.0, -gravity])
    x1 = c1 - r_ref + g_vec / lam
    P = 0.5 * (x1 + v1 / w - w * d / (w + alpha))
    Q = 0.5 * (x1 - v1 / w)
    beta = w - alpha
    with np.errstate(over="ignore", invalid="ignore"):
        grow = np.exp(w * tau)
        fall = np.exp(-w * tau)
        decay = np.exp(-alpha * tau)
        if beta > 0.0:  # E = e^{-alpha tau} (1 - e^{-beta tau}) / beta
            E = -decay * np.expm1(-beta * tau) / beta
        elif beta < 0.0:  # E = e^{-w tau} (e^{beta tau} - 1) / beta
            E = fall * np.expm1(beta * tau) / beta
        else:
            E = tau * fall
        dE = decay - w * E  # dE/dtau
        diverging = np.where(P == 0.0, 0.0, P * grow[:, None])  # no 0 * inf
        x = (
            diverging
            + Q * fall[:, None]
            + (w * d / (2.0 * (w + alpha))) * decay[:, None]
            + 0.5 * w * d * E[:, None]
        )
        xd = (
            w * diverging
            - w * Q * fall[:, None]
            - (alpha * w * d / (2.0 * (w + alpha))) * decay[:, None]
            + 0.5 * w * d * dE[:, None]
        )
    return x + r_ref - g_vec / lam, xd


def _check_finite(grid: NDArray[np.float64], com: NDArray[np.float64], comd: NDArray[np.float64]) -> None:
    """PlanError at the first time where the planned CoM leaves the float range (the plan diverges)."""
    bad = ~(np.isfinite(com).all(axis=1) & np.isfinite(comd).all(axis=1))
    if np.any(bad):
        t_bad = float(grid[int(np.argmax(bad))])
        raise PlanError(
            f"times: the open-loop plan leaves the float range at t = {t_bad:g} s (it diverges like "
            "exp(omega_f t) after its last switch; see vhip.control.plan): use a shorter horizon"
        )


def plan_stabilizer(
    stabilizer: object, com: ArrayLike, comd: ArrayLike, times: ArrayLike
) -> tuple[object, Plan]:
    """Run one control cycle of a stabilizer and plan it over ``times`` [s].

    Args:
        stabilizer: A :class:`vhip.control.Stabilizer2D` or ``Stabilizer3D``.
        com: CoM position [m] (world frame).
        comd: CoM velocity [m/s] (world frame).
        times: Times [s] from now, non-decreasing, >= 0, at most
            :data:`MAX_SAMPLES` of them, within [0, :data:`MAX_HORIZON`].

    Returns:
        The controls and their :class:`Plan`.

    Raises:
        PlanError: ``stabilizer`` is not a stabilizer, or a bad grid (checked
            before the cycle is computed).
        vhip.NoSolutionFound: The capture problem is infeasible.
        vhip.StateError: The stabilizer cannot act on this state.
    """
    if not isinstance(stabilizer, StabilizerBase):
        raise PlanError(
            f"stabilizer={stabilizer!r:.80}: must be a vhip.Stabilizer2D or vhip.Stabilizer3D "
            "(the peers plan nothing)"
        )
    _time_grid(times)  # a bad grid fails before the cycle is solved
    controls = stabilizer.compute(com, comd)
    plan = plan_trajectory(controls, com, comd, times, gravity=stabilizer.gravity)
    return controls, plan


def convergent_manifold_residuals(
    plan: Plan, solution: CaptureSolution, contact: Contact
) -> dict[str, NDArray[np.float64]]:
    r"""Residuals of the LIPM convergent-manifold conditions at :math:`s = s_1` (module docstring).

    Coordinates are those of the frame of Fig. 1 relative to the contact
    point :math:`\mathbf{r}_f`; :math:`\omega_f = \sqrt{\lambda_0} = \sqrt{g / z_f}`.

    Args:
        plan: A plan from :func:`plan_trajectory` whose grid starts at 0 and
            contains the last switch time ``solution.switch_times[-1]``.
        solution: The plan's capture solution.
        contact: The stabilizer's contact (for :math:`\mathbf{r}_f` and :math:`\mathbf{n}`).

    Returns:
        ``"horizontal"`` [m/s] (2-vector): :math:`\dot{\bar{\mathbf{c}}} + \omega_f
        \bar{\mathbf{c}} - \omega_f \mathbf{p}(s_1) / k` (no CoP term in 2D);
        ``"vertical"`` [m/s] (1-vector): :math:`\dot{\bar{z}} + \omega_f (\bar{z} - z_f)`;
        ``"position"`` [m] (2-vector): :math:`\bar{\mathbf{c}}(s_1) - s_1 [\bar{\mathbf{c}}_i +
        \frac{1}{k} \int_{s_1}^1 \mathbf{p}(u) u^{-2} du]` (2D: :math:`\bar{\mathbf{c}} - s_1
        \bar{\mathbf{c}}_i`), the integral by Gauss-Legendre quadrature in :math:`s`.

    Raises:
        PlanError: The plan has no CoM, or its grid misses 0 or the last switch time.
    """
    if plan.com is None or plan.comd is None or plan.cop is None or plan.frame is None:
        raise PlanError("plan has no CoM: build it with plan_trajectory")
    t1 = float(solution.switch_times[-1])
    hit = np.nonzero(np.isclose(plan.t, t1, rtol=0.0, atol=1e-12))[0]
    if plan.t[0] != 0.0 or len(hit) == 0:
        raise PlanError(f"plan grid must contain 0 and the last switch time {t1:.6g} s")
    i = int(hit[0])
    s1 = float(solution.problem.s[1])
    lambdas = solution.lambdas
    assert lambdas is not None and solution.omega_i is not None
    omega_f = math.sqrt(float(lambdas[0]))
    z_f = float(solution.problem.gravity / lambdas[0])
    n = contact.normal
    horizontal = plan.frame[:2]
    cbar_i = horizontal @ (plan.com[0] - contact.position)
    cbar = horizontal @ (plan.com[i] - contact.position)
    cbar_d = horizontal @ plan.comd[i]
    zbar = float((plan.com[i] - contact.position) @ n / n[2])
    zbar_d = float(plan.comd[i] @ n / n[2])
    k = plan.cop_gain
    horizontal_res = cbar_d + omega_f * cbar
    position_res = cbar - s1 * cbar_i
    if k is not None:
        p_i = horizontal @ (plan.cop[0] - contact.position)
        p_s1 = p_i * (s1 * omega_f / solution.omega_i) ** (k - 1.0)
        horizontal_res = horizontal_res - omega_f * p_s1 / k
        position_res = position_res - s1 * p_i * _cop_integral(solution, k) / k
    return {
        "horizontal": horizontal_res,
        "vertical": np.array([zbar_d + omega_f * (zbar - z_f)]),
        "position": position_res,
    }


def _cop_integral(solution: CaptureSolution, k: float) -> float:
    r""":math:`\int_{s_1}^1 f(u) u^{-2} du` with :math:`f = (u \omega(u) / \omega_i)^{k-1}`, per segment."""
    s_grid = solution.problem.s
    assert solution.omega_i is not None
    total = 0.0
    for j in range(1, len(s_grid) - 1):
        lo, hi = float(s_grid[j]), float(s_grid[j + 1])
        u = lo + 0.5 * (hi - lo) * (_GL_NODES + 1.0)
        f = (u * solution.omega_from_s(u) / solution.omega_i) ** (k - 1.0)
        total += 0.5 * (hi - lo) * float(_GL_WEIGHTS @ (f / u**2))
    return total
