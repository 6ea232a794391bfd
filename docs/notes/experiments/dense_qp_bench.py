"""The SQP's subproblem solvers on random problems of its size: median time [us] per solve.

200 random strictly convex QPs with 10 variables, one equality row, three inequality rows and
bounds on every variable (the shape of vhip.stepping.late_cost's subproblems), solved by
vhip.solvers.box_qp.box_dual_qp (bounds apart) and by vhip.solvers.dense_qp.dual_qp (the bounds as
20 more rows), each 200 times inside a compiled loop. Both must give the same solutions. Run it from
two checkouts one after the other to compare them:

    PYTHONPATH=<checkout> python docs/notes/experiments/dense_qp_bench.py
"""

from __future__ import annotations

import time

import numba
import numpy as np

from vhip.solvers.dense_qp import dual_qp

try:
    from vhip.solvers.box_qp import box_dual_qp
except ImportError:  # a checkout from before box_qp
    box_dual_qp = None


def problems(count: int = 200, n: int = 10, seed: int = 0) -> list:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        a = rng.normal(size=(n, n))
        B = a @ a.T + 0.5 * np.eye(n)
        g = 3.0 * rng.normal(size=n)
        C = rng.normal(size=(4, n))
        b = np.array([rng.normal(), -abs(rng.normal()), -1.0, -1.0])
        out.append((B, g, C, b, -rng.uniform(0.0, 1.0, n), rng.uniform(0.0, 1.0, n)))
    return out


@numba.njit
def _general(B, g, C, b, x, mu, repeat):
    ok = False
    for _ in range(repeat):
        ok = dual_qp(B, g, C, b, 1, x, mu)
    return ok


def main() -> None:
    general, box, same = [], [], 0
    if box_dual_qp is not None:

        @numba.njit
        def _box(B, g, C, b, lower, upper, x, mu, repeat):
            ok = False
            for _ in range(repeat):
                ok = box_dual_qp(B, g, C, b, 1, lower, upper, x, mu)
            return ok

    for B, g, C, b, lower, upper in problems():
        n = len(g)
        Cf = np.vstack([C, np.eye(n), -np.eye(n)])
        bf = np.concatenate([b, lower, -upper])
        x1, mu1 = np.empty(n), np.empty(len(bf))
        ok1 = _general(B, g, Cf, bf, x1, mu1, 1)
        start = time.perf_counter()
        _general(B, g, Cf, bf, x1, mu1, 200)
        general.append((time.perf_counter() - start) / 200)
        if box_dual_qp is not None:
            x2, mu2 = np.empty(n), np.empty(len(bf))
            ok2 = _box(B, g, C, b, lower, upper, x2, mu2, 1)
            start = time.perf_counter()
            _box(B, g, C, b, lower, upper, x2, mu2, 200)
            box.append((time.perf_counter() - start) / 200)
            same += ok1 == ok2 and (not ok1 or np.allclose(x1, x2, atol=1e-9))
    print(f"dual_qp (bounds as rows): {1e6 * np.median(general):.2f} us median")
    if box:
        print(
            f"box_dual_qp (bounds apart): {1e6 * np.median(box):.2f} us median; "
            f"same answer on {same} of {len(box)}"
        )


if __name__ == "__main__":
    main()
