"""The closed loop's safety checks, shared by the readable loop and the compiled ones.

:func:`check_state` stops a run whose state left its limits (a :class:`DivergenceError`
naming when, which variable and why); :func:`check_tau` refuses a control that is not
the vehicle's tau (one real number per degree of freedom: a :class:`ConfigError`, the
controller is wrong) or not finite (a divergence). Names and limits come from the
vehicle (:class:`~auv_mujoco.vehicles.Vehicle`: ``eta_names``, ``nu_names``,
``tau_names`` and its slots).
"""

from __future__ import annotations

import functools

import numpy as np

from auv_mujoco.errors import ConfigError, DivergenceError, short_repr
from auv_mujoco.scenario import Scenario
from auv_mujoco.vehicles import PLANAR, Vehicle, vehicle_of

__all__ = ["STATE_NAMES", "check_state", "check_tau", "state_names", "tau_names"]

POSITIONS = (0, 1, 2)  # the slots of eta that are positions (the rest: angles)


def state_names(vehicle: Vehicle) -> tuple[str, ...]:
    """The names of a vehicle's state (eta, nu), as the checks report them."""
    return vehicle.eta_names + vehicle.nu_names


def tau_names(vehicle: Vehicle) -> tuple[str, ...]:
    """The names of a vehicle's control, as the checks report them (``tau_X``...)."""
    return tuple("tau_" + name for name in vehicle.tau_names)


STATE_NAMES = state_names(PLANAR)


@functools.lru_cache(maxsize=64)
def _bounds(vehicle: Vehicle, position: float, velocity: float) -> np.ndarray:
    """The state's limits: positions within ``position``, angles anything but NaN,
    velocities within ``velocity`` (the compiled loops' ``state_ok`` laws)."""
    eta = [position if s in POSITIONS else np.inf for s in vehicle.slots]
    return np.array(eta + [velocity] * len(vehicle.slots))


def check_state(scenario: Scenario, n: int, t: float, eta, nu,
                vehicle: Vehicle | None = None) -> None:
    """Raise :class:`DivergenceError` naming the first non-finite or runaway variable
    (``vehicle``: the state's, by default the scenario's)."""
    vehicle = vehicle_of(scenario) if vehicle is None else vehicle
    x = np.concatenate([eta, nu]).astype(float)
    lim = _bounds(vehicle, float(scenario.position_limit), float(scenario.velocity_limit))
    if np.all(np.abs(x) <= lim):  # False for NaN, as the compiled loops' test
        return
    for name, value, bound in zip(state_names(vehicle), x, lim, strict=True):
        if not np.isfinite(value):
            raise DivergenceError(t, n, name, float(value), "not finite")
        if abs(value) > bound:
            raise DivergenceError(t, n, name, float(value), f"|{name}| > limit {bound:g}")


def check_tau(n: int, t: float, tau, vehicle: Vehicle = PLANAR) -> np.ndarray:
    """``tau`` as a float vector of shape (``vehicle.dof``,), checked (step ``n`` at
    time ``t`` [s])."""
    dof = vehicle.dof
    try:
        raw = np.asarray(tau)
        if raw.dtype.kind not in "iuf":  # no complex, bool, string or object: never coerced
            raise ValueError(raw.dtype)
        tau = raw.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError("controller", f"returned {short_repr(tau, 60)}",
                          f"tau of {dof} real numbers, shape ({dof},)") from None
    if tau.shape != (dof,):
        raise ConfigError("controller", f"returned shape {tau.shape}",
                          f"tau of shape ({dof},)")
    if not np.all(np.isfinite(tau)):
        i = int(np.flatnonzero(~np.isfinite(tau))[0])
        raise DivergenceError(t, n, tau_names(vehicle)[i], float(tau[i]), "control not finite")
    return tau
