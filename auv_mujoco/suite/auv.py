"""AUV domain: the paper's planar AUV (Table 1) as a dm_control suite domain, and the
AUV free in six degrees of freedom (``depth_track``; :mod:`auv_mujoco.suite.auv6`).

Reads like dm_control's ``cartpole.py``: the model, the task factories, a ``Physics``
with named accessors, the ``Task`` classes. The model is ``models/scene.xml`` with the
MuJoCo engine's ``table1`` hydrodynamics (:mod:`auv_mujoco.mujoco`: native added mass
and damping, the applied terms as ``mjcb_passive``, installed only while this physics
steps or forwards), so the suite and ``engine="mujoco"`` integrate one vehicle (docs/mujoco.md).

Frames and units: ``eta = (x, y, psi)`` earth frame [m, m, rad]; ``nu = (u, v, r)`` body
frame [m/s, m/s, rad/s]. An action ``a`` in [-1, 1]^3 commands the body-frame
``tau = a * limits`` (X [N], Y [N], N [N m]; default ``THRUST_LIMITS``), held over the
control step.
"""

from __future__ import annotations

import collections
import math

import mujoco as mj
import numpy as np
from dm_control.utils import containers

from auv_mujoco.dynamics import R_matrix, wrap_angle
from auv_mujoco.errors import ConfigError
from auv_mujoco.mujoco import DEFAULT_MODEL, load_model, resolve_ids
from auv_mujoco.mujoco.hydrodynamics import configure
from auv_mujoco.params import AUVParams
from auv_mujoco.reference import CircleReference, SineReference
from auv_mujoco.suite.actions import THRUST_LIMITS, ThrustLimits, limit_actuators
from auv_mujoco.suite.auv6 import TIME_LIMIT6, DepthTrack, Physics6
from auv_mujoco.suite.common import (
    REWARD,
    AUVEnvironment,
    AUVTask,
    HoldReference,
    PassivePhysics,
    Table1Terms,
)
from auv_mujoco.suite.options import check_environment_kwargs, check_task_kwargs
from auv_mujoco.validation import check_positive

__all__ = ["SUITE", "TIME_LIMITS", "build", "DepthTrack", "Physics", "Physics6", "StationKeep",
           "Track", "TrackDisturbed", "get_model"]

# Per-task default time limits [s]: the paper's 100 s run, one lap of the circle (an
# episode is a whole number of control steps: the default is rounded up to one).
TIME_LIMITS = {"track_lissajous": 100.0, "track_noise": 100.0,
               "track_circle": 2.0 * math.pi / CircleReference().omega, "station_keep": 20.0,
               "depth_track": TIME_LIMIT6}
SUITE = containers.TaggedTasks()


def get_model(params: AUVParams | None = None,
              limits: ThrustLimits = THRUST_LIMITS) -> tuple[mj.MjModel, Table1Terms]:
    """Compile ``models/scene.xml`` with Table 1 written in as the MuJoCo engine does
    (``configure("table1", ...)``); actuator ctrlrange set to +-``limits``."""
    model = load_model(DEFAULT_MODEL)
    ids = resolve_ids(model, DEFAULT_MODEL)
    coefficients = configure("table1", model, ids, AUVParams() if params is None else params)
    limit_actuators(model, ids.actuators, limits)
    return model, Table1Terms(ids=ids, coefficients=coefficients)


def build(task_name: str, task_kwargs=None, environment_kwargs=None) -> AUVEnvironment:
    """The environment of task ``task_name`` (a key of :data:`SUITE`): both keyword
    mappings checked against :data:`~.options.TASK_OPTIONS` before anything is built."""
    env_kwargs = check_environment_kwargs(environment_kwargs)
    kwargs = check_task_kwargs(task_name, task_kwargs, env_kwargs["n_sub_steps"],
                               TIME_LIMITS[task_name])
    physics, task = _BUILDERS[task_name](**{k: v for k, v in kwargs.items()
                                            if k != "time_limit"})
    return AUVEnvironment(task_name, physics, task, kwargs, env_kwargs)


_BUILDERS = {}


def _task(*tags):
    """Register ``builder(**task_kwargs) -> (physics, task)`` as the dm_control factory
    ``name(time_limit=None, ..., environment_kwargs=None)`` of the same name."""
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
    return _planar(Track(SineReference(), random=random, limits=thrust_limits))


@_task("benchmarking", "tracking", "no_reward_visualization")
def track_noise(random=None, noise_std=0.1, thrust_limits=None):
    """The paper's path under the Eq. 33 disturbance E ~ N(0, noise_std^2) [N, N, N m]."""
    return _planar(TrackDisturbed(SineReference(), noise_std=noise_std, random=random,
                                  limits=thrust_limits))


@_task("benchmarking", "tracking", "no_reward_visualization")
def track_circle(random=None, thrust_limits=None):
    """A 5 m circle at 0.05 rad/s (``CircleReference``); the default is one lap."""
    return _planar(Track(CircleReference(), random=random, limits=thrust_limits))


@_task("benchmarking", "station", "no_reward_visualization")
def station_keep(random=None, thrust_limits=None):
    """Hold a random target pose from a random initial offset."""
    return _planar(StationKeep(random=random, limits=thrust_limits))


@_task("benchmarking", "tracking", "six_dof", "no_reward_visualization")
def depth_track(random=None, thrust_limits=None, depth_offset=0.5, tilt_offset=0.1):
    """The 6-DOF vehicle on the paper's path, holding z = 0 and level attitude, from a
    random depth (+-depth_offset [m]) and roll and pitch (+-tilt_offset [rad])."""
    task = DepthTrack(SineReference(), random=random, limits=thrust_limits,
                      depth_offset=depth_offset, tilt_offset=tilt_offset)
    return Physics6.from_table1(limits=task.limits), task


def _planar(task):
    return Physics.from_table1(limits=task.limits), task


class Physics(PassivePhysics):
    """The planar AUV: dm_control physics whose steps and forwards carry the table1
    terms (:class:`~auv_mujoco.suite.common.PassivePhysics`).

    Build it with :meth:`from_table1`.
    """

    @classmethod
    def from_table1(cls, params: AUVParams | None = None,
                    limits: ThrustLimits = THRUST_LIMITS) -> Physics:
        return cls.from_terms(*get_model(params, limits))

    def _bind(self, ids) -> None:
        self._qpos, self._dof = list(ids.qpos), list(ids.dof)

    def pose(self) -> np.ndarray:
        """eta = (x, y, psi), earth frame [m, m, rad] (joints x, y, yaw)."""
        return self.data.qpos[self._qpos]

    def heading(self) -> float:
        """psi [rad]."""
        return float(self.data.qpos[self._qpos[2]])

    def bounded_pose(self) -> np.ndarray:
        """(x, y, sin psi, cos psi)."""
        x, y, psi = self.pose()
        return np.array([x, y, math.sin(psi), math.cos(psi)])

    def body_velocity(self) -> np.ndarray:
        """nu = R(psi)^T qvel = (u, v, r), body frame [m/s, m/s, rad/s] (Eq. 1)."""
        return R_matrix(self.heading()).T @ self.data.qvel[self._dof]

    def set_state(self, eta, nu) -> None:
        """Pose ``eta`` (earth frame) and body velocity ``nu``: qvel = R(psi) nu."""
        self.data.qpos[self._qpos] = eta
        self.data.qvel[self._dof] = R_matrix(eta[2]) @ np.asarray(nu, dtype=float)


class Track(AUVTask):
    """Follow ``reference`` on (x, y), starting on it at t = 0, at rest, with a heading
    drawn uniformly in [-pi, pi) (psi is free)."""

    def __init__(self, reference, random=None, limits=None):
        self.reference = reference
        super().__init__(random=random, limits=limits)

    def initialize_episode(self, physics):
        x0, y0, _ = self.reference(0.0)[0]
        self.start(physics, np.array([x0, y0, self.random.uniform(-math.pi, math.pi)]))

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

    def __init__(self, reference, noise_std=0.1, random=None, limits=None):
        self.noise_std = check_positive("noise_std", noise_std, allow_zero=True)
        self.seed = None
        self._k = 0
        self._restart()
        super().__init__(reference, random=random, limits=limits)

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
                 heading_offset=math.pi / 4):
        self.target_range = check_positive("target_range", target_range, allow_zero=True)
        self.offset_range = check_positive("offset_range", offset_range, allow_zero=True)
        self.heading_offset = check_positive("heading_offset", heading_offset, allow_zero=True)
        self.reference = HoldReference()  # until the first episode draws a target
        super().__init__(random=random, limits=limits)

    def initialize_episode(self, physics):
        rng = self.random
        x, y = rng.uniform(-self.target_range, self.target_range, 2)
        self.reference = HoldReference(float(x), float(y), float(rng.uniform(-math.pi, math.pi)))
        offset = np.append(rng.uniform(-self.offset_range, self.offset_range, 2),
                           rng.uniform(-self.heading_offset, self.heading_offset))
        self.start(physics, self.reference.pose() + offset)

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
