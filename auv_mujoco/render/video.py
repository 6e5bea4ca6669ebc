"""Replaying results into MP4: frames rendered in worker processes, encoded in order.

:class:`VideoRenderer` holds a pool of render processes (spawned with the selected GL
backend) and one ffmpeg encoder per video: while the workers render later chunks, the
main process feeds finished chunks to ffmpeg (imageio-ffmpeg's bundled binary: an
:class:`~auv_mujoco.render.encoder.H264Writer`, each chunk written to its pipe whole), so
encoding overlaps rendering. Each MP4 is written to a temporary name and
renamed when complete: an interrupted render leaves no half-written file.
"""

from __future__ import annotations

import collections
import dataclasses
from collections.abc import Callable, Sequence
from pathlib import Path

from auv_mujoco.errors import RenderError
from auv_mujoco.io import atomic_path
from auv_mujoco.processes import WorkerPool, process_pool
from auv_mujoco.render.backend import backend_environment, select_backend
from auv_mujoco.render.encoder import H264Writer
from auv_mujoco.render.scene import Track
from auv_mujoco.render.settings import RenderSettings, frame_times
from auv_mujoco.render.worker import RenderJob, ping, render_chunk

__all__ = ["CODEC", "VideoRenderer", "make_tracks", "render_video"]

CODEC = "libx264"  # H264Writer's
_FFMPEG_ARGS = ("-f", "mp4", "-movflags", "+faststart")  # -f: the temporary name ends .tmp
# x264 options beyond a preset: veryfast with superfast's subpixel refinement encodes the
# seabed's moving squares ~30 % faster for ~4 % larger files (same crf, still yuv420p).
_X264_EXTRA = {"veryfast": ("-x264-params", "subme=1")}


def make_tracks(results: Sequence, settings: RenderSettings,
                titles: Sequence[str] | None = None) -> tuple[Track, ...]:
    """One :class:`Track` per result, on the frame times of the shortest run."""
    if not results:
        raise RenderError("nothing to render: no results given")
    times = frame_times(min(float(r.t[-1]) for r in results), settings)
    titles = list(titles) if titles is not None else [None] * len(results)
    return tuple(Track.from_result(r, times, settings, title)
                 for r, title in zip(results, titles, strict=True))


class VideoRenderer:
    """A pool of render processes; use as a context manager, then :meth:`write`."""

    def __init__(self, settings: RenderSettings | None = None, *, model_path=None):
        self.settings = settings or RenderSettings()
        self.model_path = None if model_path is None else str(model_path)
        self.backend: str | None = None
        self._pool: WorkerPool | None = None
        self._env = None

    def __enter__(self) -> VideoRenderer:
        self.backend = select_backend()
        self._env = backend_environment(self.backend)
        self._env.__enter__()
        n = self.settings.n_workers
        # The workers run only this package's functions: they need not, and must not,
        # re-import the caller's __main__ (a plain script would run again in each).
        self._pool = process_pool(n, main_module=False)
        try:
            for f in [self._pool.submit(ping) for _ in range(n)]:
                f.result()
        except BaseException:
            self.__exit__(KeyboardInterrupt, None, None)
            raise
        return self

    def __exit__(self, exc_type, *exc) -> None:
        if self._pool is not None:
            if exc_type is None:
                self._pool.shutdown(wait=True)
            else:  # an error or an interrupt: end the workers now, not after their chunks
                self._pool.stop()
            self._pool = None
        if self._env is not None:
            self._env.__exit__(exc_type, *exc)
            self._env = None

    def worker_pids(self) -> list[int]:
        """Process ids of the render workers (for measurements)."""
        return [] if self._pool is None else self._pool.worker_pids()

    def write(self, results: Sequence, path, *, titles: Sequence[str] | None = None,
              progress: Callable[[int], None] | None = None,
              settings: RenderSettings | None = None) -> Path:
        """Render ``results`` side by side (one pane each) into the MP4 at ``path``.

        ``progress(n)`` is called with the number of frames encoded since the last call.
        ``settings``: this video's own (e.g. another camera; default the renderer's).
        The results are all of one vehicle, drawn on its scene (models/scene.xml for
        the planar one, scene6.xml for the free one) unless the renderer was given a
        model.
        """
        if self._pool is None:
            raise RenderError("VideoRenderer.write called outside its 'with' block")
        settings = settings or self.settings
        tracks = make_tracks(results, settings, titles)
        if len({t.vehicle.name for t in tracks}) > 1:
            raise RenderError("cannot show planar and 6-DOF results in one video")
        job = RenderJob(tracks, settings, self.model_path)
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            job = dataclasses.replace(job, partial_output=str(tmp))
            with H264Writer(tmp, job.shape, settings.fps, crf=settings.crf,
                            preset=settings.preset,
                            options=[*_X264_EXTRA.get(settings.preset, ()),
                                     *_FFMPEG_ARGS]) as writer:
                self._encode(job, writer, progress)
        return path

    def _encode(self, job: RenderJob, writer, progress) -> None:
        step = job.settings.chunk
        bounds = [(a, min(a + step, job.n_frames)) for a in range(0, job.n_frames, step)]
        ahead = 2 * self.settings.n_workers
        pending: collections.deque = collections.deque()
        try:
            for a, b in bounds:
                pending.append(self._pool.submit(render_chunk, job, a, b))
                if len(pending) >= ahead:
                    self._drain(pending.popleft(), writer, progress)
            while pending:
                self._drain(pending.popleft(), writer, progress)
        finally:
            for f in pending:
                f.cancel()

    @staticmethod
    def _drain(future, writer, progress) -> None:
        frames = future.result()
        writer.write(frames)
        if progress is not None:
            progress(len(frames))


def render_video(results: Sequence, path, settings: RenderSettings | None = None, *,
                 titles: Sequence[str] | None = None, model_path=None,
                 progress: Callable[[int], None] | None = None) -> Path:
    """Replay one result (or several side by side) into the MP4 at ``path``."""
    with VideoRenderer(settings, model_path=model_path) as renderer:
        return renderer.write(results, path, titles=titles, progress=progress)
