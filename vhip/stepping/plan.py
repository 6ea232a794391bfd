r"""One-step plans: :func:`plan_step` chooses a foothold and plans the step (:class:`StepPlan`).

For each candidate foothold the compiled planner
(:func:`vhip.stepping.plan_kernel.plan_pair`) finds the cost-optimal
stiffness profile (cost (32)) of the one-step problem, the step time (the
earliest of the profile's feasible range not before the minimum swing time),
and the takeoff CoP. The foothold is then chosen by ``criterion``:

* ``"cost"`` (default): the smallest cost (32), i.e. the smoothest
  stiffness profile, as Problem 2 does in place; ties go to the nearer foothold;
* ``"latest"``: the largest latest step time (the most time to swing the leg);
* ``"nearest"``: the shortest step (horizontal distance from the stance point).

A swing-time limit that binds (the cost-optimal profile would step too
early) is met exactly by another profile when one exists (status
``feasible``): on flat ground the cheapest one that steps at :math:`T` a
local SQP finds (:mod:`vhip.stepping.late_cost`; on the tests' problems the
optimum of a multi-start IPOPT, to 1e-6 relative), else a blend towards the
latest-step profile (its cost an upper bound of the optimum); otherwise the
plan says so (``swing_time_too_long``). No exception is raised when no foothold
works: the plan has ``found=False`` and a status saying why.

CoM height limits (``max_height`` / ``min_height``, as
:class:`vhip.control.Stabilizer3D` has): each candidate's plan is checked
exactly (:func:`vhip.stepping.heights.step_extents`: the CoM height above
the stance plane until touchdown, above the landing plane after it, until
rest), and a plan that leaves the limits is not chosen (its status
``height_limit``). This is a check of the plan found, not a constraint of the
search: the verdicts and maps do not know the limits, and a foothold whose
cost-optimal plan rises too high is refused even if another profile would not.

Leg length (``max_leg_length``): the same check of the distance from the CoM to
the stance contact's point until touchdown and to the landing contact's point
from touchdown on, until rest (:func:`vhip.stepping.heights.step_extents`,
exact); a plan that stretches a leg further is not chosen (``reach_limit``).
The one-step model has no leg otherwise: without it a foothold however far
away may be chosen.

Friction (``friction``): the contact force :math:`m \lambda (\mathbf{c} -
\mathbf{r})` is checked in the friction cone now (the first force of the
plan, as :class:`vhip.control.Stabilizer3D` checks the first force of each
cycle), at touchdown on the landing contact, and at rest there (the slope of
the landing contact); a plan that needs more is not chosen (``friction_limit``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from .._jit import ensure_compiled
from ..exceptions import ProblemError, StateError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..model.pendulum import lip_capture_point
from ..problem.solution import CaptureSolution
from ..problem.status import STATUS_OF_CODE, Code, SolutionStatus
from ..solvers.dedicated.cycle3d import HEIGHT_TOLERANCE
from ..solvers.dedicated.kernel import MAX_ITERATIONS
from .capturable import StepSetup, landing_pairs, setup
from .heights import Excess, PlanBounds, plan_bounds, plan_excess
from .model import check_stance, cop_vertices
from .plan_kernel import StepKernelResult, plan_pair
from .step_plan import StepPlan, StepStatus, limit_status
from .verdict import SWING_TIME_TOO_LONG

CRITERIA = ("cost", "latest", "nearest")
"""Foothold criteria of :func:`plan_step`."""


def candidate_contacts(candidates: Any) -> list[Contact]:
    """Candidate footholds as a list: Contacts, or a :class:`vhip.stepping.maps.FootholdGrid`."""
    contacts = getattr(candidates, "contacts", None)
    if callable(contacts):
        return list(contacts())
    if isinstance(candidates, Contact):
        return [candidates]
    if isinstance(candidates, (str, bytes)) or not isinstance(candidates, Sequence | np.ndarray):
        raise ProblemError(
            "candidates", candidates, "must be a list of vhip.Contact footholds or a FootholdGrid"
        )
    return list(candidates)


def plan_step(
    stance: Contact,
    candidates: Sequence[Contact] | Any,
    com: ArrayLike,
    comd: ArrayLike,
    *,
    target_height: float,
    lambda_min: float,
    lambda_max: float,
    min_step_time: float = 0.0,
    nb_steps: int = 10,
    gravity: float = DEFAULT_GRAVITY,
    criterion: str = "cost",
    max_iterations: int = MAX_ITERATIONS,
    max_height: float | None = None,
    min_height: float | None = None,
    cop_margin: float = 0.0,
    max_leg_length: float | None = None,
    friction: float | None = None,
) -> StepPlan:
    """Choose a foothold among ``candidates`` and plan one step to it (module docstring).

    Args:
        stance: Stance contact.
        candidates: Landing contacts (a list, or a :class:`vhip.stepping.maps.FootholdGrid`).
        com, comd: CoM position [m] and velocity [m/s], world frame.
        target_height: Rest height :math:`z_f` above the landing point [m].
        lambda_min, lambda_max: Stiffness bounds [s^-2].
        min_step_time: Earliest touchdown :math:`T \\geq 0` [s] from now.
        nb_steps: Grid size N.
        gravity: :math:`g` [m s^-2].
        criterion: ``"cost"``, ``"latest"`` or ``"nearest"`` (module docstring).
        max_iterations: Newton iteration cap of each solve.
        max_height, min_height: CoM height limits [m] above the contact in use along the plan
            (None: none; module docstring). ``max_height`` must be at least ``target_height``,
            ``min_height`` at most.
        cop_margin: Distance [m] the CoP keeps to the edges: the takeoff CoP to the stance
            polygon's (shrunk in its plane, :meth:`vhip.Contact.shrunk`), the landing CoP, each
            candidate's point, to its polygon's (default 0: the T-RO model;
            :class:`vhip.StepStabilizer` keeps 5 mm, as :class:`vhip.Stabilizer3D`).
        max_leg_length: Largest distance [m] from the CoM to the point of the contact in use, the
            stance one until touchdown, the landing one from then on, until rest (None: none;
            module docstring); at least ``target_height``.
        friction: Friction coefficient :math:`\\mu` the contact force :math:`m \\lambda (\\mathbf{c} -
            \\mathbf{r})` respects now (on the stance, or on the landing contact for a step now), at
            touchdown on the landing contact, and at rest there (None: none; module docstring).

    Returns:
        A :class:`StepPlan`; ``found=False`` with a status when no foothold works.

    Thread-safe (tested from four threads against serial runs).

    Raises:
        ProblemError: Candidates that are not Contacts, an empty list, a
            candidate overlapping the stance foot, a negative or non-finite
            ``min_step_time``, or any bad parameter (naming the field).
        StateError: A CoM state that is not two finite 3-vectors.
    """
    check_stance(stance)
    data = setup(target_height, lambda_min, lambda_max, min_step_time, nb_steps, gravity, cop_margin)
    criterion = check.choice("criterion", criterion, CRITERIA)
    iters = check.integer("max_iterations", max_iterations, low=1, high=100_000)
    contacts = candidate_contacts(candidates)
    pairs = landing_pairs(stance, contacts, "candidates", data.cop_margin)
    c = check.vector3("com", com)
    v = check.vector3("comd", comd)
    bounds = plan_bounds(data, stance, min_height, max_height, max_leg_length, friction)
    return plan_pairs(stance, contacts, pairs, c, v, data, criterion, iters, bounds=bounds)


def plan_pairs(
    stance: Contact,
    contacts: Sequence[Contact],
    pairs: NDArray[Any],
    com: NDArray[np.float64],
    comd: NDArray[np.float64],
    data: StepSetup,
    criterion: str = "cost",
    max_iterations: int = MAX_ITERATIONS,
    latest_when_binding: bool = False,
    warm_omega: float = 0.0,
    bounds: PlanBounds | None = None,
) -> StepPlan:
    """:func:`plan_step` on validated data (the controller's entry point).

    ``latest_when_binding``: with a binding swing-time limit, follow the latest-step profile (most margin);
    ``warm_omega``: start that search from this omega_i [s^-1] (0: a full search);
    ``bounds``: validated height and leg-length limits (:func:`vhip.stepping.heights.plan_bounds`), or None.
    """
    ensure_compiled("stepping")
    start = time.perf_counter()
    verts = cop_vertices(stance, data.cop_margin)
    limits = data.limits
    n = limits.nb_steps
    best: tuple[float, int, StepKernelResult, NDArray[np.float64]] | None = None
    statuses: list[str] = []
    best_latest = -1.0
    seen_swing = False
    refused: tuple[float, int, Excess] | None = (
        None  # the plan that leaves its bounds least: (excess [m], index)
    )

    def solve(k: int, latest: bool, out: NDArray[np.float64]) -> StepKernelResult:
        return StepKernelResult._make(
            plan_pair(
                com, comd, verts, len(verts), pairs[k : k + 1], limits.record, limits.grid,
                data.min_step_time, max_iterations, latest, warm_omega if latest else 0.0, out,
            )
        )  # fmt: skip

    for k in range(len(pairs)):
        out = np.empty(2 * n + 1)
        res = solve(k, latest_when_binding, out)
        if res.code == Code.BELOW_SURFACE:
            elapsed = time.perf_counter() - start
            return _not_found(
                stance,
                StepStatus.BELOW_SURFACE,
                "CoM is not above the stance surface",
                elapsed,
                criterion,
                ("below_surface",) * len(pairs),
                -1.0,
            )
        if res.code == Code.STATE_NOT_FINITE:
            raise StateError("com", com.tolist(), "must be finite")
        if res.code in (Code.OPTIMAL, Code.FEASIBLE):
            if bounds is not None:
                ex = plan_excess(com, comd, out, res, stance, contacts[k], limits, bounds)
                kind = limit_status(ex)
                if kind is not None and latest_when_binding and res.code == Code.FEASIBLE:
                    # the latest-step profile breaks a limit: plan_step's (the first blend towards it
                    # that lands at the swing time) may keep it
                    other = np.empty(2 * n + 1)
                    retry = solve(k, False, other)
                    if retry.code in (Code.OPTIMAL, Code.FEASIBLE):
                        ex2 = plan_excess(com, comd, other, retry, stance, contacts[k], limits, bounds)
                        kind2 = limit_status(ex2)
                        if kind2 is None or max(ex2.height, ex2.leg, ex2.friction) < max(
                            ex.height, ex.leg, ex.friction
                        ):  # it keeps the limits, or breaks them less: what the message reports
                            res, out, ex, kind = retry, other, ex2, kind2
                if kind is not None:
                    statuses.append(kind.value)
                    excess = max(ex.height, ex.leg, ex.friction)
                    if refused is None or excess < refused[0]:
                        refused = (excess, k, ex)
                    continue
            statuses.append(
                StepStatus.OPTIMAL.value if res.code == Code.OPTIMAL else StepStatus.FEASIBLE.value
            )
            key = _score(criterion, res, stance, contacts[k])
            if best is None or key < best[0]:
                best = (key, k, res, out)
        elif res.code == SWING_TIME_TOO_LONG:
            statuses.append(StepStatus.SWING_TIME_TOO_LONG.value)
            seen_swing = True
            best_latest = max(best_latest, res.latest)
        else:
            statuses.append(STATUS_OF_CODE[res.code][0].value if res.code in STATUS_OF_CODE else "failure")
    elapsed = time.perf_counter() - start
    if best is None:
        if refused is not None:
            assert bounds is not None
            status, message = _refusal(bounds, *refused[1:])
            return _not_found(stance, status, message, elapsed, criterion, tuple(statuses), best_latest)
        if seen_swing:
            status = StepStatus.SWING_TIME_TOO_LONG
            latest = _seconds(best_latest, data.min_step_time)
            message = (
                f"every one-step plan lands before the minimum swing time {data.min_step_time:.3g} s "
                f"(no plan touches down after {latest} s): allow a quicker step or a nearer foothold"
            )
        else:
            status = StepStatus.TOO_FAST
            message = _too_fast_message(stance, contacts, com, comd, data.limits.gravity)
        return _not_found(stance, status, message, elapsed, criterion, tuple(statuses), best_latest)
    _, k, res, out = best
    return _found(stance, contacts[k], k, res, out, data, elapsed, criterion, tuple(statuses))


def _seconds(value: float, other: float) -> str:
    """``value`` [s] with the digits that tell it from ``other`` (3 significant, up to 6)."""
    for digits in range(3, 7):
        text = f"{value:.{digits}g}"
        if text != f"{other:.{digits}g}":
            return text
    return text


def _refusal(bounds: PlanBounds, k: int, ex: Excess) -> tuple[StepStatus, str]:
    """Status and message when each candidate's plan leaves its bounds (``k``, ``ex``: the one leaving
    them least). The limits are checked on the plan found, so the message says so."""
    each = "the plan found to each candidate"
    if ex.height > HEIGHT_TOLERANCE:
        worst = ex.height_value
        side = (
            f"above max_height {bounds.max_height:g} m"
            if worst > bounds.max_height
            else f"below min_height {bounds.min_height:g} m"
        )
        message = (
            f"{each} takes the CoM {side} (the closest, to candidate {k}, reaches {worst:.3f} m above "
            "its support): allow more height, or offer other footholds"
        )
        return StepStatus.HEIGHT_LIMIT, message
    if limit_status(ex) is StepStatus.FRICTION_LIMIT:
        message = (
            f"{each} needs more friction than mu = {bounds.friction:g} (the closest, to candidate {k}, "
            f"needs {ex.friction_value:.3g} {ex.friction_when}): a flatter or nearer foothold, or more "
            "friction"
        )
        return StepStatus.FRICTION_LIMIT, message
    leg = "landing" if ex.landing_leg else "stance"
    message = (
        f"{each} takes the CoM further than max_leg_length {bounds.max_leg_length:g} m from a foot (the "
        f"closest, to candidate {k}, reaches {ex.leg_value:.3f} m from the {leg} contact's point): offer "
        "nearer footholds, or allow a longer leg"
    )
    return StepStatus.REACH_LIMIT, message


def _score(criterion: str, res: StepKernelResult, stance: Contact, contact: Contact) -> tuple[float, float]:
    distance = float(np.linalg.norm(contact.position[:2] - stance.position[:2]))
    if criterion == "latest":
        return (-res.latest, distance)
    if criterion == "nearest":
        return (distance, res.cost)
    return (res.cost, distance)


def _found(
    stance: Contact,
    contact: Contact,
    index: int,
    res: StepKernelResult,
    out: NDArray[np.float64],
    data: StepSetup,
    elapsed: float,
    criterion: str,
    statuses: tuple[str, ...],
) -> StepPlan:
    n = data.limits.nb_steps
    problem = data.limits.problem(res.zbar, res.zbar_deriv, res.omega_min, res.omega_max)
    status = SolutionStatus.OPTIMAL if res.code == Code.OPTIMAL else SolutionStatus.FEASIBLE
    solution = CaptureSolution(
        problem,
        status,
        "one-step plan",
        "stepping",
        phi=out[: n + 1].copy(),
        solve_time=elapsed,
        iterations=res.iterations,
        lambdas=out[n + 1 :].copy(),
        cost=res.cost,
        omega_i=res.omega_i,
        lambda_i=res.lambda_i,
    )
    takeoff = np.array((res.cop_x, res.cop_y, res.cop_z))
    landing = contact.position.copy()
    takeoff.setflags(write=False)
    landing.setflags(write=False)
    step_status = StepStatus.OPTIMAL if res.code == Code.OPTIMAL else StepStatus.FEASIBLE
    return StepPlan(
        found=True,
        status=step_status,
        message=f"step to candidate {index} at t = {res.step_time:.3f} s",
        contact=contact,
        index=index,
        step_time=res.step_time,
        step_time_range=(res.earliest, res.latest),
        cop_takeoff=takeoff,
        cop_landing=landing,
        omega_i=res.omega_i,
        lambda_i=res.lambda_i,
        alpha=res.alpha,
        solution=solution,
        cost=res.cost,
        solve_time=elapsed,
        criterion=criterion,
        statuses=statuses,
        stance=stance,
    )


def _too_fast_message(
    stance: Contact,
    contacts: Sequence[Contact],
    com: NDArray[np.float64],
    comd: NDArray[np.float64],
    gravity: float,
) -> str:
    """Why no candidate works even stepping at once, and where a foothold would help (the linear
    pendulum's capture point at the CoM height above the stance: a guide, not the VHIP's verdict)."""
    xi = lip_capture_point(com[:2], comd[:2], float(com[2] - stance.position[2]), gravity)
    gaps = [float(np.hypot(*(c.position[:2] - xi))) for c in contacts]
    text = (
        f"no candidate foothold ({len(contacts)} tried) can bring this state to rest in one step, even "
        f"stepping at once; the capture point (linear pendulum) is at ({xi[0]:.2f}, {xi[1]:.2f}) m, "
        f"{min(gaps):.2f} m from the nearest candidate"
    )
    if all(c.position[2] >= com[2] for c in contacts):
        return text + ", and every candidate is at or above the CoM: a lower foothold is needed"
    return text + ": a foothold nearer the capture point, or a second step, is needed"


def _not_found(
    stance: Contact,
    status: StepStatus,
    message: str,
    elapsed: float,
    criterion: str,
    statuses: tuple[str, ...],
    latest: float,
) -> StepPlan:
    return StepPlan(
        found=False,
        status=status,
        message=message,
        contact=None,
        index=None,
        step_time=math.nan,
        step_time_range=(math.nan, latest),
        cop_takeoff=None,
        cop_landing=None,
        omega_i=None,
        lambda_i=None,
        alpha=None,
        solution=None,
        cost=None,
        solve_time=elapsed,
        criterion=criterion,
        statuses=statuses,
        stance=stance,
    )


__all__ = [
    "CRITERIA",
    "StepPlan",
    "StepStatus",
    "candidate_contacts",
    "plan_pairs",
    "plan_step",
]
