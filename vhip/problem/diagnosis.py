r"""Why a capture problem has no solution, with the numbers, and what would help.

:func:`diagnose` re-derives the verdict of :mod:`vhip.problem.polytope`
from the problem and turns it into a :class:`Diagnosis`: which bound failed,
by how much, and hints (a larger stiffness bound, a target height range,
the adaptive CoP gain, a step...). Controllers pass what they know
(:class:`Context`) so that hints only suggest what applies.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..model.frame import EMPTY_OMEGA_FACTOR
from .capture_problem import CaptureProblem
from .polytope import linear_status, verdict
from .status import Code, SolutionStatus


class Context(NamedTuple):
    """What a controller knows about the problem it built (for the hints).

    Attributes:
        cop_gain: CoP gain k of the last problem tried (None without a CoP strategy, e.g. 2D).
        adaptive: Whether the adaptive gain already tried smaller gains.
        height_range: Whether the target height is already a range.
        friction: The friction coefficient the plans respect (None: none).
        min_height, max_height: The CoM height limits [m] of the plans (None: none).
    """

    cop_gain: float | None = None
    adaptive: bool = False
    height_range: bool = False
    friction: float | None = None
    min_height: float | None = None
    max_height: float | None = None


class Diagnosis(NamedTuple):
    """Why a problem is infeasible.

    Attributes:
        status: The outcome.
        reason: What failed, with the numbers (one sentence).
        hints: What would help, most useful first.
    """

    status: SolutionStatus
    reason: str
    hints: tuple[str, ...]

    @property
    def message(self) -> str:
        """The reason and the hints, in one line."""
        if not self.hints:
            return self.reason
        return f"{self.reason}. What would help: " + "; ".join(self.hints) + "."


def diagnose(
    problem: CaptureProblem, context: Context | None = None, status: SolutionStatus | None = None
) -> Diagnosis:
    """Explain the outcome of a capture problem (meant for infeasible ones).

    Args:
        problem: The problem.
        context: What the controller knows (default: nothing).
        status: The controller's status when it is not the problem's own
            (``height_limit``, ``friction_limit``).
    """
    context = Context() if context is None else context
    if status is SolutionStatus.HEIGHT_LIMIT:
        return _height(problem, context)
    if status is SolutionStatus.FRICTION_LIMIT:
        return _friction(context)
    lo, hi = problem.row_bounds()
    code = linear_status(lo, hi)
    if code == Code.TARGET_HEIGHT_UNREACHABLE:
        return _target_height(problem)
    if code == Code.EMPTY_OMEGA_RANGE:
        return _omega_range(problem, context)
    if code == Code.LINEAR_INFEASIBLE:
        return _linear(problem, lo, hi, context)
    n = problem.nb_steps
    g = problem.gravity
    phi_min, phi_max = np.empty(n + 1), np.empty(n + 1)
    delta = np.ascontiguousarray(problem.delta)
    code = verdict(delta, lo, hi, problem.init_zbar / g, problem.init_zbar_deriv / g, phi_min, phi_max)
    if code in (Code.NEEDS_MORE_STIFFNESS, Code.NEEDS_LESS_STIFFNESS):
        return _boundedness(problem, code, phi_min, phi_max, context)
    return Diagnosis(SolutionStatus.OPTIMAL, "the problem is feasible", ())


def _height(problem: CaptureProblem, context: Context) -> Diagnosis:
    z_lo = "-" if context.min_height is None else f"{context.min_height:.3g}"
    z_hi = "-" if context.max_height is None else f"{context.max_height:.3g}"
    reason = (
        f"every plan found takes the CoM out of the height limits [{z_lo}, {z_hi}] m (z_bar = "
        f"{problem.init_zbar:.3f} m, rate {problem.init_zbar_deriv:+.3f} m/s)"
    )
    hints = [*_common_hints(context), "a wider height range", "a larger lambda_max", "a step"]
    return Diagnosis(SolutionStatus.HEIGHT_LIMIT, reason, tuple(hints))


def _friction(context: Context) -> Diagnosis:
    reason = (
        f"no CoP of the strategy keeps the initial contact force within the friction cone (mu = "
        f"{context.friction:.3g}): the force would need more tangential than mu times its normal part"
    )
    hints = [*_common_hints(context)[:1], "a flatter foothold or more friction", "a step"]
    return Diagnosis(SolutionStatus.FRICTION_LIMIT, reason, tuple(hints))


def _common_hints(context: Context) -> list[str]:
    hints = []
    if context.cop_gain is not None and not context.adaptive:
        hints.append("cop_gain='adaptive' (smaller gains reach further on the foot)")
    if not context.height_range:
        hints.append("a target height range (z_min, z_max)")
    return hints


def _target_height(problem: CaptureProblem) -> Diagnosis:
    g = problem.gravity
    z_lo, z_hi = problem.target_height_range
    return Diagnosis(
        SolutionStatus.TARGET_HEIGHT_UNREACHABLE,
        f"resting at z_f in [{z_lo:.4g}, {z_hi:.4g}] m needs lambda = g / z_f in "
        f"[{g / z_hi:.4g}, {g / z_lo:.4g}] s^-2, outside [lambda_min, lambda_max] = "
        f"[{problem.lambda_min:.4g}, {problem.lambda_max:.4g}]",
        (f"a target height in [{g / problem.lambda_max:.4g}, {g / problem.lambda_min:.4g}] m",),
    )


def _omega_range(problem: CaptureProblem, context: Context) -> Diagnosis:
    w_lo, w_hi = problem.init_omega_min, problem.init_omega_max
    root_min, root_max = math.sqrt(problem.lambda_min), math.sqrt(problem.lambda_max)
    status = SolutionStatus.EMPTY_OMEGA_RANGE
    step = "a step (the CoM moves too fast for this foothold)"
    marker = abs(w_lo - EMPTY_OMEGA_FACTOR * root_max) <= 1e-12 * root_max  # a row with a zero factor
    if marker or w_hi <= 0.0:
        reason = "the CoM moves away from the foothold: no CoP on the foot can bring it back (Eq. 43)"
        return Diagnosis(status, reason, ("a step towards where the CoM is going",))
    if w_lo > w_hi:
        reason = (
            f"the CoP strategy needs omega_i >= {w_lo:.3g} s^-1 (Eq. 43) but the foot allows at most "
            f"{w_hi:.3g} s^-1"
        )
        hints = _common_hints(context)[:1]
        if w_hi >= root_max * (1 - 1e-12):
            hints.append(f"a larger lambda_max (>= omega_min^2 = {w_lo * w_lo:.3g} s^-2)")
        return Diagnosis(status, reason, (*hints, step))
    if w_lo > root_max:
        reason = f"stopping needs omega_i >= {w_lo:.3g} s^-1, above sqrt(lambda_max) = {root_max:.3g} s^-1"
        return Diagnosis(status, reason, (f"a larger lambda_max (>= {w_lo * w_lo:.3g} s^-2)", step))
    reason = f"stopping needs omega_i <= {w_hi:.3g} s^-1, below sqrt(lambda_min) = {root_min:.3g} s^-1"
    return Diagnosis(
        status, reason, (f"a smaller lambda_min (<= {w_hi * w_hi:.3g} s^-2)", "a higher target height")
    )


def _linear(problem: CaptureProblem, lo: np.ndarray, hi: np.ndarray, context: Context) -> Diagnosis:
    n = problem.nb_steps
    reach_lo, reach_hi = float(lo[:n].sum()), float(hi[:n].sum())
    reason = (
        f"no stiffness profile in [{problem.lambda_min:.4g}, {problem.lambda_max:.4g}] s^-2 links the target "
        f"height to the omega range: omega_i^2 must lie in [{lo[n]:.4g}, {hi[n]:.4g}] s^-2 but the profiles "
        f"reach [{reach_lo:.4g}, {reach_hi:.4g}]"
    )
    hints = ["wider stiffness bounds", *_common_hints(context)[1:]]
    return Diagnosis(SolutionStatus.LINEAR_INFEASIBLE, reason, tuple(hints))


def _boundedness(
    problem: CaptureProblem, code: int, phi_min: np.ndarray, phi_max: np.ndarray, context: Context
) -> Diagnosis:
    status = SolutionStatus.BOUNDEDNESS_INFEASIBLE
    state = f"z_bar = {problem.init_zbar:.3f} m, z_bar rate = {problem.init_zbar_deriv:+.3f} m/s"
    if code == Code.NEEDS_MORE_STIFFNESS:
        h = problem.boundedness(phi_max)
        reason = (
            f"the boundedness condition (44) cannot be met: even the stiffest admissible profile leaves "
            f"h = {h:.3g} s > 0, the CoM is too low or falling too fast for lambda_max ({state})"
        )
        hints = [f"a larger lambda_max (now {problem.lambda_max:.4g} s^-2)", *_common_hints(context)[1:]]
        hints.append("a lower target height")
    else:
        h = problem.boundedness(phi_min)
        reason = (
            f"the boundedness condition (44) cannot be met: even the softest admissible profile leaves "
            f"h = {h:.3g} s < 0, the CoM is too high or rising too fast for lambda_min ({state})"
        )
        hints = [f"a smaller lambda_min (now {problem.lambda_min:.4g} s^-2)", *_common_hints(context)[1:]]
        hints.append("a higher target height")
    if context.cop_gain is not None and not context.adaptive:
        hints.append("cop_gain='adaptive' (changes the omega range)")
    return Diagnosis(status, reason, tuple(hints))


__all__ = ["Context", "Diagnosis", "diagnose"]
