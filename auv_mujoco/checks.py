"""The closed loop's safety checks, shared by the readable loop and the compiled ones.

:func:`check_state` stops a run whose state left its limits (a :class:`DivergenceError`
naming when, which variable and why); :func:`check_tau` refuses a control that is not
three real numbers (a :class:`ConfigError`: the controller is wrong) or not finite (a
divergence).
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.errors import ConfigError, DivergenceError, short_repr
from auv_mujoco.laws.records import limits
from auv_mujoco.laws.vehicle import state_ok
from auv_mujoco.laws.vehicle6 import state_ok as state6_ok
from auv_mujoco.scenario import Scenario

__all__ = ["STATE6_NAMES", "STATE_NAMES", "TAU6_NAMES", "TAU_NAMES", "check_state",
           "check_tau"]

STATE_NAMES = ("x", "y", "psi", "u", "v", "r")
TAU_NAMES = ("tau_X", "tau_Y", "tau_N")
STATE6_NAMES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
TAU6_NAMES = ("tau_X", "tau_Y", "tau_Z", "tau_K", "tau_M", "tau_N")


def check_state(scenario: Scenario, n: int, t: float, eta, nu) -> None:
    """Raise :class:`DivergenceError` naming the first non-finite or runaway variable."""
    x = np.concatenate([eta, nu]).astype(float)
    pos, vel = scenario.position_limit, scenario.velocity_limit
    if len(x) == 12:
        names, lim = STATE6_NAMES, (pos,) * 3 + (np.inf,) * 3 + (vel,) * 6
        if state6_ok(x, limits(scenario)):  # the compiled loops' test
            return
    else:
        names, lim = STATE_NAMES, (pos,) * 2 + (np.inf,) + (vel,) * 3
        if state_ok(x, limits(scenario)):  # the compiled loops' test
            return
    for name, value, bound in zip(names, x, lim, strict=True):
        if not np.isfinite(value):
            raise DivergenceError(t, n, name, float(value), "not finite")
        if abs(value) > bound:
            raise DivergenceError(t, n, name, float(value), f"|{name}| > limit {bound:g}")


def check_tau(n: int, t: float, tau, dof: int = 3) -> np.ndarray:
    """``tau`` as a float vector of shape (dof,), checked (step ``n`` at time ``t`` [s])."""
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
        names = TAU6_NAMES if dof == 6 else TAU_NAMES
        raise DivergenceError(t, n, names[i], float(tau[i]), "control not finite")
    return tau
