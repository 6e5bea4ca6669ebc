"""Gymnasium binding: registered ids, Box spaces, seeded resets, off-screen frames, the
environment checker on every task, and a controller through the Gymnasium API."""

import importlib.util
import warnings
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.error import ResetNeeded
from gymnasium.utils.env_checker import check_env

import auv_mujoco.gym as auv_gym
from auv_mujoco import suite
from auv_mujoco.errors import ConfigError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "gym_episode.py"
IDS = {"track_lissajous": "auv_mujoco/TrackLissajous-v0", "track_noise": "auv_mujoco/TrackNoise-v0",
       "station_keep": "auv_mujoco/StationKeep-v0", "track_circle": "auv_mujoco/TrackCircle-v0",
       "depth_track": "auv_mujoco/DepthTrack-v0"}
# check_env's advice on unbounded Box observations: positions and velocities are unbounded.
_UNBOUNDED = "Box observation space m"


def test_every_suite_task_is_registered():
    assert auv_gym.ENV_IDS == IDS and set(IDS) == set(suite.ALL_TASKS)
    assert all(name in gymnasium.registry for name in IDS.values())
    auv_gym.register()  # again: no duplicate registration warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        auv_gym.register()


@pytest.mark.parametrize("task", sorted(IDS))
def test_env_checker_passes(task):
    env = gymnasium.make(IDS[task], render_mode="rgb_array", width=64, height=48,
                         task_kwargs={"time_limit": 1.0})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught if _UNBOUNDED not in str(w.message)] == []
    env.close()


def test_spaces_are_named_boxes():
    env = gymnasium.make(IDS["station_keep"]).unwrapped
    assert env.action_space == gymnasium.spaces.Box(-1.0, 1.0, (3,), np.float64)
    space = env.observation_space
    assert isinstance(space, gymnasium.spaces.Box) and space.shape == (14,)
    assert list(env.observation_slices) == ["pose", "velocity", "target", "error"]
    obs, info = env.reset(seed=3)
    parts = env.unflatten(obs)
    dm_obs = suite.load("station_keep", {"random": 3}).reset().observation
    for name, value in dm_obs.items():
        np.testing.assert_array_equal(parts[name], value)
    assert np.all(space.low[2:4] == -1) and np.all(space.high[2:4] == 1)  # sin, cos
    assert info == {"time": 0.0, "tau": pytest.approx(np.zeros(3))}


def test_same_seed_same_episode():
    def episode(env, seed):
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(1)
        out = [obs]
        for _ in range(20):
            out.append(env.step(rng.uniform(-1, 1, 3))[0])
        return np.array(out)

    env = gymnasium.make(IDS["track_noise"], task_kwargs={"noise_std": 50.0})
    a, b = episode(env, 7), episode(env, 7)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a[0], episode(env, 8)[0])  # the start heading is drawn
    fresh = gymnasium.make(IDS["track_noise"], task_kwargs={"noise_std": 50.0})
    np.testing.assert_array_equal(episode(fresh, 7), a)


def test_rgb_array_renders_the_scene_off_screen():
    env = gymnasium.make(IDS["track_circle"], render_mode="rgb_array", width=80, height=60,
                         camera="overview")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (60, 80, 3) and frame.dtype == np.uint8 and frame.std() > 1.0
    plain = gymnasium.make(IDS["track_circle"]).unwrapped
    plain.reset(seed=0)
    assert plain.render() is None  # no render_mode: nothing rendered
    env.close()
    env.close()


def test_episode_ends_by_truncation_and_needs_a_reset():
    env = gymnasium.make(IDS["track_lissajous"], task_kwargs={"time_limit": 0.05}).unwrapped
    with pytest.raises(ResetNeeded):
        env.step(np.zeros(3))
    env.reset(seed=0)
    ends = [env.step(np.zeros(3))[2:4] for _ in range(5)]
    assert ends == [(False, False)] * 4 + [(False, True)]
    with pytest.raises(ResetNeeded):
        env.step(np.zeros(3))


@pytest.mark.parametrize("kwargs, field", [
    ({"render_mode": "human"}, "render_mode"),
    ({"camera": "nowhere"}, "camera"),
    ({"width": 0}, "width"),
    ({"environment_kwargs": {"flat_observation": True}}, "environment_kwargs.flat_observation"),
    ({"task_kwargs": {"noise": 1.0}}, "task_kwargs.noise"),
])
def test_bad_arguments_are_config_errors(kwargs, field):
    with pytest.raises(ConfigError) as err:
        auv_gym.AUVEnv("track_noise", **kwargs)
    assert err.value.field == field


def test_bad_seed_and_options_are_config_errors():
    env = auv_gym.AUVEnv("track_circle")
    for kwargs, field in (({"seed": -1}, "seed"), ({"seed": 2**32}, "seed"),
                          ({"options": {"x": 1}}, "options")):
        with pytest.raises(ConfigError) as err:
            env.reset(**kwargs)
        assert err.value.field == field


def test_controller_through_the_gymnasium_api_matches_the_suite():
    """GymControllerPolicy gives the dm_control ControllerPolicy's actions, step by step."""
    seconds = 1.0
    env = gymnasium.make(IDS["track_circle"], task_kwargs={"time_limit": seconds})
    policy = auv_gym.GymControllerPolicy(env, "hybrid")
    obs, _ = env.reset(seed=2)
    actions, done = [], False
    while not done:
        actions.append(policy(obs))
        obs, reward, terminated, truncated, _ = env.step(actions[-1])
        done = terminated or truncated
    dm_env = suite.load("track_circle", {"random": 2, "time_limit": seconds})
    dm_policy = suite.ControllerPolicy(dm_env, "hybrid")
    time_step, expected = dm_env.reset(), []
    while not time_step.last():
        expected.append(dm_policy(time_step))
        time_step = dm_env.step(expected[-1])
    np.testing.assert_array_equal(np.array(actions), np.array(expected))
    assert reward > 0.9  # the hybrid law tracks the circle
    # a second episode starts the controller afresh
    obs, _ = env.reset(seed=2)
    np.testing.assert_array_equal(policy(obs), actions[0])
    with pytest.raises(ConfigError):
        auv_gym.GymControllerPolicy(gymnasium.make("CartPole-v1"), "hybrid")


def test_example_runs_a_random_policy_and_a_controller(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("gym_episode", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    assert example._parser().parse_args([]).out.parts[0] == "runs"
    out = tmp_path / "strip.png"
    assert example.main(["--task", "StationKeep", "--controller", "pd", "--seconds", "0.5",
                         "--frames", "2", "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("auv_mujoco/StationKeep-v0 / random: 50 steps")
    assert lines[1].startswith("auv_mujoco/StationKeep-v0 / pd: 50 steps")
    import mediapy

    assert mediapy.read_image(out).shape == (120, 2 * 160, 3)


def test_the_module_docstring_lists_every_id():
    missing = [name for name in auv_gym.ENV_IDS.values() if name not in auv_gym.__doc__]
    assert not missing, missing
