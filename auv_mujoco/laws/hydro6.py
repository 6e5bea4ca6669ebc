"""The 6-DOF MuJoCo vehicle's applied terms (mujoco/vehicle6.py derives them).

MuJoCo integrates the free body with an isotropic translational inertia ``m_ref``
(mass plus armature) in the earth frame and the rotational inertia ``I + A_2`` (body
inertia plus armature) in the body frame, with its own gravity and gyroscopic term
``w x (I w)``. In ``table1`` mode the applied terms make that exactly the equations of
:mod:`.vehicle6`: with ``F`` = :func:`.vehicle6.forces` and ``S = diag(m_ref / m_i)``,

    earth force  = R (S (F_1 + E_1) + m_ref w x v) + W e_z     (W e_z: MuJoCo's weight back)
    body moment  = F_2 + E_2 + w x (I w)

(the motors' gears carry S for tau). In ``fluid`` mode MuJoCo's fluid model gives the
hydrodynamics; the applied terms are the buoyancy at the centre of buoyancy and E.
The disturbance ``E = (E_X, E_Y, E_N)`` acts in the plane, as in the 3-DOF model.

The coefficient vector is the vehicle's :data:`~.vehicle6.P6_NAMES` followed by
:data:`EXTRA_NAMES` (:data:`COEF6_NAMES` in all).
"""

from __future__ import annotations

from auv_mujoco.laws.jit import law
from auv_mujoco.laws.vehicle6 import (
    BUOYANCY,
    I_X,
    I_Y,
    I_Z,
    P6_NAMES,
    WEIGHT,
    Z_B,
    cross,
    forces,
    rotation,
    to_body,
    to_earth,
)

__all__ = ["COEF6_NAMES", "CURRENT6", "DISTURBANCE6", "EXTRA_NAMES", "applied_force6"]

EXTRA_NAMES = ("m_ref", "s_u", "s_v", "s_w", "table1", "E_X", "E_Y", "E_N",
               "current_x", "current_y")
COEF6_NAMES = P6_NAMES + EXTRA_NAMES
M_REF, S_U, S_V, S_W, TABLE1, E_X, E_Y, E_N, CURRENT_X, CURRENT_Y = (
    COEF6_NAMES.index(name) for name in EXTRA_NAMES)
DISTURBANCE6 = slice(E_X, E_N + 1)  # the held body-frame disturbance E (X, Y, N)
CURRENT6 = slice(CURRENT_X, CURRENT_Y + 1)  # the held earth-frame current (x, y) [m/s]


@law
def applied_force6(coef, qpos, qvel, out):
    """Add the applied terms to ``out`` (the free joint's 6 qfrc_passive entries) at the
    free joint's ``qpos`` (7) and ``qvel`` (6)."""
    R = rotation(qpos[3], qpos[4], qpos[5], qpos[6])
    u, v, w = to_body(R, qvel[0], qvel[1], qvel[2])
    wp, wq, wr = qvel[3], qvel[4], qvel[5]
    if coef[TABLE1] != 0.0:
        f_x, f_y, f_z, m_x, m_y, m_z = forces(coef, R, u, v, w, wp, wq, wr,
                                              coef[CURRENT_X], coef[CURRENT_Y])
        m_ref = coef[M_REF]
        c0, c1, c2 = cross(wp, wq, wr, u, v, w)
        e0, e1, e2 = to_earth(R, coef[S_U] * (f_x + coef[E_X]) + m_ref * c0,
                              coef[S_V] * (f_y + coef[E_Y]) + m_ref * c1,
                              coef[S_W] * f_z + m_ref * c2)
        g0, g1, g2 = cross(wp, wq, wr, coef[I_X] * wp, coef[I_Y] * wq, coef[I_Z] * wr)
        out[0] += e0
        out[1] += e1
        out[2] += e2 + coef[WEIGHT]
        out[3] += m_x + g0
        out[4] += m_y + g1
        out[5] += m_z + g2 + coef[E_N]
    else:
        b, zb = coef[BUOYANCY], coef[Z_B]
        e0, e1, e2 = to_earth(R, coef[E_X], coef[E_Y], 0.0)
        out[0] += e0
        out[1] += e1
        out[2] += e2 + b
        out[3] += -zb * b * R[7]
        out[4] += zb * b * R[6]
        out[5] += coef[E_N]
