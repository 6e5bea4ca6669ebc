"""Vehicles as values, and the one table of which options act on which run.

- :data:`VEHICLES`: the registered vehicles by name (``"planar"``: the paper's vehicle;
  ``"free"``: the same hull free in six degrees of freedom; more with
  :func:`register_vehicle`), :func:`vehicle_named` and :func:`vehicle_of_dof` (the alias
  ``dof=3|6`` of the two built-in vehicles, :data:`DOF_ALIASES`).
- :mod:`.options`: which controller gains, vehicle parameters, scenario fields and
  engine options act on a run of a given vehicle, engine, controller and mode; every
  surface (``simulate``, :class:`~auv_mujoco.runconfig.RunConfig`, the command lines,
  sweeps, the tuner, the suite) refuses an option that would have no effect through it.

Adding a vehicle is one file here (a :class:`Vehicle` value, with its nominal
parameters in ``defaults``) plus its MJCF model, and ``register_vehicle(MY_VEHICLE)``;
``Scenario(vehicle="my_vehicle")`` then runs it through ``simulate``, ``RunConfig``,
the main job's configuration file and the sweeps (``[scenario] vehicle``). The tuner
and the suite's tasks are of the planar vehicle (the suite's ``depth_track``: the free
one). ``make_engine`` also takes an unregistered value, to step a plant; a run, whose
identity is its vehicle's name, needs a registered one.
"""

from __future__ import annotations

import numbers

from auv_mujoco.errors import ConfigError
from auv_mujoco.vehicles.base import ETA_NAMES, NU_NAMES, TAU_NAMES, Vehicle
from auv_mujoco.vehicles.free import FREE
from auv_mujoco.vehicles.planar import PLANAR

__all__ = ["DOF_ALIASES", "ETA_NAMES", "FREE", "NU_NAMES", "PLANAR", "TAU_NAMES", "VEHICLES",
           "Vehicle", "dof_alias", "register_vehicle", "vehicle_named", "vehicle_of",
           "vehicle_of_dof"]

VEHICLES: dict[str, Vehicle] = {}
# ``dof`` is the alias of the two built-in vehicles only (a registered vehicle is named):
# ``Scenario(dof=6)`` is ``Scenario(vehicle="free")``.
DOF_ALIASES = {PLANAR.dof: PLANAR.name, FREE.dof: FREE.name}


def register_vehicle(vehicle: Vehicle) -> Vehicle:
    """Add ``vehicle`` to :data:`VEHICLES` under its name (returned, so a vehicle's module
    can write ``MY = register_vehicle(Vehicle(...))``); a name already taken is refused."""
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"register_vehicle takes a Vehicle, not {type(vehicle).__name__}")
    if vehicle.name in VEHICLES:
        raise ValueError(f"a vehicle named {vehicle.name!r} is already registered (the "
                         f"registered ones: {', '.join(map(repr, VEHICLES))}): give the new "
                         "vehicle another name")
    VEHICLES[vehicle.name] = vehicle
    return vehicle


register_vehicle(PLANAR)
register_vehicle(FREE)


def vehicle_named(name: object, field: str = "vehicle") -> Vehicle:
    """The registered vehicle ``name``; else a ConfigError naming ``field``."""
    if isinstance(name, Vehicle) and VEHICLES.get(name.name) == name:
        return name
    if not isinstance(name, str) or name not in VEHICLES:
        raise ConfigError(field, name, "one of " + ", ".join(map(repr, VEHICLES)))
    return VEHICLES[name]


def vehicle_of_dof(dof: int, field: str = "dof") -> Vehicle:
    """The vehicle ``dof`` is the alias of (3: planar, 6: free, :data:`DOF_ALIASES`)."""
    if isinstance(dof, bool) or not isinstance(dof, numbers.Integral) \
            or int(dof) not in DOF_ALIASES:
        raise ConfigError(field, dof, " or ".join(f"{d} ({n})" for d, n in DOF_ALIASES.items())
                          + ", an integer")
    return VEHICLES[DOF_ALIASES[int(dof)]]


def dof_alias(vehicle: Vehicle | str) -> int | None:
    """The ``dof`` alias of a built-in vehicle (3 or 6), None for any other."""
    name = vehicle.name if isinstance(vehicle, Vehicle) else vehicle
    return next((d for d, n in DOF_ALIASES.items() if n == name), None)


def vehicle_of(thing) -> Vehicle:
    """The vehicle of a run description: a :class:`Vehicle`, a name, or anything with a
    ``vehicle`` attribute (its name or value, as a Scenario holds it) or else a ``dof``
    attribute (3 or 6, the alias). Every layer asks this instead of testing ``dof``.
    (A :class:`~auv_mujoco.runconfig.RunConfig`'s ``vehicle`` is its Table 1 overrides,
    not a name: ask its ``parts().scenario``.)"""
    if isinstance(thing, (Vehicle, str)):
        return vehicle_named(thing)
    named = getattr(thing, "vehicle", None)
    if isinstance(named, (Vehicle, str)):
        return vehicle_named(named)
    if not hasattr(thing, "dof"):
        raise ConfigError("vehicle", thing, "a Vehicle, a registered vehicle's name ("
                          + ", ".join(map(repr, VEHICLES)) + ") or a run description")
    return vehicle_of_dof(thing.dof)
