"""The one video writer of vhip: mp4 through ffmpeg (imageio-ffmpeg), gif through Pillow, both via imageio.

GIF frame delays are stored in hundredths of a second, so a frame rate like
30 fps cannot be kept frame by frame (33.3 ms rounds to 30 ms and the GIF
plays 10% fast). :func:`gif_durations` spreads the rounding instead: the
delays alternate (e.g. 30, 30, 40 ms) so that frame k starts within 5 ms of
k / fps, and the total length is exact to 10 ms.
"""

from __future__ import annotations

import itertools
import os
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _validation as check
from .._optional import require
from ..exceptions import RenderError

FORMATS = (".mp4", ".gif")
MAX_FPS = 240.0
"""Highest frame rate [1/s] accepted by the writer and :func:`vhip.viz.animation.animate_run`."""


def gif_durations(count: int, fps: float) -> list[int]:
    """Per-frame delays [ms] (multiples of 10) whose running sum tracks ``k / fps`` (module docstring)."""
    marks = [round(100.0 * k / fps) for k in range(count + 1)]  # centiseconds
    return [10 * max(1, b - a) for a, b in itertools.pairwise(marks)]


def check_output(
    path: str | os.PathLike[str], formats: tuple[str, ...] = FORMATS, option: str = "path"
) -> str:
    """Validate an output path before any work; returns it as a ``str``.

    The shared check of every output file of vhip (figures, videos, JSON,
    Markdown): a ``str`` or ``os.PathLike`` (never ``None``, a number, which
    would be a file descriptor, or ``bytes``), not empty, no NUL character,
    a known suffix, not a folder, in an existing folder, and writable for
    real: the file is opened for appending (created if absent) and removed
    again if it did not exist (:func:`vhip._validation.output_path`).

    Raises:
        RenderError: Naming the option, the path and what is wrong.
    """
    return check.output_path(option, path, formats)


class VideoWriter:
    """Write RGB frames (H x W x 3, uint8) to an ``.mp4`` or ``.gif`` file.

    Use as a context manager; on an exception the partial file is removed.

    Args:
        path: Output file (``.mp4`` or ``.gif``).
        fps: Frames per second (> 0).
    """

    def __init__(self, path: str | os.PathLike[str], fps: float) -> None:
        self.path = check_output(path)
        self.fps = check.render_real("fps", fps, 0.0, MAX_FPS, strict_low=True, unit="1/s")
        self.suffix = Path(self.path).suffix.lower()
        self.count = 0
        self._frames: list[NDArray[np.uint8]] = []
        self._writer: Any = None
        if self.suffix == ".mp4":
            imageio = require("imageio.v2")
            require("imageio_ffmpeg")
            try:
                self._writer = imageio.get_writer(
                    self.path,
                    format="FFMPEG",
                    mode="I",
                    fps=self.fps,
                    codec="libx264",
                    pixelformat="yuv420p",
                    macro_block_size=1,
                    ffmpeg_log_level="error",
                    output_params=["-threads", "1"],
                )
            except Exception as exc:  # imageio reports encoder problems with its own exceptions
                raise RenderError(f"cannot start the mp4 encoder for {self.path!r}: {exc}") from None
        else:
            require("PIL")

    def write(self, rgb: NDArray[np.uint8]) -> None:
        """Append one frame (sizes are padded to even numbers for the mp4 encoder)."""
        frame = np.ascontiguousarray(rgb, dtype=np.uint8)
        if frame.ndim != 3 or frame.shape[2] != 3:
            raise RenderError(f"frames must be H x W x 3 RGB images, got shape {frame.shape}")
        if self.suffix == ".mp4":
            h, w = frame.shape[:2]
            if h % 2 or w % 2:
                frame = np.pad(frame, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
            try:
                self._writer.append_data(frame)
            except Exception as exc:
                raise RenderError(f"mp4 encoder failed on {self.path!r}: {exc}") from None
        else:
            self._frames.append(frame)
        self.count += 1

    def close(self) -> str:
        """Finish the file; returns its path."""
        if self.suffix == ".mp4":
            if self._writer is not None:
                try:
                    self._writer.close()
                except Exception as exc:
                    raise RenderError(f"mp4 encoder failed on {self.path!r}: {exc}") from None
                self._writer = None
        elif self._frames:
            iio = require("imageio.v3")
            durations = gif_durations(len(self._frames), self.fps)
            try:
                iio.imwrite(
                    self.path,
                    np.stack(self._frames),
                    plugin="pillow",
                    extension=".gif",
                    # Pillow takes one delay (not a list of one) for a single frame
                    duration=durations if len(durations) > 1 else durations[0],
                    loop=0,
                )
            except OSError as exc:
                raise RenderError(f"cannot write {self.path!r}: {exc.strerror or exc}") from None
            self._frames = []
        return self.path

    def abort(self) -> None:
        """Stop and remove the partial file."""
        if self._writer is not None:
            try:
                self._writer.close()
            except Exception:
                pass
            self._writer = None
        self._frames = []
        try:
            os.remove(self.path)
        except OSError:
            pass

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if kind is None:
            self.close()
        else:
            self.abort()


__all__ = ["FORMATS", "MAX_FPS", "VideoWriter", "check_output", "gif_durations"]
