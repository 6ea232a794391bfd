"""What a closed-loop run records: time series, pushes, and its metrics."""

from __future__ import annotations

import json
import math
import os
import warnings
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _validation as check
from ..exceptions import ProblemError, RenderError
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from .cycle import integrate_cycle
from .push import Push


def distance_to_rest_segment(rel: NDArray[np.float64], heights: tuple[float, float]) -> NDArray[np.float64]:
    """Distance [m] of CoM positions relative to the contact point (n x 3, or 3) to the rest segment.

    The rest points are the vertical segment above the contact point between
    the target heights (a single point for a fixed height).
    """
    rel = np.asarray(rel, dtype=float)
    gap = rel[..., 2] - np.clip(rel[..., 2], heights[0], heights[1])
    return np.sqrt(rel[..., 0] ** 2 + rel[..., 1] ** 2 + gap**2)


def is_at_rest(
    rel: NDArray[np.float64],
    comd: NDArray[np.float64],
    heights: tuple[float, float],
    tolerance: float,
    speed: float,
) -> NDArray[np.bool_]:
    """Rest test of runs: within ``tolerance`` [m] of the rest segment and slower than ``speed`` [m/s]."""
    return (distance_to_rest_segment(rel, heights) <= tolerance) & (np.linalg.norm(comd, axis=-1) <= speed)


class RunMetrics(Mapping[str, Any]):
    """Summary metrics of a run: a read-only mapping (JSON-friendly) with attribute access.

    Keys: ``came_to_rest``, ``time_to_rest`` [s], ``first_time_at_rest`` [s],
    ``rest_tolerance`` [m], ``rest_speed`` [m/s], ``cycles``, ``height_min``,
    ``height_max``, ``height_variation`` [m], ``cop_margin`` [m] (None
    without cycles), ``lambda_applied_min``, ``lambda_applied_max`` [s^-2]
    (None without cycles), ``lambda_within_bounds``, ``solve_time_median``,
    ``solve_time_mean`` [s] (None without solves), ``failure``, and with a
    mass ``peak_force`` [N] and ``peak_friction`` (largest tangential over
    normal force).
    """

    def __init__(self, values: dict[str, Any]) -> None:
        self._values = values

    def __getitem__(self, key: str) -> Any:
        return self._values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __getattr__(self, name: str) -> Any:
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(name) from None

    def __call__(self) -> dict[str, Any]:
        """Deprecated: ``result.metrics`` is a property now; calling it returns a plain dict."""
        warnings.warn(
            "SimulationResult.metrics is a property: use result.metrics (not result.metrics())",
            DeprecationWarning,
            stacklevel=2,
        )
        return dict(self._values)

    def __repr__(self) -> str:
        return f"RunMetrics({self._values!r})"


@dataclass(repr=False)
class SimulationResult:
    """Time series and metrics of a closed-loop run.

    Time series have one row per control cycle (states at its start, controls
    applied over it); ``com`` and ``comd`` have one more row, the final state.

    Attributes:
        t: Cycle start times [s].
        com: CoM positions [m].
        comd: CoM velocities [m/s] (after any push at the cycle's start).
        cop: CoPs [m] (world frame).
        lambda_i: Stiffness applied in each cycle [s^-2].
        omega_i: Initial damping of each cycle's plan [s^-1].
        solve_time: Solver wall time per cycle [s] (0 at rest).
        status: Controls' status per cycle (``"rest"`` at rest).
        rest_point: CoM rest point above the final contact point [m].
        rest_tolerance: Distance to the rest point counted as rest [m].
        dt: Control period [s].
        contact: The contact of the first cycle (see ``contacts``).
        contacts: Every contact used, in order; ``contact_index[k]`` is cycle k's.
        contact_index: Index in ``contacts`` of each cycle's contact.
        pushes: The pushes applied.
        lambda_bounds: Stiffness bounds of the controller [s^-2].
        failure: Why the run stopped early (None if it did not).
        wall_time: Wall time of the run [s].
        rest_speed: Largest speed counted as rest [m/s].
        rest_heights: Target height range above the final contact point [m].
        mass: Controller's mass [kg] (None without).
        touchdowns: Support switches within a cycle (from each :class:`vhip.control.Touchdown`):
            tuples ``(time [s] from the start of the run, index in contacts of the landing contact,
            CoP after it [m])``, in order.
    """

    t: NDArray[np.float64]
    com: NDArray[np.float64]
    comd: NDArray[np.float64]
    cop: NDArray[np.float64]
    lambda_i: NDArray[np.float64]
    omega_i: NDArray[np.float64]
    solve_time: NDArray[np.float64]
    status: list[str]
    rest_point: NDArray[np.float64]
    rest_tolerance: float
    dt: float
    contact: Contact
    contacts: list[Contact] = field(default_factory=list)
    contact_index: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    pushes: list[Push] = field(default_factory=list)
    lambda_bounds: tuple[float, float] = (0.0, math.inf)
    failure: str | None = None
    wall_time: float = 0.0
    rest_speed: float = math.inf
    rest_heights: tuple[float, float] = (0.0, 0.0)
    mass: float | None = None
    gravity: float = DEFAULT_GRAVITY
    touchdowns: list[tuple[float, int, NDArray[np.float64]]] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.contacts:
            self.contacts = [self.contact]
        if len(self.contact_index) != len(self.t):
            self.contact_index = np.zeros(len(self.t), dtype=np.int64)

    @property
    def support_switch_times(self) -> NDArray[np.float64]:
        """Times [s] at which the support changed: within a cycle at a touchdown, else at a cycle's start.

        A run whose first cycle is already on another contact than :attr:`contact` (a step at once)
        switched at its start time.
        """
        within = [time for time, _index, _cop in self.touchdowns]
        changes = list(np.nonzero(np.diff(self.contact_index) != 0)[0] + 1)
        if len(self.contact_index) and self.contacts[int(self.contact_index[0])] is not self.contact:
            changes.insert(0, 0)
        at_start = [
            float(self.t[k])
            for k in changes
            if k == 0 or not any(self.t[k - 1] < time <= self.t[k] + 1e-9 for time in within)
        ]
        return np.array(sorted(within + at_start))

    def cycle_segments(self, k: int) -> list[tuple[float, NDArray[np.float64]]]:
        """CoPs of cycle ``k``: ``(start [s] after the cycle's start, CoP [m])``, two with a touchdown."""
        start = float(self.t[k])
        segments = [(0.0, self.cop[k])]
        for time, _index, cop in self.touchdowns:
            if start < time < start + self.dt:
                segments.append((time - start, np.asarray(cop)))
        return segments

    def states_at(
        self, times: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """CoM [m], CoP [m] and stiffness [s^-2] at arbitrary times [s] (exact, from each cycle's start).

        Pushes and touchdowns within a cycle are applied at their times. Times outside the run
        are clipped to its cycles. Returns arrays of shapes (n, 3), (n, 3) and (n,).

        Raises:
            ProblemError: Times that are not finite numbers, or a run without a cycle.
        """
        times = check.array("times", times, (None,) * np.ndim(times)).reshape(-1)
        if len(self.t) == 0:
            raise ProblemError("times", times.tolist()[:8], "the run has no control cycle")
        coms = np.empty((len(times), 3))
        cops = np.empty((len(times), 3))
        lambdas = np.empty(len(times))
        for n, t in enumerate(times):
            i = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 1))
            t0 = float(self.t[i])
            tau = float(np.clip(t - t0, 0.0, self.dt))
            lam = float(self.lambda_i[i])
            pushes = [(p.time - t0, p.delta_velocity) for p in self.pushes if t0 < p.time < t0 + self.dt]
            coms[n], _, cops[n] = integrate_cycle(
                self.com[i], self.comd[i], self.cycle_segments(i), lam, pushes, tau, self.gravity
            )
            lambdas[n] = lam
        return coms, cops, lambdas

    def __repr__(self) -> str:
        m = self.metrics
        state = (
            "came to rest" if m["came_to_rest"] else f"did not come to rest ({self.failure or 'time out'})"
        )
        return f"SimulationResult({len(self.t)} cycles of {self.dt:g} s, {state})"

    # Deprecated names -------------------------------------------------------

    @property
    def lambda_(self) -> NDArray[np.float64]:
        """Deprecated name of :attr:`lambda_i`."""
        warnings.warn(
            "SimulationResult.lambda_ is deprecated: use lambda_i", DeprecationWarning, stacklevel=2
        )
        return self.lambda_i

    @property
    def omega(self) -> NDArray[np.float64]:
        """Deprecated name of :attr:`omega_i`."""
        warnings.warn("SimulationResult.omega is deprecated: use omega_i", DeprecationWarning, stacklevel=2)
        return self.omega_i

    # Derived quantities -----------------------------------------------------

    @property
    def final_contact(self) -> Contact:
        """The contact of the last cycle, or the one its foot landed on (the one the CoM should rest on)."""
        if self.touchdowns and len(self.t) and self.touchdowns[-1][0] > self.t[-1]:
            return self.contacts[self.touchdowns[-1][1]]
        return self.contacts[int(self.contact_index[-1])] if len(self.contact_index) else self.contact

    @property
    def final_time(self) -> float:
        """Time of the final state [s]."""
        return float(self.t[-1] + self.dt) if len(self.t) else 0.0

    @property
    def distance_to_rest(self) -> NDArray[np.float64]:
        """Distance of each state (including the final one) to the rest point [m].

        With a target height range the rest points form a vertical segment
        above the contact point, and this is the distance to that segment.
        """
        return distance_to_rest_segment(self.com - self.final_contact.position, self.rest_heights)

    def _at_rest(self) -> NDArray[np.bool_]:
        rel = self.com - self.final_contact.position
        return is_at_rest(rel, self.comd, self.rest_heights, self.rest_tolerance, self.rest_speed)

    @property
    def time_to_rest(self) -> float | None:
        """First time [s] after which the CoM stays at rest (near its rest point, slow)."""
        if self.failure is not None:
            return None
        far = np.nonzero(~self._at_rest())[0]
        times = np.append(self.t, self.final_time)
        if len(far) == 0:
            return 0.0
        last = far[-1]
        return None if last == len(times) - 1 else float(times[last + 1])

    @property
    def first_time_at_rest(self) -> float | None:
        """First time [s] the CoM was at rest, even if the run did not stay there (None if never)."""
        near = np.nonzero(self._at_rest())[0]
        times = np.append(self.t, self.final_time)
        return float(times[near[0]]) if len(near) else None

    @property
    def came_to_rest(self) -> bool:
        """Whether the run ended at rest without failure."""
        return self.time_to_rest is not None

    @property
    def height_range(self) -> tuple[float, float]:
        """Smallest and largest CoM height above the contact point [m] (per cycle's contact)."""
        heights = self.com[:, 2] - self._contact_heights()
        return float(heights.min()), float(heights.max())

    def _contact_heights(self) -> NDArray[np.float64]:
        base = np.array([c.position[2] for c in self.contacts])
        index = np.append(self.contact_index, self.contact_index[-1] if len(self.contact_index) else 0)
        return base[index]

    @property
    def cop_margins(self) -> NDArray[np.float64]:
        """Distance of each cycle's CoP to its contact polygon's edges [m] (negative if outside)."""
        out = np.empty(len(self.cop))
        for k, (cop, i) in enumerate(zip(self.cop, self.contact_index, strict=True)):
            out[k] = self.contacts[int(i)].margin(cop)
        return out

    @property
    def cop_margin(self) -> float | None:
        """Smallest distance of the CoPs to the polygon's edges [m] (None without cycles)."""
        return float(np.min(self.cop_margins)) if len(self.cop) else None

    @property
    def lambda_range(self) -> tuple[float, float] | None:
        """Smallest and largest stiffness applied [s^-2] (None without cycles)."""
        if len(self.lambda_i) == 0:
            return None
        return float(self.lambda_i.min()), float(self.lambda_i.max())

    @property
    def contact_forces(self) -> NDArray[np.float64] | None:
        """Contact force of each cycle at its start, m lambda (c - r) [N] (None without a mass)."""
        if self.mass is None:
            return None
        return self.mass * self.lambda_i[:, None] * (self.com[:-1] - self.cop)

    @property
    def friction_ratios(self) -> NDArray[np.float64]:
        """Tangential over normal component of c - r at each cycle's start (the friction it needs)."""
        out = np.empty(len(self.cop))
        for k, (cop, i) in enumerate(zip(self.cop, self.contact_index, strict=True)):
            n = self.contacts[int(i)].normal
            f = self.com[k] - cop
            normal = float(f @ n)
            tangential = math.sqrt(max(float(f @ f) - normal * normal, 0.0))
            out[k] = tangential / normal if normal > 0 else math.inf
        return out

    @property
    def metrics(self) -> RunMetrics:
        """Summary metrics (see :class:`RunMetrics`)."""
        z_lo, z_hi = self.height_range
        lam = self.lambda_range
        solved = self.solve_time[self.solve_time > 0]
        values: dict[str, Any] = {
            "came_to_rest": self.came_to_rest,
            "time_to_rest": self.time_to_rest,
            "first_time_at_rest": self.first_time_at_rest,
            "rest_tolerance": self.rest_tolerance,
            "rest_speed": self.rest_speed,
            "cycles": len(self.t),
            "height_min": z_lo,
            "height_max": z_hi,
            "height_variation": z_hi - z_lo,
            "cop_margin": self.cop_margin,
            "lambda_applied_min": None if lam is None else lam[0],
            "lambda_applied_max": None if lam is None else lam[1],
            "lambda_within_bounds": bool(
                lam is None
                or (
                    lam[0] >= self.lambda_bounds[0] * (1 - 1e-9)
                    and lam[1] <= self.lambda_bounds[1] * (1 + 1e-9)
                )
            ),
            "solve_time_median": float(np.median(solved)) if len(solved) else None,
            "solve_time_mean": float(np.mean(solved)) if len(solved) else None,
            "peak_friction": float(np.max(self.friction_ratios)) if len(self.cop) else None,
            "failure": self.failure,
        }
        forces = self.contact_forces
        values["peak_force"] = (
            float(np.max(np.linalg.norm(forces, axis=1))) if forces is not None and len(forces) else None
        )
        return RunMetrics(values)

    def to_dict(self, settings: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Time series, contacts, pushes and metrics as a JSON-friendly dict.

        ``"touchdowns"`` lists the support switches within a cycle (:class:`vhip.control.Touchdown`);
        ``"support_switch_times"`` has every one, those at a cycle boundary too.

        Args:
            settings: What the run was made with (a controller's limits, a command's options), kept
                as ``"settings"`` (JSON values only); None: no such entry.

        Raises:
            ProblemError: ``settings`` that is not a mapping with string keys, or holds a value JSON
                cannot write (or a non-finite number).
        """
        data = self._series()
        if settings is not None:
            data["settings"] = _settings(settings)
        return data

    def _series(self) -> dict[str, Any]:
        return {
            "dt": self.dt,
            "t": self.t.tolist(),
            "com": self.com.tolist(),
            "comd": self.comd.tolist(),
            "cop": self.cop.tolist(),
            "lambda_i": self.lambda_i.tolist(),
            "omega_i": self.omega_i.tolist(),
            "solve_time": self.solve_time.tolist(),
            "status": self.status,
            "rest_point": self.rest_point.tolist(),
            "contact": {
                "position": self.contact.position.tolist(),
                "rotation": self.contact.rotation.tolist(),
                "vertices": self.contact.vertices.tolist(),
            },
            "contacts": [
                {
                    "position": c.position.tolist(),
                    "rotation": c.rotation.tolist(),
                    "vertices": c.vertices.tolist(),
                }
                for c in self.contacts
            ],
            "contact_index": self.contact_index.tolist(),
            "touchdowns": [
                {"time": t, "contact_index": i, "cop": np.asarray(cop).tolist()}
                for t, i, cop in self.touchdowns
            ],
            "support_switch_times": self.support_switch_times.tolist(),
            "pushes": [{"time": p.time, "delta_velocity": list(p.delta_velocity)} for p in self.pushes],
            "metrics": dict(self.metrics),
        }

    def save_json(self, path: str | os.PathLike[str], settings: Mapping[str, Any] | None = None) -> str:
        """Write :meth:`to_dict` to a JSON file; returns the path as a ``str``.

        Args:
            settings: As :meth:`to_dict` (checked before anything is written).
            path: A ``str`` or ``os.PathLike`` (any suffix). ``None``, numbers
                (an integer is never taken as a file descriptor), ``bytes``,
                an empty path, a NUL character, an existing folder, a missing
                folder or a location that cannot be written are rejected
                before anything is written (:func:`vhip._validation.output_path`).

        Raises:
            RenderError: The path is not a path, or the file cannot be written
                (output files always raise RenderError, JSON included).
        """
        text = check.output_path("path", path)
        data = self.to_dict(settings)
        try:
            with open(text, "w", encoding="utf-8") as handle:
                json.dump(data, handle, indent=1)
        except OSError as exc:
            raise RenderError(f"cannot write {text!r}: {exc.strerror or exc}") from None
        return text


def _settings(settings: Any) -> dict[str, Any]:
    """A checked copy of a run's settings (string keys, finite JSON values)."""
    if not isinstance(settings, Mapping) or not all(isinstance(k, str) for k in settings):
        raise ProblemError("settings", repr(settings)[:80], "must be a mapping with string keys")
    copy = dict(settings)
    try:
        json.dumps(copy, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise ProblemError(
            "settings", repr(settings)[:80], f"must hold finite JSON values only ({exc})"
        ) from None
    return copy


__all__ = ["RunMetrics", "SimulationResult", "distance_to_rest_segment", "is_at_rest"]
