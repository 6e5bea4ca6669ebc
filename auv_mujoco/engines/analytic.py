"""Analytic engine: Eqs. 1-2 integrated by fixed-step classical RK4."""

from __future__ import annotations

import numpy as np

from auv_mujoco.engines.base import Engine, register_engine
from auv_mujoco.laws import vehicle as law
from auv_mujoco.laws.records import vehicle

__all__ = ["AnalyticEngine", "rk4_step"]


def rk4_step(params, x: np.ndarray, force: np.ndarray, h: float) -> np.ndarray:
    """One RK4 step of the state ``x = (eta, nu)`` with ``force = tau + E`` held
    (:func:`auv_mujoco.laws.vehicle.rk4_step`); returns the new state."""
    p = params if isinstance(params, tuple) else vehicle(params)
    x = np.array(x, dtype=float)
    law.rk4_step(p, x, *map(float, force), float(h), np.empty((4, 6)), np.empty(6))
    return x


@register_engine("analytic")
class AnalyticEngine(Engine):
    """The model of Eqs. 1-7, exact up to RK4's O(h^4) truncation."""

    def reset(self, eta0, nu0):
        self._x = np.concatenate([np.asarray(eta0, float), np.asarray(nu0, float)])
        self._vehicle = vehicle(self.params)

    def state(self):
        return self._x[:3].copy(), self._x[3:].copy()

    def step(self, tau, disturbance):
        self._x = rk4_step(self._vehicle, self._x, tau + disturbance, self.dt)
