"""The 6-DOF suite task ``depth_track``: specs, rewards, seeding, the exact plant
(the same vehicle as ``simulate(..., dof=6, engine="mujoco")``) and the controller
policy's depth and attitude hold. The generic task checks of ``tests/test_suite.py``
(spec conformance, determinism, varying observations, random starts) run on it too."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from auv_mujoco import suite  # first: it picks the off-screen GL backend
from auv_mujoco.controllers import ControllerGains
from auv_mujoco.controllers.six_dof import SixDof
from auv_mujoco.errors import ConfigError
from auv_mujoco.simulate import simulate
from auv_mujoco.suite.auv import Physics
from auv_mujoco.suite.policy import ControllerPolicy, run_episode
from auv_mujoco.vehicles import FREE

TASK = "depth_track"
NAMES = ("surge", "sway", "heave", "roll_moment", "pitch_moment", "yaw_moment")


def _load(seed=0, time_limit=1.0, environment_kwargs=None, **kwargs):
    return suite.load(TASK, {"random": seed, "time_limit": time_limit, **kwargs},
                      environment_kwargs)


def _random_episode(env, seed=0):
    rng = np.random.RandomState(seed)
    spec = env.action_spec()
    time_step = env.reset()
    steps, actions = [time_step], []
    while not time_step.last():
        actions.append(rng.uniform(spec.minimum, spec.maximum))
        time_step = env.step(actions[-1])
        steps.append(time_step)
    return steps, actions


def test_specs():
    env = _load()
    spec = env.action_spec()
    assert spec.shape == (6,) and spec.dtype == np.float64 and spec.name == ",".join(NAMES)
    np.testing.assert_array_equal(spec.minimum, -np.ones(6))
    np.testing.assert_array_equal(spec.maximum, np.ones(6))
    shapes = {name: s.shape for name, s in env.observation_spec().items()}
    assert shapes == {"pose": (9,), "velocity": (6,), "reference": (2,),
                      "reference_velocity": (2,), "error": (2,), "depth": (1,)}
    assert isinstance(env.physics, Physics) and env.physics.vehicle is FREE
    assert env.control_timestep() == pytest.approx(0.01)
    assert suite.load(TASK)._step_limit == pytest.approx(100.0 / 0.01)
    np.testing.assert_array_equal(env.physics.named.model.actuator_ctrlrange["heave"],
                                  [-5000.0, 5000.0])
    np.testing.assert_array_equal(env.physics.named.model.actuator_ctrlrange["roll_moment"],
                                  [-500.0, 500.0])


def test_start_is_on_the_path_at_rest_with_a_random_depth_and_tilt():
    env = _load(seed=1, depth_offset=0.3, tilt_offset=0.05)
    starts = []
    for _ in range(20):
        obs = env.reset().observation
        np.testing.assert_array_equal(obs["pose"][:2], 0.0)
        np.testing.assert_array_equal(obs["velocity"], 0.0)
        np.testing.assert_array_equal(obs["depth"], obs["pose"][4:5])
        np.testing.assert_allclose(np.hypot(obs["pose"][[2, 5, 7]], obs["pose"][[3, 6, 8]]),
                                   1.0)
        eta = env.physics.pose()
        np.testing.assert_allclose(obs["pose"], [eta[0], eta[1], math.sin(eta[5]),
                                                 math.cos(eta[5]), eta[2], math.sin(eta[3]),
                                                 math.cos(eta[3]), math.sin(eta[4]),
                                                 math.cos(eta[4])], rtol=0, atol=1e-15)
        starts.append(env.physics.pose()[2:])
    starts = np.array(starts)
    assert np.all(np.abs(starts[:, 0]) <= 0.3) and np.ptp(starts[:, 0]) > 0.3
    assert np.all(np.abs(starts[:, 1:3]) <= 0.05 + 1e-12) and np.ptp(starts[:, 1:3]) > 0.05
    assert starts[:, 3].min() < -1.5 and starts[:, 3].max() > 1.5
    level = _load(depth_offset=0.0, tilt_offset=0.0)
    level.reset()
    np.testing.assert_allclose(level.physics.pose()[2:5], 0.0, atol=1e-15)


def test_reward_is_bounded_and_combines_position_depth_and_tilt():
    steps, _ = _random_episode(_load(seed=2, time_limit=2.0))
    rewards = np.array([ts.reward for ts in steps[1:]])
    assert np.all((rewards >= 0.0) & (rewards <= 1.0)) and rewards.min() < 0.5
    env = _load(depth_offset=0.0, tilt_offset=0.0)
    env.reset()
    assert env.task.get_reward(env.physics) == 1.0  # on the path, level, at z = 0
    env.physics.set_state([0.0, 0.0, 0.52, 0.0, 0.0, 0.0], np.zeros(6))
    assert env.task.get_reward(env.physics) == pytest.approx((1.0 + 0.1) / 2.0)
    env.physics.set_state([0.0, 0.0, 0.0, 0.3, 0.4, 1.0], np.zeros(6))
    tilt = math.acos(math.cos(0.3) * math.cos(0.4))
    assert env.physics.tilt() == pytest.approx(tilt, abs=1e-12)
    assert env.task.get_reward(env.physics) == pytest.approx(
        (1.0 + suite.REWARD.tilt(tilt)) / 2.0)


def test_seeded_episodes_are_reproducible_bit_for_bit():
    runs = []
    for _ in range(2):
        env = _load(seed=5, time_limit=0.5)
        steps, _ = _random_episode(env, seed=5)
        steps += _random_episode(env, seed=6)[0]  # a second episode of the same env
        runs.append(steps)
    assert len(runs[0]) == 2 * 51
    for a, b in zip(*runs, strict=True):
        assert a.step_type == b.step_type and a.reward == b.reward
        for key in a.observation:
            np.testing.assert_array_equal(a.observation[key], b.observation[key])
    assert not np.array_equal(runs[0][0].observation["pose"], runs[0][51].observation["pose"])


def test_actions_map_to_body_forces_within_the_limits():
    limits = (100.0, 200.0, 300.0, 10.0, 20.0, 30.0)
    env = _load(thrust_limits=limits)
    np.testing.assert_array_equal(env.physics.named.model.actuator_ctrlrange["pitch_moment"],
                                  [-20.0, 20.0])
    env.reset()
    env.step([0.5, -2.0, 1.0, -0.5, 3.0, 0.1])
    np.testing.assert_array_equal(env.physics.thrust(), [50.0, -200.0, 300.0, -5.0, 20.0, 3.0])
    with pytest.raises(ConfigError) as info:
        env.step(np.zeros(3))
    assert str(info.value) == ("action='array of shape (3,)' is invalid: expected an array of "
                               "shape (6,): (" + ", ".join(NAMES) + ") in [-1, 1]")
    with pytest.raises(ConfigError, match=r"thrust_limits\[3\]=0 is invalid"):
        _load(thrust_limits=(1, 1, 1, 0, 1, 1))
    with pytest.raises(ConfigError, match="depth_offset=-1 is invalid"):
        _load(depth_offset=-1)


def test_plant_is_the_6dof_mujoco_engine_vehicle():
    """The same open-loop forces on the suite and on simulate(dof=6, engine="mujoco")."""
    env = _load(seed=7, time_limit=1.0)
    steps, actions = _random_episode(env, seed=7)
    env.reset()
    eta0 = env.physics.pose()
    states = []
    for action in actions:
        env.step(action)
        states.append(env.physics.state())
    states = np.array(states)
    tau = np.clip(actions, -1.0, 1.0) * env.task.limits.as_array()
    n_sub, dt = 10, env.physics.timestep()

    def open_loop(t, eta, nu):
        return tau[min(int(round(t / dt)) // n_sub, len(tau) - 1)]

    result = simulate(open_loop, "mujoco", duration=1.0, dt=dt, noise_std=0.0, dof=6,
                      eta0=tuple(eta0), nu0=(0.0,) * 6)
    eta, nu = result.eta[n_sub::n_sub], result.nu[n_sub::n_sub]
    assert eta.shape == (len(actions), 6)
    assert np.abs(states[:, :3] - eta0[:3]).max() > 0.05  # it moved, out of the plane too
    assert np.abs(states[:, 3:5]).max() > 0.1
    np.testing.assert_allclose(states[:, :5], eta[:, :5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.angle(np.exp(1j * (states[:, 5] - eta[:, 5]))), 0.0,
                               atol=1e-12)
    np.testing.assert_allclose(states[:, 6:], nu, rtol=0, atol=1e-12)


def test_hybrid_policy_holds_depth_and_attitude_while_tracking():
    env = _load(seed=0, time_limit=10.0)
    policy = ControllerPolicy(env, "hybrid")
    assert isinstance(policy.controller, SixDof)
    time_step = env.reset()
    z0 = abs(time_step.observation["depth"][0])
    depths, tilts, rewards = [], [], []
    while not time_step.last():
        time_step = env.step(policy(time_step))
        depths.append(abs(env.physics.depth()))
        tilts.append(env.physics.tilt())
        rewards.append(time_step.reward)
    assert z0 > 0.1
    assert max(depths) <= z0 + 1e-9 and depths[-1] < 1e-3 and tilts[-1] < 1e-3
    assert np.hypot(*env.task.error(env.physics)) < 0.01
    assert np.mean(rewards) > 0.9


def test_policy_attitude_regulator_follows_the_gains():
    env = _load(seed=3, time_limit=0.5)
    restoring = ControllerPolicy(env, "pd", gains=ControllerGains(attitude="restoring"))
    actions = run_episode(env, restoring)["action"]
    np.testing.assert_array_equal(actions[:, 2:5], 0.0)  # Z, K, M: nothing
    assert np.abs(actions[:, [0, 1]]).max() > 0
    pd = run_episode(env, ControllerPolicy(env, "pd"))["action"]
    assert np.all(np.abs(pd[:, 2]) > 0)
    obs = env.reset().observation
    eta, nu = ControllerPolicy.state(obs)
    np.testing.assert_allclose(eta, env.physics.pose(), atol=1e-15)
    np.testing.assert_array_equal(nu, np.zeros(6))


def test_physics_copy_steps_identically_and_callback_is_scoped():
    before = mujoco.get_mjcb_passive()
    env = _load()
    env.reset()
    env.step(np.full(6, 0.2))
    assert mujoco.get_mjcb_passive() is before
    twin = env.physics.copy()
    for physics in (env.physics, twin):
        physics.step(50)
    np.testing.assert_array_equal(env.physics.data.qvel, twin.data.qvel)
    assert np.all(env.physics.data.qvel != 0)
