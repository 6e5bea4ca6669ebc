"""What runs inside a render process: one cached :class:`FrameRenderer`, chunk by chunk.

The process must have been started with ``MUJOCO_GL`` set (``backend_environment``),
because importing this module imports ``mujoco``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from auv_mujoco.processes import remove_on_exit
from auv_mujoco.render.scene import FrameRenderer, Track
from auv_mujoco.render.settings import RenderSettings

__all__ = ["RenderJob", "ping", "render_chunk"]

_CACHE: dict[tuple, FrameRenderer] = {}


@dataclasses.dataclass(frozen=True)
class RenderJob:
    """One video: its panes' tracks, the settings, the MJCF scene (None: default) and
    the temporary file the encoder is writing (removed if this worker is ended early:
    the parent may be gone, and nobody else would)."""

    tracks: tuple[Track, ...]
    settings: RenderSettings
    model_path: str | None = None
    partial_output: str | None = None

    @property
    def n_frames(self) -> int:
        return int(self.tracks[0].t.shape[0])

    @property
    def vehicle(self):
        """The tracks' vehicle (its scene is the default model)."""
        return self.tracks[0].vehicle

    @property
    def shape(self) -> tuple[int, int]:
        """(height, width) of a frame: the panes side by side."""
        return self.settings.height, self.settings.width * len(self.tracks)


def _renderer(job: RenderJob) -> FrameRenderer:
    key = (job.settings, len(job.tracks), job.model_path, job.vehicle.name)
    if key not in _CACHE:
        for old in _CACHE.values():
            old.close()
        _CACHE.clear()
        _CACHE[key] = FrameRenderer(job.settings, len(job.tracks), job.model_path,
                                       job.vehicle)
    return _CACHE[key]


def ping() -> bool:
    """A no-op task that makes the pool start its processes."""
    return True


def render_chunk(job: RenderJob, start: int, stop: int) -> np.ndarray:
    """Frames ``start`` to ``stop - 1`` of ``job``: ``(stop - start, height, width, 3)``."""
    if job.partial_output is not None:
        remove_on_exit(job.partial_output)
    renderer = _renderer(job)
    out = np.empty((stop - start, *job.shape, 3), np.uint8)
    for i, k in enumerate(range(start, stop)):
        out[i] = renderer.render(list(job.tracks), k)[::-1]
    return out
