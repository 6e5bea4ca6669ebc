"""AUV domain: the paper's planar AUV (Table 1) and the same hull free in six degrees
of freedom as a dm_control suite domain.

Reads like dm_control's ``cartpole.py``: the task factories, the ``Task`` classes; the
``Physics`` (one class, built from the task's :class:`~auv_mujoco.vehicles.Vehicle`:
its model, motors and state, :mod:`auv_mujoco.suite.physics`) carries the MuJoCo
engine's ``table1`` hydrodynamics (native added mass and damping, the applied terms as
``mjcb_passive``, installed only while this physics steps or forwards), so the suite
and ``engine="mujoco"`` integrate one vehicle (docs/mujoco.md, docs/six_dof.md). Each
task's vehicle is declared in :data:`~auv_mujoco.suite.options.TASK_VEHICLES`: the
planar tasks, and ``depth_track`` on the free vehicle.

Frames and units: ``eta`` earth frame [m, rad] and ``nu`` body frame [m/s, rad/s], of
the vehicle's slots (planar ``(x, y, psi)``, ``(u, v, r)``; free ``(x, y, z, phi,
theta, psi)``, ``(u, v, w, p, q, r)``, MuJoCo's z up). An action ``a`` in [-1, 1]^n,
one per motor, commands the body-frame ``tau = a * limits`` (planar X [N], Y [N],
N [N m], default ``THRUST_LIMITS``; free X, Y, Z [N], K, M, N [N m], default
``THRUST_LIMITS6``), held over the control step.
"""

from __future__ import annotations

import collections
import math

import numpy as np
from dm_control.utils import containers

from auv_mujoco.dynamics import wrap_angle
from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import CircleReference, SineReference
from auv_mujoco.suite.common import (
    REWARD,
    AUVEnvironment,
    AUVTask,
    HoldReference,
)
from auv_mujoco.suite.options import TASK_VEHICLES, check_environment_kwargs, check_task_kwargs
from auv_mujoco.suite.physics import Physics, get_model
from auv_mujoco.validation import check_positive
from auv_mujoco.vehicles import PLANAR, vehicle_of

__all__ = ["SUITE", "TIME_LIMITS", "build", "DepthTrack", "Physics", "StationKeep", "Track",
           "TrackDisturbed", "get_model"]

# Per-task default time limits [s]: the paper's 100 s run, one lap of the circle (an
# episode is a whole number of control steps: the default is rounded up to one).
TIME_LIMITS = {"track_lissajous": 100.0, "track_noise": 100.0,
               "track_circle": 2.0 * math.pi / CircleReference().omega, "station_keep": 20.0,
               "depth_track": 100.0}
SUITE = containers.TaggedTasks()


def build(task_name: str, task_kwargs=None, environment_kwargs=None) -> AUVEnvironment:
    """The environment of task ``task_name`` (a key of :data:`SUITE`): both keyword
    mappings checked against :data:`~.options.TASK_OPTIONS` before anything is built."""
    env_kwargs = check_environment_kwargs(environment_kwargs)
    kwargs = check_task_kwargs(task_name, task_kwargs, env_kwargs["n_sub_steps"],
                               TIME_LIMITS[task_name])
    task = _BUILDERS[task_name](**{k: v for k, v in kwargs.items() if k != "time_limit"})
    physics = Physics.from_table1(limits=task.limits, vehicle=task.vehicle)
    return AUVEnvironment(task_name, physics, task, kwargs, env_kwargs, _restored)


def _restored(task_name: str, task_kwargs: dict, environment_kwargs: dict,
              state: dict) -> AUVEnvironment:
    """A copied or unpickled environment: built afresh, then given the state."""
    env = build(task_name, task_kwargs, environment_kwargs)
    env._task = state["task"]
    env.task_kwargs = state["task_kwargs"]
    env._physics.set_disturbance(state["disturbance"])
    env._physics.set_integration_state(state["physics"])
    env._step_count = state["step_count"]
    env._reset_next_step = state["reset_next_step"]
    return env


_BUILDERS = {}


def _task(*tags):
    """Register ``builder(**task_kwargs) -> task`` (the task on its vehicle,
    :func:`_vehicle`; :func:`build` makes the vehicle's physics) as the dm_control
    factory ``name(time_limit=None, ..., environment_kwargs=None)`` of the same name."""
    def register(builder):
        name = builder.__name__
        _BUILDERS[name] = builder

        def factory(environment_kwargs=None, **task_kwargs):
            return build(name, task_kwargs, environment_kwargs)

        factory.__name__ = factory.__qualname__ = name
        factory.__doc__ = builder.__doc__
        factory.builder = builder
        return SUITE.add(*tags)(factory)
    return register


@_task("benchmarking", "tracking", "no_reward_visualization")
def track_lissajous(random=None, thrust_limits=None):
    """The paper's path x_d = 8 sin(0.01 t), y_d = 10 sin(0.01 t) (Section 6)."""
    return Track(SineReference(), random=random, limits=thrust_limits,
                 vehicle=_vehicle("track_lissajous"))


@_task("benchmarking", "tracking", "no_reward_visualization")
def track_noise(random=None, noise_std=0.1, thrust_limits=None):
    """The paper's path under the Eq. 33 disturbance E ~ N(0, noise_std^2) [N, N, N m]."""
    return TrackDisturbed(SineReference(), noise_std=noise_std, random=random,
                          limits=thrust_limits, vehicle=_vehicle("track_noise"))


@_task("benchmarking", "tracking", "no_reward_visualization")
def track_circle(random=None, thrust_limits=None):
    """A 5 m circle at 0.05 rad/s (``CircleReference``); the default is one lap."""
    return Track(CircleReference(), random=random, limits=thrust_limits,
                 vehicle=_vehicle("track_circle"))


@_task("benchmarking", "station", "no_reward_visualization")
def station_keep(random=None, thrust_limits=None):
    """Hold a random target pose from a random initial offset."""
    return StationKeep(random=random, limits=thrust_limits, vehicle=_vehicle("station_keep"))


@_task("benchmarking", "tracking", "six_dof", "no_reward_visualization")
def depth_track(random=None, thrust_limits=None, depth_offset=0.5, tilt_offset=0.1):
    """The free vehicle on the paper's path, holding z = 0 and level attitude, from a
    random depth (+-depth_offset [m]) and roll and pitch (+-tilt_offset [rad])."""
    return DepthTrack(SineReference(), random=random, limits=thrust_limits,
                      depth_offset=depth_offset, tilt_offset=tilt_offset,
                      vehicle=_vehicle("depth_track"))


def _vehicle(task_name: str):
    """The vehicle of task ``task_name``, as :data:`~.options.TASK_VEHICLES` declares it."""
    return vehicle_of(TASK_VEHICLES[task_name])


def _planar_pose(vehicle, x: float, y: float, psi: float) -> np.ndarray:
    """The pose of ``vehicle`` at (x, y, psi), in the plane and level."""
    eta = np.zeros(vehicle.dof)
    eta[list(vehicle.planar_slots)] = (x, y, psi)
    return eta


class Track(AUVTask):
    """Follow ``reference`` on (x, y), starting on it at t = 0, at rest, with a heading
    drawn uniformly in [-pi, pi) (psi is free), in the plane and level."""

    def __init__(self, reference, random=None, limits=None, vehicle=PLANAR):
        self.reference = reference
        super().__init__(random=random, limits=limits, vehicle=vehicle)

    def initialize_episode(self, physics):
        x0, y0, _ = self.reference(0.0)[0]
        self.start(physics, _planar_pose(self.vehicle, x0, y0,
                                         self.random.uniform(-math.pi, math.pi)))

    def get_observation(self, physics):
        """pose (x, y, sin psi, cos psi), velocity nu, reference (x_d, y_d) and its
        derivative, tracking error e_xy (earth frame)."""
        return self.tracking_observation(physics)

    def get_reward(self, physics):
        return REWARD.position(float(np.hypot(*self.error(physics))))


class TrackDisturbed(Track):
    """Track under Eq. 33's disturbance: E drawn once per control step, as
    ``disturbance_sequence(n, noise_std, seed)`` draws it, with ``seed`` drawn from the
    task's random state each episode, held over the step (Eq. 33). The sequence is drawn
    in blocks of :attr:`BLOCK` steps, so an episode of any length holds one block."""

    BLOCK = 4096  # control steps of E held at a time

    def __init__(self, reference, noise_std=0.1, random=None, limits=None, vehicle=PLANAR):
        self.noise_std = check_positive("noise_std", noise_std, allow_zero=True)
        self.seed = None
        self._k = 0
        self._restart()
        super().__init__(reference, random=random, limits=limits, vehicle=vehicle)

    def _restart(self) -> None:
        self._rng, self._block, self._E = None, -1, np.zeros((0, 3))

    def initialize_episode(self, physics):
        super().initialize_episode(physics)
        self.seed = int(self.random.randint(np.iinfo(np.int32).max))
        self._k = 0
        self._restart()

    def disturbance(self, k: int) -> np.ndarray:
        """E of control step ``k`` [N, N, N m] (an earlier block is drawn again from the
        seed)."""
        block, i = divmod(k, self.BLOCK)
        if block < self._block or self._rng is None:
            self._rng, self._block = np.random.default_rng(self.seed), -1
        while self._block < block:
            with np.errstate(over="ignore"):  # checked below, with the step named
                self._E = self._rng.standard_normal((self.BLOCK, 3)) * self.noise_std
            self._block += 1
        if not np.all(np.isfinite(self._E[i])):
            raise ConfigError("noise_std", self.noise_std,
                              f"a standard deviation whose Eq. 33 draws are finite (step {k} "
                              f"drew E = {self._E[i].tolist()})")
        return self._E[i]

    def before_step(self, action, physics):
        super().before_step(action, physics)
        physics.set_disturbance(self.disturbance(self._k))
        self._k += 1


class StationKeep(AUVTask):
    """Hold a target pose drawn uniformly (x_d, y_d in +-target_range [m], psi_d in
    [-pi, pi)), starting at rest offset from it by up to +-offset_range [m] in x and y
    and +-heading_offset [rad] in psi."""

    def __init__(self, random=None, limits=None, target_range=5.0, offset_range=1.0,
                 heading_offset=math.pi / 4, vehicle=PLANAR):
        self.target_range = check_positive("target_range", target_range, allow_zero=True)
        self.offset_range = check_positive("offset_range", offset_range, allow_zero=True)
        self.heading_offset = check_positive("heading_offset", heading_offset, allow_zero=True)
        self.reference = HoldReference()  # until the first episode draws a target
        super().__init__(random=random, limits=limits, vehicle=vehicle)

    def initialize_episode(self, physics):
        rng = self.random
        x, y = rng.uniform(-self.target_range, self.target_range, 2)
        self.reference = HoldReference(float(x), float(y), float(rng.uniform(-math.pi, math.pi)))
        offset = np.append(rng.uniform(-self.offset_range, self.offset_range, 2),
                           rng.uniform(-self.heading_offset, self.heading_offset))
        self.start(physics, _planar_pose(self.vehicle, *(self.reference.pose() + offset)))

    def heading_error(self, physics) -> float:
        """psi_d - psi wrapped to [-pi, pi) [rad]."""
        return float(wrap_angle(self.reference.psi - physics.heading()))

    def get_observation(self, physics):
        """pose, velocity nu, target (x_d, y_d, sin psi_d, cos psi_d), error
        (e_x, e_y, wrapped psi_d - psi)."""
        psi_d = self.reference.psi
        obs = collections.OrderedDict()
        obs["pose"] = physics.bounded_pose()
        obs["velocity"] = physics.body_velocity()
        obs["target"] = np.array([self.reference.x, self.reference.y,
                                  math.sin(psi_d), math.cos(psi_d)])
        obs["error"] = np.append(self.error(physics), self.heading_error(physics))
        return obs

    def get_reward(self, physics):
        """Position reward times (1 + heading reward) / 2."""
        position = REWARD.position(float(np.hypot(*self.error(physics))))
        return position * (1.0 + REWARD.heading(self.heading_error(physics))) / 2.0


class DepthTrack(Track):
    """Follow ``reference`` on (x, y) while holding z = 0 and level attitude, on a
    vehicle that moves out of the plane (the free one). The start is on the path at
    t = 0, at rest, with psi uniform in [-pi, pi), z uniform in +-``depth_offset`` [m]
    and phi, theta uniform in +-``tilt_offset`` [rad]."""

    def __init__(self, reference, random=None, limits=None, depth_offset=0.5,
                 tilt_offset=0.1, vehicle="free"):
        vehicle = vehicle_of(vehicle)
        if not {2, 3, 4} <= set(vehicle.slots):
            raise ConfigError("vehicle", vehicle.name, "a vehicle that moves in depth, roll "
                              "and pitch (depth_track holds them)")
        self.depth_offset = check_positive("depth_offset", depth_offset, allow_zero=True)
        self.tilt_offset = check_positive("tilt_offset", tilt_offset, allow_zero=True)
        super().__init__(reference, random=random, limits=limits, vehicle=vehicle)

    def initialize_episode(self, physics):
        x0, y0, _ = self.reference(0.0)[0]
        rng = self.random
        psi = rng.uniform(-math.pi, math.pi)
        z = rng.uniform(-self.depth_offset, self.depth_offset)
        phi, theta = rng.uniform(-self.tilt_offset, self.tilt_offset, 2)
        eta = _planar_pose(self.vehicle, x0, y0, psi)
        eta[[self.vehicle.slots.index(s) for s in (2, 3, 4)]] = (z, phi, theta)
        self.start(physics, eta)

    def get_observation(self, physics):
        """pose (x, y, sin psi, cos psi, z, sin phi, cos phi, sin theta, cos theta),
        velocity nu (6), reference (x_d, y_d) and its derivative, tracking error e_xy
        (earth frame), depth (z)."""
        obs = self.tracking_observation(physics)
        obs["depth"] = np.array([physics.depth()])
        return obs

    def get_reward(self, physics):
        """Position reward times (1 + depth reward) / 2 times (1 + tilt reward) / 2."""
        position = REWARD.position(float(np.hypot(*self.error(physics))))
        depth = REWARD.depth(physics.depth())
        tilt = REWARD.tilt(physics.tilt())
        return position * (1.0 + depth) / 2.0 * (1.0 + tilt) / 2.0
