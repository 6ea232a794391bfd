r"""Balance in place while possible, otherwise take a step: :class:`StepStabilizer`.

Each control cycle (period ``dt``):

1. **Balance** phase: the existing :class:`vhip.control.Stabilizer3D` on the
   current stance contact. When its capture problem has no solution (now, or
   one cycle ahead under its controls: ``lookahead``), a step is planned
   (:func:`vhip.stepping.plan.plan_step` over the candidate footholds, minimum
   swing time ``min_step_time``); the chosen foothold is committed and the
   **swing** phase starts (lift-off now).
2. **Swing** phase: the one-step plan to the committed foothold is
   recomputed every cycle from the measured state, with the swing time left
   (``min_step_time`` minus the time since lift-off; on a stair rounded up
   to whole cycles) as its minimum step time; its takeoff CoP (on the
   stance foot) and its stiffness, averaged over the cycle (the profile
   may switch stiffness within it), are applied. When no plan on the grid of N
   touches down late enough, the finer grids of ``swing_refinements`` (2N
   by default) are tried in turn, and the finer one is kept until
   touchdown: replanning shifts the grid in s along the trajectory, and at
   N = 10 that alone can lose more swing time than a cycle lasts. When no
   grid has a plan (or each breaks a robot limit), the last plan found is
   followed on while the state is on it (``hold``). Should the committed
   foothold stop working, every candidate is tried again (the swing foot is
   redirected).
3. **Touchdown** at the planned step time. On flat ground a step due within
   the cycle lands within it: the controls carry a
   :class:`vhip.control.Touchdown` (time, landing contact, landing CoP;
   :func:`vhip.simulate` moves the CoP there at that time, a robot's
   whole-body controller switches support then) and the next cycle starts
   on the landing contact; a step due now returns the new stance's
   controls. On a stair the foot lands at the cycle boundary where the
   landing contact can take the state. The balance phase then starts
   again: the robot stops on the new contact, or steps again.

With ``sequence=True`` the candidates are a contact sequence to walk: the
controller steps to each in turn (no balancing in place before the last),
then stops on the last one.

Every returned control keeps the CoP on the contact it names, at least
``cop_margin`` from its edges (within :data:`COP_TOLERANCE`, projected inside
otherwise), and the stiffness in ``[lambda_min, lambda_max]``.

The controller has state (phase, stance, swing time): one per robot, not
thread-safe; :meth:`StepStabilizer.reset` returns it to the initial stance.
"""

from __future__ import annotations

import itertools
import math
from collections import deque
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _validation as check
from ..control.base import Controller, ControllerLimits
from ..control.controls import Controls, Touchdown
from ..control.stabilizer import DEFAULT_COP_MARGIN, DEFAULT_REST_TOLERANCE, check_robot_limits
from ..control.stabilizer3d import Stabilizer3D
from ..exceptions import NoSolutionFound, ProblemError, VHIPError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..model.pendulum import integrate_unchecked
from ..problem.boundedness import MAX_NB_STEPS
from ..problem.timing import mean_stiffness
from .capturable import StepSetup, codes_for, landing_pairs, setup
from .heights import plan_bounds
from .model import OVERLAP_TOLERANCE, check_point_margin, check_stance, horizontal_vertices, polygons_overlap
from .plan import CRITERIA, StepPlan, StepStatus, candidate_contacts, plan_pairs
from .verdict import FLAT_TOLERANCE

COP_TOLERANCE = 1e-9
"""Largest distance [m] a planned takeoff CoP may lie outside the stance polygon before it is projected in."""
TOUCHDOWN_NOW = 1e-9
"""A flat-ground step due within this time [s] lands now (the new stance's controls are returned)."""
TIMES_KEPT = 100_000
"""Entries kept in :attr:`StepStabilizer.plan_times` and ``cycle_plan_times`` (the latest ones: a
controller that runs for hours does not grow without end; 100,000 cycles is 55 min at 30 Hz)."""
SWING_REFINEMENTS = (2,)
"""Default multiples of N of the finer grids a swing replan tries when the grid of N falls short
(2N: a binding plan takes about 4x that of N, measured 5.7-7.6 ms at 2N = 20 against 1.5-1.9 ms at
N = 10, docs/notes/stepping.md)."""

HOLD_TOLERANCE = (0.005, 0.05)
"""``(position [m], velocity [m/s])``: how far the measured CoM state may be from the last plan's
prediction for a swing to keep following that plan when a replan finds none (``hold``)."""

BINDING_PROFILES = ("latest", "cheapest")
"""What :class:`StepStabilizer` may follow when the swing-time limit binds (its ``binding_profile``)."""


class NoStepFound(NoSolutionFound):
    """No capture in place and no step either.

    Attributes:
        plan: The :class:`vhip.stepping.plan.StepPlan` that was not found (its status says why).
    """

    def __init__(self, in_place: NoSolutionFound | None, plan: StepPlan) -> None:
        self.problem = in_place.problem if in_place is not None else None
        self.solution = in_place.solution if in_place is not None else None
        self.diagnosis = in_place.diagnosis if in_place is not None else None
        self.plan = plan
        where = "no capture in place and " if in_place is not None else ""
        Exception.__init__(self, f"{where}no step ({plan.status.value}): {plan.message}")


class StepStabilizer(Controller):
    r"""Stabilizer that steps when balance in place is impossible (module docstring).

    Args:
        contact: Initial stance contact.
        candidates: Footholds the robot may step to (Contacts, or a
            :class:`vhip.stepping.maps.FootholdGrid`); with ``sequence=True``
            the contacts to walk, in order.
        target_height: Rest height :math:`z_f` above the contact point [m].
        lambda_min, lambda_max: Stiffness bounds [s^-2].
        min_step_time: Shortest swing :math:`T \geq 0` [s] from lift-off to touchdown.
        dt: Control period [s] (the controller counts its calls to time the swing).
        nb_steps: Grid size N.
        gravity: :math:`g` [m s^-2].
        criterion: Foothold criterion of :func:`vhip.stepping.plan.plan_step`.
        sequence: Walk ``candidates`` in order instead of choosing among them.
        cop_gain: CoP gain of the in-place stabilizers (see :class:`vhip.control.Stabilizer3D`).
        rest_tolerance: Rest tolerance of the in-place stabilizers [m] and [m/s].
        mass: Mass [kg] for contact forces.
        step_duration: Walking (``sequence``): the swing time aimed at [s] (the plan steps then when
            it can, else as soon as ``min_step_time`` allows), so that each step moves the CoM on.
        lookahead: In the balance phase, also solve the in-place problem of the state one cycle
            ahead; when it has no solution, step now if a step is possible (the in-place
            stabilizer can lose its plan after a feasible first cycle near its limits, and a
            step may be too late by then).
        swing_refinements: Multiples of N (increasing integers >= 2; empty: none) of the finer
            grids a swing replan tries, in turn, when no plan on the current grid touches down
            late enough; the grid that works is kept until touchdown. Default (None):
            :data:`SWING_REFINEMENTS`, those of them with N times it at most
            :data:`~vhip.problem.boundedness.MAX_NB_STEPS`. The decision to step is
            always taken on the grid of N, so the controller steps only where the verdict
            (:func:`vhip.stepping.one_step_capturable` with ``nb_steps``) says it can.
        max_height, min_height: CoM height limits [m] above the contact in use (None: none):
            the in-place stabilizers' (:class:`vhip.control.Stabilizer3D`), and every step plan
            is checked against them along its whole course, touchdown and rest included
            (:func:`vhip.stepping.plan_step`). A check of the plans found, not a constraint of the
            search: the controller may then find no step where the verdict sees one
            (:class:`NoStepFound` with status ``height_limit``).
        cop_margin: Distance [m] every CoP keeps to the edges of the foot in contact: in place
            (:class:`vhip.control.Stabilizer3D`'s), at takeoff (the stance polygon shrunk in its
            plane) and after landing. Each contact's point (the landing CoP) must be further than
            this from its edges. Default 5 mm, as :class:`vhip.control.Stabilizer3D`; 0 is the
            T-RO model of the stepping notes.
        max_leg_length: Largest distance [m] from the CoM to the point of the contact in use along
            every step plan (None: none), as :func:`vhip.stepping.plan_step` checks it: a plan that
            stretches a leg further is refused (:class:`NoStepFound` with status ``reach_limit``
            when every one is). Not a constraint of the in-place stabilizers (``max_height`` bounds
            their CoM height).
        friction: Friction coefficient of every contact (None: none): the in-place stabilizers
            keep each cycle's first contact force in its cone (:class:`vhip.control.Stabilizer3D`),
            and every step plan is checked as :func:`vhip.stepping.plan_step` does (its first
            force, the force at touchdown and at rest on the landing contact; status
            ``friction_limit``). It must allow resting on every contact.
        hold: In a swing, when a cycle's replans find no plan (no profile late enough on any
            grid, or each breaks a robot limit), keep following the last plan found, shifted by
            the time since, while the state is on it (within :data:`HOLD_TOLERANCE` of its
            prediction) and before its touchdown (:attr:`held_cycles` counts those cycles).
            Replanning puts a new grid in s on the remaining motion, and near a limit the plans
            on it can fall short where the plan the CoM follows does not: without this, the
            controller could commit to a step and give it up a few cycles later.
        binding_profile: The profile a swing follows when the swing-time limit binds (the
            cost-optimal one would land too early): ``"latest"`` (default), the latest-step profile,
            which keeps the most time in hand and warm-starts the next cycle's search (about 0.5
            ms per plan near the limit); or ``"cheapest"``, :func:`vhip.stepping.plan_step`'s
            profile, the cheapest that lands at the swing time (a compiled SQP, tens of
            microseconds where it converges), with no time in hand.

    Raises:
        ProblemError: A bad parameter (naming it): candidates that are not
            Contacts or an empty list, a negative ``min_step_time``...
    """

    def __init__(
        self,
        contact: Contact,
        candidates: Sequence[Contact] | Any,
        target_height: float,
        lambda_min: float,
        lambda_max: float,
        *,
        min_step_time: float = 0.0,
        dt: float = 0.03,
        nb_steps: int = 10,
        gravity: float = DEFAULT_GRAVITY,
        criterion: str = "cost",
        sequence: bool = False,
        cop_gain: float | str = "adaptive",
        rest_tolerance: float = DEFAULT_REST_TOLERANCE,
        mass: float | None = None,
        lookahead: bool = True,
        step_duration: float = 0.6,
        swing_refinements: Sequence[int] | None = None,
        max_height: float | None = None,
        min_height: float | None = None,
        cop_margin: float = DEFAULT_COP_MARGIN,
        max_leg_length: float | None = None,
        friction: float | None = None,
        hold: bool = True,
        binding_profile: str = "latest",
    ) -> None:
        self.initial_contact = check_stance(contact, "contact")
        self._data = setup(
            target_height, lambda_min, lambda_max, min_step_time, nb_steps, gravity, cop_margin
        )
        margin = self._data.cop_margin
        self._bounds = plan_bounds(
            self._data, self.initial_contact, min_height, max_height, max_leg_length, friction
        )
        self.dt = check.positive("dt", dt, unit="s")
        self.criterion = check.choice("criterion", criterion, CRITERIA)
        self.sequence = check.boolean("sequence", sequence)
        self.lookahead = check.boolean("lookahead", lookahead)
        self.hold = check.boolean("hold", hold)
        self.binding_profile = check.choice("binding_profile", binding_profile, BINDING_PROFILES)
        self.step_duration = check.nonnegative("step_duration", step_duration, unit="s")
        self.swing_refinements = _refinements(swing_refinements, self._data.limits.nb_steps)
        finer = (self._data.limits.nb_steps * m for m in self.swing_refinements)
        self._grids: tuple[StepSetup, ...] = (
            self._data,
            *(setup(target_height, lambda_min, lambda_max, min_step_time, n, gravity, margin) for n in finer),
        )
        self.candidates = tuple(candidate_contacts(candidates))
        if not self.candidates:
            raise ProblemError("candidates", [], "needs at least one candidate foothold")
        for k, cand in enumerate(self.candidates):
            if not isinstance(cand, Contact):
                raise ProblemError(f"candidates[{k}]", cand, "must be a vhip.Contact (a foothold)")
            check_point_margin(cand, margin, f"candidates[{k}]")  # a landing CoP, and a stance later
            if friction is not None:
                check_robot_limits(self._data.limits, cand, friction, None, None)  # resting on it
        if self.sequence:
            previous = contact
            for k, cand in enumerate(self.candidates):
                landing_pairs(previous, [cand], f"candidates[{k}]", margin)
                previous = cand
        self._stabilizer_args = dict(
            target_height=target_height,
            lambda_min=lambda_min,
            lambda_max=lambda_max,
            nb_steps=nb_steps,
            gravity=gravity,
            cop_gain=cop_gain,
            rest_tolerance=rest_tolerance,
            mass=mass,
            max_height=max_height,  # validated above, as Stabilizer3D validates them
            min_height=min_height,
            cop_margin=margin,
            friction=friction,
        )
        self._stabilizers: dict[int, Stabilizer3D] = {}
        self._pairs: dict[tuple[int, ...], Any] = {}
        self._stairs: dict[tuple[int, int], bool] = {}  # contacts are immutable: keyed by identity
        self._reachable: dict[int, list[Contact]] = {}
        first = self._stabilizer(contact)
        self.contact = contact
        self.gravity = first.gravity
        self.limits = ControllerLimits(
            lambda_min=first.lambda_min,
            lambda_max=first.lambda_max,
            target_height_range=first.target_height_range,
            mass=first.mass,
            cop_margin=margin,
            friction=first.limits.friction,
            max_height=first.limits.max_height,
            min_height=first.limits.min_height,
        )
        self.reset()

    # State ----------------------------------------------------------------------------------------

    def reset(self) -> None:
        """Back to the initial stance, balance phase, no step taken."""
        self.stance = self.initial_contact
        self.target: Contact | None = None
        self.swing_time = 0.0
        self.steps = 0
        self.last_plan: StepPlan | None = None
        # wall time [s] of every step plan (all candidates), and per control cycle that planned (its
        # plans together); the latest TIMES_KEPT of each
        self.plan_times: deque[float] = deque(maxlen=TIMES_KEPT)
        self.cycle_plan_times: deque[float] = deque(maxlen=TIMES_KEPT)
        self._cycle_time = 0.0  # [s] planned so far in this cycle
        self._cycle_plans = 0
        self._next = 0  # index of the next contact of a sequence
        self._landed = False
        self._warm_omega = 0.0
        self._level = 0  # index in self._grids of the grid of the swing plans
        # the swing's last plan found: (plan, CoM, CoM velocity when made, time since [s])
        self._held: tuple[StepPlan, Any, Any, float] | None = None
        self.held_cycles = 0

    @property
    def min_step_time(self) -> float:
        """Shortest swing [s]."""
        return self._data.min_step_time

    @property
    def swing_nb_steps(self) -> int:
        """Grid size of the current swing's plans (N, or a finer grid of ``swing_refinements``)."""
        return self._grids[self._level].limits.nb_steps

    @property
    def swinging(self) -> bool:
        """Whether a step is under way (a foothold is committed)."""
        return self.target is not None

    def _stabilizer(self, contact: Contact) -> Stabilizer3D:
        key = id(contact)
        stab = self._stabilizers.get(key)
        if stab is None:
            stab = Stabilizer3D(contact, **self._stabilizer_args)
            self._stabilizers[key] = stab
        return stab

    def _footholds(self) -> list[Contact]:
        """Candidates for a step from the current stance (a sequence: its next contact)."""
        if self.sequence:
            return list(self.candidates[self._next : self._next + 1])
        found = self._reachable.get(id(self.stance))
        if found is None:
            stance_poly = horizontal_vertices(self.stance)
            found = self._reachable[id(self.stance)] = [
                c
                for c in self.candidates
                if c is not self.stance
                and not polygons_overlap(stance_poly, horizontal_vertices(c), OVERLAP_TOLERANCE)
            ]
        return list(found)

    # The control cycle ----------------------------------------------------------------------------

    def compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        """Controls for the measured CoM position [m] and velocity [m/s] (world frame).

        The wall time of each step plan is appended to :attr:`plan_times`; a cycle may plan
        more than once (a walk's step duration first, a finer swing grid, the other footholds),
        and :attr:`cycle_plan_times` gets the sum over the cycle, the time a control loop budgets
        (both keep the latest :data:`TIMES_KEPT`).

        Raises:
            StateError: A state that is not two finite 3-vectors, or a CoM below the surface.
            NoStepFound: Neither balance in place nor a step can bring the CoM to rest.
        """
        self._cycle_time, self._cycle_plans = 0.0, 0
        try:
            return self._compute(com, comd)
        finally:
            if self._cycle_plans:
                self.cycle_plan_times.append(self._cycle_time)

    def _compute(self, com: ArrayLike, comd: ArrayLike) -> Controls:
        c = check.vector3("com", com)
        v = check.vector3("comd", comd)
        if self.target is None:
            walking = self.sequence and self._next < len(self.candidates)
            in_place = None
            if not walking:
                try:
                    controls = self._stabilizer(self.stance).compute(c, v)
                except NoSolutionFound as exc:
                    in_place = exc
                else:
                    if controls.at_rest or not self.lookahead or self._in_place_next(c, v, controls):
                        return controls
                    footholds = self._footholds()
                    plan = self._plan(footholds, c, v, self._remaining(footholds)) if footholds else None
                    if plan is None or not plan.found:
                        return controls  # nothing better: balance in place and see
                    self.target = plan.contact
                    self.swing_time = 0.0
                    return self._swing(c, v, plan)
            footholds = self._footholds()
            if not footholds:
                if in_place is not None:
                    raise in_place
            plan = None
            if self.sequence and self.step_duration > 0.0:
                plan = self._plan(footholds, c, v, max(self._remaining(footholds), self.step_duration))
            if plan is None or not plan.found:
                plan = self._plan(footholds, c, v, self._remaining(footholds))
            if not plan.found:
                raise NoStepFound(in_place, plan)
            self.target = plan.contact
            self.swing_time = 0.0
            return self._swing(c, v, plan)
        if (
            self._remaining([self.target]) == 0.0
            and self._height_change(self.target)
            and self._can_land(c, v, self.target)
        ):
            return self._touch_down(c, v, self.target)
        plan = None
        if self.sequence and self.step_duration > self.swing_time + 0.5 * self.dt:
            plan = self._plan(
                [self.target], c, v, max(self._remaining([self.target]), self.step_duration - self.swing_time)
            )
        if plan is None or not plan.found:
            plan = self._replan(c, v)
        if not plan.found:
            held = self._hold(c, v)
            if held is not None:
                return held
        if not plan.found and not self.sequence:
            others = self._footholds()
            plan = self._plan(others, c, v, self._remaining(others))
        if not plan.found:
            raise NoStepFound(None, plan)
        self.target = plan.contact
        return self._swing(c, v, plan)

    def _switch_support(self, landing: Contact) -> None:
        """The swing foot has landed on ``landing``: it is the stance from now on."""
        self.stance = landing
        self.target = None
        self.swing_time = 0.0
        self._held = None
        self._level = 0
        self.steps += 1
        if self.sequence:
            self._next += 1

    def _touch_down(self, com: Any, comd: Any, landing: Contact) -> Controls:
        """Switch the support to ``landing`` and return the controls of the new stance for this cycle."""
        self._switch_support(landing)
        self._landed = True  # at most one touchdown per cycle
        try:
            return self._compute(com, comd)
        finally:
            self._landed = False

    def _height_change(self, landing: Contact | None) -> bool:
        """Whether the landing point is off the stance plane (a stair); kept per (stance, landing) pair."""
        if landing is None:
            return False
        key = (id(self.stance), id(landing))
        stair = self._stairs.get(key)
        if stair is None:
            stair = self._stairs[key] = abs(self.stance.height_above(landing.position)) > FLAT_TOLERANCE
        return stair

    def _can_land(self, com: Any, comd: Any, landing: Contact) -> bool:
        """Whether the stabilizer of ``landing`` has a plan now and one cycle ahead (then land now).

        On a stair the plan's switch ratio fixes its profile, and with no swing time left the
        earliest step is the edge of feasibility (alpha -> 1), which replanning cannot follow:
        the foot lands as soon as the landing contact can take the state.
        """
        if self._landed:
            return False
        if self.sequence and self._next + 1 < len(self.candidates):
            # walking on: land when the next step is possible from the landing contact
            following = self.candidates[self._next + 1]
            pairs = self._pairs_of(landing, [following])
            codes, _ = codes_for(landing, pairs, com[None, :], comd[None, :], self._data, full_search=False)
            return bool(codes[0, 0] == -1)
        stab = self._stabilizer(landing)
        try:
            controls = stab.compute(com, comd)
        except NoSolutionFound:
            return False
        if controls.at_rest:
            return True
        c1, v1 = integrate_unchecked(
            com, comd, np.asarray(controls.cop), controls.lambda_i, self.dt, self.gravity
        )
        try:
            stab.compute(c1, v1)
        except NoSolutionFound:
            return False
        return True

    def _remaining(self, landings: Sequence[Any]) -> float:
        """Swing time left [s] for a step to one of ``landings``.

        On flat ground the foot may land within a cycle (:class:`~vhip.control.Touchdown`), so
        this is exact; a stair's landing waits for the landing contact to take the state at a
        cycle boundary (:meth:`_can_land`), so when any of ``landings`` is a stair it is rounded
        up to whole cycles.
        """
        left = self.min_step_time - self.swing_time
        if left <= 1e-9:
            return 0.0
        if not any(self._height_change(landing) for landing in landings):
            return left
        return math.ceil(left / self.dt - 1e-9) * self.dt

    def _in_place_next(self, com: Any, comd: Any, controls: Controls) -> bool:
        """Whether the in-place stabilizer still has a plan one cycle later, under these controls."""
        c1, v1 = integrate_unchecked(
            com, comd, np.asarray(controls.cop), controls.lambda_i, self.dt, self.gravity
        )
        try:
            self._stabilizer(self.stance).compute(c1, v1)
        except NoSolutionFound:
            return False
        return True

    def _replan(self, com: Any, comd: Any) -> StepPlan:
        """The committed step with the swing time left, on the current grid, else on the finer ones.

        The first finer grid with a plan is kept until touchdown (its plans are warm-started from
        the last cycle's omega_i, like those of the grid of N).
        """
        assert self.target is not None
        warm = self._warm_omega
        plan = self._plan([self.target], com, comd, self._remaining([self.target]))
        while not plan.found and self._level + 1 < len(self._grids):
            self._level += 1
            self._warm_omega = warm
            plan = self._plan([self.target], com, comd, self._remaining([self.target]))
        return plan

    def _pairs_of(self, stance: Contact, footholds: Sequence[Contact]) -> Any:
        """The validated pair records of steps from ``stance``, once per (stance, footholds): contacts are
        immutable."""
        key = (id(stance), *map(id, footholds))
        pairs = self._pairs.get(key)
        if pairs is None:
            pairs = self._pairs[key] = landing_pairs(stance, footholds, "candidates", self._data.cop_margin)
        return pairs

    def _plan(self, footholds: list[Contact], com: Any, comd: Any, min_step_time: float) -> StepPlan:
        data = self._grids[self._level]._replace(min_step_time=min_step_time)
        pairs = self._pairs_of(self.stance, footholds)
        warm = self._warm_omega if len(footholds) == 1 and footholds[0] is self.target else 0.0
        plan = plan_pairs(
            self.stance, footholds, pairs, com, comd, data, self.criterion,
            latest_when_binding=self.binding_profile == "latest",
            warm_omega=warm, bounds=self._bounds,
        )  # fmt: skip
        # a binding swing-time limit: the next cycle refines the latest step from this omega_i
        self._warm_omega = plan.omega_i if plan.status is StepStatus.FEASIBLE else 0.0
        self.last_plan = plan
        self.plan_times.append(plan.solve_time)
        self._cycle_time += plan.solve_time
        self._cycle_plans += 1
        return plan

    def _hold(self, com: Any, comd: Any) -> Controls | None:
        """The swing's last plan found, shifted by the time since, when this cycle's replan finds none.

        Replanning puts a new grid in s on the remaining motion, and on the grid of N the plans
        of one cycle can break a robot limit (or land too early) where the plan of the cycle
        before, which the CoM is following, does not. That plan still holds while the state
        is on it (within :data:`HOLD_TOLERANCE` of its prediction) and before its touchdown:
        its takeoff CoP, and its stiffness averaged over this cycle (the controls' ``solution``
        keeps the plan's own time origin). None when it does not hold.
        """
        if self._held is None or not self.hold:
            return None
        plan, com0, comd0, elapsed = self._held
        if not elapsed < plan.step_time or plan.solution is None:
            return None
        try:
            predicted = plan.trajectory(com0, comd0, [elapsed])
        except VHIPError:
            return None
        if (
            np.linalg.norm(predicted["com"][0] - com) > HOLD_TOLERANCE[0]
            or np.linalg.norm(predicted["comd"][0] - comd) > HOLD_TOLERANCE[1]
        ):
            return None
        solution = plan.solution
        shifted = replace(
            plan,
            step_time=plan.step_time - elapsed,
            lambda_i=_mean_stiffness(solution, elapsed, min(elapsed + self.dt, plan.step_time)),
            omega_i=float(solution.omega_from_t([elapsed])[0]),
        )
        self.held_cycles += 1
        controls = self._swing(com, comd, shifted, held=True)
        if self._held is not None:
            self._held = (plan, com0, comd0, elapsed + self.dt)
        return controls

    def _swing(self, com: Any, comd: Any, plan: StepPlan, held: bool = False) -> Controls:
        """Follow a found plan this cycle; the foot lands now, within this cycle, or later.

        On flat ground a step due within the cycle lands at its planned time: the controls
        carry a :class:`~vhip.control.Touchdown` (the CoP moves to the landing point then) and
        the next cycle starts on the landing contact. A stair's landing is decided at cycle
        boundaries (:meth:`_can_land`), or now when the step is due within half a cycle.
        """
        assert plan.contact is not None
        stair = self._height_change(plan.contact)
        due = plan.step_time
        if not self._landed and (due <= TOUCHDOWN_NOW or (stair and due <= 0.5 * self.dt)):
            return self._touch_down(com, comd, plan.contact)
        assert plan.cop_takeoff is not None and plan.lambda_i is not None and plan.omega_i is not None
        touchdown = None
        if not stair and due < self.dt:
            assert plan.cop_landing is not None
            touchdown = Touchdown(float(due), plan.contact, np.array(plan.cop_landing))
        self.swing_time += self.dt
        cop = plan.cop_takeoff
        margin = self._data.cop_margin
        if self.stance.margin_unchecked(cop) < margin - COP_TOLERANCE:
            cop = self.stance.project_inside(cop, margin)
        lam = plan.lambda_i
        if not held and plan.solution is not None:
            # the profile's stiffness may switch within the cycle: apply its mean over the cycle
            lam = _mean_stiffness(plan.solution, 0.0, min(self.dt, due))
        lam = min(max(lam, self.lambda_min), self.lambda_max)
        solution = plan.solution
        controls = Controls(
            cop=cop,
            lambda_i=lam,
            omega_i=plan.omega_i,
            com=com,
            contact=self.stance,
            gravity=self.gravity,
            mass=self.mass,
            cop_gain=1.0,
            problem=solution.problem if solution is not None else None,
            solution=solution,
            touchdown=touchdown,
        )
        if touchdown is not None:
            self._switch_support(plan.contact)
        elif not held:
            self._held = (plan, com, comd, self.dt)
        return controls

    def __repr__(self) -> str:
        return (
            f"StepStabilizer(stance={self.stance.position.tolist()}, candidates={len(self.candidates)}, "
            f"min_step_time={self.min_step_time!r}, sequence={self.sequence})"
        )


def _mean_stiffness(solution: Any, start: float, end: float) -> float:
    """Mean stiffness [s^-2] of a capture solution over the times [start, end] [s]
    (:func:`vhip.problem.timing.mean_stiffness`)."""
    return mean_stiffness(solution.phi, solution.lambdas, solution.problem.s, start, end)


def _refinements(value: Any, nb_steps: int) -> tuple[int, ...]:
    """Validated ``swing_refinements``: increasing integers >= 2 with N times each at most MAX_NB_STEPS."""
    if value is None:
        return tuple(m for m in SWING_REFINEMENTS if nb_steps * m <= MAX_NB_STEPS)
    try:
        items = list(value) if not isinstance(value, (str, bytes)) else None
    except TypeError:
        items = None
    if items is None:
        raise ProblemError("swing_refinements", value, "must be a sequence of integers (multiples of N)")
    why = f"N times it is a grid size, at most {MAX_NB_STEPS}"
    factors = tuple(
        check.integer(f"swing_refinements[{k}]", m, low=2, high=MAX_NB_STEPS // nb_steps, why=why)
        for k, m in enumerate(items)
    )
    if any(b <= a for a, b in itertools.pairwise(factors)):
        raise ProblemError("swing_refinements", list(value), "must be increasing")
    return factors


__all__ = [
    "COP_TOLERANCE",
    "HOLD_TOLERANCE",
    "SWING_REFINEMENTS",
    "TIMES_KEPT",
    "TOUCHDOWN_NOW",
    "NoStepFound",
    "StepStabilizer",
]
