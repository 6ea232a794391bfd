r"""Closed-loop simulation of a controller on the inverted pendulum.

Controls are held constant over each control cycle of duration ``dt`` and
the pendulum is integrated exactly in between (:func:`vhip.integrate`).
Pushes are velocity impulses :math:`\Delta \dot{\mathbf{c}}` applied at
given times, within a cycle if need be (the integration is split there).
The controller may change contacts (a stepping controller): each cycle's
contact is the one its controls name, and a touchdown within a cycle
(:attr:`vhip.control.Controls.touchdown`) moves the CoP to the landing
contact at its time (the integration is split there too).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from ..control.base import Controller
from ..exceptions import NoSolutionFound, ProblemError, StateError, VHIPError
from ..model.contact import Contact
from .cycle import integrate_cycle
from .push import Push, as_push
from .result import SimulationResult, is_at_rest

MAX_CYCLES = 200_000
"""Default cap on the number of control cycles of one run (``duration / dt``), so that no call can run
or allocate without bound (200,000 cycles take about 10 s and 50 MB)."""


def simulate(
    controller: Controller,
    com: ArrayLike,
    comd: ArrayLike,
    dt: float = 0.03,
    duration: float = 4.0,
    pushes: Sequence[Push | Sequence[Any]] = (),
    rest_tolerance: float = 2e-3,
    stop_at_rest: bool = False,
    rest_speed: float | None = None,
    max_cycles: int = MAX_CYCLES,
) -> SimulationResult:
    """Run a controller in closed loop on the inverted pendulum.

    Args:
        controller: A :class:`vhip.control.Controller` (stabilizer or peer).
        com: Initial CoM position [m].
        comd: Initial CoM velocity [m/s].
        dt: Control period [s] (the paper's simulations use 0.03 s).
        duration: Simulated time [s]: 0, or at least one control cycle.
        pushes: Velocity impulses: :class:`Push` objects or ``(time, delta_velocity)`` pairs,
            each before the end of the run.
        rest_tolerance: Distance to the rest point counted as rest [m].
        stop_at_rest: Stop as soon as the CoM is at rest and no push is
            pending (the paper's benchmark stops at 2 mm from the rest point).
        rest_speed: Largest CoM speed [m/s] counted as rest; default
            ``rest_tolerance * sqrt(g / z_f)``, the speed of a LIPM converging
            from that distance (so that passing through the rest point fast
            is not rest).
        max_cycles: Largest ``duration / dt`` accepted.

    Returns:
        The time series and metrics. A controller error (no solution, bad
        state) stops the run and is recorded in ``failure``; it is not raised.

    Raises:
        ProblemError: A bad argument (naming it), including a run longer
            than ``max_cycles`` cycles, a duration shorter than one cycle, or
            a push at or after the end of the run.
        StateError: A bad initial state.
    """
    if not isinstance(controller, Controller):
        raise ProblemError(
            "controller", controller, "must be a vhip.control.Controller (a stabilizer or a peer)"
        )
    dt = check.positive("dt", dt, unit="s")
    duration = check.nonnegative("duration", duration, unit="s")
    limit = check.integer("max_cycles", max_cycles, low=1, high=100_000_000)
    ratio = duration / dt  # inf for a subnormal dt: compare before converting to an integer
    if ratio + 1e-9 >= limit + 1:
        raise ProblemError(
            "duration",
            duration,
            f"duration / dt = {duration:g} / {dt:g} = {ratio:.3g} cycles exceeds max_cycles = {limit}: "
            "lengthen dt, shorten the run, or raise max_cycles",
        )
    nb_cycles = math.floor(ratio + 1e-9)
    if duration > 0.0 and nb_cycles == 0:
        raise ProblemError(
            "duration",
            duration,
            f"is shorter than one control cycle (dt = {dt:g} s): lengthen it or shorten dt",
        )
    c = check.vector3("com", com)
    v = check.vector3("comd", comd)
    rest_tolerance = check.real(
        "rest_tolerance", rest_tolerance, low=0.0, high=0.1, strict_low=True, unit="m"
    )
    stop_at_rest = check.boolean("stop_at_rest", stop_at_rest)
    gravity = controller.gravity
    heights = controller.target_height_range
    if rest_speed is None:
        rest_speed = rest_tolerance * math.sqrt(gravity / controller.target_height)
    rest_speed = check.positive("rest_speed", rest_speed, unit="m/s")
    if isinstance(pushes, (str, bytes)) or not hasattr(pushes, "__iter__"):
        raise ProblemError("pushes", pushes, "must be a sequence of (time [s], velocity change [m/s]) pushes")
    applied = sorted((as_push(p) for p in pushes), key=lambda p: p.time)
    end = nb_cycles * dt
    late = [p.time for p in applied if p.time >= end and nb_cycles > 0]
    if late:
        raise ProblemError(
            "pushes",
            late,
            f"push times must be before the end of the run ({end:g} s = {nb_cycles} cycles of {dt:g} s): "
            "lengthen the duration",
        )
    pending = list(applied)
    contacts: list[Contact] = [controller.contact]
    ts: list[float] = []
    coms = [c.copy()]
    comds = [v.copy()]
    cops: list[NDArray[np.float64]] = []
    lambdas: list[float] = []
    omegas: list[float] = []
    solve_times: list[float] = []
    statuses: list[str] = []
    index: list[int] = []
    touchdowns: list[tuple[float, int, NDArray[np.float64]]] = []
    failure = None
    contact = controller.contact
    if not contact.height_above(c) > 0.0:
        raise StateError("com", c.tolist(), "the initial CoM must be above the contact surface")
    start = time.perf_counter()
    for k in range(nb_cycles):
        t = k * dt
        while pending and pending[0].time <= t:
            v = v + np.asarray(pending.pop(0).delta_velocity)
        comds[-1] = v.copy()
        if (
            stop_at_rest
            and not pending
            and is_at_rest(c - contact.position, v, heights, rest_tolerance, rest_speed)
        ):
            break
        try:
            controls = controller.compute(c, v)
        except NoSolutionFound as exc:
            failure = f"t={t:.3f} s: {exc}"
            break
        except VHIPError as exc:
            failure = f"t={t:.3f} s: {type(exc).__name__}: {exc}"
            break
        touchdown = controls.touchdown
        if touchdown is not None and not 0.0 < touchdown.time < dt:
            failure = (
                f"t={t:.3f} s: the controller's touchdown time {touchdown.time!r} s is not within "
                f"the cycle (0, {dt:g}) s"
            )
            break
        if controls.contact is not contact:
            contact = controls.contact
            if contact not in contacts:
                contacts.append(contact)
        cop = np.array(controls.cop)
        lam = controls.lambda_i
        ts.append(t)
        cops.append(cop)
        lambdas.append(lam)
        omegas.append(controls.omega_i)
        solve_times.append(controls.solve_time)
        statuses.append(controls.status)
        index.append(contacts.index(contact))
        segments = [(0.0, cop)]
        new_contact = False
        if touchdown is not None:
            segments.append((touchdown.time, np.asarray(touchdown.cop, dtype=float)))
            new_contact = touchdown.contact not in contacts
            if new_contact:
                contacts.append(touchdown.contact)
            touchdowns.append((t + touchdown.time, contacts.index(touchdown.contact), segments[1][1]))
        with np.errstate(over="ignore", invalid="ignore"):  # an overflow ends the run just below
            due = []  # the pushes within this cycle (those at its start were applied above)
            while pending and pending[0].time < t + dt:
                push = pending.pop(0)
                due.append((push.time - t, push.delta_velocity))
            c, v, _ = integrate_cycle(c, v, segments, lam, due, dt, gravity)
        if not (np.isfinite(c).all() and np.isfinite(v).all()):
            failure = (
                f"t={t:.3f} s: the state overflowed over one control cycle of {dt:g} s "
                "(the pendulum diverges exponentially between controls): shorten dt"
            )
            for record in (ts, cops, lambdas, omegas, solve_times, statuses, index):
                record.pop()  # keep only the cycles whose end state is a number
            if touchdown is not None:
                touchdowns.pop()
                if new_contact:
                    contacts.pop()
            break
        coms.append(c.copy())
        comds.append(v.copy())
        if touchdown is not None:
            contact = touchdown.contact  # the next cycle starts on it (rest is checked above it)
    wall = time.perf_counter() - start
    return SimulationResult(
        t=np.array(ts),
        com=np.array(coms),
        comd=np.array(comds),
        cop=np.array(cops).reshape(-1, 3),
        lambda_i=np.array(lambdas),
        omega_i=np.array(omegas),
        solve_time=np.array(solve_times),
        status=statuses,
        rest_point=contact.position + np.array([0.0, 0.0, controller.target_height]),
        rest_tolerance=rest_tolerance,
        dt=dt,
        contact=contacts[0],
        contacts=contacts,
        contact_index=np.array(index, dtype=np.int64),
        pushes=applied,
        rest_speed=rest_speed,
        rest_heights=(float(heights[0]), float(heights[1])),
        lambda_bounds=(controller.lambda_min, controller.lambda_max),
        failure=failure,
        wall_time=wall,
        mass=controller.mass,
        gravity=gravity,
        touchdowns=touchdowns,
    )


__all__ = ["MAX_CYCLES", "simulate"]
