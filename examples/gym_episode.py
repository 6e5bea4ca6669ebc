"""Run a random policy and one of the study's controllers through the Gymnasium API.

    python examples/gym_episode.py --task TrackCircle --controller hybrid --seconds 10

Both policies run one episode of the same seed on ``auv_mujoco/<task>-v0``; each prints
its return and final tracking error. The controller's episode is rendered off-screen
(``render_mode="rgb_array"``) into a strip of frames, ``runs/gym_episode.png`` by
default (``--out``; ``--no-render`` writes nothing).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import gymnasium
import mediapy
import numpy as np
from tqdm import tqdm

import auv_mujoco.gym as auv_gym
from auv_mujoco.clitools import number
from auv_mujoco.controllers import CONTROLLERS
from auv_mujoco.errors import AUVError
from auv_mujoco.io import atomic_path

__all__ = ["main", "run_episode"]

TASKS = {auv_gym.env_id(t).split("/")[1].removesuffix("-v0"): t for t in auv_gym.ENV_IDS}
# The registered laws that act in the plane (the suite's tasks are planar).
PLANE_CONTROLLERS = sorted(c for c in CONTROLLERS
                           if not getattr(CONTROLLERS.lookup(c), "in_depth_only", False))


def run_episode(env, policy, *, seed: int, seconds: float, frames: int = 0,
                progress=None) -> dict:
    """One episode (``seconds`` long) of ``policy(obs) -> action`` from
    ``env.reset(seed=seed)``: its return, step count, final distance to the reference [m]
    and ``frames`` evenly spaced frames (``env.render()``); ``progress()`` is called
    after each step."""
    obs, info = env.reset(seed=seed)
    base = env.unwrapped
    total, steps, images = 0.0, 0, []
    every = max(1, round(seconds / base.dm_env.control_timestep() / max(frames, 1)))
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        if progress is not None:
            progress()
        done = terminated or truncated
        if frames and (steps % every == 0 or done) and len(images) < frames:
            images.append(env.render())
    error = base.unflatten(obs)["error"][:2]
    return {"return": total, "steps": steps, "distance": float(np.hypot(*error)),
            "frames": images}


def _write_strip(path: Path, images: list) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        mediapy.write_image(tmp, np.concatenate(images, axis=1), fmt="png")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", choices=sorted(TASKS), default="TrackLissajous",
                   help="environment auv_mujoco/<task>-v0 (default: %(default)s)")
    p.add_argument("--controller", choices=PLANE_CONTROLLERS, default="hybrid",
                   help="the controller run beside the random policy (default: %(default)s)")
    p.add_argument("--seconds", type=number("float", 0.0, strict=True), default=10.0,
                   help="episode length [s] (default: %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="reset seed (default: %(default)s)")
    p.add_argument("--out", type=Path, default=Path("runs/gym_episode.png"),
                   help="PNG strip of the controller's episode (default: %(default)s)")
    p.add_argument("--frames", type=number("int", 1), default=5, help="frames in the strip")
    p.add_argument("--no-render", action="store_true", help="render and write nothing")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    name = auv_gym.env_id(TASKS[args.task])
    frames = 0 if args.no_render else args.frames
    try:
        env = gymnasium.make(name, task_kwargs={"time_limit": args.seconds},
                             render_mode=None if args.no_render else "rgb_array",
                             width=160, height=120)
        env.action_space.seed(args.seed)
        policies = {"random": lambda obs: env.action_space.sample(),
                    args.controller: auv_gym.GymControllerPolicy(env, args.controller)}
        steps = round(args.seconds / env.unwrapped.dm_env.control_timestep())
        for label, policy in policies.items():
            with tqdm(total=steps, desc=f"{args.task} / {label}", unit="step",
                      disable=args.quiet) as bar:
                stats = run_episode(env, policy, seed=args.seed, seconds=args.seconds,
                                    frames=frames if label == args.controller else 0,
                                    progress=bar.update)
            print(f"{name} / {label}: {stats['steps']} steps, return {stats['return']:.2f}, "
                  f"final distance {stats['distance']:.3g} m")
        env.close()
        if frames:
            _write_strip(args.out, stats["frames"])
            print(f"{len(stats['frames'])} frames of the {args.controller} episode -> "
                  f"{args.out}")
    except (AUVError, ValueError, RuntimeError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
