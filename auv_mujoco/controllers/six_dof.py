"""A planar law on a vehicle that moves out of the plane: the paper's controller acts
in the horizontal plane as on the planar vehicle, the depth and attitude regulator on
the rest (:func:`on_vehicle` wraps it for the vehicle that needs it)."""

from __future__ import annotations

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.laws import control as law
from auv_mujoco.vehicles import FREE, Vehicle
from auv_mujoco.vehicles import PLANAR as PLANAR_VEHICLE

__all__ = ["PLANAR", "SixDof", "on_vehicle"]

PLANAR = PLANAR_VEHICLE.slots  # (x, y, psi) in eta and (u, v, r) in nu, (X, Y, N) in tau


class SixDof:
    """``(t, eta, nu) -> tau`` with six values each: ``planar`` (a registered
    controller) sees (x, y, psi) and (u, v, r) and gives (X, Y, N); Z, K and M come
    from :func:`auv_mujoco.laws.control.attitude_tau` with the planar law's gains."""

    def __init__(self, planar):
        self.planar = planar
        self.law = planar.law
        self.name = planar.name

    def __getattr__(self, name):  # params, gains, reference, kind... of the planar law
        return getattr(self.__dict__["planar"], name)

    def reset(self) -> None:
        self.planar.reset()

    def __call__(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        tau = np.empty(6)
        tau[list(PLANAR)] = self.planar(t, eta[list(PLANAR)], nu[list(PLANAR)])
        tau[2], tau[3], tau[4] = law.attitude_tau(self.law, float(eta[2]), float(eta[3]),
                                                  float(eta[4]), float(nu[2]),
                                                  float(nu[3]), float(nu[4]))
        return tau


def on_vehicle(planar, vehicle: Vehicle):
    """The registered planar law ``planar`` as the controller of ``vehicle``: itself
    for a vehicle that moves in the plane only (its slots are the plane's), the
    :class:`SixDof` wrapper for one that moves in all six (the free vehicle's slots)."""
    if vehicle.slots == PLANAR_VEHICLE.slots:
        return planar
    if vehicle.slots == FREE.slots:
        return SixDof(planar)
    raise ConfigError("vehicle", vehicle.name,
                      f"a vehicle moving in the plane {PLANAR_VEHICLE.slots} or in all six "
                      f"degrees of freedom {FREE.slots} (its slots: {vehicle.slots})")
