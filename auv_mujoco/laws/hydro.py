"""The MuJoCo vehicle's applied terms (mujoco/hydrodynamics.py derives them):

    F_X = k_xvr v r - lin_x u - quad_x |u| u + s_u E_X
    F_Y = k_yur u r - lin_y v - quad_y |v| v + s_v E_Y         (body frame, [N, N, N m])
    F_N = k_uv u v + E_N

with the coefficients in a float vector laid out as :data:`COEF_NAMES` (MuJoCo's passive
callback reads it by address, so it stays one contiguous vector).
"""

from __future__ import annotations

import math

from auv_mujoco.laws.jit import law

__all__ = ["COEF_NAMES", "DISTURBANCE", "applied_force"]

COEF_NAMES = ("k_xvr", "k_yur", "k_uv", "lin_x", "lin_y", "quad_x", "quad_y",
              "s_u", "s_v", "E_X", "E_Y", "E_N")
(K_XVR, K_YUR, K_UV, LIN_X, LIN_Y, QUAD_X, QUAD_Y, S_U, S_V, E_X, E_Y, E_N) = (
    COEF_NAMES.index(name) for name in COEF_NAMES)
DISTURBANCE = slice(E_X, E_N + 1)  # where the held body-frame disturbance E lives


@law
def applied_force(coef, psi, w_x, w_y, r):
    """Applied generalized force on (x, y, yaw) [N, N, N m] at earth-frame velocity
    ``(w_x, w_y, r)`` and heading ``psi``: the body-frame terms above, rotated by R2."""
    c, s = math.cos(psi), math.sin(psi)
    u, v = c * w_x + s * w_y, -s * w_x + c * w_y
    f_x = coef[K_XVR] * v * r - coef[LIN_X] * u - coef[QUAD_X] * abs(u) * u \
        + coef[S_U] * coef[E_X]
    f_y = coef[K_YUR] * u * r - coef[LIN_Y] * v - coef[QUAD_Y] * abs(v) * v \
        + coef[S_V] * coef[E_Y]
    return c * f_x - s * f_y, s * f_x + c * f_y, coef[K_UV] * u * v + coef[E_N]
