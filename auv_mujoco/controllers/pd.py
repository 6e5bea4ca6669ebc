"""PD baseline: the hybrid's ``u_h`` alone (Eq. 23), no sliding mode, no model."""

from __future__ import annotations

import numpy as np

from auv_mujoco.controllers.base import Controller, register_controller
from auv_mujoco.laws.control import pd_tau

__all__ = ["PDController"]


@register_controller("pd")
class PDController(Controller):
    """``tau_xy = R2(psi)^T u_h(e, e_dot)``: shows what the fractional sliding part adds
    (:func:`auv_mujoco.laws.control.pd_tau`)."""

    gains_used = (*Controller.gains_used, "K1", "K2", "K3")

    def control(self, t, eta, nu):
        tau = np.zeros(3)
        tau[:2] = pd_tau(self.state(eta, nu), self.law, self.reference_at(t))
        return tau
