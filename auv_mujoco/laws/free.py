"""The free vehicle's plant law (six degrees of freedom): Fossen's equations with a
current, and their RK4 step (docs/six_dof.md).

Frames (MuJoCo's, z up): earth ``(x, y, z)``; body x forward, y to port, z up; the
body origin is the centre of gravity. Attitude is a unit quaternion ``(w, x, y, z)``
rotating body to earth (no pitch singularity); ``eta`` reports it as ZYX Euler angles
``(phi, theta, psi)`` (R = Rz(psi) Ry(theta) Rx(phi)). ``nu = (u, v, w, p, q, r)``
is the body-frame velocity. With the diagonal added mass ``A = diag(a_i)`` and the
velocity relative to the water ``v_r = v - v_c`` (``v_c``: the earth-fixed current in
the body frame),

    (m + A_1) v_dot = tau_1 - m w x v - w x (A_1 v_r) - A_1 (w x v_c) - D_1(v_r) v_r
                      + (B - W) k
    (I + A_2) w_dot = tau_2 - w x ((I + A_2) w) - v_r x (A_1 v_r) - D_2(w) w
                      + B r_b x k

with ``k = R^T e_z`` (up, in the body frame), ``r_b = (0, 0, BG)`` the centre of
buoyancy and ``D_i(x) = lin_i + quad_i |x_i|`` per axis. For a still current this is
``M nu_dot + C_RB(nu) nu + C_A(nu) nu + D(nu) nu + g(eta) = tau``; the current term
``A_1 (w x v_c)`` is the added mass's response to the water's velocity turning in the
body frame (an earth-fixed current held over each step). In the plane (w = p = q = 0,
no tilt) the equations are the planar law's Eq. 2 (:mod:`.planar`).

``p`` is a float vector laid out as :data:`PARAM_NAMES` (:func:`~.records.free_vehicle`); the
MuJoCo vehicle's coefficient vector starts with the same layout, so its passive
callback calls :func:`forces` itself.

The state ``x`` of :func:`rk4_step` is 13 floats in a free joint's coordinates, as
MuJoCo integrates them: earth position, quaternion, *earth-frame* linear velocity
``R v`` and body angular velocity. RK4 moves the quaternion on the rotation group by
the rotation vector ``h sum_j b_j w_j + (h^2 / 12) w_1 x w_4`` of its stage angular
velocities (:func:`quat_integrate`; the commutator term keeps the attitude fourth
order), as MuJoCo 4's RK4 moves a free joint (measured to agree to rounding), so the
analytic and MuJoCo runs are one discretisation.
"""

from __future__ import annotations

import math

from auv_mujoco.laws.jit import law

__all__ = ["PARAM_NAMES", "euler", "forces", "observe", "quat_integrate", "quaternion",
           "rk4_step", "rotation", "state_ok", "thrust_wrench", "to_body", "to_earth",
           "unwrap"]

PARAM_NAMES = ("mass", "m_u", "m_v", "m_w", "m_p", "m_q", "m_r",
            "a_u", "a_v", "a_w", "I_x", "I_y", "I_z", "a_p", "a_q", "a_r",
            "lin_u", "lin_v", "lin_w", "lin_p", "lin_q", "lin_r",
            "quad_u", "quad_v", "quad_w", "quad_p", "quad_q", "quad_r",
            "weight", "buoyancy", "z_b", "thrust_x", "thrust_y", "thrust_z")
(MASS, M_U, M_V, M_W, M_P, M_Q, M_R, A_U, A_V, A_W, I_X, I_Y, I_Z, A_P, A_Q, A_R,
 LIN, _, _, _, _, _, QUAD, _, _, _, _, _, WEIGHT, BUOYANCY, Z_B, THRUST, THRUST_Y,
 THRUST_Z) = range(len(PARAM_NAMES))


@law
def rotation(qw, qx, qy, qz):
    """The body -> earth rotation matrix of a unit quaternion, row by row (9 floats)."""
    return (1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy - qw * qz),
            2.0 * (qx * qz + qw * qy),
            2.0 * (qx * qy + qw * qz), 1.0 - 2.0 * (qx * qx + qz * qz),
            2.0 * (qy * qz - qw * qx),
            2.0 * (qx * qz - qw * qy), 2.0 * (qy * qz + qw * qx),
            1.0 - 2.0 * (qx * qx + qy * qy))


@law
def to_body(R, a, b, c):
    """R^T (a, b, c): an earth-frame vector in the body frame."""
    return (R[0] * a + R[3] * b + R[6] * c, R[1] * a + R[4] * b + R[7] * c,
            R[2] * a + R[5] * b + R[8] * c)


@law
def to_earth(R, a, b, c):
    """R (a, b, c): a body-frame vector in the earth frame."""
    return (R[0] * a + R[1] * b + R[2] * c, R[3] * a + R[4] * b + R[5] * c,
            R[6] * a + R[7] * b + R[8] * c)


@law
def cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@law
def forces(p, R, u, v, w, wp, wq, wr, c_x, c_y):
    """The right-hand side of the module docstring's equations without ``tau``: the
    body-frame force (3) and moment (3) at quaternion rotation ``R`` (:func:`rotation`),
    velocity ``nu = (u, v, w, wp, wq, wr)`` and earth-frame current ``(c_x, c_y)``."""
    cu, cv, cw = to_body(R, c_x, c_y, 0.0)
    ur, vr, wr_ = u - cu, v - cv, w - cw
    au, av, aw = p[A_U] * ur, p[A_V] * vr, p[A_W] * wr_  # A_1 v_r
    m = p[MASS]
    g0, g1, g2 = cross(wp, wq, wr, m * u + au, m * v + av, m * w + aw)
    h0, h1, h2 = cross(wp, wq, wr, cu, cv, cw)
    k0, k1, k2 = R[6], R[7], R[8]  # R^T e_z
    net = p[BUOYANCY] - p[WEIGHT]
    f_x = -g0 - p[A_U] * h0 - (p[LIN] + p[QUAD] * abs(ur)) * ur + net * k0
    f_y = -g1 - p[A_V] * h1 - (p[LIN + 1] + p[QUAD + 1] * abs(vr)) * vr + net * k1
    f_z = -g2 - p[A_W] * h2 - (p[LIN + 2] + p[QUAD + 2] * abs(wr_)) * wr_ + net * k2
    n0, n1, n2 = cross(wp, wq, wr, p[M_P] * wp, p[M_Q] * wq, p[M_R] * wr)
    s0, s1, s2 = cross(ur, vr, wr_, au, av, aw)
    zb = p[Z_B] * p[BUOYANCY]
    m_x = -n0 - s0 - (p[LIN + 3] + p[QUAD + 3] * abs(wp)) * wp - zb * k1
    m_y = -n1 - s1 - (p[LIN + 4] + p[QUAD + 4] * abs(wq)) * wq + zb * k0
    m_z = -n2 - s2 - (p[LIN + 5] + p[QUAD + 5] * abs(wr)) * wr
    return f_x, f_y, f_z, m_x, m_y, m_z


@law
def thrust_wrench(p, X, Y, Z, K, M, N):
    """The body-frame generalised force of commanded forces (X, Y, Z) acting on the
    thrust line through ``(thrust_x, thrust_y, thrust_z)`` and moments (K, M, N)."""
    r0, r1, r2 = cross(p[THRUST], p[THRUST_Y], p[THRUST_Z], X, Y, Z)
    return X, Y, Z, K + r0, M + r1, N + r2


@law
def quat_integrate(x, i, w0, w1, w2, h):
    """``x[i:i+4] <- normalise(q (x) exp(h w / 2))``: rotate the quaternion at ``x[i]`` by
    the body-frame rotation vector ``h w`` (MuJoCo's update of a free joint's attitude)."""
    angle = h * math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    qw, qx, qy, qz = x[i], x[i + 1], x[i + 2], x[i + 3]
    norm = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    qw, qx, qy, qz = qw / norm, qx / norm, qy / norm, qz / norm
    if angle > 0.0:
        s = math.sin(0.5 * angle) * h / angle
        rw, rx, ry, rz = math.cos(0.5 * angle), s * w0, s * w1, s * w2
        qw, qx, qy, qz = (qw * rw - qx * rx - qy * ry - qz * rz,
                          qw * rx + qx * rw + qy * rz - qz * ry,
                          qw * ry - qx * rz + qy * rw + qz * rx,
                          qw * rz + qx * ry - qy * rx + qz * rw)
    norm = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    x[i], x[i + 1], x[i + 2], x[i + 3] = qw / norm, qx / norm, qy / norm, qz / norm


@law
def derivative(p, y, f, c_x, c_y, out):
    """``out`` = (earth velocity, body angular velocity, d/dt earth velocity, body
    angular acceleration) at state ``y`` with the body-frame generalised force ``f``
    (6, at the centre of gravity) held."""
    R = rotation(y[3], y[4], y[5], y[6])
    wp, wq, wr = y[10], y[11], y[12]
    u, v, w = to_body(R, y[7], y[8], y[9])
    out[0], out[1], out[2] = y[7], y[8], y[9]
    out[3], out[4], out[5] = wp, wq, wr
    f_x, f_y, f_z, m_x, m_y, m_z = forces(p, R, u, v, w, wp, wq, wr, c_x, c_y)
    c0, c1, c2 = cross(wp, wq, wr, u, v, w)  # d/dt (R v) = R (v_dot + w x v)
    out[6], out[7], out[8] = to_earth(R, (f_x + f[0]) / p[M_U] + c0,
                                      (f_y + f[1]) / p[M_V] + c1,
                                      (f_z + f[2]) / p[M_W] + c2)
    out[9] = (m_x + f[3]) / p[M_P]
    out[10] = (m_y + f[4]) / p[M_Q]
    out[11] = (m_z + f[5]) / p[M_R]


@law
def _stage(x, k, stage, step, y):
    """``y = x (+) step k[stage]``: positions and velocities add, the quaternion turns."""
    for i in range(3):
        y[i] = x[i] + step * k[stage, i]
    for i in range(3, 7):
        y[i] = x[i]
    quat_integrate(y, 3, k[stage, 3], k[stage, 4], k[stage, 5], step)
    for i in range(6, 12):
        y[i + 1] = x[i + 1] + step * k[stage, i]


@law
def rk4_step(p, x, f, c_x, c_y, h, k, y):
    """One RK4 step of ``x`` (13) in place, force ``f`` (6) and current held; the
    quaternion turns by the stage angular velocities as MuJoCo's RK4 turns a free joint
    (module docstring; ``k`` (4, 12) and ``y`` (13,) are scratch arrays)."""
    half = 0.5 * h
    derivative(p, x, f, c_x, c_y, k[0])
    for stage, step in ((1, half), (2, half), (3, h)):
        _stage(x, k, stage - 1, step, y)
        derivative(p, y, f, c_x, c_y, k[stage])
    c0, c1, c2 = cross(k[0, 3], k[0, 4], k[0, 5], k[3, 3], k[3, 4], k[3, 5])
    sixth, twelfth = h / 6.0, h * h / 12.0
    for i in range(12):
        k[0, i] = sixth * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])
    k[0, 3] += twelfth * c0
    k[0, 4] += twelfth * c1
    k[0, 5] += twelfth * c2
    _stage(x, k, 0, 1.0, y)
    for i in range(13):
        x[i] = y[i]


@law
def euler(qw, qx, qy, qz):
    """ZYX Euler angles (phi, theta, psi) of a unit quaternion, psi in [-pi, pi]."""
    phi = math.atan2(2.0 * (qw * qx + qy * qz), 1.0 - 2.0 * (qx * qx + qy * qy))
    st = 2.0 * (qw * qy - qz * qx)
    theta = math.asin(1.0 if st > 1.0 else (-1.0 if st < -1.0 else st))
    psi = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    return phi, theta, psi


@law
def unwrap(angle, previous):
    """``angle`` + 2 pi k closest to ``previous`` (a continuous heading)."""
    return previous + ((angle - previous + math.pi) % (2.0 * math.pi) - math.pi)


@law
def quaternion(phi, theta, psi):
    """The unit quaternion of ZYX Euler angles."""
    cr, sr = math.cos(0.5 * phi), math.sin(0.5 * phi)
    cp, sp = math.cos(0.5 * theta), math.sin(0.5 * theta)
    cy, sy = math.cos(0.5 * psi), math.sin(0.5 * psi)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


@law
def observe(q, iq, v, iv, s):
    """``s`` (12) = (eta, nu) of a free body: position ``q[iq:iq+3]``, quaternion
    ``q[iq+3:iq+7]``, earth velocity ``v[iv:iv+3]``, body angular velocity
    ``v[iv+3:iv+6]`` (the analytic state, or MuJoCo's qpos and qvel). The heading is
    made continuous with the previous one, held in ``s[5]``."""
    qw, qx, qy, qz = q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]
    phi, theta, psi = euler(qw, qx, qy, qz)
    s[5] = unwrap(psi, s[5])
    s[0], s[1], s[2], s[3], s[4] = q[iq], q[iq + 1], q[iq + 2], phi, theta
    s[6], s[7], s[8] = to_body(rotation(qw, qx, qy, qz), v[iv], v[iv + 1], v[iv + 2])
    s[9], s[10], s[11] = v[iv + 3], v[iv + 4], v[iv + 5]


@law
def state_ok(s, lim):
    """|x|, |y|, |z| <= position limit, angles not NaN, |nu_i| <= velocity limit
    (``s``: the 12 values of :func:`observe`)."""
    for i in range(3):
        if not abs(s[i]) <= lim.position:
            return False
    for i in range(3, 6):
        if not abs(s[i]) <= math.inf:
            return False
    for i in range(6, 12):
        if not abs(s[i]) <= lim.velocity:
            return False
    return True
