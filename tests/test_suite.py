"""The dm_control suite, after dm_control's own ``suite_test.py``.

Episodes are shortened with ``task_kwargs={"time_limit": ...}`` to keep the file fast.
"""

from __future__ import annotations

import importlib.util
import math
import os
import subprocess
import sys
from pathlib import Path

import imageio_ffmpeg
import mujoco
import numpy as np
import pytest

from auv_mujoco import suite  # first: it picks the off-screen GL backend
from auv_mujoco.controllers import ControllerGains, make_controller
from auv_mujoco.engines import make_engine
from auv_mujoco.errors import ConfigError
from auv_mujoco.mujoco import DEFAULT_MODEL
from auv_mujoco.noise import disturbance_sequence
from auv_mujoco.params import AUVParams
from auv_mujoco.reference import SineReference
from auv_mujoco.suite.policy import ControllerPolicy, run_episode

TASKS = suite.ALL_TASKS
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "suite_episode.py"


def _load(task, seed=0, time_limit=2.0, **kwargs):
    return suite.load(task, task_kwargs={"random": seed, "time_limit": time_limit, **kwargs})


class RandomPolicy:
    """Uniform actions in the action spec's bounds, seeded."""

    def __init__(self, env, seed=0):
        self.spec = env.action_spec()
        self.rng = np.random.RandomState(seed)

    def __call__(self, time_step):
        return self.rng.uniform(self.spec.minimum, self.spec.maximum)


def _trajectory(env, policy, episodes=2):
    for _ in range(episodes):
        time_step = env.reset()
        yield time_step
        while not time_step.last():
            time_step = env.step(policy(time_step))
            yield time_step


def test_all_tasks_are_registered():
    from dm_control.rl import control

    assert TASKS == ("track_lissajous", "track_noise", "track_circle", "station_keep",
                     "depth_track")
    assert suite.TASKS_BY_TAG["six_dof"] == ("depth_track",)
    assert set(suite.TASKS_BY_TAG["benchmarking"]) == set(TASKS)
    for task in TASKS:
        assert isinstance(suite.load(task), control.Environment)


@pytest.mark.parametrize("task", TASKS)
def test_specs_conform_and_rewards_are_bounded(task):
    env = _load(task, time_limit=1.0)
    action_spec = env.action_spec()
    assert action_spec.shape == ((6,) if task == "depth_track" else (3,))
    np.testing.assert_array_equal(action_spec.minimum, -1.0)
    np.testing.assert_array_equal(action_spec.maximum, 1.0)
    obs_spec = env.observation_spec()
    for time_step in _trajectory(env, RandomPolicy(env)):
        assert set(time_step.observation) == set(obs_spec)
        for name, spec in obs_spec.items():
            value = time_step.observation[name]
            assert value.shape == spec.shape and value.dtype == spec.dtype, name
            assert np.all(np.isfinite(value)), name
        if time_step.first():
            assert time_step.reward is None and time_step.discount is None
        else:
            assert isinstance(time_step.reward, float) and 0.0 <= time_step.reward <= 1.0
            assert time_step.discount == 1.0


@pytest.mark.parametrize("task", TASKS)
def test_environment_is_deterministic_for_a_seed(task):
    runs = []
    for _ in range(2):
        env = _load(task, seed=3, time_limit=1.0)
        runs.append(list(_trajectory(env, RandomPolicy(env, seed=3))))
    assert len(runs[0]) == len(runs[1]) == 2 * 101
    for a, b in zip(*runs, strict=True):
        assert a.step_type == b.step_type and a.reward == b.reward
        for key in a.observation:
            np.testing.assert_array_equal(a.observation[key], b.observation[key])


@pytest.mark.parametrize("task", TASKS)
def test_no_observation_element_is_constant(task):
    env = _load(task, time_limit=5.0)
    stacked = {}
    for time_step in _trajectory(env, RandomPolicy(env)):
        for name, value in time_step.observation.items():
            stacked.setdefault(name, []).append(value)
    for name, values in stacked.items():
        values = np.array(values)
        assert not np.any(np.all(values == values[0], axis=0)), name


@pytest.mark.parametrize("task", TASKS)
def test_initial_state_is_randomised(task):
    env = _load(task, seed=42)
    first, second = env.reset().observation, env.reset().observation
    assert not np.array_equal(first["pose"], second["pose"])


def test_tracking_starts_on_the_path_at_rest_with_a_random_heading():
    env = _load("track_lissajous", seed=1)
    headings = []
    for _ in range(20):
        obs = env.reset().observation
        np.testing.assert_array_equal(obs["pose"][:2], 0.0)
        np.testing.assert_array_equal(obs["velocity"], 0.0)
        np.testing.assert_array_equal(obs["reference_velocity"], [0.08, 0.1])
        headings.append(math.atan2(*obs["pose"][2:]))
    assert min(headings) < -1.5 and max(headings) > 1.5


def test_station_keep_target_and_offset_are_random_and_bounded():
    env = _load("station_keep", seed=5)
    targets, offsets = [], []
    for _ in range(20):
        obs = env.reset().observation
        targets.append(obs["target"][:2])
        offsets.append(obs["error"])
        np.testing.assert_allclose(np.hypot(*obs["target"][2:]), 1.0)
    targets, offsets = np.array(targets), np.array(offsets)
    assert np.all(np.abs(targets) <= 5.0) and np.ptp(targets, axis=0).min() > 2.0
    assert np.all(np.abs(offsets[:, :2]) <= 1.0) and np.all(np.abs(offsets[:, 2]) <= math.pi / 4)
    assert np.ptp(offsets, axis=0).min() > 0.3


@pytest.mark.parametrize(("time_limit", "control_timestep", "steps"),
                         [(1.0, None, 100), (1.0, 0.02, 50), (0.5, 0.001, 500)])
def test_episode_ends_at_the_time_limit(time_limit, control_timestep, steps):
    env_kwargs = {} if control_timestep is None else {"control_timestep": control_timestep}
    env = suite.load("track_lissajous", {"time_limit": time_limit}, env_kwargs)
    time_step, n = env.reset(), 0
    while not time_step.last():
        time_step = env.step(np.zeros(3))
        n += 1
    assert n == steps and time_step.discount == 1.0
    assert env.physics.time() == pytest.approx(time_limit, abs=1e-9)
    assert env.step(np.zeros(3)).first()


def test_default_time_limits_and_control_step():
    assert suite.CONTROL_TIMESTEP == 0.01
    assert suite.load("track_lissajous").control_timestep() == pytest.approx(0.01)
    limits = {task: suite.load(task)._step_limit for task in TASKS}
    assert limits["track_lissajous"] == pytest.approx(100.0 / 0.01)
    assert limits["track_circle"] == math.ceil(2 * math.pi / 0.05 / 0.01)  # whole steps
    assert limits["station_keep"] == pytest.approx(20.0 / 0.01)


def test_control_step_must_be_whole_physics_steps():
    with pytest.raises(ConfigError) as err:
        suite.load("track_circle", environment_kwargs={"control_timestep": 0.0015})
    assert str(err.value) == (
        "control_timestep=0.0015 is invalid: expected a whole multiple of the physics "
        "timestep 0.001 s (control_timestep / physics timestep = 1.5)")
    with pytest.raises(ConfigError, match="control_timestep=0.0005 is invalid"):
        suite.load("track_circle", environment_kwargs={"control_timestep": 0.0005})


def test_bad_names_and_values_are_config_errors():
    with pytest.raises(ConfigError, match="task_name='swim' is invalid: expected one of "
                                          "track_lissajous, track_noise"):
        suite.load("swim")
    with pytest.raises(ConfigError, match="task_kwargs.noise_std=1 is invalid: expected a "
                                          "keyword of task 'track_circle'"):
        suite.load("track_circle", {"noise_std": 1})
    with pytest.raises(ConfigError, match="environment_kwargs.dt=0.1 is invalid"):
        suite.load("track_circle", environment_kwargs={"dt": 0.1})
    with pytest.raises(ConfigError, match="noise_std=-1 is invalid"):
        suite.load("track_noise", {"noise_std": -1})
    with pytest.raises(ConfigError, match=r"thrust_limits\[2\]=0 is invalid"):
        suite.load("track_noise", {"thrust_limits": (1, 1, 0)})
    with pytest.raises(ConfigError, match="time_limit=0 is invalid"):
        suite.load("station_keep", {"time_limit": 0})


def test_actions_map_to_body_forces_within_the_limits():
    env = _load("track_circle", thrust_limits=(100.0, 200.0, 30.0))
    np.testing.assert_array_equal(env.physics.named.model.actuator_ctrlrange["sway"],
                                  [-200.0, 200.0])
    env.reset()
    env.step(np.array([0.5, -2.0, 1.0]))
    np.testing.assert_array_equal(env.physics.thrust(), [50.0, -200.0, 30.0])


SHAPE_EXPECTED = "expected an array of shape (3,): (surge, sway, yaw_moment) in [-1, 1]"


@pytest.mark.parametrize("action, shown", [
    ([0.1, 0.2], "'array of shape (2,)'"), (np.zeros((3, 1)), "'array of shape (3, 1)'"),
    (0.5, "'array of shape ()'"), (np.zeros(4), "'array of shape (4,)'"), ("abc", "'abc'"),
])
def test_action_of_the_wrong_shape_or_type_is_a_config_error(action, shown):
    env = _load("track_circle")
    env.reset()
    ctrl = env.physics.thrust().copy()
    with pytest.raises(ConfigError) as info:
        env.step(action)
    assert str(info.value) == f"action={shown} is invalid: {SHAPE_EXPECTED}"
    assert info.value.field == "action"
    np.testing.assert_array_equal(env.physics.thrust(), ctrl)  # nothing was applied
    env.step(np.zeros(3))  # the environment is still usable


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_actions_are_refused_alike(bad):
    env = _load("track_lissajous")
    env.reset()
    t = env.physics.time()
    with pytest.raises(ConfigError) as info:
        env.step([bad, 0.0, 0.0])
    assert str(info.value) == (f"action=[{bad!r}, 0.0, 0.0] is invalid: expected finite values "
                               "(out-of-range finite values are clipped to [-1, 1])")
    assert env.physics.time() == t  # refused before the physics stepped


def test_finite_actions_out_of_bounds_are_clipped_and_numpy_dtypes_accepted():
    env = _load("track_circle", thrust_limits=(100.0, 200.0, 30.0))
    spec = env.action_spec()
    assert spec.minimum.shape == spec.maximum.shape == (3,)  # a uniform draw has the shape
    env.reset()
    env.step(np.random.default_rng(0).uniform(spec.minimum, spec.maximum))
    env.step(np.array([3.0, -1e9, 0.5], dtype=np.float32))
    np.testing.assert_array_equal(env.physics.thrust(), [100.0, -200.0, 15.0])
    env.step([1, 0, -1])  # plain ints
    np.testing.assert_array_equal(env.physics.thrust(), [100.0, 0.0, -30.0])


@pytest.mark.parametrize("kwargs, message", [
    ({"controller": 5}, "controller=5 is invalid: expected a registered controller name or a "
                        "built Controller"),
    ({"params": {}}, "params={} is invalid: expected None or an AUVParams"),
    ({"gains": "fast"}, "gains='fast' is invalid: expected None or a ControllerGains"),
])
def test_controller_policy_refuses_wrong_types(kwargs, message):
    with pytest.raises(ConfigError) as info:
        ControllerPolicy(_load("track_circle"), **kwargs)
    assert str(info.value) == message


def _replay_on_engine(env, eta0, actions, disturbances, n_sub):
    """The suite's episode replayed on engine="mujoco" at the physics step."""
    engine = make_engine("mujoco", AUVParams(), env.physics.timestep())
    limits = env.task.limits.as_array()
    engine.reset(eta0, np.zeros(3))
    states = []
    for action, E in zip(actions, disturbances, strict=True):
        for _ in range(n_sub):
            engine.step(np.clip(action, -1, 1) * limits, E)
        states.append(np.concatenate(engine.state()))
    return np.array(states)


def test_suite_integrates_the_mujoco_engine_vehicle_exactly():
    """Same MJCF, same table1 terms, same E: the trajectories agree to rounding."""
    env = _load("track_noise", seed=7, time_limit=2.0, noise_std=50.0)
    policy = RandomPolicy(env, seed=7)
    time_step = env.reset()
    start = env.physics.pose()
    actions, states = [], []
    while not time_step.last():
        actions.append(policy(time_step))
        time_step = env.step(actions[-1])
        states.append(np.concatenate([env.physics.pose(), env.physics.body_velocity()]))
    E = np.array([env.task.disturbance(k) for k in range(len(actions))])
    replay = _replay_on_engine(env, start, actions, E, n_sub=10)
    assert np.abs(np.array(states)[:, :2]).max() > 0.05  # it moved
    np.testing.assert_allclose(np.array(states), replay, rtol=0, atol=1e-12)


def test_noise_is_eq33_seeded_from_the_task_random_state():
    env = _load("track_noise", seed=11, time_limit=0.1, noise_std=2.0)
    seeds = []
    for _ in range(2):
        env.reset()
        held = []
        for _ in range(10):
            env.step(np.zeros(3))
            held.append(env.physics.disturbance())
        seeds.append(env.task.seed)
        np.testing.assert_array_equal(held, disturbance_sequence(10, 2.0, env.task.seed))
    assert seeds[0] != seeds[1]
    fresh = _load("track_noise", seed=11, time_limit=0.1, noise_std=2.0)
    fresh.reset()
    assert fresh.task.seed == seeds[0]
    np.testing.assert_array_equal(env.task.disturbance(5000),
                                  disturbance_sequence(5001, 2.0, env.task.seed)[5000])


def test_passive_callback_is_installed_only_while_the_suite_steps():
    plain = mujoco.MjModel.from_xml_path(str(DEFAULT_MODEL))
    data = mujoco.MjData(plain)
    data.qvel[:2] = (1.0, 0.5)
    before = mujoco.get_mjcb_passive()
    env = _load("track_lissajous")
    env.reset()
    env.step(np.full(3, 0.1))
    assert mujoco.get_mjcb_passive() is before
    mujoco.mj_step(plain, data)
    other = mujoco.MjData(plain)
    other.qvel[:2] = (1.0, 0.5)
    with env.physics.passive_forces().installed():
        mujoco.mj_step(plain, other)  # a foreign mjData is left alone by the callback
    np.testing.assert_array_equal(data.qvel, other.qvel)


def test_physics_copy_steps_identically():
    env = _load("track_circle")
    env.reset()
    env.step(np.array([0.3, -0.2, 0.1]))
    twin = env.physics.copy()
    for physics in (env.physics, twin):
        physics.step(50)
    np.testing.assert_array_equal(env.physics.data.qvel, twin.data.qvel)
    assert np.any(env.physics.data.qvel != 0)


def test_hybrid_tracks_the_paper_path_far_better_than_random():
    env = _load("track_lissajous", seed=0, time_limit=10.0)
    hybrid = run_episode(env, ControllerPolicy(env, "hybrid"))["reward"]
    random = run_episode(env, RandomPolicy(env))["reward"]
    assert len(hybrid) == len(random) == 1000
    assert hybrid.mean() >= 0.9
    assert random.mean() < 0.3 and hybrid.mean() - random.mean() > 0.6


def test_clipping_the_first_step_spike_leaves_an_offset():
    """The RL-type surface's first-step spike: with 3 kN limits the hybrid never recovers
    the circle."""
    ends = {}
    for limits in (None, (3000.0, 3000.0, 500.0)):
        env = _load("track_circle", seed=0, time_limit=10.0, thrust_limits=limits)
        run_episode(env, ControllerPolicy(env, "hybrid"))
        ends[limits] = float(np.hypot(*env.task.error(env.physics)))
    assert ends[None] < 0.01 and ends[(3000.0, 3000.0, 500.0)] > 0.1


def test_policy_resets_controller_memory_each_episode():
    env_a, env_b = _load("station_keep", seed=2), _load("station_keep", seed=2)
    policy_a = ControllerPolicy(env_a, "hybrid")
    run_episode(env_a, policy_a)
    run_episode(env_b, ControllerPolicy(env_b, "hybrid"))
    second_a = run_episode(env_a, policy_a)["action"]
    second_b = run_episode(env_b, ControllerPolicy(env_b, "hybrid"))["action"]
    np.testing.assert_array_equal(second_a, second_b)
    assert policy_a.controller.reference is env_a.task.reference


def test_policy_checks_its_controller_and_observations():
    env = _load("track_lissajous")
    wrong = make_controller("pd", AUVParams(), ControllerGains(), SineReference(), 0.001)
    with pytest.raises(ConfigError, match="controller.dt=0.001 is invalid: expected the "
                                          "environment's control timestep 0.01 s"):
        ControllerPolicy(env, wrong)
    flat = suite.load("track_lissajous", environment_kwargs={"flat_observation": True})
    with pytest.raises(ConfigError, match="flat_observation=False"):
        ControllerPolicy(flat, "pd")(flat.reset())


@pytest.mark.filterwarnings("ignore:.*DISPLAY environment variable is missing")
def test_viewer_runtime_runs_the_policy_like_run_episode():
    """What ``viewer.launch(env, policy)`` drives, without a window (dm_control's viewer
    starts GLFW when imported, hence the warning filter on a headless machine)."""
    from dm_control.viewer import runtime

    env = _load("track_lissajous", seed=4, time_limit=1.0)
    rt = runtime.Runtime(env, ControllerPolicy(env, "hybrid"))
    errors = []
    rt.on_error += errors.append
    while rt.state != runtime.State.STOPPED:
        rt.tick(1.0, paused=False)
    viewer_pose = env.physics.pose()
    ref = _load("track_lissajous", seed=4, time_limit=1.0)
    run_episode(ref, ControllerPolicy(ref, "hybrid"))
    assert not errors
    np.testing.assert_array_equal(viewer_pose, ref.physics.pose())


def test_domain_can_join_dm_control_suite(monkeypatch):
    from dm_control import suite as dm_suite

    monkeypatch.setitem(dm_suite._DOMAINS, "auv", suite.auv)
    env = dm_suite.load("auv", "track_circle", task_kwargs={"random": 0, "time_limit": 0.1})
    assert isinstance(env.physics, suite.auv.Physics)
    assert env.reset().observation["reference"].shape == (2,)


def test_example_renders_an_episode_strip(tmp_path, monkeypatch):
    out = tmp_path / "strip.png"
    cmd = [sys.executable, str(EXAMPLE), "--seconds", "0.5", "--strip", "3",
           "--size", "48", "64", "--out", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False,
                          env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
    if proc.returncode != 0 and "GL" in proc.stderr and not out.exists():
        pytest.skip(f"no off-screen OpenGL here: {proc.stderr.strip().splitlines()[-1]}")
    assert proc.returncode == 0, proc.stderr
    assert "track_lissajous / hybrid: 50 steps" in proc.stdout
    import mediapy

    image = mediapy.read_image(out)
    assert image.shape == (48, 3 * 64, 3) and image.std() > 1.0
    monkeypatch.setenv("MUJOCO_GL", os.environ.get("MUJOCO_GL", "egl"))
    spec = importlib.util.spec_from_file_location("suite_episode", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    assert example.main(["--out", str(tmp_path / "x.gif")]) == 2
    assert not (tmp_path / "x.gif").exists()
    frames = np.random.default_rng(0).integers(0, 255, (7, 48, 64, 3), dtype=np.uint8)
    example._write(tmp_path / "clip.mp4", frames, fps=10.0, strip=3)
    reader = imageio_ffmpeg.read_frames(str(tmp_path / "clip.mp4"))
    meta = next(reader)
    assert meta["size"] == (64, 48) and meta["codec"] == "h264" and len(list(reader)) == 7
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4", "strip.png"]


def test_interleaved_environments_do_not_share_hydrodynamic_state():
    """The compiled callback is one process global: each env rebinds it to its data."""
    def episode(envs):
        poses = {id(env): [] for env in envs}
        for env in envs:
            env.reset()
        for k in range(100):
            for env in envs:
                env.step(np.array([0.2, -0.1, 0.05]) * (1 + k % 3))
                poses[id(env)].append(env.physics.pose())
        return [np.array(poses[id(env)]) for env in envs]

    alone = [episode([_load(task, seed=1)])[0] for task in ("track_noise", "track_circle")]
    together = episode([_load("track_noise", seed=1), _load("track_circle", seed=1)])
    for a, b in zip(alone, together, strict=True):
        np.testing.assert_array_equal(a, b)


def test_the_scene_draws_the_paper_path_only_for_the_tasks_that_follow_it():
    """The scenes' site reference_path is the paper's segment: drawn for the tasks on the
    paper's reference, hidden for the circle and the station (after every reset)."""
    import mujoco

    from auv_mujoco import suite as auv_suite
    from auv_mujoco.suite.common import PAPER_PATH_SITE

    drawn = {}
    for task in ("track_lissajous", "track_noise", "track_circle", "station_keep",
                 "depth_track"):
        env = auv_suite.load(task, task_kwargs={"random": 0})
        env.reset()
        model = env.physics.model.ptr
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, PAPER_PATH_SITE)
        drawn[task] = float(model.site_rgba[site, 3])
        env.close()
    assert drawn == {"track_lissajous": 1.0, "track_noise": 1.0, "track_circle": 0.0,
                     "station_keep": 0.0, "depth_track": 1.0}
