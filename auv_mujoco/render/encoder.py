"""The H.264 encoder of a video: one ffmpeg process fed raw RGB frames through a pipe.

:class:`H264Writer` starts ffmpeg (:func:`~auv_mujoco.render.ffmpeg.ffmpeg_exe`) on a
file and writes whole chunks of frames, ``(n, height, width, 3)`` uint8 arrays, to its
standard input as they are (no per-frame copy or check in this process). On leaving its
``with`` block normally it closes the pipe and waits for the file to be complete; on an
error or an interrupt it ends ffmpeg at once (the caller discards the partial file), so
no encoder outlives the video. A failing ffmpeg is a :class:`RenderError` with its
message.
"""

from __future__ import annotations

import contextlib
import subprocess
from collections.abc import Sequence

import numpy as np

from auv_mujoco.errors import RenderError
from auv_mujoco.render.ffmpeg import ffmpeg_exe

__all__ = ["H264Writer"]

_STOP_TIMEOUT_S = 10.0


class H264Writer:
    """Encode frames of ``shape`` (height, width) at ``fps`` into the file at ``path``
    with libx264 at ``crf`` and ``preset`` (``options``: further output arguments)."""

    def __init__(self, path, shape: tuple[int, int], fps: int, *, crf: int,
                 preset: str, options: Sequence[str] = ()):
        self.path = str(path)
        self.shape = (int(shape[0]), int(shape[1]))
        h, w = self.shape
        self.command = [ffmpeg_exe(), "-v", "error", "-nostdin",
                        "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w}x{h}",
                        "-r", str(int(fps)), "-i", "-", "-an",
                        "-vcodec", "libx264", "-pix_fmt", "yuv420p", "-crf", str(int(crf)),
                        "-preset", preset, *options, "-y", self.path]
        self._proc: subprocess.Popen | None = None

    def __enter__(self) -> H264Writer:
        try:
            self._proc = subprocess.Popen(self.command, stdin=subprocess.PIPE,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        except OSError as exc:
            raise RenderError(f"cannot start ffmpeg to encode {self.path}: {exc}") from None
        return self

    def write(self, frames: np.ndarray) -> None:
        """Append ``frames`` ``(n, height, width, 3)`` uint8 (or one frame, without n)."""
        frames = np.asarray(frames)
        if frames.dtype != np.uint8 or frames.shape[-3:] != (*self.shape, 3):
            raise RenderError(f"frames of shape {frames.shape} and type {frames.dtype} for "
                              f"a video of {self.shape[1]}x{self.shape[0]} RGB uint8")
        if self._proc is None:
            raise RenderError("H264Writer.write called outside its 'with' block")
        try:
            self._proc.stdin.write(np.ascontiguousarray(frames).data)
        except (BrokenPipeError, ValueError):
            self._proc.wait()
            raise RenderError(self._failure()) from None

    def _failure(self) -> str:
        message = " ".join(self._proc.stderr.read().decode(errors="replace").split())
        return (f"ffmpeg failed (exit {self._proc.returncode}) writing {self.path}"
                + (f": {message}" if message else ""))

    def __exit__(self, exc_type, *exc) -> None:
        proc, self._proc = self._proc, None
        if proc is None:
            return
        if exc_type is None:
            try:
                proc.stdin.close()
            except BrokenPipeError:
                pass
            if proc.wait() != 0:
                self._proc = proc
                try:
                    raise RenderError(self._failure())
                finally:
                    self._proc = None
            proc.stderr.close()
            return
        proc.kill()  # an error or an interrupt: the file is discarded anyway
        with contextlib.suppress(OSError):
            proc.stdin.close()
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(timeout=_STOP_TIMEOUT_S)
        proc.stderr.close()
