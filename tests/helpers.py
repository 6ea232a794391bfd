"""Helpers shared by the tests (import them from here, not from conftest)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

import vhip

G = 9.81
LMIN, LMAX = 0.1 * G, 2.0 * G
PEER_DIR = Path(__file__).resolve().parents[1].parent / "shared" / "peer-tests" / "cps"


def load_peer_problem(path: Path) -> dict:
    """Parse the ``key = value;`` lines of a peer test problem."""
    data: dict = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        match = re.match(r"\s*(\w+)\s*=\s*(.*);\s*$", line)
        if not match:
            continue
        key, value = match.group(1), match.group(2).strip()
        if value.startswith("["):
            data[key] = np.array([float(x) for x in value.strip("[]").split(",")])
        else:
            data[key] = float(value)
    return data


def peer_capture_problem(data: dict) -> vhip.CaptureProblem:
    """The :class:`vhip.CaptureProblem` of a parsed peer test problem."""
    return vhip.CaptureProblem(
        data["lambda_min"],
        data["lambda_max"],
        data["z_f"],
        data["z_bar"],
        data["zd_bar"],
        data["omega_i_min"],
        data["omega_i_max"],
        nb_steps=len(data["Delta"]),
        gravity=data["g"],
    )


def random_problem(rng: np.random.Generator, nb_steps: int = 10) -> vhip.CaptureProblem:
    """A random (often feasible) 3D capture problem around the paper's numbers."""
    z_f = 0.8
    zbar = rng.uniform(0.6, 1.1)
    zbar_deriv = rng.uniform(-0.6, 0.6)
    w_lo = rng.uniform(1.0, 4.5)
    w_hi = w_lo + rng.uniform(0.0, 2.0)
    return vhip.CaptureProblem(0.1 * G, 2.0 * G, z_f, zbar, zbar_deriv, w_lo, w_hi, nb_steps, G)


#: The stepping notes' limits (lambda in [0.1 g, 2 g], rest 0.8 m above the landing point) and feet.
STEP_LIMITS = {"target_height": 0.8, "lambda_min": LMIN, "lambda_max": LMAX}
FOOT = (0.12, 0.06)


def foot(x: float, y: float = 0.0, z: float = 0.0, rpy=(0.0, 0.0, 0.0)) -> vhip.Contact:
    """A foot of the stepping notes (half-sizes :data:`FOOT`) at (x, y, z), oriented by ``rpy``."""
    return vhip.Contact.from_rpy([x, y, z], rpy, half_sizes=FOOT)
