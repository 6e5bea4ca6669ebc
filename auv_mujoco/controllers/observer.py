"""A nonlinear disturbance observer (Chen 2000) on the force axes of the free vehicle.

The nominal model is ``M_1 v_dot = f_1(eta, nu) + tau_1`` (body frame, still water,
:func:`auv_mujoco.laws.free.forces`); whatever else acts is the disturbance ``d``,
``M_1 v_dot = f_1 + tau_1 + d``. The observer drives its estimate by the model's
residual, ``d_hat' = L (M_1 v_dot - f_1 - tau_1 - d_hat)``, in the auxiliary-variable
form that needs no acceleration: ``d_hat = z + L M_1 v``,
``z' = -L (z + L M_1 v + f_1 + tau_1)``, per body axis (surge, sway, heave; ``L`` and
``M_1`` diagonal). For a constant ``d`` the error obeys ``e' = -L e``: it falls to 1 %
in ``ln(100) / L`` seconds. At the control step ``h`` the auxiliary variable moves by
forward Euler, so the error falls by ``(1 - h L)`` a step (``h L`` must not exceed 1:
:func:`check_gain`); it starts at ``d_hat = 0``.
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.laws import free as free_law

__all__ = ["DisturbanceObserver", "check_gain", "settling_time"]


def check_gain(gain, dt: float) -> tuple[float, float, float]:
    """``ControllerGains.observer_gain`` at the control step ``dt``: each in
    (0, 1/dt] 1/s (beyond, the discrete observer overshoots and then diverges)."""
    limit = 1.0 / dt
    for i, value in enumerate(gain):
        if not 0.0 < value <= limit:
            raise ConfigError(f"ControllerGains.observer_gain[{i}]", value,
                              f"a gain in (0, {limit:g}] 1/s at dt = {dt:g} s (the "
                              "observer's step dt * gain must not exceed 1)")
    return tuple(map(float, gain))


def settling_time(gain: float, fraction: float = 0.01) -> float:
    """Seconds for the estimate's error of a constant disturbance to fall to
    ``fraction`` of its start (the continuous first-order law ``exp(-L t)``)."""
    return math.log(1.0 / fraction) / gain


class DisturbanceObserver:
    """The observer of the body-frame force disturbance (X, Y, Z) of the nominal
    free-vehicle model ``p`` (:func:`~auv_mujoco.laws.records.free_vehicle`) at step
    ``dt`` with gains ``gain`` (3, [1/s]); :attr:`history` (capacity, 3) holds the
    estimate given at each call of :meth:`estimate`."""

    def __init__(self, p: np.ndarray, gain, dt: float, capacity: int):
        self.p = p
        self.gain = np.array(check_gain(gain, dt))
        self.dt = dt
        self.mass = np.array([p[free_law.M_U], p[free_law.M_V], p[free_law.M_W]])
        self.history = np.zeros((capacity, 3))
        self.reset()

    def reset(self) -> None:
        self.z = None  # set on the first estimate, so that d_hat starts at 0
        self.n = 0
        self.history[:] = 0.0

    def estimate(self, v: np.ndarray) -> np.ndarray:
        """``d_hat = z + L M_1 v`` at the body velocity ``v`` (3,) [N]."""
        momentum = self.gain * self.mass * v
        if self.z is None:
            self.z = -momentum
        self.d_hat = self.z + momentum
        if self.n < self.history.shape[0]:
            self.history[self.n] = self.d_hat
        self.n += 1
        return self.d_hat

    def update(self, R, nu, tau: np.ndarray) -> None:
        """Step ``z`` over one control step with the applied force ``tau`` (3,) at the
        attitude ``R`` and body velocity ``nu`` (6 floats) of the last estimate."""
        f = np.array(free_law.forces(self.p, R, *nu, 0.0, 0.0)[:3])
        self.z = self.z - self.dt * self.gain * (self.d_hat + f + tau)

    def recorded(self) -> np.ndarray:
        """The estimates given so far, one row per call (n, 3)."""
        return self.history[:self.n].copy()
