"""A practitioner's baseline for the free vehicle on a reference in depth: PID with
acceleration feed-forward in Fossen's standard form,

    tau_1 = M_1 (R^T a_d - w x v) - f_1(eta, nu) + R^T (Kp e + Ki I + Kd e_dot)

per earth axis (x, y, z): ``e = eta_d - eta``, ``e_dot = eta_d_dot - R v``, ``a_d`` the
reference's acceleration, ``I`` the integral of ``e`` by backward rectangles
(``I_n = I_{n-1} + h e_n``, so ``I_0 = h e_0``), ``f_1`` the nominal 6-DOF model's force in
still water (the model-based terms ``C(nu) nu + D(nu) nu + g(eta)`` of Fossen's form);
the law is :class:`auv_mujoco.controllers.six_dof.FourAxis`'s ``"pid"`` branch, with the
yaw mode on N and the roll and pitch regulator on K and M as for the other laws.
"""

from __future__ import annotations

from auv_mujoco.controllers.base import Controller, register_controller

__all__ = ["PIDController"]


@register_controller("pid")
class PIDController(Controller):
    """PID with acceleration feed-forward (module docstring) on x, y and z of the free
    vehicle tracking a reference in depth; on any other run :func:`on_vehicle` refuses
    it (a ConfigError naming the reference or the vehicle)."""

    gains_used = (*Controller.gains_used, "pid_kp", "pid_ki", "pid_kd", "observer",
                  "observer_gain")
    uses_model = True
    in_depth_only = True  # no law for a path in the plane (the suite's tasks, the paper's)

    def control(self, t, eta, nu):
        raise NotImplementedError("the pid law acts on the free vehicle's four axes "
                                  "(controllers.six_dof.FourAxis)")
