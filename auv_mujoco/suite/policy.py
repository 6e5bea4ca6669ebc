"""The study's controllers as dm_env policies: ``policy(time_step) -> action``.

``dm_control.viewer.launch(env, policy=ControllerPolicy(env, "hybrid"))`` runs the
hybrid law in the viewer. The FSMC and hybrid controllers carry Grünwald-Letnikov
memory (Eqs. 30-31): a policy must be called exactly once per control step, in time
order, as the viewer and ``run_episode`` do; it resets the controller at each episode's
FIRST time step and takes that episode's reference from the task.
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.controllers import Controller, ControllerGains, make_controller
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.suite.common import HoldReference

__all__ = ["ControllerPolicy", "run_episode"]

_TIME_TOLERANCE = 1e-9  # [s] allowed mismatch between controller and control step


class ControllerPolicy:
    """A registered controller (``"fsmc"``, ``"hybrid"``, ``"pd"``) or a built
    :class:`Controller` driving an AUV suite environment.

    The k-th call of an episode evaluates ``tau = controller(k h, eta, nu)`` with ``h``
    the environment's control timestep, ``eta = (x, y, atan2(sin psi, cos psi))`` and
    ``nu`` from the observation, and returns ``clip(tau / task.limits, -1, 1)``.
    A built controller's ``dt`` must equal ``h``.
    """

    def __init__(self, env, controller: str | Controller = "hybrid", *,
                 params: AUVParams | None = None, gains: ControllerGains | None = None):
        self.task = env.task
        self.dt = env.control_timestep()
        if params is not None and not isinstance(params, AUVParams):
            raise ConfigError("params", params, "None or an AUVParams")
        if gains is not None and not isinstance(gains, ControllerGains):
            raise ConfigError("gains", gains, "None or a ControllerGains")
        if not isinstance(controller, (str, Controller)):
            raise ConfigError("controller", controller,
                              "a registered controller name or a built Controller")
        if isinstance(controller, str):
            controller = make_controller(
                controller, AUVParams() if params is None else params,
                ControllerGains() if gains is None else gains,
                self.task.reference or HoldReference(), self.dt)
        elif abs(controller.dt - self.dt) > _TIME_TOLERANCE:
            raise ConfigError("controller.dt", controller.dt,
                              f"the environment's control timestep {self.dt:g} s")
        self.controller = controller
        self._scale = 1.0 / self.task.limits.as_array()
        self._k = 0
        self.last_tau = np.zeros(3)

    def __call__(self, time_step) -> np.ndarray:
        if time_step.first():
            self.controller.reference = self.task.reference
            self.controller.reset()
            self._k = 0
        eta, nu = self.state(time_step.observation)
        self.last_tau = self.controller(self._k * self.dt, eta, nu)
        self._k += 1
        return np.clip(self.last_tau * self._scale, -1.0, 1.0)

    @staticmethod
    def state(observation) -> tuple[np.ndarray, np.ndarray]:
        """(eta, nu) from an observation dict with ``pose`` and ``velocity``."""
        try:
            x, y, sin_psi, cos_psi = observation["pose"]
            nu = np.array(observation["velocity"], dtype=float)
        except (KeyError, TypeError, IndexError, ValueError):
            raise ConfigError("observation", type(observation).__name__,
                              "a dict with 'pose' and 'velocity' "
                              "(environment_kwargs flat_observation=False)") from None
        return np.array([x, y, math.atan2(sin_psi, cos_psi)]), nu


def run_episode(env, policy) -> dict[str, np.ndarray]:
    """Run one episode of ``policy``; time-major ``reward (N,)``, ``action (N, 3)``."""
    time_step = env.reset()
    rewards, actions = [], []
    while not time_step.last():
        action = policy(time_step)
        time_step = env.step(action)
        rewards.append(time_step.reward)
        actions.append(action)
    return {"reward": np.array(rewards), "action": np.array(actions)}
