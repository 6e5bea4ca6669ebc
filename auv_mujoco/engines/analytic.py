"""Analytic engine: Eqs. 1-2 integrated by fixed-step classical RK4."""

from __future__ import annotations

import numpy as np

from auv_mujoco.engines.base import Engine, register_engine, register_engine6
from auv_mujoco.errors import ConfigError
from auv_mujoco.laws import vehicle as law
from auv_mujoco.laws import vehicle6 as law6
from auv_mujoco.laws.records import vehicle, vehicle6
from auv_mujoco.vehicles import PLANAR

__all__ = ["AnalyticEngine", "AnalyticEngine6", "rk4_step"]


def rk4_step(params, x: np.ndarray, force: np.ndarray, h: float) -> np.ndarray:
    """One RK4 step of the state ``x = (eta, nu)`` with ``force = tau + E`` held
    (:func:`auv_mujoco.laws.vehicle.rk4_step`); returns the new state."""
    p = params if isinstance(params, tuple) else vehicle(params)
    x = np.array(x, dtype=float)
    law.rk4_step(p, x, *map(float, force), float(h), np.empty((4, 6)), np.empty(6))
    return x


@register_engine("analytic")
class AnalyticEngine(Engine):
    """The model of Eqs. 1-7, exact up to RK4's O(h^4) truncation. In a current
    (``current=True``) the plant is the 6-DOF model of :class:`AnalyticEngine6` held in
    the plane (it stays there exactly: no out-of-plane force or moment arises), whose
    relative-velocity equations reduce to Eq. 2 in still water."""

    def __init__(self, params, dt, *, current: bool = False, **options):
        super().__init__(params, dt, **options)
        self._free = AnalyticEngine6(params, dt) if current else None

    @property
    def free_plant(self):
        """The 6-DOF plant that carries the vehicle in a current (None in still water)."""
        return self._free

    def reset(self, eta0, nu0):
        if self._free is not None:
            e, n = [float(v) for v in eta0], [float(v) for v in nu0]
            self._free.reset((e[0], e[1], 0.0, 0.0, 0.0, e[2]), (n[0], n[1], 0.0, 0.0, 0.0, n[2]))
            return
        self._x = np.concatenate([np.asarray(eta0, float), np.asarray(nu0, float)])
        self._vehicle = vehicle(self.params)

    def state(self):
        if self._free is not None:
            eta, nu = self._free.state()
            slots = list(PLANAR.slots)
            return eta[slots], nu[slots]
        return self._x[:3].copy(), self._x[3:].copy()

    def step(self, tau, disturbance, current=None):
        if self._free is not None:
            self._free.step(np.array([tau[0], tau[1], 0.0, 0.0, 0.0, tau[2]]), disturbance,
                            current)
            return
        if current is not None and (current[0] != 0.0 or current[1] != 0.0):
            raise ConfigError("current", tuple(current),
                              "still water for an engine built without a current")
        self._x = rk4_step(self._vehicle, self._x, tau + disturbance, self.dt)


@register_engine6("analytic")
class AnalyticEngine6(Engine):
    """The 6-DOF model of :mod:`auv_mujoco.laws.vehicle6` (quaternion attitude), RK4."""

    dof = 6

    def __init__(self, params, dt, *, thrust_offset=(0.0, 0.0, 0.0), current=False,
                 **options):
        super().__init__(params, dt, **options)
        self.thrust_offset = tuple(float(r) for r in thrust_offset)
        self._p = vehicle6(params, self.thrust_offset)
        self._k, self._y, self._f = np.empty((4, 12)), np.empty(13), np.empty(6)

    def reset(self, eta0, nu0):
        eta0, nu0 = [float(v) for v in eta0], [float(v) for v in nu0]
        q = law6.quaternion(*eta0[3:])
        self._x = np.array([*eta0[:3], *q, *law6.to_earth(law6.rotation(*q), *nu0[:3]),
                            *nu0[3:]])
        self._s = np.zeros(12)
        self._s[5] = eta0[5]

    def state(self):
        law6.observe(self._x, 0, self._x, 7, self._s)
        return self._s[:6].copy(), self._s[6:].copy()

    def step(self, tau, disturbance, current=None):
        f = self._f
        f[:] = law6.thrust_wrench(self._p, *map(float, tau))
        f[0] += disturbance[0]
        f[1] += disturbance[1]
        f[5] += disturbance[2]
        c_x, c_y = (0.0, 0.0) if current is None else map(float, current)
        law6.rk4_step(self._p, self._x, f, c_x, c_y, float(self.dt), self._k, self._y)

    def metadata(self) -> dict:
        return {"engine": self.name, "dof": 6, "thrust_offset": list(self.thrust_offset)}
