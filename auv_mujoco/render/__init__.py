"""Off-screen replay of results in the MuJoCo scene, into MP4 (H.264, bundled ffmpeg).

``render_video([result], "videos/run.mp4")`` replays one run; two results give the
side-by-side video (e.g. FSMC | hybrid). :class:`VideoRenderer` keeps its render
processes for several videos. The GL backend is ``MUJOCO_GL=egl``, else ``osmesa``
(:func:`select_backend`); if neither works, a one-line :class:`RenderError` says so.

The main process's side (:mod:`~auv_mujoco.render.video` and the encoder,
:mod:`~auv_mujoco.render.ffmpeg`) is imported on first use of its names, so a render
worker process, which imports only :mod:`~auv_mujoco.render.worker`, starts without it.
"""

from __future__ import annotations

import importlib

from auv_mujoco.render.backend import BACKENDS, select_backend
from auv_mujoco.render.settings import CAMERAS, RenderSettings, frame_times

__all__ = [
    "BACKENDS",
    "CAMERAS",
    "RenderSettings",
    "VideoRenderer",
    "ffmpeg_exe",
    "frame_times",
    "make_tracks",
    "render_video",
    "select_backend",
]

# Names imported on first use, and the module of each.
_LAZY = {"VideoRenderer": "video", "make_tracks": "video", "render_video": "video",
         "ffmpeg_exe": "ffmpeg"}


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
