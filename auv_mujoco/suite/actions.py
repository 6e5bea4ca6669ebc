"""The AUV tasks' actions: the body-frame limits an action of +-1 commands, one per
actuator of the vehicle (:data:`LIMITS`, by vehicle: planar: surge, sway, yaw moment;
free: the six motors), and the check of an action before it reaches MuJoCo."""

from __future__ import annotations

import dataclasses

import mujoco as mj
import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.validation import check_positive, check_vector
from auv_mujoco.vehicles import FREE, PLANAR, Vehicle, vehicle_of

__all__ = ["LIMITS", "THRUST_LIMITS", "THRUST_LIMITS6", "ThrustLimits", "ThrustLimits6",
           "check_action", "limit_actuators", "limits_of", "thrust_limits"]


class _Limits:
    """A frozen dataclass of positive body-frame limits, one per actuator, in order."""

    @property
    def names(self) -> tuple[str, ...]:
        """The actuators' names, in the action's order."""
        return tuple(f.name for f in dataclasses.fields(self))

    def __post_init__(self):
        for name in self.names:
            check_positive(f"{type(self).__name__}.{name}", getattr(self, name))

    def as_array(self) -> np.ndarray:
        return np.array([getattr(self, name) for name in self.names])


@dataclasses.dataclass(frozen=True)
class ThrustLimits(_Limits):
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


@dataclasses.dataclass(frozen=True)
class ThrustLimits6(_Limits):
    """The 6-DOF vehicle's limits, in its motors' order: surge X, sway Y, heave Z [N],
    roll K, pitch M, yaw N moments [N m]. The planar ones as :class:`ThrustLimits`;
    heave as sway, roll and pitch as yaw (the depth and attitude regulator's default
    gains need far less from a 0.5 m, 0.1 rad start: about 130 N and 20 N m)."""

    surge: float = 5000.0
    sway: float = 5000.0
    heave: float = 5000.0
    roll_moment: float = 500.0
    pitch_moment: float = 500.0
    yaw_moment: float = 500.0


THRUST_LIMITS = ThrustLimits()
THRUST_LIMITS6 = ThrustLimits6()
# Vehicle name -> its limits' type, one field per motor (Vehicle.actuators, in order).
LIMITS: dict[str, type] = {PLANAR.name: ThrustLimits, FREE.name: ThrustLimits6}
for _name, _kind in LIMITS.items():
    assert _kind().names == vehicle_of(_name).actuators, _name


def limits_of(vehicle: Vehicle | str) -> type:
    """The limits' type of ``vehicle`` (a :class:`Vehicle` or its name)."""
    return LIMITS[vehicle_of(vehicle).name]


def thrust_limits(value, vehicle: Vehicle | str = PLANAR):
    """The limits of ``vehicle``'s motors: None (its defaults), a value of its type
    (:data:`LIMITS`: :class:`ThrustLimits` or :class:`ThrustLimits6`), or one limit per
    actuator in its order."""
    kind = limits_of(vehicle)
    if value is None:
        return kind()
    if isinstance(value, kind):
        return value
    n = len(dataclasses.fields(kind))
    return kind(*check_vector("thrust_limits", value, n, positive=True, allow_zero=False))


def limit_actuators(model: mj.MjModel, actuators, limits) -> None:
    """Clamp each actuator's control to +-its limit (``ctrlrange``)."""
    for actuator, limit in zip(actuators, limits.as_array(), strict=True):
        model.actuator_ctrllimited[actuator] = True
        model.actuator_ctrlrange[actuator] = (-limit, limit)


def check_action(action, names=ThrustLimits().names) -> np.ndarray:
    """``action`` as a float array of the action spec's shape (one per actuator of
    ``names``), all finite.

    A wrong shape or an action that is not real numbers (strings, booleans, complex,
    None, Python integers too large for numpy) is a ConfigError naming ``action`` (numpy
    would broadcast, cast or fail deep inside), and so is NaN or +-inf, or a value too
    large for a float64 (MuJoCo would reject NaN mid-step and clip inf to the bound). A
    finite value outside [-1, 1] is clipped to the bounds, as a MuJoCo actuator clamps
    its control to ``ctrlrange``.
    """
    n = len(names)
    expected = f"an array of shape ({n},): ({', '.join(names)}) in [-1, 1]"
    try:
        a = np.asarray(action)
    except (TypeError, ValueError, OverflowError):  # ragged, or a failing __array__
        raise ConfigError("action", action, expected) from None
    if a.dtype.kind not in "iuf":
        shown = action if isinstance(action, (str, bytes)) else f"array of dtype {a.dtype}"
        raise ConfigError("action", shown, expected)
    if a.shape != (n,):
        raise ConfigError("action", f"array of shape {a.shape}", expected)
    with np.errstate(over="ignore"):  # a float128 beyond float64: inf, refused below
        a = a.astype(np.float64)
    if not np.all(np.isfinite(a)):
        raise ConfigError("action", a.tolist(), "finite values (out-of-range finite values "
                          "are clipped to [-1, 1])")
    return a
