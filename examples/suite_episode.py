"""Run one AUV suite episode with a controller and render it off-screen.

    python examples/suite_episode.py --task track_circle --controller hybrid \
        --seconds 10 --out runs/episode.mp4     # or a .png: a strip of frames

Writes ``runs/suite_episode.mp4`` by default. MP4 goes through mediapy with
imageio-ffmpeg's bundled ffmpeg; the file is written whole or not at all. Without a
display and with ``MUJOCO_GL`` unset, importing the suite picks ``egl`` (else
``osmesa``) for off-screen rendering.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import imageio_ffmpeg
import mediapy
import numpy as np
from tqdm import tqdm

from auv_mujoco import suite
from auv_mujoco.clitools import number
from auv_mujoco.controllers import CONTROLLERS
from auv_mujoco.errors import AUVError
from auv_mujoco.io import atomic_path
from auv_mujoco.suite.policy import ControllerPolicy

__all__ = ["main", "render_episode"]


# The registered laws that act in the plane (the suite's tasks are planar).
PLANE_CONTROLLERS = sorted(c for c in CONTROLLERS
                           if not getattr(CONTROLLERS.lookup(c), "in_depth_only", False))


def _random_policy(env, seed):
    rng = np.random.default_rng(seed)
    return lambda time_step: rng.uniform(-1.0, 1.0, env.action_spec().shape)


def render_episode(env, policy, *, fps: float, height: int, width: int, camera: str,
                   progress=None):
    """Frames (time-major, ``(F, height, width, 3)`` uint8) every ``1 / fps`` s of the
    episode, and the rewards of every step; ``progress()`` is called after each step."""
    stride = max(1, round(1.0 / (fps * env.control_timestep())))
    time_step = env.reset()
    frames = [env.physics.render(height, width, camera_id=camera)]
    rewards = []
    while not time_step.last():
        time_step = env.step(policy(time_step))
        rewards.append(time_step.reward)
        if progress is not None:
            progress()
        if len(rewards) % stride == 0:
            frames.append(env.physics.render(height, width, camera_id=camera))
    return np.array(frames), np.array(rewards)


def _write(path: Path, frames: np.ndarray, fps: float, strip: int) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        if path.suffix.lower() == ".png":
            pick = np.linspace(0, len(frames) - 1, min(strip, len(frames))).round().astype(int)
            mediapy.write_image(tmp, np.concatenate(frames[pick], axis=1), fmt="png")
        else:
            mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
            mediapy.write_video(tmp, frames, fps=fps, ffmpeg_args=["-f", "mp4"])


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", choices=suite.ALL_TASKS, default="track_lissajous")
    p.add_argument("--controller", choices=[*PLANE_CONTROLLERS, "random"], default="hybrid")
    p.add_argument("--seconds", type=number("float", 0.0, strict=True), default=10.0,
                   help="episode length [s]")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=Path("runs/suite_episode.mp4"),
                   help=".mp4 or .png (default: %(default)s)")
    p.add_argument("--fps", type=number("float", 0.0, strict=True), default=20.0)
    p.add_argument("--strip", type=number("int", 1), default=None,
                   help="frames in a .png strip (default 6)")
    p.add_argument("--camera", default="chase", help="a camera of models/scene.xml")
    p.add_argument("--size", type=int, nargs=2, default=(240, 320), metavar=("H", "W"))
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.out.suffix.lower() not in (".mp4", ".png"):
        print(f"error: --out={args.out} must end in .mp4 or .png", file=sys.stderr)
        return 2
    if args.strip is not None and args.out.suffix.lower() != ".png":
        print("error: --strip is for a .png --out (a video has every frame)", file=sys.stderr)
        return 2
    args.strip = 6 if args.strip is None else args.strip
    try:
        env = suite.load(args.task, {"random": args.seed, "time_limit": args.seconds})
        policy = (_random_policy(env, args.seed) if args.controller == "random"
                  else ControllerPolicy(env, args.controller))
        steps = round(args.seconds / env.control_timestep())
        with tqdm(total=steps, desc=f"{args.task} / {args.controller}", unit="step",
                  disable=args.quiet) as bar:
            frames, rewards = render_episode(env, policy, fps=args.fps, height=args.size[0],
                                             width=args.size[1], camera=args.camera,
                                             progress=bar.update)
        _write(args.out, frames, args.fps, args.strip)
    except (AUVError, ValueError, RuntimeError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"{args.task} / {args.controller}: {len(rewards)} steps, mean reward "
          f"{rewards.mean():.3f}, {len(frames)} frames -> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
