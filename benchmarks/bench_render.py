"""Off-screen rendering speed: naive MuJoCo Renderer against auv_mujoco.render.

    python benchmarks/bench_render.py [--frames 150] [--width 640] [--height 480]

Prints frames/s (wall clock, rendering + H.264 encoding to a real MP4) for
- ``naive``, a fixed baseline: a plain ``mujoco.Renderer`` in one process, frames only
  (no encoding, no overlay or paths), on the shipped ``models/scene.xml`` seen from the
  same tracking camera, with MuJoCo's stock rendering settings set here whatever
  ``models/world.xml`` says (4x multisampling, a 4096 px shadow map, shadows from the
  light, the renderer's default scene flags: shadows, reflections, skybox, no fog), so
  that the row keeps its meaning as the scene's own look is tuned;
- ``ours`` with 1 and with ``--workers`` render processes, including encoding;
and the CPU milliseconds per frame (naive: its process's CPU time), in the steady state
for ours: summed over all processes and split into the render processes' share,
ffmpeg's (H.264 encoding and its RGB to YUV conversion) and this process's (receiving
the frames and piping them to ffmpeg). The machine may be shared: compare the ratios
printed within one run, not numbers across runs; CPU time per frame is steadier under
load than frames/s.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from auv_mujoco.render import RenderSettings, VideoRenderer, select_backend
from auv_mujoco.render.backend import backend_environment
from auv_mujoco.result import Result


def synthetic_result(duration: float, dt: float = 0.01) -> Result:
    """A run shaped like the paper's (a lagging vehicle on the sine path), no simulation."""
    t = np.arange(0.0, duration + dt / 2, dt)
    s = np.sin(0.01 * t)
    eta_d = np.column_stack([8 * s, 10 * s, np.zeros_like(t)])
    lag = 0.05 * (1 - np.exp(-t / 5.0))
    eta = eta_d - np.column_stack([lag, 1.2 * lag, -0.1 * np.sin(0.05 * t)])
    z = np.zeros_like(eta)
    return Result(t=t, eta=eta, nu=z, eta_d=eta_d, tau=z,
                  metadata={"controller": "hybrid", "engine": "synthetic"})


def _proc_cpu_seconds(pid: int) -> float:
    """utime + stime of a live process from /proc (Linux), 0 where unavailable."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _cpu_seconds(who: int) -> float:
    """CPU seconds of this process (RUSAGE_SELF) or of its finished children
    (RUSAGE_CHILDREN: ffmpeg, once a video is written)."""
    usage = resource.getrusage(who)
    return usage.ru_utime + usage.ru_stime


def _naive_worker(frames: int, width: int, height: int, queue) -> None:
    import mujoco

    from auv_mujoco.mujoco.model import load_model, resolve_ids

    model = load_model()  # models/scene.xml as shipped
    # MuJoCo's stock settings, whatever the scene sets (see the module docstring).
    model.vis.quality.offsamples = 4
    model.vis.quality.shadowsize = 4096
    model.light_castshadow[:] = 1
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    ids = resolve_ids(model)
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, height, width)
    camera = mujoco.MjvCamera()
    settings = RenderSettings()
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = ids.body
    camera.distance, camera.elevation, camera.azimuth = (
        settings.track_distance, settings.track_elevation, settings.track_azimuth)
    for k in range(frames + 5):
        if k == 5:  # after a warm-up
            wall, cpu = time.perf_counter(), time.process_time()
        data.qpos[ids.qpos[0]] = 0.01 * k
        mujoco.mj_forward(model, data)
        renderer.update_scene(data, camera=camera)
        renderer.render()
    queue.put((frames / (time.perf_counter() - wall), (time.process_time() - cpu) / frames))


def naive_fps(backend: str, frames: int, width: int, height: int) -> tuple[float, float]:
    """(frames/s, CPU s per frame) of the naive baseline, in a fresh process."""
    ctx = multiprocessing.get_context("spawn")
    queue = ctx.Queue()
    p = ctx.Process(target=_naive_worker, args=(frames, width, height, queue))
    with backend_environment(backend):  # one llvmpipe thread, as the render workers
        p.start()
    fps, cpu = queue.get()
    p.join()
    return fps, cpu


def ours_fps(settings: RenderSettings, frames: int,
             out: Path) -> tuple[float, dict[str, float]]:
    """(wall frames/s of write(), CPU s per frame of the render processes, of ffmpeg
    and of this process), measured after a warm-up video (steady state)."""
    result = synthetic_result(frames * settings.speed / settings.fps)
    with VideoRenderer(settings) as renderer:
        renderer.write([synthetic_result(4 * settings.speed / settings.fps)], out)  # warm-up
        pids = renderer.worker_pids()
        before = (sum(map(_proc_cpu_seconds, pids)),
                  _cpu_seconds(resource.RUSAGE_CHILDREN), _cpu_seconds(resource.RUSAGE_SELF))
        start = time.perf_counter()
        renderer.write([result], out)
        wall = time.perf_counter() - start
        after = (sum(map(_proc_cpu_seconds, pids)),
                 _cpu_seconds(resource.RUSAGE_CHILDREN), _cpu_seconds(resource.RUSAGE_SELF))
    parts = {k: (b - a) / frames
             for k, a, b in zip(("render", "ffmpeg", "main"), before, after, strict=True)}
    return frames / wall, parts


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--frames", type=int, default=150)
    p.add_argument("--width", type=int, default=640)
    p.add_argument("--height", type=int, default=480)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = p.parse_args(argv)
    backend = select_backend()
    print(f"backend MUJOCO_GL={backend}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.2f}, {args.width}x{args.height}, {args.frames} frames")
    naive, naive_cpu = naive_fps(backend, args.frames, args.width, args.height)
    print(f"naive   1 process : {naive:6.1f} frames/s (no encoding); CPU/frame "
          f"{naive_cpu * 1e3:.1f} ms")
    with tempfile.TemporaryDirectory() as tmp:
        for workers in sorted({1, args.workers}):
            s = RenderSettings(width=args.width, height=args.height, workers=workers)
            fps, cpu = ours_fps(s, args.frames, Path(tmp) / f"bench{workers}.mp4")
            print(f"ours    {workers} process{'es' if workers > 1 else '  '}: {fps:6.1f} "
                  f"frames/s incl. H.264 ({fps / naive:.1f}x naive); CPU/frame "
                  f"{sum(cpu.values()) * 1e3:.1f} ms = render {cpu['render'] * 1e3:.1f} "
                  f"+ ffmpeg {cpu['ffmpeg'] * 1e3:.1f} + main {cpu['main'] * 1e3:.1f}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
