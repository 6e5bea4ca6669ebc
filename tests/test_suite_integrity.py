"""Hostile input to the dm_control suite and the Gymnasium ids: keyword types and names,
options that would have no effect, environments closed, copied and pickled, bad
actions, episode lengths. Every refusal is a ConfigError (or ClosedError) naming the
field, raised before anything is built; no numpy or MuJoCo warning gets out (this file
turns warnings into errors)."""

from __future__ import annotations

import copy
import math
import pickle

import gymnasium
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import auv_mujoco.gym as auv_gym
from auv_mujoco import suite
from auv_mujoco.controllers import ControllerGains, make_controller
from auv_mujoco.errors import ClosedError, ConfigError, DivergenceError
from auv_mujoco.noise import disturbance_sequence
from auv_mujoco.params import AUVParams
from auv_mujoco.reference import SineReference
from auv_mujoco.suite import auv, options
from auv_mujoco.suite.policy import ControllerPolicy

pytestmark = pytest.mark.filterwarnings("error")

SHAPE3 = "expected an array of shape (3,): (surge, sway, yaw_moment) in [-1, 1]"


@pytest.fixture(scope="module")
def circle():
    return suite.load("track_circle", {"random": 0, "time_limit": 0.1})


def test_one_declaration_lists_every_factory_keyword():
    import inspect

    assert set(suite.TASK_OPTIONS) == set(suite.ALL_TASKS)
    for task, names in suite.TASK_OPTIONS.items():
        builder = auv.SUITE[task].builder
        assert {"time_limit", *inspect.signature(builder).parameters} == set(names), task
    assert options.SIX_DOF_TASKS == suite.TASKS_BY_TAG["six_dof"]


@pytest.mark.parametrize("task, task_kwargs, env_kwargs, message", [
    ("track_circle", {"random": 2.9}, None, "random=2.9 is invalid: expected an integer"),
    ("track_circle", {"random": True}, None, "random=True is invalid: expected an integer"),
    ("track_circle", {"random": "3"}, None, "random='3' is invalid: expected an integer"),
    ("track_circle", {"random": -1}, None, "random=-1 is invalid: expected None, a numpy "
     "RandomState or an integer seed from 0 to 4294967295"),
    ("track_circle", {"random": 2**32}, None, "random=4294967296 is invalid: expected None, a "
     "numpy RandomState or an integer seed from 0 to 4294967295"),
    ("track_circle", {"time_limit": 1.005}, None, "time_limit=1.005 is invalid: expected a "
     "whole number of steps of control_timestep=0.01 s: the nearest are 1 s (100 steps) and "
     "1.01 s (101 steps)"),
    ("track_circle", {"time_limit": math.inf}, None,
     "time_limit=inf is invalid: expected a finite real number"),
    ("track_circle", {"time_limit": 1e300}, None, "time_limit=1e+300 is invalid: expected "
     "from one control step (0.01 s) to 5e+07 control steps (500000 s)"),
    ("track_circle", {"time_limit": 0.004}, None, "time_limit=0.004 is invalid: expected "
     "from one control step (0.01 s) to 5e+07 control steps (500000 s)"),
    ("track_circle", None, {"control_timestep": 1e300},
     "control_timestep=1e+300 is invalid: expected a value in (0, 1]"),
    ("track_circle", None, {"n_sub_steps": 2**62}, "n_sub_steps=4611686018427387904 is "
     "invalid: expected an integer from 1 to 1000 (a control step of at most 1 s)"),
    ("track_circle", None, {"flat_observation": 1},
     "flat_observation=1 is invalid: expected True or False"),
    ("track_circle", None, {"legacy_step": "no"},
     "legacy_step='no' is invalid: expected True or False"),
    ("track_circle", {1: 2}, None,
     "task_kwargs=1 is invalid: expected keyword names (strings) as the mapping's keys"),
    ("track_circle", [("random", 1)], None, "task_kwargs=[('random', 1)] is invalid: "
     "expected None or a mapping of keyword names to values"),
    ("track_circle", None, [1],
     "environment_kwargs=[1] is invalid: expected None or a mapping of keyword names to values"),
    ("track_circle", {"timelimit": 1}, None, "task_kwargs.timelimit=1 is invalid: expected a "
     "keyword of task 'track_circle': time_limit, random, thrust_limits "
     "(did you mean time_limit?)"),
    ("track_circle", {"tilt_offset": 0.1}, None, "task_kwargs.tilt_offset=0.1 is invalid: "
     "expected a keyword of task 'track_circle': time_limit, random, thrust_limits "
     "(tilt_offset acts only on depth_track)"),
    ("track_lissajous", {"noise_std": 0.0}, None, "task_kwargs.noise_std=0.0 is invalid: "
     "expected a keyword of task 'track_lissajous': time_limit, random, thrust_limits "
     "(noise_std acts only on track_noise)"),
    ("depth_track", {"current": {"speed": 0.5}}, None, "task_kwargs.current={'speed': 0.5} is "
     "invalid: expected a keyword of task 'depth_track': time_limit, random, thrust_limits, "
     "depth_offset, tilt_offset (current: no suite task has a current "
     "(simulate(..., current=...) has one))"),
    ("depth_track", {"thrust_offset": (0.1, 0, 0)}, None, "task_kwargs.thrust_offset=(0.1, 0, "
     "0) is invalid: expected a keyword of task 'depth_track': time_limit, random, "
     "thrust_limits, depth_offset, tilt_offset (thrust_offset: the suite's 6-DOF vehicle has "
     "its thrust line through the centre of gravity (simulate(..., dof=6, thrust_offset=...) "
     "moves it))"),
    ("track_noise", {"thrust_limits": suite.THRUST_LIMITS6}, None, "thrust_limits=ThrustLimits6"
     "(surge=5000.0, sway=5000...., pitch_moment=500.0, yaw_moment=500.0) is invalid: "
     "expected a ThrustLimits or 3 positive numbers (surge, sway, yaw_moment)"),
    ("track_noise", {"thrust_limits": [1e308, 1, 1]}, None, "thrust_limits[0]=1e+308 is "
     "invalid: expected > 0 and at most 1e+06 (N or N m)"),
    ("depth_track", {"tilt_offset": 100}, None,
     "tilt_offset=100 is invalid: expected from 0 to 1.5708 rad"),
    ("depth_track", {"depth_offset": 1e9}, None,
     "depth_offset=1000000000.0 is invalid: expected from 0 to 10000 m"),
    (["a"], None, None, "task_name=['a'] is invalid: expected one of track_lissajous, "
     "track_noise, track_circle, station_keep, depth_track"),
])
def test_bad_keywords_are_config_errors_before_anything_is_built(task, task_kwargs,
                                                                  env_kwargs, message,
                                                                  monkeypatch):
    monkeypatch.setattr(auv.Physics, "from_table1", None)  # nothing may be built
    with pytest.raises(ConfigError) as info:
        suite.load(task, task_kwargs, env_kwargs)
    assert str(info.value) == message


def test_numpy_scalars_are_accepted_and_kept_as_given():
    given = {"random": np.uint32(3), "time_limit": np.float64(0.5), "noise_std": np.float32(0.25)}
    env = suite.load("track_noise", given, {"n_sub_steps": np.int16(5)})
    assert env.task_kwargs == given and env.environment_kwargs == {"n_sub_steps": 5}
    assert env._step_limit == 100 and env.control_timestep() == pytest.approx(0.005)
    plain = suite.load("track_noise", {"random": 3, "time_limit": 0.5, "noise_std": 0.25},
                       {"n_sub_steps": 5})
    np.testing.assert_array_equal(env.reset().observation["pose"],
                                  plain.reset().observation["pose"])


def test_dm_control_suite_load_is_checked_alike(monkeypatch):
    from dm_control import suite as dm_suite

    monkeypatch.setitem(dm_suite._DOMAINS, "auv", auv)
    with pytest.raises(ConfigError, match=r"^random=2.9 is invalid: expected an integer$"):
        dm_suite.load("auv", "track_circle", task_kwargs={"random": 2.9})


@pytest.mark.parametrize("action, message", [
    ([1j, 0, 0], f"action='array of dtype complex128' is invalid: {SHAPE3}"),
    ([True, False, True], f"action='array of dtype bool' is invalid: {SHAPE3}"),
    (["0.1", "0", "0"], f"action='array of dtype <U3' is invalid: {SHAPE3}"),
    ([None, 0, 0], f"action='array of dtype object' is invalid: {SHAPE3}"),
    ([10**400, 0, 0], f"action='array of dtype object' is invalid: {SHAPE3}"),
])
def test_actions_that_are_not_finite_real_numbers_are_refused(circle, action, message):
    circle.reset()
    t = circle.physics.time()
    with pytest.raises(ConfigError) as info:
        circle.step(action)
    assert str(info.value) == message and circle.physics.time() == t


def test_an_action_is_checked_even_when_the_step_starts_an_episode():
    env = suite.load("track_circle", {"time_limit": 0.01})
    with pytest.raises(ConfigError, match=r"^action=\[nan, 0.0, 0.0\] is invalid"):
        env.step([math.nan, 0.0, 0.0])  # before the first reset: dm_control would reset


def test_a_diverging_physics_is_a_divergence_error():
    env = suite.load("track_noise", {"random": 0, "time_limit": 0.01, "noise_std": 1e300})
    env.reset()
    with pytest.raises(DivergenceError) as info:
        env.step(np.zeros(3))
    assert info.value.t == 0.0 and "MuJoCo flagged the state" in info.value.reason


def test_the_disturbance_of_a_long_episode_holds_one_block():
    env = suite.load("track_noise", {"random": 4, "time_limit": 0.01, "noise_std": 2.0})
    env.reset()
    task = env.task
    k = 3 * task.BLOCK + 5
    np.testing.assert_array_equal(task.disturbance(k),
                                  disturbance_sequence(k + 1, 2.0, task.seed)[k])
    assert task._E.shape == (task.BLOCK, 3)
    np.testing.assert_array_equal(task.disturbance(1), disturbance_sequence(2, 2.0, task.seed)[1])


def test_policy_options_without_effect_are_refused(circle):
    with pytest.raises(ConfigError) as info:
        ControllerPolicy(circle, "pd", gains=ControllerGains(depth_kp=10.0))
    assert str(info.value) == ("gains.depth_kp=10.0 is invalid: expected an option that acts "
                               "on this policy: depth_kp acts on the free vehicle only, and "
                               "this run's vehicle is 'planar', so it would have no effect")
    with pytest.raises(ConfigError, match=r"^gains\.K1=\(2\.0, 2\.0\) is invalid: expected an "
                                          r"option that acts on this policy: K1 is read by"):
        ControllerPolicy(circle, "fsmc", gains=ControllerGains(K1=(2.0, 2.0)))
    built = make_controller("pd", AUVParams(), ControllerGains(), SineReference(), 0.01)
    with pytest.raises(ConfigError, match=r"^gains=ControllerGains\(.*expected None with a "
                                          r"built Controller"):
        ControllerPolicy(circle, built, gains=ControllerGains())
    ControllerPolicy(circle, "pd", gains=ControllerGains(K1=(2.0, 2.0)))  # planar gains act


def _stepped(task, steps=5):
    kwargs = {"random": 3, "time_limit": 1.0}
    if task == "track_noise":
        kwargs["noise_std"] = 50.0
    env = suite.load(task, kwargs)
    env.reset()
    n = env.action_spec().shape[0]
    for k in range(steps):
        env.step(np.full(n, 0.3 * (-1) ** k))
    return env


def _same_from_here(a, b, steps=8):
    rng = np.random.default_rng(0)
    for _ in range(steps):
        action = rng.uniform(-1, 1, a.action_spec().shape)
        sa, sb = a.step(action), b.step(action)
        assert sa.step_type == sb.step_type and sa.reward == sb.reward
        for name in sa.observation:
            np.testing.assert_array_equal(sa.observation[name], sb.observation[name])


@pytest.mark.parametrize("task", ["track_noise", "station_keep", "depth_track"])
def test_copies_and_pickles_are_independent_and_step_identically(task):
    env = _stepped(task)
    clones = [copy.copy(env), copy.deepcopy(env), pickle.loads(pickle.dumps(env))]
    for clone in clones:
        assert clone.physics.data.ptr is not env.physics.data.ptr
        assert clone.task is not env.task and clone.task_kwargs == env.task_kwargs
        np.testing.assert_array_equal(clone.physics.disturbance(), env.physics.disturbance())
    for clone in clones[:2]:  # each against the original, stepping in turn
        twin = copy.deepcopy(env)
        _same_from_here(clone, twin)
    _same_from_here(clones[2], env)


def test_a_closed_environment_refuses_use():
    env = suite.load("track_circle", {"time_limit": 0.05})
    env.reset()
    env.close()
    env.close()  # again: nothing
    for operation, call in (("step", lambda: env.step(np.zeros(3))), ("reset", env.reset),
                            ("observation_spec", env.observation_spec),
                            ("copy or pickle", lambda: copy.deepcopy(env)),
                            ("copy or pickle", lambda: pickle.dumps(env))):
        with pytest.raises(ClosedError) as info:
            call()
        assert str(info.value) == (f"{operation} of a closed environment: close() freed its "
                                   "simulation; make a new environment")
    error = pickle.loads(pickle.dumps(ClosedError("step")))
    assert error.operation == "step" and str(error).startswith("step of a closed")


@pytest.fixture(scope="module")
def gym_env():
    return gymnasium.make("auv_mujoco/TrackNoise-v0",
                          task_kwargs={"time_limit": 0.5, "noise_std": 20.0}).unwrapped


def test_gym_keywords_are_checked(gym_env):
    with pytest.raises(ConfigError) as info:
        gymnasium.make("auv_mujoco/TrackCircle-v0", widht=64)
    assert str(info.value) == ("widht=64 is invalid: expected a keyword of an auv_mujoco "
                               "Gymnasium environment: task, task_kwargs, environment_kwargs, "
                               "render_mode, width, height, camera (did you mean width?)")
    with pytest.raises(ConfigError) as info:
        gymnasium.make("auv_mujoco/TrackCircle-v0", task="track_noise")
    assert str(info.value) == ("task='track_noise' is invalid: expected 'track_circle' or "
                               "absent: auv_mujoco/TrackCircle-v0 fixes the task (make "
                               "auv_mujoco/TrackNoise-v0 instead)")
    with pytest.raises(ConfigError, match=r"^environment_kwargs=\[1\] is invalid"):
        auv_gym.AUVEnv("track_circle", environment_kwargs=[1])
    with pytest.raises(ConfigError, match=r"^flat_observation=1 is invalid: expected True or"):
        auv_gym.AUVEnv("track_circle", environment_kwargs={"flat_observation": 1})
    for options_ in ([], "x", {"x": 1}):
        with pytest.raises(ConfigError, match=r"^options=.* is invalid: expected None or \{\}"):
            gym_env.reset(options=options_)
    for seed in (2.9, True, np.float64(3.0), "3"):
        with pytest.raises(ConfigError, match=r"^seed=.* is invalid: expected an integer$"):
            gym_env.reset(seed=seed)
    obs, _ = gym_env.reset(seed=np.int64(3), options={})
    np.testing.assert_array_equal(obs, gym_env.reset(seed=3)[0])


def test_gym_copies_and_pickles_step_identically_and_closing_is_final(gym_env):
    gym_env.reset(seed=1)
    gym_env.step(np.full(3, 0.2))
    clones = [copy.copy(gym_env), copy.deepcopy(gym_env), pickle.loads(pickle.dumps(gym_env))]
    action = np.array([0.3, -0.1, 0.2])
    expected = copy.deepcopy(gym_env).step(action)[0]
    for clone in clones:
        assert clone.dm_env.physics.data.ptr is not gym_env.dm_env.physics.data.ptr
        np.testing.assert_array_equal(clone.step(action)[0], expected)
    np.testing.assert_array_equal(gym_env.step(action)[0], expected)
    closed = clones[0]
    closed.close()
    closed.close()
    for operation, call in (("step", lambda: closed.step(action)), ("reset", closed.reset),
                            ("render", closed.render),
                            ("copy or pickle", lambda: copy.copy(closed))):
        with pytest.raises(ClosedError, match=f"^{operation} of a closed environment"):
            call()


# --- properties: any value of any type is taken as given or refused as a ConfigError ----

_VALUES = st.one_of(
    st.integers(-2**70, 2**70), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
    st.text(max_size=4), st.complex_numbers(), st.none(),
    st.lists(st.one_of(st.floats(), st.integers(-10, 10), st.text(max_size=2)), max_size=7),
    st.sampled_from([np.int64(2), np.float32(0.5), np.float64(2.0), np.bool_(True),
                     np.array(1.0), np.random.RandomState(0), (100.0, 200.0, 30.0),
                     (1.0,) * 6, 0.5, 1.0, 0.05, 7]),
)
_KEYWORDS = sorted({(task, key) for task, keys in suite.TASK_OPTIONS.items() for key in keys})


def _as_given(reported, value) -> bool:
    if isinstance(reported, tuple):  # thrust_limits: a sequence kept as its floats
        return len(reported) == len(value) and all(r == v and type(v) is not bool
                                                   for r, v in zip(reported, value, strict=True))
    return reported is value


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_any_task_keyword_value_builds_as_given_or_is_a_config_error(data):
    task, key = data.draw(st.sampled_from(_KEYWORDS))
    value = data.draw(_VALUES)
    kwargs = {key: value} if key == "time_limit" else {key: value, "time_limit": 0.01}
    try:
        env = suite.load(task, kwargs)
    except ConfigError as error:
        assert error.field.split(".")[-1].split("[")[0] in (key, "task_kwargs")
        return
    if key == "time_limit" and value is None:
        assert env._step_limit == math.ceil(auv.TIME_LIMITS[task] / 0.01 - 1e-9)
    else:
        assert _as_given(env.task_kwargs[key], value), (env.task_kwargs[key], value)
    env.close()


@settings(max_examples=30, deadline=None)
@given(key=st.sampled_from(options.ENVIRONMENT_OPTIONS), value=_VALUES)
def test_any_environment_keyword_value_is_kept_as_given_or_a_config_error(key, value):
    try:
        env = suite.load("track_circle", None, {key: value})
    except ConfigError as error:
        assert error.field in (key, "environment_kwargs")
        return
    assert not isinstance(value, (str, complex, list)) and value is not None
    checked = env.environment_kwargs
    if key == "control_timestep":
        assert env.control_timestep() == pytest.approx(value)
        assert not isinstance(value, (bool, np.bool_))
    elif key == "n_sub_steps":
        assert checked[key] == value and not isinstance(value, (bool, np.bool_, float))
    else:
        assert checked[key] == value and isinstance(value, (bool, np.bool_))
    env.close()


@settings(max_examples=40, deadline=None)
@given(seed=_VALUES, options_=_VALUES)
def test_any_gym_reset_argument_is_taken_or_a_config_error(gym_env, seed, options_):
    try:
        gym_env.reset(seed=seed, options=options_)
    except ConfigError as error:
        assert error.field in ("seed", "options")
        return
    assert seed is None or (int(seed) == seed and not isinstance(seed, (bool, np.bool_, float)))
    assert options_ is None
