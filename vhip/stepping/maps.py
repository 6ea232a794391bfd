r"""Foothold maps: from which footholds of a grid is the current state one-step capturable?

A :class:`FootholdGrid` is a regular grid of landing contacts of one shape
and orientation on a plane; :func:`foothold_map` runs the compiled batched
verdict (:func:`vhip.stepping.capturable.codes_for`, over the cores) on every foothold at once.
The landing polygons only matter for the overlap with the stance foot,
tested for the whole grid with the Minkowski difference of the two polygons,
so no :class:`vhip.Contact` is built per cell. ``vhip.viz.step_plots`` draws
the map.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _validation as check
from .._jit import ensure_compiled
from ..exceptions import ProblemError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..problem.status import Code
from ..solvers.dedicated.kernel import MAX_ITERATIONS
from .capturable import StepSetup, codes_for, setup
from .heights import PlanBounds, plan_bounds, plan_excess
from .model import PAIR_DTYPE, check_point_margin, check_stance, cop_vertices, horizontal_vertices
from .plan_kernel import StepKernelResult, plan_pair
from .step_plan import limit_status

OVERLAP = -100
"""Code of a grid foothold that overlaps the stance foot (not a step)."""


@dataclass(frozen=True)
class FootholdGrid:
    """A regular grid of landing contacts (x by y) of one shape and orientation on a plane.

    Attributes:
        x, y: Grid coordinates of the contact points [m] (1-D, increasing).
        z: Height of the contact points [m].
        half_sizes: Half-length and half-width of each foot [m].
        rpy: Roll, pitch, yaw of each foot [rad] (the plane's tilt).
    """

    x: ArrayLike
    y: ArrayLike
    z: float = 0.0
    half_sizes: Sequence[float] = (0.12, 0.06)
    rpy: Sequence[float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("x", "y"):
            values = check.array(name, getattr(self, name), (None,))
            if values.size == 0:
                raise ProblemError(name, [], "needs at least one grid coordinate [m]")
            values.setflags(write=False)
            object.__setattr__(self, name, values)
        object.__setattr__(self, "z", check.real("z", self.z, unit="m"))
        self.template()  # validates half_sizes and rpy

    @property
    def shape(self) -> tuple[int, int]:
        """``(len(y), len(x))``: the shape of the map arrays."""
        return (len(self.y), len(self.x))  # type: ignore[arg-type]

    def template(self, position: ArrayLike = (0.0, 0.0, 0.0)) -> Contact:
        """The grid's foothold at ``position``."""
        return Contact.from_rpy(position, self.rpy, half_sizes=self.half_sizes)

    def points(self) -> NDArray[np.float64]:
        """Contact points (ny * nx x 3), row-major in y then x [m]."""
        xx, yy = np.meshgrid(self.x, self.y)
        return np.stack([xx.ravel(), yy.ravel(), np.full(xx.size, self.z)], axis=1)

    def contacts(self) -> list[Contact]:
        """The footholds as :class:`vhip.Contact` objects (for :func:`vhip.stepping.plan.plan_step`)."""
        return [self.template(p) for p in self.points()]


@dataclass(frozen=True)
class FootholdMap:
    """Verdicts over a :class:`FootholdGrid`.

    Attributes:
        grid: The grid.
        capturable: Boolean array of :attr:`FootholdGrid.shape`.
        codes: Verdict codes (-1 capturable, :data:`OVERLAP` for footholds overlapping the stance foot).
        latest: Latest step time [s] when a minimum swing time was given (else -1); with
            ``full_search=False`` only a step time >= ``min_step_time`` where capturable, and
            where not, an upper bound of it (below ``min_step_time``).
        full_search: Whether ``latest`` comes from the full search.
        min_step_time: The minimum swing time [s].
        elapsed: Wall time of the batched verdicts [s].
        within_limits: With robot limits (``max_height``, ``min_height``, ``max_leg_length``,
            ``friction`` of :func:`foothold_map`): where the foothold is capturable and the plan
            :func:`vhip.stepping.plan_step` makes to it keeps them (None without limits).
        limits_elapsed: Wall time of those plans and their checks [s] (0 without limits).
    """

    grid: FootholdGrid
    capturable: NDArray[np.bool_]
    codes: NDArray[np.int64]
    latest: NDArray[np.float64]
    min_step_time: float
    elapsed: float
    full_search: bool = True
    within_limits: NDArray[np.bool_] | None = None
    limits_elapsed: float = 0.0

    @property
    def rate(self) -> float:
        """Footholds decided per second."""
        return self.codes.size / self.elapsed if self.elapsed > 0.0 else float("inf")


def _overlapping(stance: Contact, grid: FootholdGrid, points: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Whether each grid foothold's polygon overlaps the stance polygon (Minkowski difference test)."""
    from scipy.spatial import ConvexHull

    s = horizontal_vertices(stance)
    f = horizontal_vertices(grid.template())
    diff = (s[:, None, :] - f[None, :, :]).reshape(-1, 2)
    hull = ConvexHull(diff)
    A = hull.equations[:, :2]
    b = -hull.equations[:, 2]
    return np.all(points[:, :2] @ A.T < b[None, :] - 1e-9, axis=1)


def foothold_map(
    stance: Contact,
    grid: FootholdGrid,
    com: ArrayLike,
    comd: ArrayLike,
    *,
    target_height: float,
    lambda_min: float,
    lambda_max: float,
    min_step_time: float = 0.0,
    nb_steps: int = 10,
    gravity: float = DEFAULT_GRAVITY,
    full_search: bool = True,
    cop_margin: float = 0.0,
    max_height: float | None = None,
    min_height: float | None = None,
    max_leg_length: float | None = None,
    friction: float | None = None,
) -> FootholdMap:
    """One-step capturability of a state from every foothold of ``grid`` (batched compiled verdicts).

    ``full_search`` (with ``min_step_time > 0``): True also finds each capturable foothold's
    latest step time (:attr:`FootholdMap.latest`, drawn by the map figure); False stops each
    verdict at the first plan that steps late enough, or at the proof that none does
    (:mod:`vhip.stepping.bound`): the same verdicts, much faster, and ``latest`` then only a step
    time >= ``min_step_time``, or an upper bound below it. ``cop_margin`` [m]: as in
    :func:`vhip.stepping.plan_step` (the takeoff CoP keeps it to the stance polygon's edges).

    Robot limits (``max_height``, ``min_height``, ``max_leg_length``, ``friction``, as in
    :func:`vhip.stepping.plan_step`): the verdicts do not know them, so each capturable foothold
    is also planned and its plan checked (:attr:`FootholdMap.within_limits`). That costs a plan per
    capturable foothold: about 70 us each (the plan and its check) without a swing-time limit, up
    to 2 ms where the limit binds.

    Raises:
        ProblemError: Bad parameters or grid (naming the field).
        StateError: A CoM state that is not two finite 3-vectors.
    """
    check_stance(stance)
    full = check.boolean("full_search", full_search)
    if not isinstance(grid, FootholdGrid):
        raise ProblemError("grid", grid, "must be a vhip.stepping.maps.FootholdGrid")
    data = setup(target_height, lambda_min, lambda_max, min_step_time, nb_steps, gravity, cop_margin)
    check_point_margin(grid.template(), data.cop_margin, "the grid's footholds")
    cop_vertices(stance, data.cop_margin)  # raises if the margin empties the stance polygon
    bounds = plan_bounds(data, stance, min_height, max_height, max_leg_length, friction)
    c = check.vector3("com", com)[None, :]
    v = check.vector3("comd", comd)[None, :]
    points = grid.points()
    overlap = _overlapping(stance, grid, points)
    pairs = np.zeros(len(points), PAIR_DTYPE)
    pairs["landing"] = points
    pairs["stance_point"] = stance.position
    pairs["stance_normal"] = stance.normal
    # Eq. (7) for every landing point at once (vhip.model.frame.height_above_surface, vectorised)
    pairs["height_change"] = (points - stance.position) @ stance.normal / stance.normal[2]
    pairs.setflags(write=False)
    ensure_compiled("stepping")  # before the clock: a first call may compile
    start = time.perf_counter()
    codes, latest = codes_for(stance, pairs, c, v, data, full)
    elapsed = time.perf_counter() - start
    codes = codes.reshape(grid.shape)
    codes[overlap.reshape(grid.shape)] = OVERLAP
    within, limits_elapsed = None, 0.0
    if bounds is not None:
        start = time.perf_counter()
        within = _within_limits(
            stance, grid, points, pairs, codes.reshape(-1) == -1, c[0], v[0], data, bounds
        )
        within = within.reshape(grid.shape)
        limits_elapsed = time.perf_counter() - start
    return FootholdMap(
        grid=grid,
        capturable=codes == -1,
        codes=codes,
        latest=latest.reshape(grid.shape),
        min_step_time=data.min_step_time,
        elapsed=elapsed,
        full_search=full,
        within_limits=within,
        limits_elapsed=limits_elapsed,
    )


class _Foothold(NamedTuple):
    """What :func:`vhip.stepping.heights.plan_excess` reads of a landing contact."""

    position: NDArray[np.float64]
    normal: NDArray[np.float64]


def _within_limits(
    stance: Contact,
    grid: FootholdGrid,
    points: NDArray[np.float64],
    pairs: NDArray[Any],
    capturable: NDArray[np.bool_],
    com: NDArray[np.float64],
    comd: NDArray[np.float64],
    data: StepSetup,
    bounds: PlanBounds,
) -> NDArray[np.bool_]:
    """Whether each capturable foothold's plan (:func:`vhip.stepping.plan_step`'s) keeps ``bounds``."""
    limits = data.limits
    n = limits.nb_steps
    verts = cop_vertices(stance, data.cop_margin)
    out = np.empty(2 * n + 1)
    within = np.zeros(len(points), dtype=bool)
    normal = grid.template().normal  # one plane for the whole grid
    for i in np.flatnonzero(capturable):
        res = StepKernelResult._make(
            plan_pair(
                com, comd, verts, len(verts), pairs[i : i + 1], limits.record, limits.grid,
                data.min_step_time, MAX_ITERATIONS, False, 0.0, out,
            )
        )  # fmt: skip
        if res.code in (Code.OPTIMAL, Code.FEASIBLE):
            ex = plan_excess(com, comd, out, res, stance, _Foothold(points[i], normal), limits, bounds)
            within[i] = limit_status(ex) is None
    return within


__all__ = ["OVERLAP", "FootholdGrid", "FootholdMap", "foothold_map"]
