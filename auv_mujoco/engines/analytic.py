"""Analytic engine: Eqs. 1-2 integrated by fixed-step classical RK4."""

from __future__ import annotations

import numpy as np

from auv_mujoco.dynamics import body_acceleration, eta_dot
from auv_mujoco.engines.base import Engine, register_engine

__all__ = ["AnalyticEngine", "rk4_step"]


def _deriv(params, x, force):
    return np.concatenate([eta_dot(x[:3], x[3:]), body_acceleration(params, x[3:], force)])


def rk4_step(params, x: np.ndarray, force: np.ndarray, h: float) -> np.ndarray:
    """One RK4 step of the state ``x = (eta, nu)`` with ``force = tau + E`` held."""
    k1 = _deriv(params, x, force)
    k2 = _deriv(params, x + 0.5 * h * k1, force)
    k3 = _deriv(params, x + 0.5 * h * k2, force)
    k4 = _deriv(params, x + h * k3, force)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@register_engine("analytic")
class AnalyticEngine(Engine):
    """The model of Eqs. 1-7, exact up to RK4's O(h^4) truncation."""

    def reset(self, eta0, nu0):
        self._x = np.concatenate([np.asarray(eta0, float), np.asarray(nu0, float)])

    def state(self):
        return self._x[:3].copy(), self._x[3:].copy()

    def step(self, tau, disturbance):
        self._x = rk4_step(self.params, self._x, tau + disturbance, self.dt)
