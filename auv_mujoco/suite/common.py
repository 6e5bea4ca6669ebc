"""Pieces the AUV domain shares: thrust limits, reward shape, timing, a fixed reference,
the tasks' common base.

Every number is a named field with its unit. Timing belongs to the environment: the
control step must be a whole number of physics steps (:func:`control_steps`).
"""

from __future__ import annotations

import dataclasses
import inspect
import math

import numpy as np
from dm_control.rl import control
from dm_control.suite import base
from dm_control.utils import rewards
from dm_env import specs

from auv_mujoco.errors import ConfigError
from auv_mujoco.mujoco import VehicleIds
from auv_mujoco.reference import Reference
from auv_mujoco.validation import check_finite, check_int, check_positive, check_vector

__all__ = [
    "AUVTask",
    "CONTROL_TIMESTEP",
    "REWARD",
    "THRUST_LIMITS",
    "HoldReference",
    "RewardShape",
    "Table1Terms",
    "ThrustLimits",
    "check_action",
    "check_noise",
    "control_steps",
    "make_environment",
    "thrust_limits",
]

CONTROL_TIMESTEP = 0.01  # [s] default: 10 physics steps of models/auv.xml's 1 ms
_ENV_KWARGS = tuple(inspect.signature(control.Environment).parameters)[3:]


@dataclasses.dataclass(frozen=True)
class ThrustLimits:
    """Body-frame force/moment an action of +-1 commands: surge X [N], sway Y [N], yaw
    moment N [N m].

    The defaults leave room for the paper's hybrid law (K_s = 1000 N, Section 6) at
    the default 10 ms control step: only its first-step spike (the RL-type surface
    with e_dot(0) != 0, docs/readings.md) can reach them. Clipping that spike harder leaves an
    offset the law never removes; ``tests/test_suite.py`` measures both.
    """

    surge: float = 5000.0
    sway: float = 5000.0
    yaw_moment: float = 500.0

    def __post_init__(self):
        for name in ("surge", "sway", "yaw_moment"):
            check_positive(f"ThrustLimits.{name}", getattr(self, name))

    def as_array(self) -> np.ndarray:
        return np.array([self.surge, self.sway, self.yaw_moment])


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

    def position(self, distance: float) -> float:
        return float(rewards.tolerance(distance, bounds=(0.0, self.position_bound),
                                       margin=self.position_margin, sigmoid=self.sigmoid,
                                       value_at_margin=self.value_at_margin))

    def heading(self, angle: float) -> float:
        return float(rewards.tolerance(abs(angle), bounds=(0.0, self.heading_bound),
                                       margin=self.heading_margin, sigmoid=self.sigmoid,
                                       value_at_margin=self.value_at_margin))


THRUST_LIMITS = ThrustLimits()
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
    and the applied-term coefficients (laid out as ``hydrodynamics.COEF_NAMES``)."""

    ids: VehicleIds
    coefficients: np.ndarray


def thrust_limits(value) -> ThrustLimits:
    """None (the defaults), a ThrustLimits, or three limits (X [N], Y [N], N [N m])."""
    if value is None:
        return THRUST_LIMITS
    if isinstance(value, ThrustLimits):
        return value
    return ThrustLimits(*check_vector("thrust_limits", value, 3, positive=True,
                                      allow_zero=False))


class AUVTask(base.Task):
    """Shared by the AUV tasks: the normalised action, the marker, the episode start.

    ``limits``: the :class:`ThrustLimits` an action of +-1 commands (default
    :data:`THRUST_LIMITS`), or (X [N], Y [N], N [N m]).
    """

    reference = None

    def __init__(self, random=None, limits=None):
        self.limits = thrust_limits(limits)
        super().__init__(random=random)

    def action_spec(self, physics):
        """a in [-1, 1]^3: fractions of ``limits`` (surge X, sway Y, yaw moment N); the
        bounds have the action's shape, as dm_control's ``mujoco.action_spec`` gives them."""
        return specs.BoundedArray((3,), np.float64, -np.ones(3), np.ones(3),
                                  name="surge,sway,yaw_moment")

    def before_step(self, action, physics):
        physics.set_control(np.clip(check_action(action), -1.0, 1.0) * self.limits.as_array())

    def after_step(self, physics):
        physics.move_target(self.reference(physics.time())[0])

    def start(self, physics, eta0) -> None:
        """Begin at pose ``eta0`` at rest, no disturbance held."""
        physics.set_state(eta0, np.zeros(3))
        physics.set_disturbance(np.zeros(3))
        super().initialize_episode(physics)

    def error(self, physics, eta_d=None) -> np.ndarray:
        """e = eta_d - eta on (x, y), earth frame [m] (Eq. 10)."""
        eta_d = self.reference(physics.time())[0] if eta_d is None else eta_d
        return eta_d[:2] - physics.pose()[:2]


def check_action(action) -> np.ndarray:
    """``action`` as a float array of the action spec's shape (3,), all finite.

    A wrong shape or a non-numeric action is a ConfigError naming ``action`` (numpy
    would broadcast or fail deep inside), and so is NaN or +-inf (MuJoCo would reject
    NaN mid-step and clip inf to the bound). A finite value outside [-1, 1] is clipped
    to the bounds, as a MuJoCo actuator clamps its control to ``ctrlrange``.
    """
    expected = "an array of shape (3,): (surge, sway, yaw_moment) in [-1, 1]"
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError("action", action, expected) from None
    if a.shape != (3,):
        raise ConfigError("action", f"array of shape {a.shape}", expected)
    if not np.all(np.isfinite(a)):
        raise ConfigError("action", a.tolist(), "finite values (out-of-range finite values "
                          "are clipped to [-1, 1])")
    return a


def check_noise(noise_std) -> float:
    return check_positive("noise_std", noise_std, allow_zero=True)


def control_steps(control_timestep, physics_timestep: float) -> int:
    """Physics steps per control step; ConfigError unless a whole number >= 1."""
    dt = check_finite("control_timestep", control_timestep)
    ratio = dt / physics_timestep
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-8:
        raise ConfigError("control_timestep", control_timestep,
                          f"a whole multiple of the physics timestep {physics_timestep:g} s "
                          f"(control_timestep / physics timestep = {ratio:g})")
    return n


def _time_limit(time_limit) -> float:
    if time_limit == float("inf"):
        return time_limit
    return check_positive("time_limit", time_limit)


def make_environment(physics, task, time_limit, environment_kwargs=None):
    """``control.Environment`` with a validated time limit [s] and control step.

    ``environment_kwargs`` may hold ``control_timestep`` [s] (default
    :data:`CONTROL_TIMESTEP`) or ``n_sub_steps``, and ``flat_observation``,
    ``legacy_step``.
    """
    kwargs = dict(environment_kwargs or {})
    for key in kwargs:
        if key not in _ENV_KWARGS:
            raise ConfigError(f"environment_kwargs.{key}", kwargs[key],
                              "one of " + ", ".join(_ENV_KWARGS))
    if "n_sub_steps" in kwargs:
        if "control_timestep" in kwargs:
            raise ConfigError("environment_kwargs", kwargs,
                              "control_timestep or n_sub_steps, not both")
        check_int("n_sub_steps", kwargs["n_sub_steps"], minimum=1)
    else:
        kwargs["n_sub_steps"] = control_steps(kwargs.pop("control_timestep", CONTROL_TIMESTEP),
                                              physics.timestep())
    return control.Environment(physics, task, time_limit=_time_limit(time_limit), **kwargs)
