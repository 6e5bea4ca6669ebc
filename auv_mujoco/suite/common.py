"""Pieces the AUV domain shares: reward shape, a fixed reference, the physics and task
bases, and the environment (:class:`AUVEnvironment`; the physics of each vehicle:
:mod:`.physics`; the actions: :mod:`.actions`; the keywords each task takes:
:mod:`.options`).

Every number is a named field with its unit. Timing belongs to the environment: the
control step must be a whole number of physics steps, an episode a whole number of
control steps (:func:`~.options.control_steps`, :func:`~.options.episode_steps`).

An environment after ``close()``, ``copy.copy``/``copy.deepcopy`` and a pickle round
trip (:class:`AUVEnvironment`):

- ``close()`` frees the MuJoCo data; ``reset``, ``step``, ``observation_spec``, copying
  and pickling it afterwards raise :class:`~auv_mujoco.errors.ClosedError`; a second
  ``close()`` does nothing.
- ``copy.copy``, ``copy.deepcopy`` and ``pickle`` give an independent environment of
  the same task, keywords and state (its own MuJoCo model and data, physics state,
  held disturbance, task random state and episode, step count): it steps bit for bit
  as the original would. (A shallow copy sharing one ``MjData`` is never made.)
"""

from __future__ import annotations

import collections
import copy
import dataclasses
import math

import mujoco as mj
import numpy as np
from dm_control import mujoco
from dm_control.mujoco import wrapper
from dm_control.rl import control
from dm_control.suite import base
from dm_control.utils import rewards
from dm_env import specs

from auv_mujoco.errors import ClosedError, DivergenceError
from auv_mujoco.mujoco import PassiveForces, VehicleIds, capi
from auv_mujoco.mujoco.free import FreeIds
from auv_mujoco.mujoco.hydrodynamics import DISTURBANCE
from auv_mujoco.reference import Reference, SineReference
from auv_mujoco.suite.actions import check_action, thrust_limits
from auv_mujoco.suite.options import CONTROL_TIMESTEP, PHYSICS_TIMESTEP, episode_steps
from auv_mujoco.vehicles import PLANAR, Vehicle

__all__ = [
    "AUVEnvironment",
    "AUVTask",
    "CONTROL_TIMESTEP",
    "REWARD",
    "HoldReference",
    "PassivePhysics",
    "RewardShape",
    "Table1Terms",
]

_STATE = mj.mjtState.mjSTATE_INTEGRATION  # all that the next step depends on


@dataclasses.dataclass(frozen=True)
class RewardShape:
    """``rewards.tolerance`` of the tracking error, in [0, 1].

    Full reward within ``position_bound`` [m] of the reference (``heading_bound`` [rad]
    for station keeping); ``value_at_margin`` at a further ``position_margin`` [m]
    (``heading_margin`` [rad]), with a ``sigmoid`` tail.
    """

    position_bound: float = 0.02
    position_margin: float = 0.5
    heading_bound: float = 0.05
    heading_margin: float = math.pi / 2
    value_at_margin: float = 0.1
    sigmoid: str = "gaussian"
    depth_bound: float = 0.02
    depth_margin: float = 0.5
    tilt_bound: float = 0.02
    tilt_margin: float = 0.5

    def _tolerance(self, x: float, bound: float, margin: float) -> float:
        return float(rewards.tolerance(abs(x), bounds=(0.0, bound), margin=margin,
                                       sigmoid=self.sigmoid,
                                       value_at_margin=self.value_at_margin))

    def position(self, distance: float) -> float:
        return self._tolerance(distance, self.position_bound, self.position_margin)

    def heading(self, angle: float) -> float:
        return self._tolerance(angle, self.heading_bound, self.heading_margin)

    def depth(self, error: float) -> float:
        """Of the depth error ``z_d - z`` [m] (6-DOF)."""
        return self._tolerance(error, self.depth_bound, self.depth_margin)

    def tilt(self, angle: float) -> float:
        """Of the tilt, the angle between the body z axis and the vertical [rad] (6-DOF)."""
        return self._tolerance(angle, self.tilt_bound, self.tilt_margin)


REWARD = RewardShape()


@dataclasses.dataclass(frozen=True)
class HoldReference(Reference):
    """A fixed pose eta_d = (x, y, psi) [m, m, rad], earth frame, zero derivatives."""

    x: float = 0.0
    y: float = 0.0
    psi: float = 0.0

    def pose(self) -> np.ndarray:
        return np.array([self.x, self.y, self.psi])

    def __call__(self, t: float):
        return self.pose(), np.zeros(3), np.zeros(3)


@dataclasses.dataclass(frozen=True)
class Table1Terms:
    """What the table1 passive callback needs: the vehicle's ids in the compiled model
    and the applied-term coefficients (laid out as ``hydrodynamics.COEF_NAMES`` for the
    planar vehicle, ``hydro.FREE_COEF_NAMES`` for the free one), and which ``vehicle``."""

    ids: VehicleIds | FreeIds
    coefficients: np.ndarray
    vehicle: Vehicle = PLANAR


_TARGET = "target"  # mocap body of the scenes (models/world.xml) marking the reference
PAPER_PATH_SITE = "reference_path"  # the scenes' drawn paper path (models/world.xml)


class PassivePhysics(mujoco.Physics):
    """dm_control physics whose steps and forwards carry the MuJoCo engine's table1
    applied terms (:class:`~auv_mujoco.mujoco.PassiveForces`), as the engine steps them.

    The callback is installed around each ``step``/``forward`` and the previous
    ``mjcb_passive`` restored after. A subclass builds the model the way the vehicle's
    engine does and calls :meth:`from_terms`; it binds the vehicle's state addresses in
    :meth:`_bind` and names where the held disturbance lies (``disturbance_slice``).
    """

    _terms: Table1Terms | None = None
    _forces: PassiveForces | None = None
    disturbance_slice = DISTURBANCE

    @classmethod
    def from_terms(cls, model: mj.MjModel, terms: Table1Terms):
        physics = cls.from_model(wrapper.MjModel(model))
        physics._attach(terms)
        mj.mj_setConst(physics.model.ptr, physics.data.ptr)
        physics.after_reset()
        return physics

    def _attach(self, terms: Table1Terms) -> None:
        """Keep the table1 terms and the addresses resolved by name once."""
        self._terms, self._forces = terms, None
        self._actuators = list(terms.ids.actuators)
        target = mj.mj_name2id(self.model.ptr, mj.mjtObj.mjOBJ_BODY, _TARGET)
        self._mocap = int(self.model.body_mocapid[target]) if target >= 0 else -1
        self._bind(terms)

    def _bind(self, terms: Table1Terms) -> None:
        raise NotImplementedError

    def copy(self, share_model=False):
        new = super().copy(share_model=share_model)
        new._attach(self._terms)
        new.set_disturbance(self.disturbance())
        new.after_reset()
        return new

    def integration_state(self) -> np.ndarray:
        """MuJoCo's full integration state (time, qpos, qvel, ctrl, warm start, mocap...)."""
        state = np.empty(mj.mj_stateSize(self.model.ptr, _STATE))
        mj.mj_getState(self.model.ptr, self.data.ptr, state, _STATE)
        return state

    def set_integration_state(self, state) -> None:
        mj.mj_setState(self.model.ptr, self.data.ptr, np.asarray(state, np.float64), _STATE)
        self.forward()

    def passive_forces(self) -> PassiveForces:
        """The table1 applied terms bound to this physics' current mjData."""
        if self._terms is None:
            raise RuntimeError(f"AUV {type(self).__name__} without Table 1 terms: build it "
                               f"with {type(self).__name__}.from_table1()")
        if self._forces is None or self._forces.data is not self.data.ptr:
            self._forces = PassiveForces(self.data.ptr, self._terms.ids,
                                         self._terms.coefficients)
        return self._forces

    def step(self, nstep: int = 1) -> None:
        """``nstep`` physics steps with the table1 terms. A state MuJoCo flags (a
        non-finite or huge control, position, velocity or acceleration: it resets the
        data then) is a DivergenceError naming the warnings and the time."""
        t = float(self.data.time)
        with capi.warnings_captured(), self.passive_forces().installed():
            try:
                super().step(nstep)
            except control.PhysicsError:
                names = [w.removeprefix("mjWARN_") for i, w in
                         enumerate(mj.mjtWarning.__members__) if i < len(self.data.warning)
                         and self.data.warning[i].number > 0]
                text = capi.last_warning()
                raise DivergenceError(t, int(round(t / self.timestep())),
                                      "/".join(names) or "state", float("nan"),
                                      "MuJoCo flagged the state" + (f": {text}" if text else "")
                                      ) from None

    def forward(self) -> None:
        if self._terms is None:  # only while dm_control's constructor runs
            return super().forward()
        with self.passive_forces().installed():
            super().forward()

    def thrust(self) -> np.ndarray:
        """Commanded tau, body frame, in the actuators' order [N, N m]."""
        return self.data.ctrl[self._actuators]

    def disturbance(self) -> np.ndarray:
        """Held Eq. 33 disturbance E = (X, Y, N), body frame [N, N, N m]."""
        return self.passive_forces().coefficients[self.disturbance_slice].copy()

    def set_disturbance(self, disturbance) -> None:
        self.passive_forces().coefficients[self.disturbance_slice] = disturbance

    def move_target(self, eta_d) -> None:
        """Put the scene's mocap marker at the reference point (visual only)."""
        if self._mocap >= 0:
            self.data.mocap_pos[self._mocap, :2] = eta_d[:2]

    def show_reference_path(self, visible: bool) -> None:
        """Draw or hide the scene's site ``reference_path``, the paper's segment from
        (-8, -10) to (8, 10) m (visual only): a task following another path hides it."""
        site = mj.mj_name2id(self.model.ptr, mj.mjtObj.mjOBJ_SITE, PAPER_PATH_SITE)
        if site >= 0:  # MuJoCo's default rgba draws the site's material; alpha 0 nothing
            self.model.site_rgba[site] = (0.5, 0.5, 0.5, 1.0 if visible else 0.0)


class AUVTask(base.Task):
    """Shared by the AUV tasks: the normalised action, the marker, the episode start.

    ``vehicle``: the task's vehicle (a :class:`~auv_mujoco.vehicles.Vehicle` or its
    name); ``limits``: the limits an action of +-1 commands, of the vehicle's type
    (:data:`~.actions.LIMITS`: :class:`ThrustLimits` for the planar vehicle, default
    :data:`THRUST_LIMITS`) or one value per actuator.
    """

    reference = None

    def __init__(self, random=None, limits=None, vehicle: Vehicle | str = PLANAR):
        from auv_mujoco.vehicles import vehicle_of

        self.vehicle = vehicle_of(vehicle)
        self.limits = thrust_limits(limits, self.vehicle)
        super().__init__(random=random)

    def action_spec(self, physics):
        """a in [-1, 1]^n: fractions of ``limits`` (planar: surge X, sway Y, yaw moment
        N); the bounds have the action's shape, as dm_control's ``mujoco.action_spec``
        gives them."""
        n = len(self.limits.names)
        return specs.BoundedArray((n,), np.float64, -np.ones(n), np.ones(n),
                                  name=",".join(self.limits.names))

    def before_step(self, action, physics):
        physics.set_control(np.clip(check_action(action, self.limits.names), -1.0, 1.0)
                            * self.limits.as_array())

    def after_step(self, physics):
        physics.move_target(self.reference(physics.time())[0])

    def start(self, physics, eta0) -> None:
        """Begin at pose ``eta0`` (of the vehicle's slots) at rest, no disturbance held;
        the scene's drawn path shown only when it is this task's (the paper's)."""
        physics.show_reference_path(self.reference == SineReference())
        physics.set_state(eta0, np.zeros(len(eta0)))
        physics.set_disturbance(np.zeros(3))
        super().initialize_episode(physics)

    def tracking_observation(self, physics) -> collections.OrderedDict:
        """The tracking tasks' observation: ``pose`` (the physics' bounded pose),
        ``velocity`` nu, ``reference`` (x_d, y_d) and ``reference_velocity``, ``error``
        e_xy (earth frame)."""
        eta_d, eta_d_dot, _ = self.reference(physics.time())
        obs = collections.OrderedDict()
        obs["pose"] = physics.bounded_pose()
        obs["velocity"] = physics.body_velocity()
        obs["reference"] = eta_d[:2].copy()
        obs["reference_velocity"] = eta_d_dot[:2].copy()
        obs["error"] = self.error(physics, eta_d)
        return obs

    def error(self, physics, eta_d=None) -> np.ndarray:
        """e = eta_d - eta on (x, y), earth frame [m] (Eq. 10)."""
        eta_d = self.reference(physics.time())[0] if eta_d is None else eta_d
        return eta_d[:2] - physics.pose()[:2]


class AUVEnvironment(control.Environment):
    """``control.Environment`` of the AUV task ``task_name``, built by its factory from
    checked keywords: ``task_kwargs`` (with ``time_limit`` [s], a whole number of
    control steps) and ``environment_kwargs`` (with ``n_sub_steps``), as given: the
    environment's reported configuration.

    ``rebuild(task_name, task_kwargs, environment_kwargs, state)`` makes a copy or an
    unpickled one (the suite's builder, given by it). ``step`` checks the action
    (:func:`~.actions.check_action`) even when it starts a
    new episode instead; see the module for ``close``, copying and pickling.
    """

    def __init__(self, task_name: str, physics, task, task_kwargs: dict,
                 environment_kwargs: dict, rebuild):
        if physics.timestep() != PHYSICS_TIMESTEP:
            raise RuntimeError(f"the AUV models' physics step is {PHYSICS_TIMESTEP:g} s, "
                               f"got {physics.timestep():g} s")
        self.task_name = task_name
        self.task_kwargs = task_kwargs
        self.environment_kwargs = environment_kwargs
        self._rebuild = rebuild  # (task_name, task_kwargs, environment_kwargs, state) -> env
        self._closed = False
        time_limit = task_kwargs["time_limit"]
        super().__init__(physics, task, time_limit=time_limit, **environment_kwargs)
        self._step_limit = episode_steps(time_limit, self.control_timestep())

    def _open(self, operation: str) -> None:
        if self._closed:
            raise ClosedError(operation)

    def reset(self):
        self._open("reset")
        return super().reset()

    def step(self, action):
        self._open("step")
        return super().step(check_action(action, self._task.limits.names))

    def observation_spec(self):
        self._open("observation_spec")
        return super().observation_spec()

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._physics.free()

    def __copy__(self):
        return copy.deepcopy(self)

    def __reduce__(self):
        self._open("copy or pickle")
        state = {"physics": self._physics.integration_state(),
                 "disturbance": self._physics.disturbance(), "task": self._task,
                 "step_count": self._step_count, "reset_next_step": self._reset_next_step,
                 "task_kwargs": self.task_kwargs}
        kwargs = {k: v for k, v in self.task_kwargs.items() if k != "random"}
        return (self._rebuild, (self.task_name, kwargs, self.environment_kwargs, state))
