"""Video and HTML player of a physics run (the MuJoCo model itself is rendered)."""

from __future__ import annotations

import numpy as np

from ..._optional import require
from ..._progress import progress as progress_bar
from ...viz.video import VideoWriter
from ..render_html import write_player
from ..render_video import OffscreenRenderer, Overlay, frame_index, offscreen_gl, write_png
from .simulate import RunResult


def caption_lines(result: RunResult, t: float) -> list[str]:
    """Caption of a frame at time ``t`` [s]."""
    m = result.metrics
    if m.get("initial_com_velocity"):
        push = "tilted foothold, initial CoM velocity {:.2f} m/s".format(
            np.linalg.norm(m["initial_com_velocity"])
        )
    elif m["push"]:
        push = f"push ({m['push'][0]:+.2f}, {m['push'][1]:+.2f}) m/s at {m['push_time']:.1f} s"
    else:
        push = "no push"
    verdict = (
        f"FELL at {m['fall_time']:.2f} s" if m["fell"] else "recovered" if m["came_to_rest"] else "standing"
    )
    return [
        f"JVRC-1 in MuJoCo, {m['support']} foot support, {m['controller']} + whole-body QP   t = {t:.2f} s",
        f"{push}; torque limit {m['torque_limit']:.0f} N m; {verdict}",
        "red: CoP   green: CoM   black: pendulum leg   yellow: support polygon",
    ]


def render_physics_video(
    result: RunResult,
    path: str | None,
    fps: float,
    width: int,
    height: int,
    progress: bool | None = None,
    frame_png: str | None = None,
    frame_time: float | None = None,
) -> int:
    """Render the recorded frames of a physics run to a video; returns the number of frames.

    ``path`` None: no video, only ``frame_png``, the PNG of the frame nearest ``frame_time`` [s]
    (default :func:`default_frame_time`).
    """
    offscreen_gl()
    mujoco = require("mujoco")
    model = result.physics.model
    data = mujoco.MjData(model)
    frames = sample(result, fps)
    renderer = OffscreenRenderer(model, width, height, (0.0, 0.0, 0.6))
    polygon = result.polygon + np.array([0.0, 0.0, 0.002])
    times = np.array([f.t for f in frames])
    png_index = -1
    if frame_png is not None:
        png_index = frame_index(times, default_frame_time(result) if frame_time is None else frame_time)
    writer = VideoWriter(path, fps) if path is not None else None
    try:
        for n, frame in enumerate(progress_bar(frames, total=len(frames), desc="video", enabled=progress)):
            if writer is None and n != png_index:
                continue
            data.qpos[:] = frame.qpos
            mujoco.mj_kinematics(model, data)
            trail = np.array([f.com_ref for f in frames[: n + 1 : 3]])
            overlay = Overlay(polygon, frame.cop, frame.com, trail, caption_lines(result, frame.t))
            image = renderer.render(data, overlay)
            if writer is not None:
                writer.write(image)
            if n == png_index:
                write_png(frame_png, image)
    except BaseException:
        if writer is not None:
            writer.abort()
        raise
    finally:
        renderer.close()
    if writer is not None:
        writer.close()
    return len(frames)


def default_frame_time(result: RunResult) -> float:
    """Time of the README frame [s]: 0.25 s after the push (the CoP at the sole's edge), else a third."""
    m = result.metrics
    if m.get("push_time") is not None:
        return float(m["push_time"]) + 0.25
    return result.frames[-1].t / 3.0 if result.frames else 0.0


def sample(result: RunResult, fps: float) -> list:
    """Recorded frames at about ``fps`` [Hz]."""
    frames = result.frames
    if len(frames) < 2:
        return list(frames)
    step = max(1, round((1.0 / fps) / (frames[1].t - frames[0].t)))
    return frames[::step]


def write_physics_html(result: RunResult, path: str, fps: float) -> int:
    """The HTML player of a physics run; returns the number of frames."""
    frames = sample(result, fps)
    state = result.physics.state
    zeros = np.zeros(result.physics.model.nv)
    qs = np.array([state.to_pinocchio(f.qpos, zeros)[0] for f in frames])
    m = result.metrics
    caption = " ".join(caption_lines(result, frames[-1].t)[1:2]) + (
        f"; CoM deviation from the point-mass plan {m['com_deviation_max'] * 1e3:.1f} mm; "
        f"peak torque {m['peak_torque_ratio'] * 100:.0f}% of the limit"
    )
    return write_player(
        result.physics.robot,
        path,
        np.array([f.t for f in frames]),
        qs,
        np.array([f.com for f in frames]),
        np.array([f.com_ref for f in frames]),
        np.array([f.cop for f in frames]),
        result.polygon + np.array([0.0, 0.0, 0.002]),
        fps,
        f"JVRC-1 under real dynamics (MuJoCo): {m['controller']} + whole-body inverse-dynamics QP",
        caption,
        floor=0.0,
        target=(0.0, 0.0, 0.6),
    )


__all__ = ["caption_lines", "default_frame_time", "render_physics_video", "sample", "write_physics_html"]
