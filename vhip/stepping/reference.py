r"""Multi-start IPOPT reference of the one-step problem (CasADi, extra ``ipopt``), for the tests.

The joint problem in :math:`(\varphi_1, \dots, \varphi_N, \beta)`
(:mod:`vhip.stepping.model`): rows (35)-(36), the stance rows
:math:`(\mathbf{b} - A\mathbf{c})\omega_i - \mathbf{b}\beta \geq A\dot{\mathbf{c}}`
with :math:`\omega_i = \sqrt{\varphi_N}`, :math:`0 \leq \beta \leq
\omega_i`, and :math:`\tilde{h} = h(\varphi) + \Delta_h \beta / g = 0`. The
step time (Appendix B) is smooth once the switch segment :math:`m`
(:math:`\varphi_m \leq \beta^2 \leq \varphi_{m+1}`) is fixed, so each start
fixes one segment; starts cover every segment with random stiffness
profiles. IPOPT is local: the best of the starts is a lower bound of the
latest step time and an upper bound of the minimum cost.

This is a second transcription of the equations (as :mod:`vhip.solvers.ipopt`
is for Problem 2), kept independent on purpose. Thread-safe: it holds
:data:`vhip.solvers.ipopt.CASADI_LOCK` (CasADi is not), so calls from several
threads run one at a time.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._optional import require
from ..model.constants import DEFAULT_GRAVITY
from ..model.contact import Contact
from ..solvers.ipopt import holding_casadi_lock

OPTIONS: dict[str, Any] = {
    "print_time": False,
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-12,
    "ipopt.constr_viol_tol": 1e-12,
    "ipopt.max_iter": 3000,
}


class ReferenceResult(NamedTuple):
    """Best point of the multi-start reference."""

    found: bool
    value: float
    """Latest step time [s] (``objective="latest"``) or minimum cost (32) [s^-4]."""
    step_time: float
    """Step time of the best point [s]."""
    cost: float
    """Cost (32) of the best point [s^-4]."""
    phi: np.ndarray | None


def _data(stance: Contact, target: Contact, com: ArrayLike, comd: ArrayLike) -> dict[str, Any]:
    c = np.asarray(com, dtype=float)
    v = np.asarray(comd, dtype=float)
    rf = target.position
    verts = stance.world_vertices[:, :2]
    edges = np.roll(verts, -1, axis=0) - verts
    A = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
    A /= np.linalg.norm(A, axis=1)[:, None]
    b = np.einsum("ij,ij->i", A, verts - rf[:2])
    n = stance.normal
    zbar = float((c - stance.position) @ n / n[2])
    zbar_d = float(v @ n / n[2])
    dh = float((rf - stance.position) @ n / n[2])
    return {"A": A, "b": b, "c": c[:2] - rf[:2], "v": v[:2], "zbar": zbar, "zbar_d": zbar_d, "dh": dh}


@holding_casadi_lock
def solve_reference(
    stance: Contact,
    target: Contact,
    com: ArrayLike,
    comd: ArrayLike,
    *,
    target_height: float,
    lambda_min: float,
    lambda_max: float,
    min_step_time: float = 0.0,
    objective: str = "latest",
    nb_steps: int = 10,
    gravity: float = DEFAULT_GRAVITY,
    starts: int = 6,
    seed: int = 0,
) -> ReferenceResult:
    """Multi-start IPOPT on the one-step problem.

    Args:
        objective: ``"latest"`` maximises the step time; ``"cost"`` minimises
            the cost (32) subject to a step time of at least ``min_step_time``.
        starts: Random starts per switch segment.

    Returns:
        The best of the starts (``found=False`` when none converged).
    """
    ca = require("casadi")
    d = _data(stance, target, com, comd)
    g = gravity
    N = nb_steps
    s = np.arange(N + 1) / N
    D = s[1:] ** 2 - s[:-1] ** 2
    rng = np.random.default_rng(seed)
    best: ReferenceResult | None = None
    segments = range(N) if (objective == "latest" or min_step_time > 0.0) else [None]
    for m in segments:
        phi = ca.MX.sym("phi", N)
        beta = ca.MX.sym("beta")
        P = ca.vertcat(0, phi)
        q = ca.sqrt(P)
        lam = [(P[j + 1] - P[j]) / D[j] for j in range(N)]
        omega = q[N]
        h = sum(D[j] / (q[j] + q[j + 1]) for j in range(N)) - (d["zbar"] * omega + d["zbar_d"]) / g
        h = h + d["dh"] * beta / g
        cost = sum((lam[j] - lam[j - 1]) ** 2 for j in range(1, N))
        cons = [h, P[1]]
        lbg = [0.0, D[0] * g / target_height]
        ubg = [0.0, D[0] * g / target_height]
        cons += lam[1:]
        lbg += [lambda_min] * (N - 1)
        ubg += [lambda_max] * (N - 1)
        cons += [P[N]]
        lbg += [lambda_min]
        ubg += [lambda_max]
        for r in range(len(d["b"])):
            a = d["A"][r]
            cons.append((d["b"][r] - a @ d["c"]) * omega - d["b"][r] * beta - a @ d["v"])
            lbg.append(0.0)
            ubg.append(math.inf)
        cons.append(omega - beta)
        lbg.append(0.0)
        ubg.append(math.inf)
        t_sw = None
        if m is not None:
            cons += [beta**2 - P[m], P[m + 1] - beta**2]
            lbg += [0.0, 0.0]
            ubg += [math.inf, math.inf]
            t_sw = 0
            for j in range(m + 1, N):
                w = ca.sqrt(lam[j])
                t_sw += ca.log((q[j + 1] + w * s[j + 1]) / (q[j] + w * s[j])) / w
            w = ca.sqrt(lam[m])
            s_sw = ca.sqrt(s[m] ** 2 + (beta**2 - P[m]) / lam[m])
            t_sw += ca.log((q[m + 1] + w * s[m + 1]) / (beta + w * s_sw)) / w
            if objective == "cost" and min_step_time > 0.0:
                cons.append(t_sw)
                lbg.append(min_step_time)
                ubg.append(math.inf)
        f = -t_sw if objective == "latest" else cost
        x = ca.vertcat(phi, beta)
        solver = ca.nlpsol("S", "ipopt", {"x": x, "f": f, "g": ca.vertcat(*cons)}, OPTIONS)
        evaluate = ca.Function("F", [x], [t_sw if t_sw is not None else 0.0, cost])
        for _ in range(starts):
            lams = rng.uniform(lambda_min, lambda_max, N)
            lams[0] = g / target_height
            P0 = np.concatenate([[0.0], np.cumsum(lams * D)])
            if m is None:
                b0 = rng.uniform(0.0, 1.0) * math.sqrt(P0[N])
            else:
                b0 = math.sqrt(P0[m] + rng.uniform() * (P0[m + 1] - P0[m]))
            res = solver(
                x0=np.concatenate([P0[1:], [b0]]),
                lbg=lbg,
                ubg=ubg,
                lbx=[1e-9] * N + [0.0],
                ubx=[math.inf] * (N + 1),
            )
            if solver.stats()["return_status"] not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
                continue
            xs = np.array(res["x"]).ravel()
            t_val, c_val = (float(a) for a in evaluate(xs))
            value = t_val if objective == "latest" else c_val
            better = best is None or (value > best.value if objective == "latest" else value < best.value)
            if better:
                best = ReferenceResult(True, value, t_val, c_val, np.concatenate([[0.0], xs[:N]]))
    return best if best is not None else ReferenceResult(False, math.nan, math.nan, math.nan, None)


__all__ = ["OPTIONS", "ReferenceResult", "solve_reference"]
