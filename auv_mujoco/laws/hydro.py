"""The MuJoCo vehicles' applied terms, both dynamics families, and their coefficients'
layouts (MuJoCo's passive callback reads each by address, so each stays one contiguous
float vector).

**Planar** (``mujoco/hydrodynamics.py`` derives them), laid out as :data:`COEF_NAMES`:

    F_X = k_xvr v r - lin_x u - quad_x |u| u + s_u E_X
    F_Y = k_yur u r - lin_y v - quad_y |v| v + s_v E_Y         (body frame, [N, N, N m])
    F_N = k_uv u v + E_N

**Free** (``mujoco/free.py`` derives them), laid out as :data:`FREE_COEF_NAMES`: the
free vehicle's :data:`~.free.PARAM_NAMES` followed by :data:`FREE_EXTRA_NAMES`.
MuJoCo integrates the free body with an isotropic translational inertia ``m_ref``
(mass plus armature) in the earth frame and the rotational inertia ``I + A_2`` (body
inertia plus armature) in the body frame, with its own gravity and gyroscopic term
``w x (I w)``. In ``table1`` mode the applied terms make that exactly the equations of
:mod:`.free`: with ``F`` = :func:`.free.forces` and ``S = diag(m_ref / m_i)``,

    earth force  = R (S (F_1 + E_1) + m_ref w x v) + W e_z     (W e_z: MuJoCo's weight back)
    body moment  = F_2 + E_2 + w x (I w)

(the motors' gears carry S for tau). In ``fluid`` mode MuJoCo's fluid model gives the
hydrodynamics; the applied terms are the buoyancy at the centre of buoyancy and E.
The disturbance ``E = (E_X, E_Y, E_N)`` acts in the plane, as on the planar vehicle.

The planar vehicle in a current (``table1`` mode) uses the free layout too, held in the
plane (:func:`applied_force_current`).
"""

from __future__ import annotations

import math

from auv_mujoco.laws.free import (
    BUOYANCY,
    I_X,
    I_Y,
    I_Z,
    PARAM_NAMES,
    WEIGHT,
    Z_B,
    cross,
    forces,
    rotation,
    to_body,
    to_earth,
)
from auv_mujoco.laws.jit import law

__all__ = ["COEF_NAMES", "DISTURBANCE", "FREE_COEF_NAMES", "FREE_CURRENT",
           "FREE_DISTURBANCE", "FREE_EXTRA_NAMES", "applied_force", "applied_force_current",
           "applied_force_free"]

# --- the planar layout ------------------------------------------------------------------

COEF_NAMES = ("k_xvr", "k_yur", "k_uv", "lin_x", "lin_y", "quad_x", "quad_y",
              "s_u", "s_v", "E_X", "E_Y", "E_N")
(K_XVR, K_YUR, K_UV, LIN_X, LIN_Y, QUAD_X, QUAD_Y, S_U, S_V, E_X, E_Y, E_N) = (
    COEF_NAMES.index(name) for name in COEF_NAMES)
DISTURBANCE = slice(E_X, E_N + 1)  # where the held body-frame disturbance E lives

# --- the free layout --------------------------------------------------------------------

FREE_EXTRA_NAMES = ("m_ref", "s_u", "s_v", "s_w", "table1", "E_X", "E_Y", "E_N",
                    "current_x", "current_y")
FREE_COEF_NAMES = PARAM_NAMES + FREE_EXTRA_NAMES
(F_M_REF, F_S_U, F_S_V, F_S_W, F_TABLE1, F_E_X, F_E_Y, F_E_N, F_CURRENT_X,
 F_CURRENT_Y) = (FREE_COEF_NAMES.index(name) for name in FREE_EXTRA_NAMES)
FREE_DISTURBANCE = slice(F_E_X, F_E_N + 1)  # the held body-frame disturbance E (X, Y, N)
FREE_CURRENT = slice(F_CURRENT_X, F_CURRENT_Y + 1)  # the held earth-frame current [m/s]


@law
def applied_force(coef, psi, w_x, w_y, r):
    """The planar vehicle's applied generalized force on (x, y, yaw) [N, N, N m] at
    earth-frame velocity ``(w_x, w_y, r)`` and heading ``psi``: the body-frame terms
    above, rotated by R2."""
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
    damping): the free law :func:`~.free.forces` in the plane with the relative
    velocity, scaled and with the frame term as in the module docstring, all of it
    applied. ``coef6`` is laid out as :data:`FREE_COEF_NAMES`."""
    c, s = math.cos(psi), math.sin(psi)
    u, v = c * w_x + s * w_y, -s * w_x + c * w_y
    R = (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    f_x, f_y, _, _, _, m_z = forces(coef6, R, u, v, 0.0, 0.0, 0.0, r, coef6[F_CURRENT_X],
                                    coef6[F_CURRENT_Y])
    m_ref = coef6[F_M_REF]
    b_x = coef6[F_S_U] * (f_x + coef6[F_E_X]) - m_ref * r * v
    b_y = coef6[F_S_V] * (f_y + coef6[F_E_Y]) + m_ref * r * u
    return c * b_x - s * b_y, s * b_x + c * b_y, m_z + coef6[F_E_N]


@law
def applied_force_free(coef, qpos, qvel, out):
    """The free vehicle's applied terms, added to ``out`` (the free joint's 6
    qfrc_passive entries) at the free joint's ``qpos`` (7) and ``qvel`` (6)."""
    R = rotation(qpos[3], qpos[4], qpos[5], qpos[6])
    u, v, w = to_body(R, qvel[0], qvel[1], qvel[2])
    wp, wq, wr = qvel[3], qvel[4], qvel[5]
    if coef[F_TABLE1] != 0.0:
        f_x, f_y, f_z, m_x, m_y, m_z = forces(coef, R, u, v, w, wp, wq, wr,
                                              coef[F_CURRENT_X], coef[F_CURRENT_Y])
        m_ref = coef[F_M_REF]
        c0, c1, c2 = cross(wp, wq, wr, u, v, w)
        e0, e1, e2 = to_earth(R, coef[F_S_U] * (f_x + coef[F_E_X]) + m_ref * c0,
                              coef[F_S_V] * (f_y + coef[F_E_Y]) + m_ref * c1,
                              coef[F_S_W] * f_z + m_ref * c2)
        g0, g1, g2 = cross(wp, wq, wr, coef[I_X] * wp, coef[I_Y] * wq, coef[I_Z] * wr)
        out[0] += e0
        out[1] += e1
        out[2] += e2 + coef[WEIGHT]
        out[3] += m_x + g0
        out[4] += m_y + g1
        out[5] += m_z + g2 + coef[F_E_N]
    else:
        b, zb = coef[BUOYANCY], coef[Z_B]
        e0, e1, e2 = to_earth(R, coef[F_E_X], coef[F_E_Y], 0.0)
        out[0] += e0
        out[1] += e1
        out[2] += e2 + b
        out[3] += -zb * b * R[7]
        out[4] += zb * b * R[6]
        out[5] += coef[F_E_N]
