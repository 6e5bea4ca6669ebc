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
from auv_mujoco.scenario import Scenario

__all__ = ["STATE_NAMES", "TAU_NAMES", "check_state", "check_tau"]

STATE_NAMES = ("x", "y", "psi", "u", "v", "r")
TAU_NAMES = ("tau_X", "tau_Y", "tau_N")


def check_state(scenario: Scenario, n: int, t: float, eta, nu) -> None:
    """Raise :class:`DivergenceError` naming the first non-finite or runaway variable."""
    x = np.concatenate([eta, nu]).astype(float)
    if state_ok(x, limits(scenario)):  # the compiled loops' test
        return
    lim = (scenario.position_limit,) * 2 + (np.inf,) + (scenario.velocity_limit,) * 3
    for name, value, bound in zip(STATE_NAMES, x, lim, strict=True):
        if not np.isfinite(value):
            raise DivergenceError(t, n, name, float(value), "not finite")
        if abs(value) > bound:
            raise DivergenceError(t, n, name, float(value), f"|{name}| > limit {bound:g}")


def check_tau(n: int, t: float, tau) -> np.ndarray:
    """``tau`` as a float vector of shape (3,), checked (step ``n`` at time ``t`` [s])."""
    try:
        tau = np.asarray(tau, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError("controller", f"returned {short_repr(tau, 60)}",
                          "tau of 3 real numbers, shape (3,)") from None
    if tau.shape != (3,):
        raise ConfigError("controller", f"returned shape {tau.shape}", "tau of shape (3,)")
    if not np.all(np.isfinite(tau)):
        i = int(np.flatnonzero(~np.isfinite(tau))[0])
        raise DivergenceError(t, n, TAU_NAMES[i], float(tau[i]), "control not finite")
    return tau
