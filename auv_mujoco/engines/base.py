"""Engine interface and registry: one closed loop, interchangeable plants, any vehicle.

An engine is built for a :class:`~auv_mujoco.vehicles.Vehicle` (a value: the planar
vehicle, the free one, or one of the user's with the same dynamics family) and picks
its plant law from the vehicle's ``family``.
"""

from __future__ import annotations

import contextlib

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.registry import Registry
from auv_mujoco.vehicles import PLANAR, VEHICLES, Vehicle, vehicle_named

__all__ = ["ENGINES", "FAMILIES", "Engine", "as_vehicle", "check_thrusters", "make_engine",
           "register_engine", "thrust_line"]

FAMILIES = ("planar", "free")  # the dynamics families every engine steps


def as_vehicle(vehicle) -> Vehicle:
    """A :class:`Vehicle` value as it is (a registered one or the user's), or a
    registered vehicle's name; else a ConfigError naming ``vehicle``."""
    if not isinstance(vehicle, Vehicle):
        return vehicle_named(vehicle)
    if vehicle.family not in FAMILIES:
        raise ConfigError("vehicle", vehicle.name,
                          "a vehicle of dynamics family " + " or ".join(map(repr, FAMILIES))
                          + f" (its family is {vehicle.family!r})")
    return vehicle


class Engine:
    """A plant advanced by fixed steps with ``tau`` and ``E`` held over each step.

    ``vehicle``: the :class:`~auv_mujoco.vehicles.Vehicle` it steps. Subclasses write
    ``reset`` and ``step``; ``state()`` returns ``(eta, nu)``, earth-frame pose and
    body-frame velocity, each shape (``vehicle.dof``,), in the order of
    ``vehicle.eta_names`` and ``vehicle.nu_names`` ((x, y, psi) and (u, v, r) for the
    planar vehicle). ``step`` takes tau of shape (``vehicle.dof``,), the disturbance E
    (X, Y, N) and the earth-frame current (c_x, c_y) [m/s] or None.
    """

    name = "engine"
    options: tuple[str, ...] = ()  # keyword options the engine accepts

    def __init__(self, params: AUVParams, dt: float, *, vehicle=PLANAR, **options):
        unknown = set(options) - set(self.options)
        if unknown:
            key = sorted(unknown)[0]
            allowed = ", ".join(self.options) or "none"
            raise ConfigError(key, options[key], f"an option of engine {self.name!r} ({allowed})")
        self.vehicle = as_vehicle(vehicle)
        self.params = params
        self.dt = dt

    @property
    def dof(self) -> int:
        """The vehicle's number of degrees of freedom (``vehicle.dof``)."""
        return self.vehicle.dof

    def reset(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        raise NotImplementedError

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def session(self):
        """Context around a whole run: engines holding process-wide resources (MuJoCo's
        callbacks) take them once here instead of at every step."""
        return contextlib.nullcontext(self)

    def step(self, tau: np.ndarray, disturbance: np.ndarray, current=None) -> None:
        """Advance one step of ``dt`` with body-frame ``tau``, ``E`` and the current held."""
        raise NotImplementedError

    def step_thrust(self, forces: np.ndarray, disturbance: np.ndarray, current=None) -> None:
        """Advance one step with the thrusters' ``forces`` (k,) [N] held, each along its
        direction at its position (an engine built with ``thrusters=``), ``E`` and the
        current as in :meth:`step`."""
        raise ConfigError("actuators", "thrusters",
                          f"an engine that drives thrusters (engine {self.name!r} does not)")

    def metadata(self) -> dict:
        return {"engine": self.name}


def check_thrusters(vehicle: Vehicle, thrusters, thrust_offset) -> object:
    """``thrusters`` (None, or the vehicle's layout) for an engine of ``vehicle``; a
    thrust line off the centre of gravity is refused beside them (each thruster has its
    own position)."""
    if thrusters is None:
        return None
    from auv_mujoco.actuation import ThrusterLayout

    if not isinstance(thrusters, ThrusterLayout):
        raise ConfigError("thrusters", thrusters, "None or a ThrusterLayout")
    thrusters.check_axes(vehicle.slots, f"vehicle {vehicle.name!r}")
    if any(float(r) != 0.0 for r in thrust_offset):
        raise ConfigError("thrust_offset", tuple(thrust_offset),
                          "(0, 0, 0) with thrusters (each thruster has its own position)")
    return thrusters


def thrust_line(vehicle: Vehicle, thrust_offset) -> tuple[float, float, float]:
    """``thrust_offset`` [m] as three floats; a non-zero one only for a vehicle that
    models its thrust line (``"thrust_offset"`` among ``vehicle.scenario``)."""
    offset = tuple(float(r) for r in thrust_offset)
    if any(offset) and "thrust_offset" not in vehicle.scenario:
        raise ConfigError("thrust_offset", offset,
                          f"(0, 0, 0) for the {vehicle.name!r} vehicle (it models no "
                          "thrust line off the centre of gravity)")
    return offset


ENGINES = Registry("engine")
register_engine = ENGINES.register  # class decorator: @register_engine("name")


def make_engine(name: str, params: AUVParams, dt: float, *, vehicle=PLANAR,
                thrust_offset=(0.0, 0.0, 0.0), current: bool = False, thrusters=None,
                **options) -> Engine:
    """Build the registered engine ``name`` for the plant ``params`` and step ``dt``:
    ``vehicle`` (a :class:`~auv_mujoco.vehicles.Vehicle` or a registered vehicle's
    name) with its thrust line through ``thrust_offset`` [m] (a vehicle that models
    one); ``current``: whether the run has an ocean current; ``thrusters``: a
    :class:`~auv_mujoco.actuation.ThrusterLayout` the engine drives through
    :meth:`Engine.step_thrust` (None: body-frame forces only)."""
    if "dof" in options:
        raise ConfigError("dof", options["dof"],
                          "vehicle= instead (a Vehicle or one of "
                          + ", ".join(map(repr, VEHICLES)) + "); make_engine takes no dof")
    if thrusters is not None:
        options["thrusters"] = thrusters  # only engines that drive thrusters take it
    return ENGINES.lookup(name)(params, dt, vehicle=vehicle, thrust_offset=thrust_offset,
                                current=current, **options)
