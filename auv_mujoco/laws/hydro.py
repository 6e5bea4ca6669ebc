"""The MuJoCo vehicle's applied terms (mujoco/hydrodynamics.py derives them):

    F_X = k_xvr v r - lin_x u - quad_x |u| u + s_u E_X
    F_Y = k_yur u r - lin_y v - quad_y |v| v + s_v E_Y         (body frame, [N, N, N m])
    F_N = k_uv u v + E_N

with the coefficients in a float vector laid out as :data:`COEF_NAMES` (MuJoCo's passive
callback reads it by address, so it stays one contiguous vector).
"""

from __future__ import annotations

import math

from auv_mujoco.laws import hydro6 as h6
from auv_mujoco.laws.jit import law
from auv_mujoco.laws.vehicle6 import forces

__all__ = ["COEF_NAMES", "DISTURBANCE", "applied_force", "applied_force_current"]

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


@law
def applied_force_current(coef6, psi, w_x, w_y, r):
    """The planar vehicle's applied terms in a current (``table1`` mode, no native
    damping): the 6-DOF law :func:`~.vehicle6.forces` in the plane with the relative
    velocity, scaled and with the frame term as in the module docstring, all of it
    applied. ``coef6`` is laid out as :data:`~.hydro6.COEF6_NAMES`."""
    c, s = math.cos(psi), math.sin(psi)
    u, v = c * w_x + s * w_y, -s * w_x + c * w_y
    R = (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    f_x, f_y, _, _, _, m_z = forces(coef6, R, u, v, 0.0, 0.0, 0.0, r, coef6[h6.CURRENT_X],
                                    coef6[h6.CURRENT_Y])
    m_ref = coef6[h6.M_REF]
    b_x = coef6[h6.S_U] * (f_x + coef6[h6.E_X]) - m_ref * r * v
    b_y = coef6[h6.S_V] * (f_y + coef6[h6.E_Y]) + m_ref * r * u
    return c * b_x - s * b_y, s * b_x + c * b_y, m_z + coef6[h6.E_N]
