"""Self-contained interactive HTML player of a humanoid run (no network, no external library).

The page is the package data file ``vhip/humanoid/player.html`` (a small
WebGL viewer: drag to orbit, wheel to zoom, play/pause and a time slider);
:func:`write_player` replaces its ``__DATA__`` placeholder with a JSON payload
(meshes, per-frame mesh placements, CoM, CoP, support polygon, base64-packed).
:func:`export_html` and :func:`export_step_html` write the kinematic and the stepping demos.
"""

from __future__ import annotations

import base64
import json
from collections.abc import Sequence
from importlib import resources
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .._optional import require
from ..model import Contact
from .kinematic import HumanoidTrajectory
from .robot import Robot
from .scene import (
    BLOCK_RGBA,
    FLOOR_HEIGHT,
    box_mesh,
    foothold_block,
    mesh_placements,
    platform,
    visual_meshes,
)

if TYPE_CHECKING:
    from .stepping_demo import StepTrajectory

PLAYER_FILE = "player.html"
PLACEHOLDER = "__DATA__"


def player_template() -> str:
    """The HTML player with its ``__DATA__`` placeholder (package data)."""
    return resources.files(__package__).joinpath(PLAYER_FILE).read_text(encoding="utf-8")


def b64(array: NDArray, dtype: str) -> str:
    """Base64 of an array's bytes in ``dtype`` (little-endian float32 ``<f4`` or uint32 ``<u4``)."""
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


def pose_array(robot: Robot, configurations: NDArray[np.float64], nmeshes: int) -> NDArray[np.float64]:
    """Per-frame mesh poses (frames x meshes x 7: position [m], quaternion x, y, z, w)."""
    pin = require("pinocchio")
    poses = np.zeros((len(configurations), nmeshes, 7))
    for n, q in enumerate(configurations):
        for i, placement in enumerate(mesh_placements(robot, q)[:nmeshes]):
            quat = pin.Quaternion(placement.rotation)
            poses[n, i, :3] = placement.translation
            poses[n, i, 3:] = [quat.x, quat.y, quat.z, quat.w]
    return poses


def write_player(
    robot: Robot,
    path: str,
    times: NDArray[np.float64],
    configurations: NDArray[np.float64],
    com: NDArray[np.float64],
    com_ref: NDArray[np.float64],
    cop: NDArray[np.float64],
    polygon: NDArray[np.float64],
    fps: float,
    title: str,
    caption: str = "",
    foothold: Contact | None = None,
    floor: float = FLOOR_HEIGHT,
    target: Sequence[float] = (0.0, 0.0, 0.62),
) -> int:
    """Write the HTML player of a run, one row per frame.

    Args:
        robot: The robot model (its meshes are embedded).
        path: Output HTML path.
        times: Frame times [s].
        configurations: Pinocchio configurations, one per frame.
        com, com_ref: Robot CoM and reference CoM per frame [m].
        cop: CoP per frame [m].
        polygon: Support polygon vertices (k x 3) [m].
        fps: Player frame rate [Hz].
        title, caption: Text shown in the page.
        foothold: Contact drawn as a tilted block (None: no block).
        floor: Floor height [m].
        target: Camera target [m].

    Returns:
        Number of frames embedded.
    """
    meshes = [
        {"v": b64(m.vertices, "<f4"), "f": b64(m.triangles, "<u4"), "c": m.rgba[:3].round(3).tolist()}
        for m in visual_meshes(robot)
    ]
    block = None
    if foothold is not None:
        half, center = foothold_block(foothold)
        bverts, bfaces = box_mesh(half, center, foothold.rotation)
        block = {"v": b64(bverts, "<f4"), "f": b64(bfaces, "<u4"), "c": list(BLOCK_RGBA[:3])}
    payload: dict[str, Any] = {
        "title": title,
        "fps": fps,
        "nframes": len(times),
        "nmeshes": len(meshes),
        "t": np.round(times, 4).tolist(),
        "meshes": meshes,
        "block": block,
        "poses": b64(pose_array(robot, configurations, len(meshes)), "<f4"),
        "com": b64(com, "<f4"),
        "comref": b64(com_ref, "<f4"),
        "cop": b64(cop, "<f4"),
        "polygon": np.round(polygon, 5).tolist(),
        "floor": floor,
        "target": [float(x) for x in target],
        "caption": caption,
    }
    html = player_template().replace(PLACEHOLDER, json.dumps(payload, separators=(",", ":")))
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(html)
    return len(times)


def export_html(
    robot: Robot,
    trajectory: HumanoidTrajectory,
    path: str,
    fps: float = 30.0,
    metrics: dict[str, Any] | None = None,
) -> int:
    """Write the HTML player of a kinematic run (:func:`vhip.humanoid.kinematic.track`).

    Returns:
        Number of frames embedded.
    """
    contact = trajectory.contact
    indices = trajectory.sample(fps)
    caption = ""
    if metrics:
        caption = (
            f"CoM tracking RMS {metrics['com_error_rms'] * 1e3:.3f} mm, "
            f"max {metrics['com_error_max'] * 1e3:.3f} mm; "
            f"IK step {metrics['ik_step_time_mean'] * 1e3:.2f} ms; joint limits "
            f"{'respected' if metrics['joint_limits_ok'] else 'violated'}"
        )
    target = 0.5 * (trajectory.com_ref[0] + contact.position) * [1, 1, 0] + [0, 0, 0.62]
    return write_player(
        robot,
        path,
        trajectory.t[indices],
        trajectory.q[indices],
        trajectory.com[indices],
        trajectory.com_ref[indices],
        trajectory.cop[indices],
        contact.world_vertices + 0.002 * contact.normal,
        fps,
        "JVRC-1 push recovery: vhip Stabilizer3D (point mass: CoP + stiffness) tracked by whole-body IK",
        caption,
        foothold=contact,
        target=target,
    )


def export_step_html(robot: Robot, trajectory: StepTrajectory, path: str, fps: float, metrics: dict) -> int:
    """Write the HTML player of a stepping run (the landing polygon drawn); returns the frame count."""
    indices = trajectory.sample(fps)
    landing = trajectory.contacts[1]
    caption = (
        f"touchdown at {metrics['touchdown_time']:.2f} s; CoM tracking RMS "
        f"{metrics['com_error_rms'] * 1e3:.3f} mm, max {metrics['com_error_max'] * 1e3:.3f} mm; "
        f"landing sole error {metrics['landing_error_at_touchdown'] * 1e3:.2f} mm; joint limits "
        f"{'respected' if metrics['joint_limits_ok'] else 'violated'}"
    )
    mid = 0.5 * (trajectory.com_ref[0] + trajectory.com_ref[-1])
    return write_player(
        robot, path, trajectory.t[indices], trajectory.q[indices], trajectory.com[indices],
        trajectory.com_ref[indices], trajectory.cop[indices], landing.world_vertices + 0.002 * landing.normal,
        fps, "JVRC-1 push recovery by one step: vhip StepStabilizer (point mass) tracked by whole-body IK",
        caption, foothold=platform(trajectory.contacts), target=(mid[0], mid[1], 0.55),
    )  # fmt: skip


__all__ = ["PLACEHOLDER", "PLAYER_FILE", "export_html", "export_step_html", "player_template", "write_player"]
