"""Video settings and the frame timeline (which simulated instant each frame shows)."""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.validation import check_choice, check_int, check_positive

__all__ = ["CAMERAS", "MAX_FPS", "MAX_FRAMES", "MAX_FRAME_AREA", "MAX_FRAME_SIDE",
           "MAX_RENDER_WORKERS", "SCENE6_CAMERAS", "X264_PRESETS", "RenderSettings",
           "check_video", "frame_count", "frame_times"]

# "track": a camera that follows the vehicle; the others are cameras of models/scene.xml.
CAMERAS = ("track", "overview", "side", "chase")
# Cameras of the 6-DOF vehicle (models/auv6.xml) that the planar scene lacks: "astern"
# follows the vehicle from behind, so its roll and pitch show.
SCENE6_CAMERAS = ("astern",)
X264_PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium")
MAX_FPS = 240
# Frames per video: 100 s at the default speed and fps make 300; 100000 are ~55 min of
# video at 30 fps, hours of rendering on a software rasteriser.
MAX_FRAMES = 100_000
# The largest frame side: x264 refuses wider or taller frames ("Invalid argument"), and
# Mesa llvmpipe's off-screen framebuffer (GL_MAX_RENDERBUFFER_SIZE) is 16384 px too;
# check_video also takes the selected backend's own limit.
MAX_FRAME_SIDE = 16384
# H.264's largest frame (level 6.2): 139264 macroblocks of 16 x 16 px, e.g. 8192 x 4352.
MAX_FRAME_AREA = 139264 * 256
MAX_RENDER_WORKERS = 256


@dataclasses.dataclass(frozen=True)
class RenderSettings:
    """How a run is replayed into a video.

    ``width`` x ``height`` [px] per pane (even numbers, for yuv420p); ``fps`` video
    frames per second; ``speed`` simulated seconds per video second (the reference's
    period is 628 s, so the default 10 is a time-lapse: 100 s become 10 s of video);
    ``camera`` one of :data:`CAMERAS` (or :data:`SCENE6_CAMERAS`, for 6-DOF results);
    ``track_distance`` [m] and ``track_elevation`` [deg] of the tracking camera;
    ``workers`` render processes (None: one per core); ``chunk`` frames per task;
    ``crf`` the H.264 quality (lower is better, larger); ``preset`` the x264 speed
    preset (``"superfast"`` encodes ~30 % faster into files ~2.5x larger);
    ``path_segments`` the most line segments drawn for each of the travelled and
    reference paths.
    """

    width: int = 640
    height: int = 480
    fps: int = 30
    speed: float = 10.0
    camera: str = "track"
    track_distance: float = 6.0
    track_elevation: float = -35.0
    track_azimuth: float = -120.0
    workers: int | None = None
    chunk: int = 6
    crf: int = 26
    preset: str = "veryfast"
    path_segments: int = 150

    def __post_init__(self):
        p = "RenderSettings."
        for name in ("width", "height"):
            value = check_int(p + name, getattr(self, name), minimum=16)
            if value % 2 or value > MAX_FRAME_SIDE:
                raise ConfigError(p + name, value,
                                  f"an even number of pixels from 16 to {MAX_FRAME_SIDE}")
        fps = check_int(p + "fps", self.fps, minimum=1)
        if fps > MAX_FPS:
            raise ConfigError(p + "fps", fps, f"an integer from 1 to {MAX_FPS}")
        object.__setattr__(self, "speed", check_positive(p + "speed", self.speed))
        check_choice(p + "camera", self.camera, CAMERAS + SCENE6_CAMERAS)
        check_positive(p + "track_distance", self.track_distance)
        if self.workers is not None:
            workers = check_int(p + "workers", self.workers, minimum=1)
            if workers > MAX_RENDER_WORKERS:
                raise ConfigError(p + "workers", workers,
                                  f"an integer from 1 to {MAX_RENDER_WORKERS}")
        check_int(p + "chunk", self.chunk, minimum=1)
        check_int(p + "crf", self.crf, minimum=0)
        check_choice(p + "preset", self.preset, X264_PRESETS)
        check_int(p + "path_segments", self.path_segments, minimum=1)

    @property
    def n_workers(self) -> int:
        return self.workers or max(1, os.cpu_count() or 1)

    def replace(self, **changes) -> RenderSettings:
        return dataclasses.replace(self, **changes)


def frame_count(t_end: float, settings: RenderSettings) -> int:
    """Number of frames of a replay of ``t_end`` simulated seconds (at least one)."""
    step = settings.speed / settings.fps
    frames = t_end / step + 1e-9
    return int(math.floor(frames)) + 1 if frames < 2.0 ** 62 else 2 ** 62


def _round_up(x: float) -> float:
    """``x`` rounded up to 3 significant digits (a bound that is safe to print)."""
    if not 0.0 < x < math.inf:
        return x
    unit = 10.0 ** (math.floor(math.log10(x)) - 2)
    return math.ceil(x / unit * (1 - 1e-12)) * unit


def check_video(settings: RenderSettings, t_end: float, *, panes: int = 1,
                max_side: int | None = None) -> int:
    """The number of frames of a ``panes``-wide replay of ``t_end`` seconds, after
    checking it is a video that can be rendered and encoded: at most
    :data:`MAX_FRAMES` frames, a frame (panes side by side) at most
    :data:`MAX_FRAME_SIDE` px (and ``max_side``, the GL backend's off-screen limit)
    wide and high and :data:`MAX_FRAME_AREA` px in all. A ConfigError names the field."""
    p, s = "RenderSettings.", settings
    n = frame_count(t_end, s)
    if n > MAX_FRAMES:
        least = _round_up(t_end * s.fps / (MAX_FRAMES - 1))
        raise ConfigError(p + "speed", s.speed,
                          f">= {least:.3g} for {t_end:g} s at {s.fps} fps (a video of at "
                          f"most {MAX_FRAMES} frames; this one would have "
                          f"{n if n < 10 ** 7 else f'{n:.3g}'})")
    side = MAX_FRAME_SIDE if max_side is None else min(MAX_FRAME_SIDE, max_side)
    reason = (f"the frame, {panes} panes side by side, is at most {side} px wide"
              + ("" if side == MAX_FRAME_SIDE else " on this OpenGL backend"))
    if s.width * panes > side:
        raise ConfigError(p + "width", s.width,
                          f"an even number of pixels from 16 to {side // panes // 2 * 2} "
                          f"({reason})")
    if s.height > side:
        raise ConfigError(p + "height", s.height,
                          f"an even number of pixels from 16 to {side // 2 * 2} (the frame "
                          f"is at most {side} px high on this OpenGL backend)")
    if s.width * panes * s.height > MAX_FRAME_AREA:
        widest = min(MAX_FRAME_AREA // (panes * s.height), side // panes) // 2 * 2
        raise ConfigError(p + "width", s.width,
                          f"an even number of pixels from 16 to {widest} at height "
                          f"{s.height} (H.264 takes frames of at most {MAX_FRAME_AREA} px; "
                          f"{panes} panes of {s.width} x {s.height} make "
                          f"{s.width * panes * s.height})")
    return n


def frame_times(t_end: float, settings: RenderSettings) -> np.ndarray:
    """Simulated time [s] shown by each frame: ``k * speed / fps`` for k = 0, 1, ...
    up to ``t_end`` (always at least one frame; at most :data:`MAX_FRAMES`)."""
    n = check_video(settings, t_end)
    return np.arange(n) * (settings.speed / settings.fps)
