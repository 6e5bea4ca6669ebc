"""The study's controllers as dm_env policies: ``policy(time_step) -> action``.

``dm_control.viewer.launch(env, policy=ControllerPolicy(env, "hybrid"))`` runs the
hybrid law in the viewer. The FSMC and hybrid controllers carry Grünwald-Letnikov
memory (Eqs. 30-31): a policy must be called exactly once per control step, in time
order, as the viewer and ``run_episode`` do; it resets the controller at each episode's
FIRST time step and takes that episode's reference from the task.

On the free vehicle's task (``depth_track``) the planar law drives (X, Y, N) from (x, y, psi) and
(u, v, r), and the depth and attitude regulator
:func:`auv_mujoco.laws.control.attitude_tau`, with the planar law's gains
(``ControllerGains.attitude``, ``depth_kp``...), drives (Z, K, M)
(:class:`~auv_mujoco.controllers.six_dof.SixDof`, as ``simulate(..., dof=6)``: the
vehicle's entry of :data:`WRAPPERS`).
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.controllers import Controller, ControllerGains, make_controller
from auv_mujoco.controllers.six_dof import SixDof
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.suite.common import HoldReference
from auv_mujoco.suite.physics import pose_layout
from auv_mujoco.vehicles import FREE, VEHICLES, Vehicle, vehicle_of

__all__ = ["WRAPPERS", "ControllerPolicy", "run_episode"]

_TIME_TOLERANCE = 1e-9  # [s] allowed mismatch between controller and control step
# Vehicle name -> how a planar law drives it: the free vehicle's depth and attitude
# regulator around the law (the planar vehicle: the law itself).
WRAPPERS = {FREE.name: SixDof}


class ControllerPolicy:
    """A registered controller (``"fsmc"``, ``"hybrid"``, ``"pd"``) or a built
    :class:`Controller` driving an AUV suite environment.

    The k-th call of an episode evaluates ``tau = controller(k h, eta, nu)`` with ``h``
    the environment's control timestep, ``eta = (x, y, atan2(sin psi, cos psi))`` and
    ``nu`` from the observation, and returns ``clip(tau / task.limits, -1, 1)``.
    A built controller's ``dt`` must equal ``h``. On the free vehicle the controller is
    wrapped in :class:`SixDof` (:data:`WRAPPERS`; ``eta``, ``nu`` and ``tau`` of six
    values, the angles from their sines and cosines).
    """

    def __init__(self, env, controller: str | Controller = "hybrid", *,
                 params: AUVParams | None = None, gains: ControllerGains | None = None,
                 **unknown):
        if unknown:
            _refuse_keyword(*next(iter(unknown.items())))
        self.task = env.task
        self.vehicle = vehicle_of(env.task)
        self.dt = env.control_timestep()
        if params is not None and not isinstance(params, AUVParams):
            raise ConfigError("params", params, "None or an AUVParams")
        if gains is not None and not isinstance(gains, ControllerGains):
            raise ConfigError("gains", gains, "None or a ControllerGains")
        if not isinstance(controller, (str, Controller)):
            raise ConfigError("controller", controller,
                              "a registered controller name or a built Controller")
        if not isinstance(controller, str) and (params is not None or gains is not None):
            raise ConfigError("params" if params is not None else "gains",
                              params if params is not None else gains,
                              "None with a built Controller (it has its own; pass a "
                              "registered controller name to use these)")
        if gains is not None and isinstance(controller, str):
            _check_gains(controller, gains, self.vehicle)
        if params is not None and isinstance(controller, str):
            _check_params(controller, params)
        if isinstance(controller, str):
            controller = make_controller(
                controller, AUVParams() if params is None else params,
                ControllerGains() if gains is None else gains,
                self.task.reference or HoldReference(), self.dt)
        elif abs(controller.dt - self.dt) > _TIME_TOLERANCE:
            raise ConfigError("controller.dt", controller.dt,
                              f"the environment's control timestep {self.dt:g} s")
        self._scale = 1.0 / self.task.limits.as_array()
        wrapper = WRAPPERS.get(self.vehicle.name)
        if wrapper is not None and not isinstance(controller, wrapper):
            controller = wrapper(controller)
        self.controller = controller
        self._k = 0
        self.last_tau = np.zeros(len(self._scale))

    def __call__(self, time_step) -> np.ndarray:
        if time_step.first():
            planar = getattr(self.controller, "planar", self.controller)
            planar.reference = self.task.reference
            self.controller.reset()
            self._k = 0
        eta, nu = self.state(time_step.observation, self.vehicle)
        self.last_tau = self.controller(self._k * self.dt, eta, nu)
        self._k += 1
        return np.clip(self.last_tau * self._scale, -1.0, 1.0)

    @staticmethod
    def state(observation, vehicle: Vehicle | str | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
        """(eta, nu) of ``vehicle`` (default: the vehicle whose bounded pose is as long)
        from an observation dict with ``pose`` and ``velocity``: planar ``pose`` (x, y,
        sin psi, cos psi), or free (the same, then z and the sines and cosines of phi and
        theta), giving eta = (x, y, psi) or (x, y, z, phi, theta, psi)
        (:func:`~auv_mujoco.suite.physics.pose_layout`)."""
        try:
            pose = np.array(observation["pose"], dtype=float)
            nu = np.array(observation["velocity"], dtype=float)
            layouts = ({len(pose_layout(v)): v for v in VEHICLES.values()} if vehicle is None
                       else {len(pose_layout(vehicle_of(vehicle))): vehicle_of(vehicle)})
            if pose.ndim != 1 or len(pose) not in layouts:
                raise ValueError
        except (KeyError, TypeError, IndexError, ValueError):
            raise ConfigError("observation", type(observation).__name__,
                              "a dict with 'pose' and 'velocity' "
                              "(environment_kwargs flat_observation=False)") from None
        vehicle = layouts[len(pose)]
        eta = np.zeros(vehicle.dof)
        layout = pose_layout(vehicle)
        for k, (i, kind) in enumerate(layout):
            if kind == "value":
                eta[i] = pose[k]
            elif kind == "sin":
                eta[i] = math.atan2(pose[k], pose[k + 1])
        return eta, nu


_KEYWORDS = ("controller", "params", "gains")


def _refuse_keyword(name: str, value) -> None:
    """An unknown keyword of :class:`ControllerPolicy`: a ConfigError naming it and the
    closest keyword (or the dataclass that holds a field of that name)."""
    from auv_mujoco.validation import closest_name

    expected = "a keyword of ControllerPolicy: " + ", ".join(_KEYWORDS)
    if name in ControllerGains.field_names():
        expected += f" ({name} is a gain: gains=ControllerGains({name}=...))"
    elif name in AUVParams.__dataclass_fields__:
        expected += f" ({name} is a model parameter: params=AUVParams({name}=...))"
    else:
        close = closest_name(name, _KEYWORDS)
        if close:
            expected += f" (did you mean {close!r}?)"
    raise ConfigError(name, value, expected)


def _check_params(controller: str, params: AUVParams) -> None:
    """Nominal-model fields that differ from the defaults and that this controller's
    model does not read are refused: the PD reads no model; the others' planar model
    reads only Table 1 (:data:`auv_mujoco.vehicles.planar.TABLE1`)."""
    from auv_mujoco.controllers import CONTROLLERS
    from auv_mujoco.vehicles.planar import TABLE1

    entry = CONTROLLERS.lookup(controller)  # an unknown name: its own error first
    default = AUVParams()
    for name in AUVParams.__dataclass_fields__:
        value = getattr(params, name)
        if _same(value, getattr(default, name)):
            continue
        if not entry.uses_model:
            raise ConfigError(f"params.{name}", value, f"the default: the {controller} "
                              "reads no nominal model, so it would have no effect")
        if name not in TABLE1:
            raise ConfigError(f"params.{name}", value, f"the default: the {controller}'s "
                              "model reads only Table 1 (" + ", ".join(TABLE1)
                              + "), so it would have no effect")


def _same(a, b) -> bool:
    try:
        return bool(np.all(np.asarray(a) == np.asarray(b)))
    except (TypeError, ValueError):
        return a == b


def _check_gains(controller: str, gains: ControllerGains, vehicle: Vehicle) -> None:
    """Gains that would have no effect on this controller and task's vehicle are
    refused (the option table, :mod:`auv_mujoco.vehicles.options`): a planar task has
    no depth or attitude to regulate; the FSMC reads no K1..K3."""
    from auv_mujoco.controllers import CONTROLLERS
    from auv_mujoco.vehicles.options import inactive_options

    CONTROLLERS.lookup(controller)  # an unknown name: its own error first
    default = ControllerGains()
    given = {name: getattr(gains, name) for name in ControllerGains.field_names()
             if getattr(gains, name) != getattr(default, name)}
    found = inactive_options(vehicle=vehicle, engine="mujoco",
                             controller=controller, gains=gains, gain_overrides=given)
    if found:
        raise ConfigError(f"gains.{found[0].field}", found[0].value,
                          f"an option that acts on this policy: {found[0].why}, so it would "
                          "have no effect")


def run_episode(env, policy) -> dict[str, np.ndarray]:
    """Run one episode of ``policy``; time-major ``reward (N,)``, ``action (N, n)``."""
    time_step = env.reset()
    rewards, actions = [], []
    while not time_step.last():
        action = policy(time_step)
        time_step = env.step(action)
        rewards.append(time_step.reward)
        actions.append(action)
    return {"reward": np.array(rewards), "action": np.array(actions)}
