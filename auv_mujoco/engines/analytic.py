"""Analytic engine: the vehicle's plant law integrated by fixed-step classical RK4.

The plant law follows the vehicle's dynamics family (``vehicle.family``): ``"planar"``,
Eqs. 1-2 (:mod:`auv_mujoco.laws.planar`); ``"free"``, Fossen's 6-DOF body with
quaternion attitude (:mod:`auv_mujoco.laws.free`). A planar vehicle in a current
(``current=True``) is carried by the free law held in the plane (it stays there
exactly: no out-of-plane force or moment arises), whose relative-velocity equations
reduce to Eq. 2 in still water.
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.engines.base import Engine, check_thrusters, register_engine, thrust_line
from auv_mujoco.errors import ConfigError
from auv_mujoco.laws import free as free_law
from auv_mujoco.laws import planar as planar_law
from auv_mujoco.laws.records import free_vehicle, vehicle
from auv_mujoco.vehicles import PLANAR

__all__ = ["AnalyticEngine", "FreePlant", "PlanarPlant", "rk4_step"]


def rk4_step(params, x: np.ndarray, force: np.ndarray, h: float) -> np.ndarray:
    """One RK4 step of the planar state ``x = (eta, nu)`` with ``force = tau + E`` held
    (:func:`auv_mujoco.laws.planar.rk4_step`); returns the new state."""
    p = params if isinstance(params, tuple) else vehicle(params)
    x = np.array(x, dtype=float)
    planar_law.rk4_step(p, x, *map(float, force), float(h), np.empty((4, 6)), np.empty(6))
    return x


class PlanarPlant:
    """Eq. 2 in still water: the state ``x = (x, y, psi, u, v, r)``; ``record`` the
    law's :class:`~auv_mujoco.laws.records.Vehicle`."""

    law = "planar"

    def __init__(self, params, vehicle_, thrust_offset):
        self.record = vehicle(params)

    def reset(self, eta0, nu0) -> None:
        self.x = np.concatenate([np.asarray(eta0, float), np.asarray(nu0, float)])

    def state(self):
        return self.x[:3].copy(), self.x[3:].copy()

    def step(self, tau, disturbance, current, dt) -> None:
        if current is not None and (current[0] != 0.0 or current[1] != 0.0):
            raise ConfigError("current", tuple(current),
                              "still water for an engine built without a current")
        self.x = rk4_step(self.record, self.x, tau + disturbance, dt)


class FreePlant:
    """The free law (:mod:`auv_mujoco.laws.free`) in Fossen's 6-vectors, the vehicle's
    own state in its ``slots`` of them (all six for the free vehicle; (x, y, psi) for
    the planar one in a current). ``x``: the 13 free-joint coordinates; ``record``: the
    law's float vector (:func:`~auv_mujoco.laws.records.free_vehicle`)."""

    law = "free"

    def __init__(self, params, vehicle_, thrust_offset):
        self.slots = list(vehicle_.slots)
        self.record = free_vehicle(params, thrust_offset)
        self._k, self._y, self._f = np.empty((4, 12)), np.empty(13), np.empty(6)
        self._tau = np.zeros(6)

    def reset(self, eta0, nu0) -> None:
        e, n = np.zeros(6), np.zeros(6)
        e[self.slots], n[self.slots] = eta0, nu0
        eta0, nu0 = [float(v) for v in e], [float(v) for v in n]
        q = free_law.quaternion(*eta0[3:])
        self.x = np.array([*eta0[:3], *q, *free_law.to_earth(free_law.rotation(*q), *nu0[:3]),
                           *nu0[3:]])
        self.s = np.zeros(12)  # (eta, nu); s[5] the previous heading
        self.s[5] = eta0[5]

    def state(self):
        free_law.observe(self.x, 0, self.x, 7, self.s)
        return self.s[:6][self.slots], self.s[6:][self.slots]

    def step(self, tau, disturbance, current, dt) -> None:
        f, t6 = self._f, self._tau
        t6[self.slots] = tau
        f[:] = free_law.thrust_wrench(self.record, *map(float, t6))
        f[0] += disturbance[0]
        f[1] += disturbance[1]
        f[5] += disturbance[2]
        c_x, c_y = (0.0, 0.0) if current is None else map(float, current)
        free_law.rk4_step(self.record, self.x, f, c_x, c_y, float(dt), self._k, self._y)


PLANTS = {"planar": PlanarPlant, "free": FreePlant}  # by plant law


@register_engine("analytic")
class AnalyticEngine(Engine):
    """The vehicle's plant law, exact up to RK4's O(h^4) truncation (module docstring).
    ``plant``: the :class:`PlanarPlant` or :class:`FreePlant` that carries it."""

    def __init__(self, params, dt, *, vehicle=PLANAR, thrust_offset=(0.0, 0.0, 0.0),
                 current: bool = False, thrusters=None, **options):
        super().__init__(params, dt, vehicle=vehicle, **options)
        self.thrust_offset = thrust_line(self.vehicle, thrust_offset)
        law = "free" if current else self.vehicle.family  # still water: its own law
        self.plant = PLANTS[law](params, self.vehicle, self.thrust_offset)
        self.thrusters = check_thrusters(self.vehicle, thrusters, self.thrust_offset)
        # the configuration matrix: the body wrench of the thrusters' forces
        self._b = None if thrusters is None else thrusters.matrix(self.vehicle.slots)

    def reset(self, eta0, nu0):
        self.plant.reset(eta0, nu0)

    def state(self):
        return self.plant.state()

    def step(self, tau, disturbance, current=None):
        self.plant.step(tau, disturbance, current, self.dt)

    def step_thrust(self, forces, disturbance, current=None):
        """The thrusters' wrench ``B forces`` held over the step (the engine's
        ``thrusters``)."""
        if self._b is None:
            super().step_thrust(forces, disturbance, current)
        self.plant.step(self._b @ np.asarray(forces, dtype=float), disturbance, current,
                        self.dt)

    def metadata(self) -> dict:
        info = {"engine": self.name}
        if "thrust_offset" in self.vehicle.scenario:
            info.update(dof=self.vehicle.dof, thrust_offset=list(self.thrust_offset))
        return info
