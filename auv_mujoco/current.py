"""The ocean current: earth-fixed, horizontal, constant or with a first-order
Gauss–Markov speed (Fossen 2011, Sec. 8.3), held over each control step.

The water moves toward heading ``direction`` [rad] (earth frame, measured like psi)
at speed ``V(t)`` [m/s]. With ``std = 0`` the speed is ``speed``; otherwise it is the
stationary Gauss–Markov process ``dV = -(V - speed) / time_constant dt + noise`` with
standard deviation ``std`` [m/s], sampled exactly at the control steps from its own
seeded stream (the run's ``seed``; the disturbance E keeps its numbers):

    V_(n+1) = speed + a (V_n - speed) + std sqrt(1 - a^2) xi_n,   a = exp(-dt / T),

starting at ``V_0 = speed``. The vehicles see it through Fossen's relative velocity
(``auv_mujoco.laws.free``); the water's own acceleration between samples is
neglected (a Gauss–Markov speed changes by millimetres per second each second).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.validation import check_finite, check_positive, check_range, shown

__all__ = ["Current", "MAX_SPEED", "as_current", "current_sequence"]

MAX_SPEED = 5.0  # [m/s]: faster than any ocean current the model is meant for
_STREAM = 0x6375  # the current's random stream: SeedSequence([seed, _STREAM])


@dataclasses.dataclass(frozen=True)
class Current:
    """An earth-fixed current: mean ``speed`` [m/s] in [0, 5], toward ``direction``
    [rad]; Gauss–Markov ``std`` [m/s] >= 0 (0: constant) with ``time_constant`` [s] > 0."""

    speed: float = 0.0
    direction: float = 0.0
    std: float = 0.0
    time_constant: float = 60.0

    def __post_init__(self):
        set_ = object.__setattr__
        p = "current."
        set_(self, "speed", check_range(p + "speed", self.speed, 0.0, MAX_SPEED,
                                        lo_open=False, hi_open=False))
        set_(self, "direction", check_finite(p + "direction", self.direction))
        set_(self, "std", check_range(p + "std", self.std, 0.0, MAX_SPEED, lo_open=False,
                                      hi_open=False))
        set_(self, "time_constant", check_positive(p + "time_constant", self.time_constant))

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))


def as_current(value) -> Current | None:
    """``None``, a :class:`Current`, a mapping of its fields or ``((name, value), ...)``
    pairs (the form a RunConfig stores) as a Current or None."""
    if value is None or isinstance(value, Current):
        return value
    if isinstance(value, (list, tuple)) and all(
            isinstance(p, (list, tuple)) and len(p) == 2 for p in value):
        value = dict(value)
    if not isinstance(value, Mapping):
        raise ConfigError("current", value, "None, a Current(speed, direction, std, "
                          "time_constant) or a mapping of those fields")
    for key in value:
        if not isinstance(key, str):
            raise ConfigError("current", shown(key), "a mapping with string field names: "
                              + ", ".join(Current.field_names()))
    unknown = sorted(set(value) - set(Current.field_names()))
    if unknown:
        raise ConfigError(f"current.{unknown[0]}", value[unknown[0]],
                          "a field of Current: " + ", ".join(Current.field_names()))
    return Current(**value)


def current_sequence(current: Current | None, n_steps: int, dt: float,
                     seed: int) -> np.ndarray | None:
    """The earth-frame current (c_x, c_y) [m/s] held over each of ``n_steps`` steps,
    shape (n_steps, 2); None for still water."""
    if current is None:
        return None
    speed = np.full(n_steps, current.speed)
    if current.std > 0.0 and n_steps > 1:
        a = math.exp(-dt / current.time_constant)
        rng = np.random.default_rng(np.random.SeedSequence([seed, _STREAM]))
        kicks = current.std * math.sqrt(1.0 - a * a) * rng.standard_normal(n_steps - 1)
        v = current.speed
        for n in range(1, n_steps):
            v = current.speed + a * (v - current.speed) + kicks[n - 1]
            speed[n] = v
    return np.column_stack([speed * math.cos(current.direction),
                            speed * math.sin(current.direction)])
