"""The videos' look: the 6-DOF view has water, not black, above the horizon; the seabed's
squares stream past the tracking camera; the drawn reference is the run's own (a
circle on the circle reference); the 6-DOF video follows the job's camera."""

import types
from pathlib import Path

import numpy as np

from auv_mujoco import Result
from auv_mujoco.render import RenderSettings, make_tracks
from auv_mujoco.render.worker import RenderJob, render_chunk
from auv_mujoco.vehicles import FREE, PLANAR

SMALL = RenderSettings(width=96, height=72, fps=1, speed=1.0, workers=1, chunk=4)


def straight_run(vehicle=PLANAR, t_end: float = 3.0) -> Result:
    """A vehicle heading +x at 1 m/s on its reference, level (a free one 0.5 m down)."""
    t = np.arange(0.0, t_end + 5e-4, 0.01)
    eta_d = np.column_stack([t, 0 * t, 0 * t])
    eta = eta_d.copy()
    if vehicle is FREE:
        eta = np.column_stack([t, 0 * t, -0.5 + 0 * t, 0 * t, 0 * t, 0 * t])
    z = np.zeros_like(eta)
    return Result(t=t, eta=eta, nu=z, eta_d=eta_d, tau=z,
                  metadata={"controller": "hybrid", "engine": "test", "vehicle": vehicle.name})


def frames(pool, results, settings) -> np.ndarray:
    job = RenderJob(make_tracks(results, settings), settings)
    return pool.submit(render_chunk, job, 0, job.n_frames).result()


def test_six_dof_view_has_water_above_the_horizon_and_follows_the_camera(render_process):
    """From astern the top of the frame is background: water-coloured (blue-green, not
    black); the tracking camera shows another picture of the same instant."""
    astern, track = (frames(render_process, [straight_run(FREE, 0.0)],
                            SMALL.replace(camera=c))[0] for c in ("astern", "track"))
    # the overlay's box sits top left: the right half of the top rows
    rgb = astern[: SMALL.height // 5, SMALL.width // 2:].reshape(-1, 3).mean(axis=0)
    assert rgb.sum() > 120 and rgb[2] > rgb[0] + 20, rgb
    assert np.abs(astern.astype(int) - track).mean() > 10.0


def test_seabed_streams_past_the_tracking_camera(render_process):
    """The vehicle moves 1.5 m along x between two frames (the tracking camera keeps it in
    place): the seabed below it, textured with squares, looks different."""
    shots = frames(render_process, [straight_run(PLANAR, 1.5)],
                   SMALL.replace(fps=2, speed=1.5))  # t = 0 and 0.75 s ... 1.5 s
    seabed_a, seabed_b = (s[-SMALL.height // 4:, : SMALL.width // 3].astype(int)
                          for s in (shots[0], shots[-1]))  # bottom left: seabed alone
    assert seabed_a.std() > 8.0  # squares, not a flat colour
    assert np.abs(seabed_a - seabed_b).mean() > 8.0


def circle_run() -> Result:
    """The circle reference's path (radius 5 m about (-5, 0), once round), followed."""
    t = np.arange(0.0, 126.0, 0.1)
    w = 0.05
    eta_d = np.column_stack([-5 + 5 * np.cos(w * t), 5 * np.sin(w * t), w * t + np.pi / 2])
    return Result(t=t, eta=eta_d.copy(), nu=np.zeros_like(eta_d), eta_d=eta_d,
                  tau=np.zeros_like(eta_d), metadata={"controller": "hybrid", "engine": "test"})


def test_circle_reference_is_drawn_as_its_circle(render_process):
    """In the overview camera (30 m above the origin, 45 deg field) the reference's green
    pixels lie on the circle's image: 5 m about (-5, 0) m, and all around it."""
    s = RenderSettings(width=160, height=120, fps=1, speed=125.0, workers=1, chunk=1,
                       camera="overview")
    frame = frames(render_process, [circle_run()], s)[-1].astype(int)
    r, g, b = frame[..., 0], frame[..., 1], frame[..., 2]
    ys, xs = np.nonzero((g > r + 50) & (g > b + 20))
    m_per_px = 2 * 30.32 * np.tan(np.radians(22.5)) / s.height  # at the path's depth
    cx, cy = s.width / 2 - 0.5 + -5.0 / m_per_px, s.height / 2 - 0.5
    radius = np.hypot(xs - cx, ys - cy) * m_per_px
    assert xs.size > 100
    assert np.abs(np.median(radius) - 5.0) < 0.3 and np.percentile(np.abs(radius - 5), 95) < 0.6
    angles = np.degrees(np.arctan2(ys - cy, xs - cx))
    assert np.histogram(angles, bins=8, range=(-180, 180))[0].min() > 3  # all round


def test_six_dof_video_follows_the_job_camera():
    """The main job's 6-DOF video uses --camera (the job's RenderSettings), as the planar
    videos do."""
    from auv_mujoco.run import job as job_module

    spec = types.SimpleNamespace(role=job_module.SIX_DOF_VIDEO_ROLE, controller="hybrid",
                                 label="mujoco-hybrid-6dof-offset")
    study = type("S", (), {"first_engine": lambda self: None,
                           "__iter__": lambda self: iter([(spec, object())])})()
    render = RenderSettings(camera="overview")
    job = types.SimpleNamespace(out=Path("out"), videos=Path("out/videos"), render=render)
    plan = job_module._video_plan(job, study)
    assert len(plan) == 1
    settings = plan[0][4] or job.render
    assert settings.camera == "overview"
