"""Sensors between the plant and the controller: sampling, delay, noise and hold.

``simulate(..., sensors={name: {"std": s, "rate": f, "latency": L}, ...})`` replaces,
in what the controller is handed each step, the part of the state each sensor measures
(:data:`SENSORS`; the parts no sensor measures stay exact). A sensor of period
``P = 1 / (rate dt)`` steps (a whole number) and latency ``D = latency / dt`` steps
(a whole number) gives at sample ``n`` [step]::

    m(n) = P floor((n - D) / P)          the last sample instant whose value has arrived
    measured[n] = true[max(m(n), 0)] + std * z_k,   k = max(m(n), 0) / P

with ``z_k`` standard normal, one draw per component per sample instant, from the
sensor's own stream ``SeedSequence([seed, STREAM, code])`` (``code`` fixed per sensor
name, :data:`SENSORS`): the same seed gives the same noise and sample clock on every
engine and in every process (so measurements of the same state are equal), and adding
a sensor changes neither the disturbance E, the current, nor another sensor's noise.
Between sample instants the value is held (zero-order hold). Before the first sample
has arrived (``n < D``) the controller sees sample 0: the vehicle is taken to have
rested at its initial state before ``t = 0``.

:func:`check_sensors` checks the option before a run (one :class:`ConfigError` naming
the sensor and the field); :class:`Sensing` is a run's sensors and their record.
"""

from __future__ import annotations

import math
import numbers
from typing import NamedTuple

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.validation import closest_name
from auv_mujoco.versions import config_hash

__all__ = ["FIELDS", "SENSORS", "STREAM", "Sensing", "SensorSpec", "available", "check_sensors",
           "sensed_key"]

STREAM = 0x73656E73  # the sensors' random streams: SeedSequence([seed, STREAM, code])


class _Kind(NamedTuple):
    code: int          # the sensor's own stream (never reused, never renumbered)
    state: str         # "eta" (earth-frame pose) or "nu" (body-frame velocity)
    components: tuple  # the state names it measures, where the vehicle has them
    what: str


SENSORS = {
    "position": _Kind(1, "eta", ("x", "y", "z"), "earth-frame position x, y (z) [m]"),
    "heading": _Kind(2, "eta", ("psi",), "heading psi [rad]"),
    "attitude": _Kind(3, "eta", ("phi", "theta"), "roll phi and pitch theta [rad]"),
    "velocity": _Kind(4, "nu", ("u", "v", "w"), "body-frame velocity u, v (w) [m/s], "
                      "as a DVL"),
    "angular_rate": _Kind(5, "nu", ("p", "q", "r"), "body-frame angular rate (p, q) r "
                          "[rad/s], as a gyro"),
}
FIELDS = ("std", "rate", "latency")


class SensorSpec(NamedTuple):
    """One checked sensor: its ``name``, ``std`` (in its components' units), ``rate``
    [Hz], ``latency`` [s], and the same as whole steps (``period``, ``delay``)."""

    name: str
    std: float
    rate: float
    latency: float
    period: int
    delay: int

    def as_dict(self) -> dict:
        return {"std": self.std, "rate": self.rate, "latency": self.latency}


def sensed_key(key: str, sensing: dict) -> str:
    """The identity of a run with sensors: the key of the run without them (its
    ``run_key``, or ``actuated_key`` with thrusters) and the sensors
    (:meth:`Sensing.metadata`) hashed together, so a run with sensors never shares a
    key with the same run on the exact state."""
    return config_hash({"key": key, "sensing": sensing})


def _steps(value: float, dt: float) -> int | None:
    """``value / dt`` as a whole number of steps (to 1e-9 of a step), else None."""
    steps = round(value / dt)
    return int(steps) if abs(value / dt - steps) <= 1e-9 * max(1.0, steps) else None


def _number(where: str, value) -> float:
    if (isinstance(value, bool) or not isinstance(value, numbers.Real)
            or not math.isfinite(value)):
        raise ConfigError(where, value, "a finite number")
    return float(value)


def check_sensors(sensors, vehicle, dt: float,
                  duration: float | None = None) -> tuple[SensorSpec, ...]:
    """``sensors``: None, or a dict ``{name: {"std": >= 0, "rate": (0, 1/dt] [Hz],
    "latency": >= 0 [s]}}`` with names of :data:`SENSORS` the ``vehicle`` has
    (``rate`` defaults to every step, ``std`` and ``latency`` to 0; the period
    ``1/rate`` and the latency whole numbers of steps, the latency shorter than a run of
    ``duration`` [s] if given); the sensors in :data:`SENSORS` order, each rate and
    latency as its whole steps give it (``1 / (period dt)``, ``delay dt``: two spellings
    of one sensor are one run). One ConfigError naming the sensor and the field
    otherwise."""
    if sensors is None:
        return ()
    if not isinstance(sensors, dict) or not sensors:
        raise ConfigError("sensors", sensors, "None (the exact state) or a dict "
                          '{sensor: {"std": ..., "rate": ..., "latency": ...}} of '
                          + ", ".join(SENSORS))
    had = available(vehicle)
    for name in sensors:
        if not isinstance(name, str) or name not in SENSORS:
            close = closest_name(name, SENSORS) if isinstance(name, str) else None
            raise ConfigError("sensors", name, "a sensor name: " + ", ".join(SENSORS)
                              + (f"; did you mean {close!r}?" if close else ""))
        if name not in had:
            raise ConfigError(f"sensors.{name}", sensors[name],
                              f"a sensor of vehicle {vehicle.name!r} ({', '.join(had)}): "
                              f"it has no {SENSORS[name].what.split(' [')[0]}")
    out = []
    for name in SENSORS:
        if name not in sensors:
            continue
        spec = sensors[name]
        where = f"sensors.{name}"
        if not isinstance(spec, dict) or not set(spec) <= set(FIELDS):
            unknown = sorted(set(spec) - set(FIELDS), key=str) if isinstance(spec, dict) \
                else spec
            raise ConfigError(where, unknown, "a dict with the keys std, rate and latency "
                              "(each optional)")
        std = _number(f"{where}.std", spec.get("std", 0.0))
        if std < 0:
            raise ConfigError(f"{where}.std", std, "a standard deviation >= 0")
        rate = _number(f"{where}.rate", spec.get("rate", 1.0 / dt))
        if not 0 < rate <= (1.0 / dt) * (1 + 1e-9):
            raise ConfigError(f"{where}.rate", rate, f"a rate in (0, {1 / dt:g}] Hz (at "
                              f"most one sample per step of dt={dt:g} s)")
        period = _steps(1.0 / rate, dt)
        if period is None:
            lo = max(int(1.0 / (rate * dt)), 1)
            near = " or ".join(f"{1.0 / (k * dt):.4g}" for k in (lo, lo + 1))
            raise ConfigError(f"{where}.rate", rate, "a rate whose period 1/rate is a whole "
                              f"number of steps of dt={dt:g} s (the nearest: {near} Hz)")
        latency = _number(f"{where}.latency", spec.get("latency", 0.0))
        if latency < 0:
            raise ConfigError(f"{where}.latency", latency, "a delay >= 0 [s]")
        delay = _steps(latency, dt)
        if delay is None:
            raise ConfigError(f"{where}.latency", latency, "a latency of a whole number of "
                              f"steps of dt={dt:g} s")
        if duration is not None and delay * dt >= duration * (1 - 1e-12):
            raise ConfigError(f"{where}.latency", latency, f"a latency shorter than the run "
                              f"({duration:g} s): no sample of this one would ever arrive")
        if std == 0 and period == 1 and delay == 0:
            raise ConfigError(where, spec, "a sensor with noise, a rate below 1/dt or a "
                              "latency (this one gives the exact state: leave it out)")
        out.append(SensorSpec(name, std, 1.0 / (period * dt), delay * dt, period, delay))
    return tuple(out)


def available(vehicle) -> tuple[str, ...]:
    """The sensors ``vehicle`` has: those measuring at least one of its state's names."""
    names = {"eta": vehicle.eta_names, "nu": vehicle.nu_names}
    return tuple(s for s, kind in SENSORS.items()
                 if any(c in names[kind.state] for c in kind.components))


class Sensing:
    """A run's sensors (module docstring) for ``vehicle``, ``n_samples`` samples, the
    run's ``seed``. :meth:`measure` gives what the controller sees at sample ``n`` from
    the true states recorded so far; ``measured`` (n_samples, k) records it, one column
    per measured component (:attr:`columns`)."""

    def __init__(self, specs, vehicle, n_samples: int, seed: int):
        self.specs = tuple(specs)
        self.vehicle = vehicle
        self.n_samples = int(n_samples)
        self.seed = int(seed)
        self.columns = []       # measured component names, e.g. ("x", "y", "u")
        self._parts = []        # (spec, state "eta"|"nu", column indices in that state)
        self._noise = []        # per sensor: (n_instants, width) std * z
        names = {"eta": vehicle.eta_names, "nu": vehicle.nu_names}
        for spec in self.specs:
            kind = SENSORS[spec.name]
            comps = [c for c in kind.components if c in names[kind.state]]
            index = np.array([names[kind.state].index(c) for c in comps])
            instants = (self.n_samples - 1) // spec.period + 1
            rng = np.random.default_rng(np.random.SeedSequence([self.seed, STREAM,
                                                                kind.code]))
            self._noise.append(rng.standard_normal((instants, len(comps))) * spec.std)
            self._parts.append((spec, kind.state, index))
            self.columns.extend(comps)
        self.columns = tuple(self.columns)
        self.measured = np.zeros((self.n_samples, len(self.columns)))

    def instant(self, spec: SensorSpec, n: int) -> int:
        """The sample instant [step] whose value the sensor shows at sample ``n``."""
        return max(((n - spec.delay) // spec.period) * spec.period, 0)

    def measure(self, n: int, eta: np.ndarray, nu: np.ndarray):
        """What the controller sees at sample ``n``: copies of ``eta[n]`` and ``nu[n]``
        (``eta``, ``nu``: the true states recorded up to ``n``, (>= n+1, dof)) with each
        sensor's components replaced by its measurement (recorded in ``measured[n]``)."""
        seen = {"eta": eta[n].copy(), "nu": nu[n].copy()}
        true = {"eta": eta, "nu": nu}
        col = 0
        for (spec, state, index), noise in zip(self._parts, self._noise, strict=True):
            m = self.instant(spec, n)
            value = true[state][m, index] + noise[m // spec.period]
            seen[state][index] = value
            self.measured[n, col:col + len(index)] = value
            col += len(index)
        return seen["eta"], seen["nu"]

    def metadata(self) -> dict:
        """The sensors as JSON: each sensor's settings, the seed of their noise and the
        measured columns."""
        return {"sensors": {s.name: s.as_dict() for s in self.specs}, "seed": self.seed,
                "columns": list(self.columns)}
