"""Rendering: tiny off-screen videos decode to the expected frames; every camera shows
the vehicle; settings and errors."""

import dataclasses

import imageio_ffmpeg
import mujoco
import numpy as np
import pytest

from auv_mujoco import ConfigError, RenderError, Result, simulate
from auv_mujoco.mujoco.model import HULL_NAME, VEHICLE_MODEL, load_model
from auv_mujoco.render import (
    CAMERAS,
    RenderSettings,
    VideoRenderer,
    frame_times,
    make_tracks,
    render_video,
)
from auv_mujoco.render import backend as backend_module
from auv_mujoco.render.polyline import simplify
from auv_mujoco.render.worker import RenderJob, render_chunk

TINY = RenderSettings(width=64, height=64, fps=10, speed=1.0, workers=1, chunk=3)


def synthetic(t_end: float, lag: float = 0.05) -> Result:
    t = np.arange(0.0, t_end + 5e-4, 1e-3)
    eta_d = np.column_stack([8 * np.sin(0.5 * t), 10 * np.sin(0.5 * t), 0 * t])
    eta = eta_d - lag
    eta[:, 2] = 0.5 * t  # the hull turns, so consecutive frames differ
    z = np.zeros_like(eta)
    return Result(t=t, eta=eta, nu=z, eta_d=eta_d, tau=z,
                  metadata={"controller": "hybrid", "engine": "test"})


def _backend_or_skip() -> str:
    try:
        return backend_module.select_backend()
    except RenderError as exc:
        pytest.skip(f"no off-screen OpenGL backend: {exc}")


def decode(path) -> np.ndarray:
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    return np.stack([np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in gen])


@pytest.fixture(scope="module")
def renderer():
    _backend_or_skip()
    with VideoRenderer(TINY) as r:
        yield r


def test_frame_times_closed_form():
    times = frame_times(100.0, RenderSettings())  # 10x at 30 fps: a frame per 1/3 s
    assert times.shape == (301,)
    np.testing.assert_allclose(np.diff(times), 1.0 / 3.0)
    assert times[-1] == pytest.approx(100.0)
    assert frame_times(0.05, TINY).tolist() == [0.0]


def test_tiny_render_decodes_to_every_frame(renderer, tmp_path):
    path = renderer.write([synthetic(0.7)], tmp_path / "tiny.mp4")
    frames = decode(path)
    assert frames.shape == (8, 64, 64, 3)  # t = 0, 0.1, ..., 0.7 s at 10 fps, 1x
    assert frames[0].std() > 5.0  # not a constant picture
    assert np.abs(frames[-1].astype(int) - frames[0]).mean() > 0.5  # the scene moved
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tiny.mp4"]


def test_side_by_side_is_two_panes_wide(renderer, tmp_path):
    path = renderer.write([synthetic(0.3), synthetic(0.5, lag=1.0)], tmp_path / "pair.mp4",
                          titles=["FSMC", "hybrid"])
    frames = decode(path)
    assert frames.shape == (4, 64, 128, 3)  # the shorter run sets the length
    left, right = frames[-1, :, :64], frames[-1, :, 64:]
    assert not np.array_equal(left, right)


def test_interrupted_render_leaves_no_file(renderer, tmp_path):
    def stop(n):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        renderer.write([synthetic(2.0)], tmp_path / "cut.mp4", progress=stop)
    assert list(tmp_path.iterdir()) == []


def test_render_workers_do_not_import_the_encoders_modules(renderer, tmp_path):
    # A render process only renders: mediapy (and the matplotlib it imports) is the
    # encoding side's, in the main process; importing it cost every worker's start-up.
    renderer.write([synthetic(0.2)], tmp_path / "w.mp4")  # the worker has rendered
    check = "sorted({'mediapy', 'matplotlib', 'imageio_ffmpeg'} & set(__import__('sys').modules))"
    assert renderer._pool.submit(eval, check).result() == []


def test_encoder_failure_is_one_line_and_leaves_no_ffmpeg(tmp_path):
    from auv_mujoco.render.encoder import H264Writer

    bad = tmp_path / "missing" / "v.mp4"  # ffmpeg cannot open it
    frames = np.zeros((2, 16, 16, 3), np.uint8)
    with pytest.raises(RenderError, match=r"ffmpeg failed .*v\.mp4") as info:
        with H264Writer(bad, (16, 16), 10, crf=26, preset="veryfast") as writer:
            proc = writer._proc
            writer.write(frames)
    assert "\n" not in str(info.value)
    assert proc.poll() is not None  # ended and reaped
    with pytest.raises(RenderError, match="16x16 RGB uint8"):
        H264Writer(tmp_path / "v.mp4", (16, 16), 10, crf=26, preset="veryfast").write(
            np.zeros((16, 8, 3), np.uint8))


def test_render_video_one_call(tmp_path):
    _backend_or_skip()
    path = render_video([synthetic(0.2)], tmp_path / "v" / "one.mp4", TINY)
    assert decode(path).shape[0] == 3


def test_settings_are_validated():
    with pytest.raises(ConfigError, match=r"RenderSettings.width=63 is invalid: expected an "
                                          r"even number"):
        RenderSettings(width=63)
    with pytest.raises(ConfigError, match="RenderSettings.speed"):
        RenderSettings(speed=0.0)
    with pytest.raises(ConfigError, match="RenderSettings.camera"):
        RenderSettings(camera="drone")


def test_no_backend_is_one_line_naming_both(monkeypatch):
    reasons = {"egl": "EGL: no display", "osmesa": "libOSMesa.so: not found"}
    monkeypatch.setattr(backend_module, "probe_backend", reasons.get)
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    with pytest.raises(RenderError) as info:
        backend_module.select_backend.__wrapped__()
    message = str(info.value)
    assert "\n" not in message
    assert "MUJOCO_GL=egl: EGL: no display" in message
    assert "MUJOCO_GL=osmesa: libOSMesa.so: not found" in message
    assert "--no-video" in message


def test_backend_order_prefers_the_users_choice(monkeypatch):
    tried = []
    monkeypatch.setattr(backend_module, "probe_backend",
                        lambda b: tried.append(b) or ("fails" if b != "osmesa" else None))
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    assert backend_module.select_backend.__wrapped__() == "osmesa"
    assert tried == ["osmesa"]
    monkeypatch.delenv("MUJOCO_GL")
    tried.clear()
    assert backend_module.select_backend.__wrapped__() == "osmesa"
    assert tried == ["egl", "osmesa"]


def test_simplify_straight_path_and_tolerance():
    s = np.linspace(0, 1, 1001)
    line = np.column_stack([8 * s, 10 * s])
    assert simplify(line).tolist() == [0, 1000]  # the paper's reference is a segment
    wiggle = np.column_stack([s, 0.01 * np.sin(20 * s)])
    keep = simplify(wiggle, tolerance=1e-3)
    assert keep[0] == 0 and keep[-1] == 1000 and 5 < keep.size < 200
    approx = np.interp(wiggle[:, 0], wiggle[keep, 0], wiggle[keep, 1])
    assert np.abs(approx - wiggle[:, 1]).max() <= 1e-3 + 1e-12
    assert simplify(wiggle, tolerance=1e-6, max_vertices=20).size <= 20


# Every camera: raw frames (no video compression) of a short closed-loop run. 320x240 keeps
# the hull ~50 px in the overview camera 30 m above the seabed.
CAMERA_VIEW = RenderSettings(width=320, height=240, fps=2, speed=1.0, workers=1, chunk=5)
HULL_MIN_PX = 20  # pixels of hull colour required in every frame
HULL_CHROMA_TOL = 0.1  # distance of r, g, b / (r + g + b) from the hull's
DARK_LEVEL = 10  # a pixel whose channels are all below this is black


def hull_rgb() -> np.ndarray:
    """The hull's colour (0..1) as the MJCF scene gives it: its material's, else its own."""
    model = load_model()
    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, HULL_NAME)
    mid = model.geom_matid[gid]
    return np.array((model.mat_rgba[mid] if mid >= 0 else model.geom_rgba[gid])[:3], float)


def seabed_colours() -> np.ndarray:
    """The distinct colours (0..1) of the seabed's texture in the MJCF scene."""
    model = load_model()
    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "seabed")
    tex = model.mat_texid[model.geom_matid[gid]][mujoco.mjtTextureRole.mjTEXROLE_RGB]
    adr, n = model.tex_adr[tex], model.tex_width[tex] * model.tex_height[tex]
    texels = model.tex_data[adr: adr + 3 * n].reshape(-1, 3)
    return np.unique(texels, axis=0) / 255.0


def hull_pixels(frame: np.ndarray, rgb: np.ndarray) -> int:
    """Pixels of ``frame`` (uint8) with the hull's hue: chromaticity within
    HULL_CHROMA_TOL of ``rgb``'s and at least 30 % of its brightness (shading varies)."""
    p = frame.reshape(-1, 3).astype(float) / 255.0
    total = p.sum(axis=1)
    chroma = p / np.maximum(total, 1e-9)[:, None]
    near = np.linalg.norm(chroma - rgb / rgb.sum(), axis=1) < HULL_CHROMA_TOL
    return int(np.count_nonzero(near & (total > 0.3 * rgb.sum())))


@pytest.fixture(scope="module")
def short_run() -> Result:
    return simulate("hybrid", "analytic", duration=2.0)


def test_hull_colour_is_told_from_the_seabed():
    rgb = hull_rgb()
    hull = np.full((4, 4, 3), np.round(255 * rgb * 0.8), np.uint8)  # a shaded hull
    assert hull_pixels(hull, rgb) == 16
    for floor in seabed_colours():  # the seabed's squares and edges: as given, lit brighter
        assert hull_pixels(np.full((4, 4, 3), np.round(255 * floor[:3]), np.uint8), rgb) == 0
        assert hull_pixels(np.full((4, 4, 3), np.round(200 * floor[:3] / floor[:3].max()),
                                   np.uint8), rgb) == 0
    assert hull_pixels(np.zeros((4, 4, 3), np.uint8), rgb) == 0


@pytest.mark.parametrize("camera", CAMERAS)
def test_every_camera_shows_the_vehicle(camera, render_process, short_run):
    settings = CAMERA_VIEW.replace(camera=camera)
    job = RenderJob(make_tracks([short_run], settings), settings)
    assert job.n_frames == 5  # t = 0, 0.5, ..., 2 s
    frames = render_process.submit(render_chunk, job, 0, job.n_frames).result()
    assert frames.shape == (5, 240, 320, 3)
    rgb = hull_rgb()
    for k, frame in enumerate(frames):
        dark = np.count_nonzero(frame.max(axis=2) < DARK_LEVEL) / (frame.size // 3)
        assert dark < 0.5 and frame.mean() > 40.0, (
            f"camera {camera!r}, frame {k}: {dark:.0%} black, mean level {frame.mean():.1f}")
        n = hull_pixels(frame, rgb)
        assert n >= HULL_MIN_PX, f"camera {camera!r}, frame {k}: {n} hull pixels"


def test_vehicle_out_of_view_has_no_hull_pixels(render_process, short_run):
    """The hull count sees the vehicle, not the scene: far from the overview camera's
    field (the path is within 10 m of the origin) it is 0."""
    settings = CAMERA_VIEW.replace(camera="overview")
    far = dataclasses.replace(short_run, eta=short_run.eta + np.array([100.0, 100.0, 0.0]))
    job = RenderJob(make_tracks([far], settings), settings)
    frames = render_process.submit(render_chunk, job, 0, 1).result()
    assert hull_pixels(frames[0], hull_rgb()) == 0
    assert frames[0].mean() > 40.0


def test_camera_missing_from_the_model_is_a_render_error(render_process, short_run):
    settings = CAMERA_VIEW.replace(camera="overview")
    job = RenderJob(make_tracks([short_run], settings), settings, str(VEHICLE_MODEL))
    with pytest.raises(RenderError, match=r"has no camera named 'overview' \(its cameras: "
                                          r"'chase'\)"):
        render_process.submit(render_chunk, job, 0, 1).result()
