"""vhip in forked children and under numba's workqueue threading layer."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.integration

FORK = textwrap.dedent(
    """
    import multiprocessing as mp
    import numpy as np
    import vhip
    from vhip.stepping import FootholdGrid, foothold_map

    def batch(k):
        heights = np.linspace(0.6, 1.0, 100)
        return int(vhip.solve_capture_problems(0.981, 19.62, 0.8, heights, 0.0, 2.0, 4.0 + k).found.sum())

    def cycle(k):
        foot = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
        ctrl = vhip.Stabilizer3D(foot, 0.8, 0.981, 19.62)
        return ctrl.compute([-0.1, 0, 0.8], [0.35 + 0.01 * k, 0, 0]).lambda_i

    def footholds(k):
        stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
        grid = FootholdGrid(x=np.linspace(0.2, 0.6, 9), y=np.linspace(-0.2, 0.2, 5))
        kw = dict(min_step_time=0.3, target_height=0.8, lambda_min=0.981, lambda_max=19.62)
        fmap = foothold_map(stance, grid, [0, 0, 0.8], [0.8 + 0.05 * k, 0, 0], **kw)
        return int(fmap.capturable.sum())

    if __name__ == "__main__":
        kinds = (batch, cycle, footholds)
        parent = [[f(k) for k in range(3)] for f in kinds]  # the parent used every kernel
        with mp.get_context("fork").Pool(2) as pool:
            children = [pool.map(f, range(3)) for f in kinds]
        print("same" if children == parent else f"differ {children} {parent}")
    """
)

THREADS = textwrap.dedent(
    """
    import threading
    import numpy as np
    import vhip
    from vhip.stepping import FootholdGrid, foothold_map

    args = (0.981, 19.62, 0.8, np.linspace(0.6, 1.0, 3000), 0.0, 2.0, 4.0)
    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    grid = FootholdGrid(x=np.linspace(0.2, 0.6, 9), y=np.linspace(-0.2, 0.2, 5))
    kw = dict(min_step_time=0.3, target_height=0.8, lambda_min=0.981, lambda_max=19.62, full_search=False)

    def batch():
        return vhip.solve_capture_problems(*args).phi.tobytes()

    def footholds():
        return foothold_map(stance, grid, [0, 0, 0.8], [0.8, 0, 0], **kw).codes.tobytes()

    serial = {job: job() for job in (batch, footholds)}
    out = []

    def work():
        for _ in range(3):
            for job in (batch, footholds):
                out.append(job() == serial[job])

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    print("same" if len(out) == 24 and all(out) else f"differ {out}")
    """
)


def _run(code: str, tmp_path, **env: str) -> subprocess.CompletedProcess:
    script = tmp_path / "child.py"
    script.write_text(code)
    return subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=600, env={**os.environ, **env}
    )


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork on this platform")
def test_forked_children_solve_after_the_parent_did(tmp_path):
    proc = _run(FORK, tmp_path)
    assert proc.returncode == 0 and proc.stdout.strip() == "same", proc.stdout + proc.stderr
    assert "GNU OpenMP" not in proc.stderr


def test_batches_from_threads_under_the_workqueue_layer(tmp_path):
    """The batch solver and foothold maps (both over the cores) from four threads: the serial results."""
    proc = _run(THREADS, tmp_path, NUMBA_THREADING_LAYER="workqueue")
    assert proc.returncode == 0 and proc.stdout.strip() == "same", proc.stdout + proc.stderr


def test_one_step_verdicts_and_plans_from_threads():
    """one_step_capturable and plan_step shared by four threads give the serial answers."""
    import threading

    import numpy as np

    import vhip
    from vhip.stepping import one_step_capturable, plan_step

    stance = vhip.Contact([0, 0, 0], half_sizes=(0.12, 0.06))
    target = vhip.Contact([0.45, 0.0, 0.0], half_sizes=(0.12, 0.06))
    kw = dict(min_step_time=0.3, target_height=0.8, lambda_min=0.981, lambda_max=19.62)
    speeds = np.linspace(0.6, 1.2, 7)

    def answers():
        verdicts = [one_step_capturable(stance, target, [0, 0, 0.8], [v, 0, 0], **kw) for v in speeds]
        plans = [plan_step(stance, [target], [0, 0, 0.8], [v, 0, 0], **kw) for v in speeds]
        return verdicts, [(p.status, p.step_time if p.found else None, p.lambda_i) for p in plans]

    serial = answers()
    assert any(serial[0]) and not all(serial[0])
    assert any(step is not None for _, step, _ in serial[1]) and any(step is None for _, step, _ in serial[1])
    out = []
    threads = [threading.Thread(target=lambda: out.append(answers())) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(out) == 4 and all(o == serial for o in out)
