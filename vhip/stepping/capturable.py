r"""Public one-step verdicts: :func:`one_step_capturable` and its batched form.

The maths is in :mod:`vhip.stepping.verdict`: exact and O(N) on flat ground
without a swing-time limit; exact at each switch ratio with a 1-D search
for a height change; exact at each :math:`\omega_i` with a 1-D search and
a bang-bang profile family for a minimum swing time (tolerances there).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from numba import get_num_threads
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from .._jit import ensure_compiled
from ..control.stabilizer import check_rest_height
from ..exceptions import ProblemError, StateError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..problem.capture_problem import ProblemLimits
from ..problem.status import Code
from .model import PAIR_DTYPE, check_landing, check_point_margin, check_stance, cop_vertices, pair_record
from .verdict import batch_codes, parallel_codes


class StepSetup(NamedTuple):
    """Validated data shared by the verdicts, the planner and the controller."""

    limits: ProblemLimits
    min_step_time: float
    cop_margin: float = 0.0
    """Distance [m] the takeoff CoP keeps to the stance polygon's edges (the landing CoP, the
    landing contact's point, keeps it to the landing polygon's)."""


PARALLEL_MIN_VERDICTS = 16
"""Batches of at least this many verdicts (states x footholds) with a swing-time limit run over
the cores (:mod:`vhip._parallel`); smaller ones, such as the controller's, and those without a
limit (about 1 us per verdict: two threads were no faster, docs/notes/stepping.md) run on the
calling thread."""

MAX_STEP_TIME = 10.0
"""Largest ``min_step_time`` accepted [s]: a swing longer than this is no step (and the cycle
counts derived from it stay small integers)."""


def setup(
    target_height: Any,
    lambda_min: Any,
    lambda_max: Any,
    min_step_time: Any,
    nb_steps: Any,
    gravity: Any,
    cop_margin: Any = 0.0,
) -> StepSetup:
    """Validate the parameters of a one-step problem.

    Raises:
        ProblemError: A bad bound, height, grid size or gravity (see
            :class:`vhip.ProblemLimits`), a rest stiffness g / z_f outside the
            bounds, a ``min_step_time`` outside [0, :data:`MAX_STEP_TIME`], or a
            negative ``cop_margin`` (whether it fits a contact is checked with the contact).
    """
    limits = ProblemLimits(lambda_min, lambda_max, target_height, nb_steps, gravity)
    check_rest_height(limits)
    step = check.real("min_step_time", min_step_time, low=0.0, high=MAX_STEP_TIME, unit="s")
    margin = check.real("cop_margin", cop_margin, low=0.0, high=1.0, unit="m")
    return StepSetup(limits, step, margin)


def landing_pairs(
    stance: Contact, targets: Sequence[Any], field: str = "targets", cop_margin: float = 0.0
) -> NDArray[Any]:
    """The :data:`~vhip.stepping.model.PAIR_DTYPE` records of landing contacts (validated, read-only).

    Each landing contact's point, the landing CoP, must keep ``cop_margin`` [m] to its edges.
    """
    check_stance(stance)
    if isinstance(targets, Contact):
        targets = [targets]
    if isinstance(targets, (str, bytes)) or not hasattr(targets, "__len__"):
        raise ProblemError(field, targets, "must be a list of vhip.Contact footholds")
    if len(targets) == 0:
        raise ProblemError(field, [], "needs at least one candidate foothold")
    pairs = np.zeros(len(targets), PAIR_DTYPE)
    for k, target in enumerate(targets):
        name = field if len(targets) == 1 else f"{field}[{k}]"
        if not isinstance(target, Contact):
            check_landing(stance, target, name)  # raises, naming the field
        pairs[k] = _checked_pair(stance, target, cop_margin, name)[0]
    pairs.setflags(write=False)
    return pairs


@functools.lru_cache(maxsize=1024)
def _checked_pair(stance: Contact, target: Contact, cop_margin: float, field: str) -> NDArray[Any]:
    """The validated pair record of one step (kept per pair: contacts are immutable; thread-safe)."""
    check_landing(stance, target, field)
    check_point_margin(target, cop_margin, field)
    return pair_record(stance, target)


def one_step_capturable(
    stance: Contact,
    target: Contact,
    com: ArrayLike,
    comd: ArrayLike,
    *,
    target_height: float,
    lambda_min: float,
    lambda_max: float,
    min_step_time: float = 0.0,
    nb_steps: int = 10,
    gravity: float = DEFAULT_GRAVITY,
    cop_margin: float = 0.0,
) -> bool:
    r"""Whether one step from ``stance`` to ``target`` can bring the CoM to rest above ``target``.

    The T-RO 2019 one-step model (:mod:`vhip.stepping.model`): constant CoP on
    the stance foot until the switch, then the CoP at ``target.position``
    and rest at ``target_height`` above it, with a stiffness in
    ``[lambda_min, lambda_max]`` piecewise constant on the grid of N steps.

    Args:
        stance: Stance contact.
        target: Landing contact (must not overlap the stance foot).
        com, comd: CoM position [m] and velocity [m/s], world frame.
        target_height: :math:`z_f` above the landing point [m] (or a range).
        lambda_min, lambda_max: Stiffness bounds [s^-2].
        min_step_time: Earliest landing time :math:`T \geq 0` [s].
        nb_steps: Grid size N.
        gravity: :math:`g` [m s^-2].
        cop_margin: Distance [m] the CoP keeps to the edges: the takeoff CoP to the stance
            polygon's (shrunk in its plane, :meth:`vhip.Contact.shrunk`), the landing CoP,
            ``target.position``, to the target's (default 0: the model of the T-RO paper).

    Returns:
        True when capturable. Exact on flat ground without swing-time limit;
        otherwise exact up to the tolerances of :mod:`vhip.stepping.verdict`.

    Raises:
        ProblemError: Bad parameters, a target that is not a Contact or that
            overlaps the stance foot (naming the field).
        StateError: A CoM state that is not two finite 3-vectors.
    """
    codes, _ = one_step_codes(
        stance,
        [target],
        com,
        comd,
        target_height=target_height,
        lambda_min=lambda_min,
        lambda_max=lambda_max,
        min_step_time=min_step_time,
        nb_steps=nb_steps,
        gravity=gravity,
        cop_margin=cop_margin,
        field="target",
        full_search=False,
    )
    return bool(codes.reshape(-1)[0] == Code.FEASIBLE_VERDICT)


def one_step_codes(
    stance: Contact,
    targets: Sequence[Contact],
    com: ArrayLike,
    comd: ArrayLike,
    *,
    target_height: float,
    lambda_min: float,
    lambda_max: float,
    min_step_time: float = 0.0,
    nb_steps: int = 10,
    gravity: float = DEFAULT_GRAVITY,
    cop_margin: float = 0.0,
    field: str = "targets",
    full_search: bool = True,
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Batched verdicts over states (M x 3, or one 3-vector) and footholds (K).

    ``full_search`` (with ``min_step_time > 0``): True searches the latest step time to the end;
    False stops at the first plan that steps at or after ``min_step_time``, or at a proof that
    none does (:mod:`vhip.stepping.bound`), which decides the same codes much faster, but
    ``latest`` is then only a step time >= ``min_step_time``, or for a state that is not
    capturable an upper bound of its latest step time (:func:`one_step_capturable` and the
    stepping controller use it).

    Returns:
        ``(codes, latest)``, M x K: ``Code.FEASIBLE_VERDICT`` (-1) when
        capturable, else why not (:data:`vhip.stepping.verdict.SWING_TIME_TOO_LONG`
        included); ``latest`` is the latest step time [s] when
        ``min_step_time > 0`` (else -1).

    Raises:
        ProblemError: As :func:`one_step_capturable`.
        StateError: States of the wrong shape.
    """
    check_stance(stance)
    data = setup(target_height, lambda_min, lambda_max, min_step_time, nb_steps, gravity, cop_margin)
    pairs = landing_pairs(stance, targets, field, data.cop_margin)
    coms = _states("com", com)
    comds = _states("comd", comd)
    if coms.shape != comds.shape:
        raise StateError("comd", comds.shape, f"must have the shape of com {coms.shape}")
    return codes_for(stance, pairs, coms, comds, data, check.boolean("full_search", full_search))


def codes_for(
    stance: Contact,
    pairs: NDArray[Any],
    coms: NDArray[np.float64],
    comds: NDArray[np.float64],
    data: StepSetup,
    full_search: bool = True,
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """:func:`one_step_codes` on validated data (the compiled batch; see :data:`PARALLEL_MIN_VERDICTS`).

    Thread-safe. The batches over the cores run one at a time in a process (they use every core).
    """
    ensure_compiled("stepping")
    verts = cop_vertices(stance, data.cop_margin)
    codes = np.empty((len(coms), len(pairs)), np.int64)
    latest = np.empty((len(coms), len(pairs)))
    args = (
        coms,
        comds,
        verts,
        len(verts),
        pairs,
        data.limits.record,
        data.limits.grid,
        data.min_step_time,
        full_search,
        codes,
        latest,
    )
    if data.min_step_time > 0.0 and codes.size >= PARALLEL_MIN_VERDICTS and get_num_threads() > 1:
        parallel_codes(*args)
    else:
        batch_codes(*args)
    return codes, latest


def _states(field: str, value: Any) -> NDArray[np.float64]:
    if isinstance(value, (str, bytes)):
        raise StateError(field, value, "must be a 3-vector or an M x 3 array of states, not a string")
    arr = check.array(field, value, (None,) * np.ndim(value), error=StateError)
    if arr.ndim == 1:
        arr = check.vector3(field, arr)[None, :]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise StateError(field, arr.shape, "must be a 3-vector or an M x 3 array of states")
    return np.ascontiguousarray(arr)


__all__ = [
    "PARALLEL_MIN_VERDICTS",
    "StepSetup",
    "codes_for",
    "landing_pairs",
    "one_step_capturable",
    "one_step_codes",
    "setup",
]
