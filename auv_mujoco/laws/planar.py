"""The planar vehicle's plant law: Eqs. 1-2 and their RK4 step, and the split of
Eqs. 5-7 (docs/readings.md).

Scalars in, scalars out (no small arrays): ``p`` is a :class:`~.records.Vehicle`,
``x = (x, y, psi, u, v, r)`` a float array of 6.
"""

from __future__ import annotations

import math

from auv_mujoco.laws.jit import law

__all__ = ["body_acceleration", "derivative", "earth_a0", "kinematics", "rk4_step",
           "state_ok", "to_body"]


@law
def kinematics(psi, u, v, r):
    """eta_dot = R(psi) nu (Eq. 1), earth frame."""
    c, s = math.cos(psi), math.sin(psi)
    return c * u - s * v, s * u + c * v, r


@law
def to_body(psi, f_x, f_y):
    """An earth-frame (x, y) vector in the body frame, R2(psi)^T f (nu from qvel)."""
    c, s = math.cos(psi), math.sin(psi)
    return c * f_x + s * f_y, -s * f_x + c * f_y


@law
def body_acceleration(p, u, v, r, f_x, f_y, f_n):
    """nu_dot = M^-1 (-C(nu) nu - D(nu) nu + f) (Eq. 2), body frame."""
    d_u = p.lin_u + p.quad_u * abs(u)
    d_v = p.lin_v + p.quad_v * abs(v)
    d_r = p.lin_r + p.quad_r * abs(r)
    return ((p.m_v * v * r - d_u * u + f_x) / p.m_u,
            (-p.m_u * u * r - d_v * v + f_y) / p.m_v,
            ((p.m_u - p.m_v) * u * v - d_r * r + f_n) / p.m_r)


@law
def derivative(p, y, f_x, f_y, f_n, out):
    """``out = (eta_dot, nu_dot)`` at state ``y``: Eq. 1 (eta_dot = R(psi) nu) and Eq. 2."""
    u, v, r = y[3], y[4], y[5]
    out[0], out[1], out[2] = kinematics(y[2], u, v, r)
    out[3], out[4], out[5] = body_acceleration(p, u, v, r, f_x, f_y, f_n)


@law
def rk4_step(p, x, f_x, f_y, f_n, h, k, y):
    """One classical RK4 step of ``x`` in place with the force ``f = tau + E`` held.

    ``k`` (4, 6) and ``y`` (6,) are scratch arrays.
    """
    half = 0.5 * h
    derivative(p, x, f_x, f_y, f_n, k[0])
    for stage, step in ((1, half), (2, half), (3, h)):
        for i in range(6):
            y[i] = x[i] + step * k[stage - 1, i]
        derivative(p, y, f_x, f_y, f_n, k[stage])
    sixth = h / 6.0
    for i in range(6):
        x[i] = x[i] + sixth * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])


@law
def earth_a0(p, psi, u, v, r):
    """(x, y) of ``a0 = R_dot nu + R M^-1 (-C nu - D nu)``, the tau-free part of
    ``eta_ddot = a0 + R M^-1 tau`` (Eqs. 5-7)."""
    c, s = math.cos(psi), math.sin(psi)
    du, dv, _ = body_acceleration(p, u, v, r, 0.0, 0.0, 0.0)
    return ((r * -s * u + r * -c * v) + (c * du - s * dv),
            (r * c * u + r * -s * v) + (s * du + c * dv))


@law
def state_ok(x, lim):
    """|x|, |y| <= position limit, psi not NaN, |nu_i| <= velocity limit (``lim``)."""
    return (abs(x[0]) <= lim.position and abs(x[1]) <= lim.position
            and abs(x[2]) <= math.inf and abs(x[3]) <= lim.velocity
            and abs(x[4]) <= lim.velocity and abs(x[5]) <= lim.velocity)
