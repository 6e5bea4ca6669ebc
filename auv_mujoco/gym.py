"""The AUV suite's tasks as Gymnasium environments, over the same dm_control physics.

``import auv_mujoco.gym`` registers one environment per suite task (:data:`ENV_IDS`)::

    auv_mujoco/TrackLissajous-v0   auv_mujoco/TrackNoise-v0   auv_mujoco/TrackCircle-v0
    auv_mujoco/StationKeep-v0      (the planar vehicle)
    auv_mujoco/DepthTrack-v0       (the vehicle free in six degrees of freedom)

    import gymnasium
    import auv_mujoco.gym

    env = gymnasium.make("auv_mujoco/TrackCircle-v0", render_mode="rgb_array",
                         task_kwargs={"time_limit": 10.0})
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    frame = env.render()                     # (240, 320, 3) uint8, off-screen

- **Spaces**: the action is the suite's ``a`` in [-1, 1]^k, one fraction of the thrust
  limits per motor of the task's vehicle: ``Box(-1, 1, (3,), float64)`` (surge X, sway
  Y, yaw moment N) on the planar vehicle, ``(6,)`` (X, Y, Z, K, M, N) for
  ``DepthTrack-v0``. The observation
  is the task's dict of observations joined into one ``Box`` of float64, in the task's
  order (``AUVEnv.observation_slices`` names each part; ``AUVEnv.unflatten`` splits an
  observation back): e.g. ``pose`` (x, y, sin psi, cos psi), ``velocity`` (u, v, r),
  ``reference``, ``reference_velocity``, ``error`` for the tracking tasks. Sines and
  cosines are bounded by [-1, 1]; positions, velocities and errors are unbounded.
- **Seeding**: ``reset(seed=s)`` gives the task the random state ``RandomState(s)``, so
  the episode is the one ``auv_mujoco.suite.load(task, {"random": s})`` starts with
  (same start, same target, same disturbance sequence), and the same seed always gives
  the same observations; ``reset()`` without a seed goes on with that random state.
- **Episodes** end by the task's time limit (``truncated``; the tasks never
  ``terminate``). ``info`` holds ``time`` [s] and the applied ``tau`` (X [N], Y [N],
  N [N m]). Stepping a finished episode raises ``gymnasium.error.ResetNeeded``.
- **Rendering**: ``render_mode="rgb_array"`` renders the scene's ``camera`` (default
  ``"chase"``; ``"overview"``, ``"side"``) at ``width`` x ``height`` off-screen, with the
  backend :mod:`auv_mujoco.suite` picks on a machine without a display.
- ``task_kwargs`` and ``environment_kwargs`` are :func:`auv_mujoco.suite.load`'s
  (``time_limit``, ``noise_std``, ``thrust_limits``, ``control_timestep``...), checked
  as it checks them; any other keyword of ``gymnasium.make`` is a ConfigError naming
  the closest valid one. ``reset(seed=...)`` takes an integer from 0 to 2**32 - 1 (a
  numpy integer too; not a float or a bool), ``options`` only None or ``{}``.
- **Closing, copying, pickling**: after ``close()``, ``reset``, ``step`` and ``render``
  raise :class:`auv_mujoco.errors.ClosedError` (a second ``close()`` does nothing);
  ``copy.copy``, ``copy.deepcopy`` and ``pickle`` of an open environment give an
  independent one in the same state, stepping as the original would (its own MuJoCo
  data; :mod:`auv_mujoco.suite.common`). A Gymnasium wrapper's ``copy.copy`` is
  Gymnasium's: a second wrapper of the same environment; deep-copy it instead.

Why a thin wrapper of ours rather than a general dm_control converter (such as
shimmy's ``DmControlCompatibilityV0``, which would do the seeding the same way): a
converter hands the dict observations over as a ``Dict`` space, so most RL code needs a
flattening wrapper on top and the parts lose their names; its ``render_fps`` is the
control step times 1000 (10 for a 100 Hz task) and is written into a class attribute
shared by every instance; its module imports Gymnasium's on-screen MuJoCo viewer, and
its dm-control extra adds h5py and imageio. Here the observation is one named ``Box``,
the frame rate is the control rate, the scene's own cameras render off-screen at a
checked size, a finished episode asks for ``reset()``, and the study's controllers run
as policies (:class:`GymControllerPolicy`); the only new dependency is Gymnasium.
"""

from __future__ import annotations

import copy

import gymnasium
import numpy as np
from dm_env import StepType, TimeStep
from gymnasium import spaces
from gymnasium.error import ResetNeeded

from auv_mujoco import suite
from auv_mujoco.errors import ClosedError, ConfigError
from auv_mujoco.suite.options import MAX_SEED, check_mapping
from auv_mujoco.suite.policy import ControllerPolicy
from auv_mujoco.validation import check_choice, check_int, closest_name

__all__ = ["ENV_IDS", "AUVEnv", "GymControllerPolicy", "env_id", "make_registered",
           "register"]

_KEYWORDS = ("task", "task_kwargs", "environment_kwargs", "render_mode", "width", "height",
             "camera")
# Parts of an observation that are sines and cosines (bounded by [-1, 1]): name -> indices
# (the pose's: its vehicle's, Physics.pose_units).
_UNIT_PARTS = {"target": (2, 3)}


def env_id(task: str) -> str:
    """``"track_lissajous"`` -> ``"auv_mujoco/TrackLissajous-v0"``."""
    return "auv_mujoco/" + "".join(w.capitalize() for w in task.split("_")) + "-v0"


ENV_IDS = {task: env_id(task) for task in suite.ALL_TASKS}


class AUVEnv(gymnasium.Env):
    """One AUV suite task (``task``, one of ``auv_mujoco.suite.ALL_TASKS``) through the
    Gymnasium API; see the module for spaces, seeding and rendering."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 1.0 / suite.CONTROL_TIMESTEP}

    def __init__(self, task: str = "track_lissajous", *, task_kwargs: dict | None = None,
                 environment_kwargs: dict | None = None, render_mode: str | None = None,
                 width: int = 320, height: int = 240, camera: str = "chase", **unknown):
        for key, value in unknown.items():
            near = closest_name(key, _KEYWORDS)
            raise ConfigError(key, value, "a keyword of an auv_mujoco Gymnasium environment: "
                              + ", ".join(_KEYWORDS)
                              + ("" if near is None else f" (did you mean {near}?)"))
        self._closed = True  # until built: nothing to free
        if render_mode is not None:
            check_choice("render_mode", render_mode, tuple(self.metadata["render_modes"]))
        environment_kwargs = check_mapping("environment_kwargs", environment_kwargs)
        flat = environment_kwargs.get("flat_observation", False)
        if flat is True or flat is np.True_:
            raise ConfigError("environment_kwargs.flat_observation", True,
                              "False or absent (the Gymnasium environment joins the "
                              "observations into one Box itself)")
        self.task_name = task
        self.dm_env = suite.load(task, task_kwargs, environment_kwargs)
        physics = self.dm_env.physics
        self.camera = check_choice("camera", camera, _cameras(physics))
        limits = physics.model.vis.global_
        self.width = _int_in("width", width, 1, int(limits.offwidth))
        self.height = _int_in("height", height, 1, int(limits.offheight))
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.dm_env.control_timestep()}

        spec = self.dm_env.action_spec()
        self.action_space = spaces.Box(np.asarray(spec.minimum, np.float64),
                                       np.asarray(spec.maximum, np.float64), spec.shape,
                                       np.float64)
        self.observation_slices: dict[str, slice] = {}
        low, high, start = [], [], 0
        units = {**_UNIT_PARTS, "pose": physics.pose_units()}
        for name, part in self.dm_env.observation_spec().items():
            size = int(np.prod(part.shape, dtype=int))
            self.observation_slices[name] = slice(start, start + size)
            lo, hi = np.full(size, -np.inf), np.full(size, np.inf)
            for i in units.get(name, ()):
                lo[i], hi[i] = -1.0, 1.0
            low.append(lo)
            high.append(hi)
            start += size
        self.observation_space = spaces.Box(np.concatenate(low), np.concatenate(high),
                                            (start,), np.float64)
        self.episode_step = 0  # control steps since the last reset
        self._needs_reset = True
        self._closed = False

    def _flatten(self, observation) -> np.ndarray:
        return np.concatenate([np.asarray(observation[name], np.float64).ravel()
                               for name in self.observation_slices])

    def unflatten(self, observation) -> dict[str, np.ndarray]:
        """The parts of a flat observation by name (copies), as the suite gives them."""
        observation = np.asarray(observation, np.float64)
        return {name: observation[part].copy() for name, part in self.observation_slices.items()}

    def _info(self) -> dict:
        physics = self.dm_env.physics
        return {"time": float(physics.time()), "tau": np.array(physics.thrust(), np.float64)}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._open("reset")
        if seed is not None:
            seed = _int_in("seed", seed, 0, MAX_SEED)
        if options is not None and (not isinstance(options, dict) or options):
            raise ConfigError("options", options, "None or {} (the AUV tasks take no reset "
                              "options; pass task_kwargs when making the environment)")
        super().reset(seed=seed)
        if seed is not None:
            # dm_control keeps a task's random state in Task._random (what its `random`
            # argument becomes); a seeded reset replaces it as that argument would.
            self.dm_env.task._random = np.random.RandomState(seed)
        time_step = self.dm_env.reset()
        self.episode_step = 0
        self._needs_reset = False
        return self._flatten(time_step.observation), self._info()

    def _open(self, operation: str) -> None:
        if self._closed:
            raise ClosedError(operation)

    def step(self, action):
        self._open("step")
        if self._needs_reset:
            raise ResetNeeded("call reset() before step(), and again after an episode ends "
                              "(terminated or truncated)")
        time_step = self.dm_env.step(action)
        self.episode_step += 1
        last = time_step.last()
        terminated = bool(last and time_step.discount == 0.0)
        truncated = bool(last and not terminated)
        self._needs_reset = last
        return (self._flatten(time_step.observation), float(time_step.reward), terminated,
                truncated, self._info())

    def render(self):
        """The current frame, ``(height, width, 3)`` uint8, if ``render_mode`` is
        ``"rgb_array"``; else None."""
        self._open("render")
        if self.render_mode != "rgb_array":
            return None
        return self.dm_env.physics.render(self.height, self.width, camera_id=self.camera)

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self.dm_env.close()

    def __copy__(self):
        return copy.deepcopy(self)

    def __getstate__(self):
        self._open("copy or pickle")
        return self.__dict__


def _int_in(field: str, value, lo: int, hi: int) -> int:
    x = check_int(field, value)
    if not lo <= x <= hi:
        raise ConfigError(field, value, f"an integer from {lo} to {hi}")
    return x


def _cameras(physics) -> tuple[str, ...]:
    model = physics.model
    return tuple(model.id2name(i, "camera") for i in range(model.ncam))


class GymControllerPolicy:
    """One of the study's controllers (``"fsmc"``, ``"hybrid"``, ``"pd"`` or a built
    ``Controller``) as a policy of an :class:`AUVEnv`: ``action = policy(obs)``.

    It wraps :class:`auv_mujoco.suite.policy.ControllerPolicy` on the environment's
    dm_control environment, reading the episode's start from ``env.episode_step``; call
    it once per step with the observation ``reset``/``step`` just returned.
    """

    def __init__(self, env, controller="hybrid", **kwargs):
        base = getattr(env, "unwrapped", env)
        if not isinstance(base, AUVEnv):
            raise ConfigError("env", type(base).__name__, "an auv_mujoco Gymnasium "
                              "environment (gymnasium.make('auv_mujoco/...'))")
        self.env = base
        self.policy = ControllerPolicy(base.dm_env, controller, **kwargs)

    def __call__(self, observation) -> np.ndarray:
        first = self.env.episode_step == 0
        time_step = TimeStep(StepType.FIRST if first else StepType.MID, None, None,
                             self.env.unflatten(observation))
        return self.policy(time_step)


def make_registered(*, id_task: str, task=None, **kwargs) -> AUVEnv:
    """What a registered id builds: its own task's :class:`AUVEnv` (a ``task`` keyword
    naming another is a ConfigError: the id fixes it)."""
    if task is not None and task != id_task:
        raise ConfigError("task", task, f"{id_task!r} or absent: {ENV_IDS[id_task]} fixes "
                          f"the task (make {ENV_IDS.get(task, 'another id')} instead)")
    return AUVEnv(id_task, **kwargs)


make_registered.metadata = AUVEnv.metadata  # what gymnasium.make reads of its creator


def register() -> None:
    """Register :data:`ENV_IDS` with Gymnasium (done on import; repeating it is harmless)."""
    for task, name in ENV_IDS.items():
        if name not in gymnasium.registry:
            gymnasium.register(name, entry_point=make_registered, kwargs={"id_task": task},
                               max_episode_steps=None, nondeterministic=False)


register()
