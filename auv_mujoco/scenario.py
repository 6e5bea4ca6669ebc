"""The simulated scenario (the paper's Section 6): the vehicle, run length, step, seed,
disturbance, reference."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from auv_mujoco.current import Current, as_current
from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import REFERENCES
from auv_mujoco.validation import (
    check_choice,
    check_int,
    check_positive,
    check_range,
    check_vector,
)
from auv_mujoco.vehicles import VEHICLES, Vehicle, dof_alias, vehicle_named, vehicle_of_dof

__all__ = ["ALIASES", "MAX_NOISE_STD", "MAX_THRUST_OFFSET", "MIN_DT", "Scenario",
           "chosen_vehicle"]

# Keywords a Scenario takes besides its fields, and the field each one sets: ``dof`` 3
# or 6, the alias of the planar and the free vehicle.
ALIASES = {"dof": "vehicle"}
MAX_THRUST_OFFSET = 1.0  # [m] per component: the hull is 1.5 m long, 0.5 m across

MAX_STEPS = 50_000_000
MIN_DT = 1e-6  # [s]: a microsecond step is far below any vehicle's time scale
MAX_NOISE_STD = 1e15  # [N]: far past any force (a run diverges at once), far from overflow
# duration / dt may miss a whole number by float rounding (100 / 0.001 = 100000.00000000001);
# a run is a whole number of steps, so anything farther off than this is refused.
STEP_TOLERANCE = 1e-9


def _check_whole_steps(duration: float, dt: float, *, field: str = "Scenario.duration",
                       step: str = "dt") -> None:
    """``duration`` must be a whole number of steps of ``dt`` (else the run would end
    early or late, and its metadata would not say so); errors name ``field`` and the
    step as ``step``."""
    steps = duration / dt
    nearest = math.floor(steps + 0.5)
    if abs(steps - nearest) <= STEP_TOLERANCE * max(1.0, steps):
        return
    below, above = math.floor(steps), math.floor(steps) + 1
    raise ConfigError(field, duration,
                      f"a whole number of steps of {step}={dt:g} s: the nearest are "
                      f"{below * dt:.10g} s ({below} steps) and {above * dt:.10g} s "
                      f"({above} steps)")


def _check_perturbation(value) -> tuple[tuple[str, float], ...]:
    """Normalise ``{field: rel}`` or ``((field, rel), ...)`` and validate it (Eq. 8)."""
    from auv_mujoco.params import AUVParams

    field = "Scenario.plant_perturbation"
    if isinstance(value, dict):
        value = tuple(value.items())
    try:
        pairs = tuple((k, v) for k, v in value)
    except (TypeError, ValueError):
        raise ConfigError(field, value, "a mapping {parameter: relative change}") from None
    names = [k for k, _ in pairs]
    for k in names:
        if not isinstance(k, str):
            raise ConfigError(f"{field}.{k!r}", dict(pairs).get(k), "a parameter name (a string)")
    if len(set(names)) != len(names):
        twice = next(k for k in names if names.count(k) > 1)
        raise ConfigError(f"{field}.{twice}", [v for k, v in pairs if k == twice],
                          "one relative change per parameter")
    AUVParams().perturbed(dict(pairs))  # names and ranges, errors name the field
    return tuple(sorted(pairs))


def chosen_vehicle(vehicle, dof, prefix: str = "Scenario.") -> Vehicle:
    """The vehicle a run names: ``vehicle`` (a registered name or Vehicle; None: the
    planar one) or its alias ``dof`` (3 or 6; None: not given); both given must agree,
    else one ConfigError naming ``dof`` (fields named with ``prefix``)."""
    if dof is not None and (isinstance(dof, (bool, np.bool_))
                            or not isinstance(dof, (int, np.integer))):
        raise ConfigError(prefix + "dof", dof, "3 (planar) or 6 (free), an integer")
    aliased = None if dof is None else vehicle_of_dof(dof, prefix + "dof")
    if vehicle is None:
        return aliased or VEHICLES["planar"]
    named = vehicle_named(vehicle, prefix + "vehicle")
    if aliased is not None and aliased is not named:
        alias = dof_alias(named)
        raise ConfigError(prefix + "dof", dof,
                          (f"{alias} for vehicle={named.name!r}" if alias is not None else
                           f"no dof with vehicle={named.name!r} (dof is the alias of the "
                           "'planar' and 'free' vehicles only)")
                          + " (dof is the vehicle's alias: give one of them)")
    return named


def _spelled(vehicle: Vehicle) -> str:
    alias = dof_alias(vehicle)
    return f"vehicle={vehicle.name!r}" if alias is None else f"dof={alias}"


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One closed-loop run.

    ``duration`` [s] and control/physics step ``dt`` [s] (dt <= duration, a whole
    number of steps up to float rounding, at most 5e7 steps); ``seed`` of the
    disturbance generator; ``noise_std`` sigma of the Eq. 33 disturbance [N, N, N m];
    ``reference`` a registered path name;
    ``plant_perturbation`` relative changes of Table 1 parameters in the plant only
    (Eq. 8), as ``((field, change), ...)``; ``eta0`` and ``nu0`` the initial state;
    ``position_limit`` [m] and ``velocity_limit`` [m/s or rad/s] mark a runaway.

    ``vehicle`` the name of a registered vehicle (:data:`auv_mujoco.vehicles.VEHICLES`;
    given as a name or a Vehicle, stored as its name; default ``"planar"``, the paper's
    vehicle; ``"free"``: the vehicle free in six degrees of freedom). ``dof`` is its
    alias: ``Scenario(dof=6)`` is ``Scenario(vehicle="free")``, ``dof=3`` the planar
    vehicle; both given must agree. ``scenario.dof`` (read-only) is the vehicle's number
    of degrees of freedom. ``eta0``, ``nu0`` take one value per degree of freedom, or
    three read as the planar (x, y, psi) and (u, v, r) with the rest zero;
    ``thrust_offset`` the thrust line's point relative to the centre of gravity [m],
    each component in [-1, 1] (the free vehicle only); ``current`` None (still water)
    or a :class:`~auv_mujoco.current.Current` (or a mapping of its fields).
    ``actuators`` ``"ideal"`` (the controller's body-frame forces act as they are) or
    ``"thrusters"`` (the vehicle's thrusters, docs/thrusters.md); ``thruster_faults``
    with thrusters, ``{"thruster": index or name, "at": t [s], "efficiency": e in
    [0, 1]}`` entries, stored by time as ``(("at", t), ("efficiency", e), ("thruster",
    name))``.
    """

    duration: float = 100.0
    dt: float = 1e-3
    seed: int = 0
    noise_std: float = 0.1
    reference: str = "paper"
    plant_perturbation: tuple[tuple[str, float], ...] = ()
    eta0: tuple[float, float, float] = (0.0, 0.0, 0.0)
    nu0: tuple[float, float, float] = (0.0, 0.0, 0.0)
    position_limit: float = 1e4
    velocity_limit: float = 1e3
    vehicle: str = "planar"
    thrust_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    current: Current | None = None
    actuators: str = "ideal"
    thruster_faults: tuple = ()

    def __post_init__(self):
        set_ = object.__setattr__
        p = "Scenario."
        set_(self, "duration", check_positive(p + "duration", self.duration))
        set_(self, "dt", check_range(p + "dt", self.dt, 0.0, 1.0, hi_open=False))
        if self.dt < MIN_DT:
            raise ConfigError(p + "dt", self.dt, f"a step in [{MIN_DT:g}, 1] s")
        if self.dt > self.duration:
            raise ConfigError(p + "dt", self.dt, f"<= duration ({self.duration:g} s)")
        if self.duration / self.dt > MAX_STEPS:
            raise ConfigError(p + "duration", self.duration,
                              f"at most {MAX_STEPS:.0e} steps of dt={self.dt:g} s")
        _check_whole_steps(self.duration, self.dt)
        set_(self, "seed", check_int(p + "seed", self.seed, minimum=0))
        set_(self, "noise_std", check_positive(p + "noise_std", self.noise_std, allow_zero=True))
        if self.noise_std > MAX_NOISE_STD:
            raise ConfigError(p + "noise_std", self.noise_std,
                              f"a disturbance sigma in [0, {MAX_NOISE_STD:g}] N")
        check_choice(p + "reference", self.reference, REFERENCES)
        set_(self, "plant_perturbation", _check_perturbation(self.plant_perturbation))
        vehicle = vehicle_named(self.vehicle, p + "vehicle")
        set_(self, "vehicle", vehicle.name)
        for name in ("eta0", "nu0"):
            value = getattr(self, name)
            n = vehicle.dof if hasattr(value, "__len__") and len(value) != 3 else 3
            set_(self, name, check_vector(p + name, value, n))
        set_(self, "thrust_offset", check_vector(p + "thrust_offset", self.thrust_offset, 3))
        for i, r in enumerate(self.thrust_offset):
            if abs(r) > MAX_THRUST_OFFSET:
                raise ConfigError(f"{p}thrust_offset[{i}]", r, "in [-1, 1] m")
        if "thrust_offset" not in vehicle.scenario and any(self.thrust_offset):
            owners = [v for v in VEHICLES.values() if "thrust_offset" in v.scenario]
            raise ConfigError(p + "thrust_offset", self.thrust_offset,
                              f"(0, 0, 0) for {_spelled(vehicle)} (a thrust line off the "
                              "centre of gravity needs the "
                              + " or ".join(f"{v.dof}-DOF vehicle: {_spelled(v)}"
                                            for v in owners) + ")")
        set_(self, "current", as_current(self.current))
        if REFERENCES[self.reference].has_depth and 2 not in vehicle.slots:
            raise ConfigError(p + "reference", self.reference,
                              f"a reference in the plane ('paper' or 'circle') for vehicle "
                              f"{vehicle.name!r}, which does not move in depth (a reference "
                              f"in depth needs the free vehicle: vehicle='free' or dof=6)")
        self._check_actuation(vehicle)
        if self.actuators == "thrusters" and any(self.thrust_offset):
            raise ConfigError(p + "thrust_offset", self.thrust_offset,
                              "(0, 0, 0) with thrusters (each thruster has its own "
                              "position)")
        set_(self, "position_limit", check_positive(p + "position_limit", self.position_limit))
        set_(self, "velocity_limit", check_positive(p + "velocity_limit", self.velocity_limit))

    def _check_actuation(self, vehicle: Vehicle) -> None:
        from auv_mujoco.actuation.dynamics import canonical_faults, check_actuators

        actuators = check_actuators(self.actuators)
        if actuators == "thrusters" and vehicle.thrusters is None:
            raise ConfigError("actuators", actuators,
                              f"'ideal' for vehicle {vehicle.name!r} (it has no thruster "
                              "layout)")
        faults = () if self.thruster_faults is None else self.thruster_faults
        if actuators == "ideal":
            if not (isinstance(faults, (list, tuple)) and len(faults) == 0):
                raise ConfigError("thruster_faults", faults, 'none unless actuators='
                                  '"thrusters" (ideal forces have no thrusters)')
        else:
            faults = canonical_faults(faults, vehicle.thrusters, self.duration, self.dt)
        object.__setattr__(self, "thruster_faults", faults)

    @property
    def n_steps(self) -> int:
        """Number of control steps, round(duration / dt)."""
        return max(1, int(math.floor(self.duration / self.dt + 0.5)))

    def state0(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The initial ``(eta, nu)`` of ``dof`` values each (a planar start of a 6-DOF
        run is placed in the plane z = 0, level)."""
        vehicle = vehicle_named(self.vehicle)

        def lift(v):
            if len(v) == vehicle.dof:
                return v
            out = [0.0] * vehicle.dof
            for i, value in zip(vehicle.planar_slots, v, strict=True):
                out[i] = value
            return tuple(out)
        return lift(self.eta0), lift(self.nu0)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The keywords a Scenario takes: its fields and the alias ``dof``."""
        return tuple(f.name for f in dataclasses.fields(cls)) + tuple(ALIASES)


def _dof(self) -> int:
    """The number of degrees of freedom of the run's vehicle (3 planar, 6 free); the
    keyword ``dof`` is the alias of ``vehicle``."""
    return vehicle_named(self.vehicle).dof


_fields_init = Scenario.__init__


@functools.wraps(_fields_init)
def _init(self, *args, dof=None, **kwargs):
    """The dataclass's ``__init__`` plus the keyword ``dof``, the vehicle's alias (not a
    field: ``dataclasses.replace`` and ``asdict`` see ``vehicle`` only)."""
    if dof is not None:
        kwargs["vehicle"] = chosen_vehicle(kwargs.get("vehicle"), dof).name
    _fields_init(self, *args, **kwargs)


Scenario.__init__ = _init
Scenario.dof = property(_dof, doc=_dof.__doc__)
