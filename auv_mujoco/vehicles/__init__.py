"""Vehicles as values, and the one table of which options act on which run.

- :data:`VEHICLES`: the registered vehicles by name (``"planar"``: the paper's vehicle;
  ``"free"``: the same hull free in six degrees of freedom), :func:`vehicle_named` and
  :func:`vehicle_of_dof` (``Scenario.dof`` 3 or 6 selects one).
- :mod:`.options`: which controller gains, vehicle parameters, scenario fields and
  engine options act on a run of a given vehicle, engine, controller and mode; every
  surface (``simulate``, :class:`~auv_mujoco.runconfig.RunConfig`, the command lines,
  sweeps, the tuner, the suite) refuses an option that would have no effect through it.

Adding a vehicle is one file here (a :class:`Vehicle` value) plus its MJCF model.
"""

from __future__ import annotations

from auv_mujoco.errors import ConfigError
from auv_mujoco.vehicles.base import ETA_NAMES, NU_NAMES, TAU_NAMES, Vehicle
from auv_mujoco.vehicles.free import FREE
from auv_mujoco.vehicles.planar import PLANAR

__all__ = ["ETA_NAMES", "FREE", "NU_NAMES", "PLANAR", "TAU_NAMES", "VEHICLES", "Vehicle",
           "vehicle_named", "vehicle_of", "vehicle_of_dof"]

VEHICLES = {v.name: v for v in (PLANAR, FREE)}


def vehicle_named(name: object, field: str = "vehicle") -> Vehicle:
    """The registered vehicle ``name``; else a ConfigError naming ``field``."""
    if isinstance(name, Vehicle) and VEHICLES.get(name.name) == name:
        return name
    if not isinstance(name, str) or name not in VEHICLES:
        raise ConfigError(field, name, "one of " + ", ".join(map(repr, VEHICLES)))
    return VEHICLES[name]


def vehicle_of_dof(dof: int) -> Vehicle:
    """The vehicle that moves ``dof`` degrees of freedom (3: planar, 6: free)."""
    for v in VEHICLES.values():
        if v.dof == dof:
            return v
    raise ConfigError("dof", dof, " or ".join(f"{v.dof} ({v.name})" for v in VEHICLES.values()))


def vehicle_of(thing) -> Vehicle:
    """The vehicle of a run description: a :class:`Vehicle`, a name, or anything with a
    ``vehicle`` attribute (its name or value, as a Scenario holds it) or else a ``dof``
    attribute (3 or 6, the alias). Every layer asks this instead of testing ``dof``."""
    if isinstance(thing, (Vehicle, str)):
        return vehicle_named(thing)
    named = getattr(thing, "vehicle", None)
    if named is not None:
        return vehicle_named(named)
    return vehicle_of_dof(getattr(thing, "dof"))
