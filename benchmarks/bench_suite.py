"""Suite throughput: ``env.step`` against raw physics steps on the same model.

Rows, all measured in this one run, interleaved over ``--repeat`` rounds (best round of
each kept; on a shared machine only ratios within one run mean anything; ``vs raw`` is
against the planar ``raw mj_step`` row). Rates are in
*physics* steps per second (1 ms each) so rows compare directly; an ``env.step`` is
``n_sub`` of them (default control step 10 ms -> 10).

* ``raw mj_step``: ``mujoco.mj_step`` on the suite's compiled model with the table1
  callback set once around the loop (the cheapest exact stepping): the baseline.
* ``Physics.step(n_sub)``: the dm_control physics, callback set/restored per call,
  warning checks, RK4 legacy ``mj_step1``.
* ``env.step (zero action)``: the whole dm_control step: action mapping, physics,
  reward, observation dict, marker.
* ``env.step + hybrid policy``: with :class:`ControllerPolicy` computing the action.
* ``depth_track ...``: the same three rows (raw, env.step, env.step + hybrid policy)
  on the 6-DOF vehicle (``models/scene6.xml``, free joint, six motors).

    python benchmarks/bench_suite.py [--control-timestep 0.01] [--seconds 20] [--repeat 3]
    python benchmarks/bench_suite.py --rewards    # mean reward per task and policy
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from auv_mujoco import suite
from auv_mujoco.suite.policy import ControllerPolicy, run_episode


def _env(control_timestep: float, seconds: float, task="track_lissajous", seed=0):
    return suite.load(task, {"random": seed, "time_limit": seconds},
                      {"control_timestep": control_timestep})


def raw_steps(env, n: int) -> float:
    """Seconds per physics step of bare mj_step with the callback installed once."""
    env.reset()
    model, data = env.physics.model.ptr, env.physics.data.ptr
    data.ctrl[:] = 0.002 * env.task.limits.as_array()
    with env.physics.passive_forces().installed():
        start = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        return (time.perf_counter() - start) / n


def physics_steps(env, n: int, n_sub: int) -> float:
    env.reset()
    env.physics.set_control(0.002 * env.task.limits.as_array())
    start = time.perf_counter()
    for _ in range(n // n_sub):
        env.physics.step(n_sub)
    return (time.perf_counter() - start) / (n // n_sub * n_sub)


def env_steps(env, n: int, n_sub: int, policy=None) -> float:
    time_step = env.reset()
    action = np.full(env.action_spec().shape, 0.01)
    start = time.perf_counter()
    for _ in range(n // n_sub):
        time_step = env.step(action if policy is None else policy(time_step))
    return (time.perf_counter() - start) / (n // n_sub * n_sub)


def throughput(control_timestep: float, seconds: float, repeat: int) -> None:
    env = _env(control_timestep, seconds + 1.0)
    env6 = _env(control_timestep, seconds + 1.0, "depth_track")
    n_sub = int(round(control_timestep / env.physics.timestep()))
    n = int(round(seconds / env.physics.timestep()))
    rows = {"raw mj_step": lambda: raw_steps(env, n),
            f"Physics.step({n_sub})": lambda: physics_steps(env, n, n_sub),
            "env.step (zero action)": lambda: env_steps(env, n, n_sub),
            "env.step + hybrid policy": lambda: env_steps(env, n, n_sub,
                                                          ControllerPolicy(env, "hybrid")),
            "depth_track raw mj_step": lambda: raw_steps(env6, n),
            "depth_track env.step": lambda: env_steps(env6, n, n_sub),
            "depth_track env.step+hybrid": lambda: env_steps(env6, n, n_sub,
                                                             ControllerPolicy(env6, "hybrid"))}
    raw_steps(env, 100)  # compile the callbacks outside the timings
    raw_steps(env6, 100)
    best = {name: np.inf for name in rows}
    for _ in range(repeat):
        for name, run in rows.items():
            best[name] = min(best[name], run())
    base = best["raw mj_step"]
    print(f"control step {control_timestep:g} s = {n_sub} physics steps; "
          f"{n} physics steps per row, best of {repeat}")
    print(f"{'row':28s} {'physics steps/s':>16s} {'env.step/s':>11s} {'vs raw':>7s}")
    for name, sec in best.items():
        print(f"{name:28s} {1 / sec:16,.0f} {1 / (sec * n_sub):11,.0f} {base / sec:7.2f}")


def reward_table(control_timestep: float, seconds: float, seeds: int) -> None:
    """Mean reward per step, averaged over ``seeds`` episodes of ``seconds``."""
    policies = ("hybrid", "fsmc", "pd", "random")
    print(f"mean reward, {seconds:g} s episodes, control step {control_timestep:g} s, "
          f"seeds 0..{seeds - 1}")
    print(f"{'task':16s}" + "".join(f"{p:>9s}" for p in policies))
    for task in suite.ALL_TASKS:
        means = []
        for name in policies:
            scores = []
            for seed in range(seeds):
                env = _env(control_timestep, seconds, task, seed)
                rng = np.random.default_rng(seed)
                shape = env.action_spec().shape
                policy = ((lambda ts, rng=rng, shape=shape: rng.uniform(-1, 1, shape))
                          if name == "random" else ControllerPolicy(env, name))
                scores.append(run_episode(env, policy)["reward"].mean())
            means.append(np.mean(scores))
        print(f"{task:16s}" + "".join(f"{m:9.3f}" for m in means))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--control-timestep", type=float, default=suite.CONTROL_TIMESTEP)
    p.add_argument("--seconds", type=float, default=20.0, help="simulated time per row")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--rewards", action="store_true", help="print the reward table instead")
    p.add_argument("--seeds", type=int, default=3, help="episodes per cell (--rewards)")
    args = p.parse_args()
    if args.rewards:
        reward_table(args.control_timestep, args.seconds, args.seeds)
    else:
        throughput(args.control_timestep, args.seconds, args.repeat)


if __name__ == "__main__":
    main()
