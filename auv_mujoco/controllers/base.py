"""Controller interface, registry and the small pieces every law shares.

The laws are :mod:`auv_mujoco.laws.control` (the functions the compiled loops inline);
a controller holds their records (``law``: gains and option codes; its memory) and
turns arrays into the laws' scalars and back.
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.controllers.gains import ControllerGains
from auv_mujoco.laws import control as law
from auv_mujoco.laws.options import KINDS, code
from auv_mujoco.laws.records import law_params
from auv_mujoco.params import AUVParams
from auv_mujoco.reference import Reference
from auv_mujoco.registry import Registry

__all__ = ["CONTROLLERS", "Controller", "make_controller", "register_controller"]


class Controller:
    """A feedback law ``(t, eta, nu) -> tau`` (earth-frame pose, body velocity in,
    body-frame force/moment out).

    Controllers with memory (the fractional surface) must be called once per control
    step, in time order, starting at t = 0; ``reset()`` starts a new run.
    """

    name = "controller"
    kind = "pd"  # the law family (laws.options.KINDS)
    # The ControllerGains fields the law reads (the option table refuses the others) and
    # whether it reads the nominal Table 1 model (auv_mujoco.vehicles.options).
    gains_used: tuple[str, ...] = ("saturation", "yaw", "yaw_kp", "yaw_kd")
    uses_model = False

    def __init__(self, params: AUVParams, gains: ControllerGains, reference: Reference,
                 dt: float, *, capacity: int = 1024):
        self.params = params
        self.gains = gains
        self.reference = reference
        self.dt = dt
        self.capacity = capacity
        self.law = law_params(gains, dt, kind=code(KINDS, self.kind), hybrid=self.hybrid)

    @property
    def hybrid(self) -> float:
        """Weight of u_h added to the law: 0 (none), +1 or -1 (Eq. 22's sign)."""
        return 0.0

    def reset(self) -> None:
        """Forget any memory (start of a run)."""

    def __call__(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        tau = self.control(t, eta, nu)
        tau[0], tau[1], tau[2] = law.yaw_and_limits(self.law, float(eta[2]), float(nu[2]),
                                                    float(tau[0]), float(tau[1]))
        return tau

    def control(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        """The law proper: body-frame tau of shape (3,) (tau_N is set by the yaw mode)."""
        raise NotImplementedError

    def yaw_moment(self, eta: np.ndarray, nu: np.ndarray) -> float:
        """``yaw = "hold"``: PD toward psi = 0 [N m]."""
        return law.yaw_hold(self.law, float(eta[2]), float(nu[2]))

    def hybrid_force(self, e: np.ndarray, e_dot: np.ndarray) -> np.ndarray:
        """``u_h = K1 e + K2 e_dot + K3 sign(e)|e|^(1/2)`` (Eq. 23), earth frame [N]."""
        return np.array(law.hybrid_force(self.law, *map(float, e), *map(float, e_dot)))

    @staticmethod
    def to_body(psi: float, f_xy: np.ndarray) -> np.ndarray:
        """Rotate an earth-frame (x, y) vector into the body frame, R2(psi)^T f."""
        return np.array(law.to_body(float(psi), float(f_xy[0]), float(f_xy[1])))

    def reference_at(self, t: float) -> tuple[float, ...]:
        """The laws' reference tuple at ``t``: (x, y) of eta_d, eta_d_dot, eta_d_ddot."""
        p, v, a = self.reference(t)
        return float(p[0]), float(p[1]), float(v[0]), float(v[1]), float(a[0]), float(a[1])

    @staticmethod
    def state(eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        """The laws' state ``x = (eta, nu)`` (6 floats)."""
        return np.concatenate([np.asarray(eta, float), np.asarray(nu, float)])


CONTROLLERS = Registry("controller")
register_controller = CONTROLLERS.register  # class decorator: @register_controller("name")


def make_controller(name: str, params: AUVParams, gains: ControllerGains,
                    reference: Reference, dt: float, *, capacity: int = 1024) -> Controller:
    """Build the registered controller ``name``."""
    return CONTROLLERS.lookup(name)(params, gains, reference, dt, capacity=capacity)
