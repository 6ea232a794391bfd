"""Offscreen video of a humanoid run with MuJoCo (``MUJOCO_GL=egl`` by default, no display needed).

:class:`OffscreenRenderer` draws a MuJoCo model's scene plus the overlay of
the balance controller (contact polygon, CoP, CoM, the pendulum's leg, the
CoM trail) and a caption; :func:`render_video` renders the kinematic demo
(the JVRC-1 meshes placed every frame as MuJoCo mocap bodies, the tilted
foothold), :func:`render_step_video` the stepping demo (a flat platform, the support
polygon of each frame), both through :func:`render_frames`. Frames go to
:class:`vhip.viz.video.VideoWriter`.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from functools import partial
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from .._optional import require
from .._progress import progress as progress_bar
from ..exceptions import RenderError
from ..viz.video import VideoWriter
from .kinematic import HumanoidTrajectory
from .robot import Robot
from .scene import (
    BLOCK_RGBA,
    COM_RGBA,
    CONTACT_RGBA,
    COP_RGBA,
    FLOOR_HEIGHT,
    LEG_RGBA,
    foothold_block,
    mesh_placements,
    platform,
    visual_meshes,
)

if TYPE_CHECKING:
    from .stepping_demo import StepTrajectory

#: Camera azimuth and elevation [deg]: in front of the robot, facing the plane of the motion.
CAMERA_AZIMUTH = 240.0
CAMERA_ELEVATION = -22.0
#: Opacity of the robot's meshes, of its feet, of its pelvis: see-through so that the overlay shows.
ROBOT_ALPHA, FOOT_ALPHA, PELVIS_ALPHA = 0.75, 0.3, 0.4
TRAIL_RGBA = (0.1, 0.6, 0.2, 0.6)
#: The landing foothold of a step, outlined until touchdown.
TARGET_RGBA = (0.1, 0.35, 0.9, 1.0)
#: Camera azimuth and elevation [deg] of the stepping video: from the robot's left, nearly level
#: (the step in profile, the swing foot in front of the stance one).
STEP_CAMERA = (265.0, -4.0)


class Overlay(NamedTuple):
    """What the controller adds to a frame (world frame, [m]).

    Attributes:
        polygon: Support polygon vertices (k x 3), drawn as a closed line.
        cop: CoP.
        com: CoM.
        trail: Earlier CoM positions (n x 3), drawn as small spheres.
        caption: Text lines written in the top-left corner.
        target: A landing foothold's polygon (n x 3) outlined in blue, or None.
    """

    polygon: NDArray[np.float64]
    cop: NDArray[np.float64]
    com: NDArray[np.float64]
    trail: NDArray[np.float64]
    caption: Sequence[str]
    target: NDArray[np.float64] | None = None


def offscreen_gl() -> None:
    """Default to EGL offscreen rendering unless the user chose a backend (before mujoco is imported)."""
    os.environ.setdefault("MUJOCO_GL", "egl")


def add_marker(
    scene: Any, kind: str, rgba: Sequence[float], a: NDArray, b: NDArray | None = None, size: float = 0.02
) -> None:
    """Append a sphere (``kind="sphere"``) at ``a`` or a capsule from ``a`` to ``b`` to a MjvScene."""
    mujoco = require("mujoco")
    if scene.ngeom >= scene.maxgeom:
        return
    geom = scene.geoms[scene.ngeom]
    colour = np.array(rgba, dtype=np.float32)
    eye = np.eye(3).flatten()
    if kind == "sphere":
        mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_SPHERE, np.array([size, 0, 0]), a, eye, colour)
    else:
        mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), eye, colour)
        mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, size, a, b)
    scene.ngeom += 1


def caption(image: NDArray[np.uint8], lines: Sequence[str]) -> NDArray[np.uint8]:
    """Write text lines in the top-left corner of an RGB image (Pillow)."""
    pil_image = require("PIL.Image")
    pil_draw = require("PIL.ImageDraw")
    pil_font = require("PIL.ImageFont")
    pil = pil_image.fromarray(image)
    draw = pil_draw.Draw(pil)
    size = max(10, image.shape[0] // 40)
    try:
        font = pil_font.load_default(size=size)
    except TypeError:  # old Pillow
        font = pil_font.load_default()
    y = 6
    for line in lines:
        draw.text((8, y), line, fill=(20, 20, 20), font=font)
        y += int(size * 1.35)
    return np.asarray(pil)


def write_png(path: str, image: NDArray[np.uint8]) -> None:
    """Save an RGB image as PNG (Pillow)."""
    require("PIL.Image").fromarray(image).save(path)


class OffscreenRenderer:
    """MuJoCo offscreen renderer with a free camera and the controller overlay.

    Args:
        model: A compiled MjModel (its offscreen buffer is enlarged if needed).
        width, height: Image size [px].
        lookat: Camera target [m].
        distance: Camera distance [m].

    Raises:
        RenderError: No OpenGL context could be created offscreen.
    """

    def __init__(self, model: Any, width: int, height: int, lookat: Sequence[float], distance: float = 3.0):
        offscreen_gl()
        mujoco = require("mujoco")
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), width)
        model.vis.global_.offheight = max(int(model.vis.global_.offheight), height)
        try:
            self.renderer = mujoco.Renderer(model, height, width)
        except Exception as exc:
            raise RenderError(
                f"offscreen rendering failed with MUJOCO_GL={os.environ.get('MUJOCO_GL')}: {exc}"
            ) from exc
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = True
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.lookat[:] = lookat
        self.camera.distance = distance
        self.camera.azimuth = CAMERA_AZIMUTH
        self.camera.elevation = CAMERA_ELEVATION

    def render(self, data: Any, overlay: Overlay) -> NDArray[np.uint8]:
        """One RGB frame of ``data`` (kinematics already computed) with the overlay."""
        self.renderer.update_scene(data, camera=self.camera)
        scene = self.renderer.scene
        polygon = overlay.polygon
        for i in range(len(polygon)):
            add_marker(scene, "line", CONTACT_RGBA, polygon[i], polygon[(i + 1) % len(polygon)], 0.004)
        target = overlay.target if overlay.target is not None else ()
        for i in range(len(target)):
            add_marker(scene, "line", TARGET_RGBA, target[i], target[(i + 1) % len(target)], 0.006)
        for point in overlay.trail:
            add_marker(scene, "sphere", TRAIL_RGBA, point, size=0.006)
        add_marker(scene, "line", LEG_RGBA, overlay.cop, overlay.com, 0.006)
        add_marker(scene, "sphere", COP_RGBA, overlay.cop, size=0.018)
        add_marker(scene, "sphere", COM_RGBA, overlay.com, size=0.03)
        return caption(self.renderer.render().copy(), overlay.caption)

    def close(self) -> None:
        """Release the OpenGL context."""
        self.renderer.close()


def add_scene_assets(spec: Any) -> None:
    """Lights, sky and a checker-board floor material named ``grid`` in a MjSpec."""
    mujoco = require("mujoco")
    spec.visual.quality.shadowsize = 2048
    spec.visual.headlight.ambient = [0.45, 0.45, 0.45]
    spec.visual.headlight.diffuse = [0.6, 0.6, 0.6]
    tex = spec.add_texture()
    tex.name = "grid"
    tex.type = mujoco.mjtTexture.mjTEXTURE_2D
    tex.builtin = mujoco.mjtBuiltin.mjBUILTIN_CHECKER
    tex.rgb1 = [0.95, 0.95, 0.96]
    tex.rgb2 = [0.82, 0.84, 0.87]
    tex.width = tex.height = 256
    sky = spec.add_texture()
    sky.name = "sky"
    sky.type = mujoco.mjtTexture.mjTEXTURE_SKYBOX
    sky.builtin = mujoco.mjtBuiltin.mjBUILTIN_GRADIENT
    sky.rgb1 = [0.93, 0.95, 0.98]
    sky.rgb2 = [0.55, 0.65, 0.78]
    sky.width = sky.height = 256
    mat = spec.add_material()
    mat.name = "grid"
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    mat.texrepeat = [8, 8]
    light = spec.worldbody.add_light()
    light.pos = [1.0, -1.0, 3.0]
    light.dir = [-0.3, 0.3, -1.0]
    light.castshadow = True


def mesh_alpha(name: str) -> float:
    """Opacity of a robot mesh by link name: see-through feet and pelvis."""
    if "ANKLE_P" in name:
        return FOOT_ALPHA
    if "PELVIS" in name or "WAIST" in name or "HIP" in name:
        return PELVIS_ALPHA
    return ROBOT_ALPHA


def mocap_model(robot: Robot, contact: Any) -> tuple[Any, list[str]]:
    """MuJoCo model for the kinematic demo: floor, foothold block and one mocap body per robot mesh."""
    mujoco = require("mujoco")
    spec = mujoco.MjSpec()
    spec.modelname = "jvrc1_push_recovery"
    add_scene_assets(spec)
    world = spec.worldbody
    floor = world.add_geom()
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [4.0, 4.0, 0.05]
    floor.pos = [0.0, 0.0, FLOOR_HEIGHT]
    floor.material = "grid"
    half, center = foothold_block(contact)
    block = world.add_geom()
    block.type = mujoco.mjtGeom.mjGEOM_BOX
    block.size = half.tolist()
    block.pos = center.tolist()
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(contact.rotation).flatten())
    block.quat = quat.tolist()
    block.rgba = list(BLOCK_RGBA)
    names = []
    for mesh in visual_meshes(robot):
        asset = spec.add_mesh()
        asset.name = mesh.name
        asset.uservert = mesh.vertices.flatten().tolist()
        asset.userface = mesh.triangles.flatten().tolist()
        asset.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
        body = world.add_body()
        body.name = mesh.name
        body.mocap = True
        geom = body.add_geom()
        geom.type = mujoco.mjtGeom.mjGEOM_MESH
        geom.meshname = mesh.name
        geom.rgba = [*mesh.rgba[:3].tolist(), mesh_alpha(mesh.name)]
        geom.contype = geom.conaffinity = 0
        geom.mass = 0.01
        names.append(mesh.name)
    for geom in (floor, block):
        geom.contype = geom.conaffinity = 0
    return spec.compile(), names


def frame_index(times: NDArray, png_time: float | None) -> int:
    """Index of the frame nearest to ``png_time`` [s] (default a third of the run)."""
    target = times[-1] / 3.0 if png_time is None else png_time
    return int(np.argmin(np.abs(times - target)))


def render_video(
    robot: Robot,
    trajectory: HumanoidTrajectory,
    path: str | None,
    fps: float = 30.0,
    width: int = 960,
    height: int = 720,
    progress: bool | None = None,
    frame_png: str | None = None,
    frame_time: float | None = None,
) -> int:
    """Render a kinematic run offscreen to a video (mp4 or gif) with MuJoCo.

    Args:
        robot: The robot model.
        trajectory: The run from :func:`vhip.humanoid.kinematic.track`.
        path: Output video path (None: only ``frame_png``).
        fps: Frame rate [Hz].
        width, height: Image size [px].
        progress: Show a progress bar (None: on a terminal only).
        frame_png: Also save one frame as PNG there (None: no).
        frame_time: Time [s] of that frame (default: a third of the run).

    Returns:
        Number of frames rendered.

    Raises:
        RenderError: No OpenGL context offscreen, or the encoder failed.
    """
    offscreen_gl()
    require("mujoco")
    contact = trajectory.contact
    model, names = mocap_model(robot, contact)
    mid = 0.5 * (trajectory.com_ref[0] + contact.position)
    renderer = OffscreenRenderer(model, width, height, (mid[0], mid[1], 0.62))
    indices = trajectory.sample(fps)
    png_index = frame_index(trajectory.t[indices], frame_time) if frame_png is not None else -1
    polygon = contact.world_vertices + 0.002 * contact.normal
    overlays = frame_overlays(
        trajectory,
        indices,
        lambda k: polygon,
        lambda k, err: [
            f"JVRC-1 push recovery (vhip Stabilizer3D + whole-body IK)   t = {trajectory.t[k]:.2f} s",
            f"CoM tracking error {err * 1e3:.2f} mm   stiffness {trajectory.lambda_[k]:.1f} s^-2",
            "red: CoP   green: CoM   black: pendulum leg   yellow: contact polygon",
        ],
    )
    return render_frames(
        robot,
        model,
        names,
        renderer,
        trajectory.q[indices],
        overlays,
        path,
        fps,
        progress,
        frame_png,
        png_index,
    )


def frame_overlays(
    trajectory: Any,
    indices: NDArray[np.int64],
    polygon_at: Callable[[int], NDArray[np.float64]],
    caption_at: Callable[[int, float], list[str]],
    target_at: Callable[[int], NDArray[np.float64] | None] | None = None,
) -> Iterator[Overlay]:
    """The overlay of each frame: support polygon, CoP, CoM, the reference CoM's trail and a caption.

    ``caption_at(k, err)`` gets the sample index and the CoM tracking error there [m];
    ``target_at(k)`` the landing foothold to outline at sample k (None: none).
    """
    err = np.linalg.norm(trajectory.com - trajectory.com_ref, axis=1)
    trail_step = max(1, len(trajectory.t) // 120)
    for k in indices:
        yield Overlay(
            polygon=polygon_at(k),
            cop=trajectory.cop[k],
            com=trajectory.com[k],
            trail=trajectory.com_ref[0:k:trail_step],
            caption=caption_at(k, float(err[k])),
            target=target_at(k) if target_at is not None else None,
        )


def render_frames(
    robot: Robot,
    model: Any,
    names: Sequence[str],
    renderer: OffscreenRenderer,
    configurations: NDArray[np.float64],
    overlays: Iterable[Overlay],
    path: str | None,
    fps: float,
    progress: bool | None = None,
    frame_png: str | None = None,
    png_index: int = -1,
) -> int:
    """Render configurations (one per frame) with their overlays to a video; closes ``renderer``.

    Args:
        robot: The robot model.
        model, names: The MuJoCo model of :func:`mocap_model` and its mocap body names.
        renderer: An :class:`OffscreenRenderer` of ``model`` (closed on return).
        configurations: Pinocchio configurations, one per frame.
        overlays: One :class:`Overlay` per frame.
        path: Output video path (None: only ``frame_png``).
        fps: Frame rate [Hz].
        progress: Show a progress bar (None: on a terminal only).
        frame_png, png_index: Also save frame number ``png_index`` as PNG there (None: no).

    Returns:
        Number of frames rendered.

    Raises:
        RenderError: The encoder failed.
    """
    mujoco = require("mujoco")
    data = mujoco.MjData(model)
    mocap_ids = [model.body(name).mocapid[0] for name in names]
    count = len(configurations)
    writer = VideoWriter(path, fps) if path is not None else None
    try:
        frames = zip(configurations, overlays, strict=True)
        for n, (q, overlay) in enumerate(progress_bar(frames, total=count, desc="video", enabled=progress)):
            for mocap, placement in zip(mocap_ids, mesh_placements(robot, q), strict=True):
                data.mocap_pos[mocap] = placement.translation
                rotation = np.ascontiguousarray(placement.rotation).flatten()
                mujoco.mju_mat2Quat(data.mocap_quat[mocap], rotation)
            mujoco.mj_kinematics(model, data)
            image = renderer.render(data, overlay)
            if writer is not None:
                writer.write(image)
            if n == png_index and frame_png is not None:
                write_png(frame_png, image)
    except BaseException:
        if writer is not None:
            writer.abort()
        raise
    finally:
        renderer.close()
    if writer is not None:
        writer.close()
    return count


def step_caption(trajectory: StepTrajectory, k: int, err: float) -> list[str]:
    """Caption lines of video frame ``k`` (time [s], phase, CoM error ``err`` [m])."""
    t = trajectory.t[k]
    phase = "swing" if trajectory.liftoff <= t <= trajectory.touchdown else "stance"
    if t > trajectory.touchdown:
        phase = "landed (left foot)"
    return [
        f"JVRC-1 push recovery by one step (vhip StepStabilizer + whole-body IK)   t = {t:.2f} s",
        f"{phase}   touchdown at {trajectory.touchdown:.2f} s   CoM tracking error {err * 1e3:.2f} mm",
        "red: CoP   green: CoM   black: pendulum leg   yellow: support polygon   blue: landing foothold",
    ]


def render_step_video(
    robot: Robot,
    trajectory: StepTrajectory,
    path: str | None,
    fps: float = 30.0,
    width: int = 960,
    height: int = 720,
    progress: bool | None = None,
    frame_png: str | None = None,
) -> int:
    """Render a stepping run offscreen (MuJoCo) to an mp4 / gif, like :func:`~.render_video.render_video`.

    ``frame_png``: also save the frame at mid-swing as PNG. Returns the number of frames.

    Raises:
        RenderError: No OpenGL context offscreen, or the encoder failed.
    """
    offscreen_gl()
    model, names = mocap_model(robot, platform(trajectory.contacts))
    mid = 0.5 * (trajectory.com_ref[0] + trajectory.com_ref[-1])
    renderer = OffscreenRenderer(model, width, height, (mid[0], mid[1], 0.6), distance=3.2)
    renderer.camera.azimuth, renderer.camera.elevation = STEP_CAMERA
    indices = trajectory.sample(fps)
    mid_swing = 0.5 * (trajectory.liftoff + trajectory.touchdown)
    png_index = int(np.argmin(np.abs(trajectory.t[indices] - mid_swing)))
    polygons = [c.world_vertices + 0.002 * c.normal for c in trajectory.contacts]
    landing = polygons[-1]
    overlays = frame_overlays(
        trajectory,
        indices,
        lambda k: polygons[trajectory.support[k]],
        partial(step_caption, trajectory),
        lambda k: landing if trajectory.support[k] != len(polygons) - 1 else None,  # until touchdown
    )
    return render_frames(
        robot,
        model,
        names,
        renderer,
        trajectory.q[indices],
        overlays,
        path,
        fps,
        progress,
        frame_png,
        png_index,
    )


__all__ = [
    "CAMERA_AZIMUTH",
    "CAMERA_ELEVATION",
    "OffscreenRenderer",
    "Overlay",
    "add_marker",
    "add_scene_assets",
    "caption",
    "frame_index",
    "mesh_alpha",
    "mocap_model",
    "offscreen_gl",
    "render_frames",
    "render_step_video",
    "render_video",
    "step_caption",
    "write_png",
]
