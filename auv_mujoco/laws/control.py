"""The FSMC, hybrid and PD laws (Eqs. 10-23, read as in docs/readings.md), in pieces.

Tracked coordinates are (x, y), earth frame; ``e = eta_d - eta`` (Eq. 10), the surface
``s = e_dot + alpha D^mu g`` (Eq. 11) with ``g = e`` (RL) or ``g = e - e(0) - t e_dot(0)``
(Caputo), and

    tau_xy = diag(m_u, m_v) R2^T (A - a0_xy) + R2^T (K_s sw(s) + hybrid u_h)

with ``A`` the commanded earth-frame acceleration of the equivalent control. ``law`` is a
:class:`~.records.LawParams`, ``mem`` the memory record, ``x`` the state (6 floats),
``ref`` the reference's (x, y) of eta_d, eta_d_dot, eta_d_ddot (6 floats). The
fractional operator sits between :func:`tracking` and :func:`sliding_force`: the
compiled loop pushes ``g`` with :mod:`.gl` (:func:`sliding_tau`), a controller object
with its own operator; both then call the same pieces.
"""

from __future__ import annotations

import math

from auv_mujoco.laws.free import M_U, M_V, M_W
from auv_mujoco.laws.free import cross as free_cross
from auv_mujoco.laws.free import forces as free_forces
from auv_mujoco.laws.free import state_ok as free_state_ok
from auv_mujoco.laws.free import to_body as free_to_body
from auv_mujoco.laws.gl import gl_pending, gl_push
from auv_mujoco.laws.jit import law
from auv_mujoco.laws.options import (
    CAPUTO,
    CONTINUOUS,
    DISCRETE,
    HOLD,
    OK,
    PD,
    RESTORING,
    SAT,
    STATE,
    TAU,
)
from auv_mujoco.laws.planar import earth_a0, state_ok, to_body
from auv_mujoco.laws.reference import reference_xy

__all__ = ["a_continuous", "a_discrete", "a_paper", "attitude_tau", "clip",
           "free_sliding_force", "hybrid_force",
           "offset", "pd_tau", "recorded_tau", "recorded_tau_free", "sign", "sliding_force",
           "sliding_tau", "surface", "switching_force", "tau", "to_body", "tracking",
           "yaw_and_limits", "yaw_hold"]


@law
def sign(z):
    """sign(z): -1, 0 or 1 (NaN stays NaN)."""
    return 1.0 if z > 0.0 else (-1.0 if z < 0.0 else (0.0 if z == 0.0 else z))


@law
def clip(z, limit):
    """z clipped to [-limit, limit]."""
    return limit if z > limit else (-limit if z < -limit else z)


@law
def hybrid_force(law, ex, ey, edx, edy):
    """``u_h = K1 e + K2 e_dot + K3 sign(e)|e|^(1/2)`` (Eq. 23), earth frame [N]."""
    hx = law.k1_x * ex + law.k2_x * edx + law.k3_x * sign(ex) * math.sqrt(abs(ex))
    hy = law.k1_y * ey + law.k2_y * edy + law.k3_y * sign(ey) * math.sqrt(abs(ey))
    return hx, hy


@law
def switching_force(law, sx, sy):
    """``K_s sw(s)`` with sw = sign, or sat(s / phi) = clip(s / phi, -1, 1) [N]."""
    if law.switching == SAT:
        phi = law.phi
        return law.ks_x * clip(sx / phi, 1.0), law.ks_y * clip(sy / phi, 1.0)
    return law.ks_x * sign(sx), law.ks_y * sign(sy)


@law
def yaw_hold(law, psi, r):
    """``yaw = "hold"``: PD toward psi = 0, psi wrapped to [-pi, pi) [N m]."""
    wrapped = (psi + math.pi) % (2.0 * math.pi) - math.pi
    return -law.yaw_kp * wrapped - law.yaw_kd * r


@law
def yaw_and_limits(law, psi, r, t_x, t_y):
    """tau = (X, Y, N): tau_N from the yaw mode, then the optional saturation."""
    t_n = yaw_hold(law, psi, r) if law.yaw == HOLD else 0.0
    if law.saturate != 0:
        t_x, t_y, t_n = clip(t_x, law.sat_x), clip(t_y, law.sat_y), clip(t_n, law.sat_n)
    return t_x, t_y, t_n


@law
def pd_tau(x, law, ref):
    """(tau_X, tau_Y) = R2^T u_h(e, e_dot): the PD baseline, body frame."""
    pdx, pdy, vdx, vdy, _, _ = ref
    c, s = math.cos(x[2]), math.sin(x[2])
    ex, ey = pdx - x[0], pdy - x[1]
    edx = vdx - (c * x[3] - s * x[4])
    edy = vdy - (s * x[3] + c * x[4])
    hx, hy = hybrid_force(law, ex, ey, edx, edy)
    return c * hx + s * hy, -s * hx + c * hy


@law
def offset(mem, t):
    """The Caputo offset e(0) + t e_dot(0) (zero until set, and for the RL surface)."""
    if mem.has_offset == 0.0:
        return 0.0, 0.0
    return mem.e0_x + t * mem.ed0_x, mem.e0_y + t * mem.ed0_y


@law
def tracking(n, t, x, law, mem, ref):
    """(e, e_dot, earth velocity, g) at step n, time t, each (x, y); sets the Caputo
    offset at n = 0."""
    pdx, pdy, vdx, vdy, _, _ = ref
    c, s = math.cos(x[2]), math.sin(x[2])
    vx, vy = c * x[3] - s * x[4], s * x[3] + c * x[4]
    ex, ey = pdx - x[0], pdy - x[1]
    edx, edy = vdx - vx, vdy - vy
    if law.surface == CAPUTO and n == 0:
        mem.e0_x, mem.e0_y, mem.ed0_x, mem.ed0_y = ex, ey, edx, edy
        mem.has_offset = 1.0
    ox, oy = offset(mem, t)
    return ex, ey, edx, edy, vx, vy, ex - ox, ey - oy


@law
def surface(law, edx, edy, dx, dy):
    """s = e_dot + alpha D^mu g (Eq. 11)."""
    return edx + law.alpha * dx, edy + law.alpha * dy


@law
def a_discrete(t, x, vx, vy, sx, sy, law, mem, ref_next, hx, hy):
    """A making the one-step prediction s_(n+1) = s_n, given the reference at t + dt and
    the pending sum (hx, hy) of sample n+1 (Eqs. 12-13, read as in docs/readings.md)."""
    h = law.dt
    ah = law.alpha * law.h_mu
    pdx, pdy, vdx, vdy, _, _ = ref_next
    ox, oy = offset(mem, t + h)
    gfx = pdx - ox - x[0] - h * vx  # g_(n+1) at A = 0
    gfy = pdy - oy - x[1] - h * vy
    den = h + ah * h * h
    return (vdx - vx + ah * (gfx + hx) - sx) / den, (vdy - vy + ah * (gfy + hy) - sy) / den


@law
def a_continuous(law, mem, ref, dx, dy):
    """Textbook s_dot = 0: A = eta_d_ddot + alpha D^(mu+1) e, D^(mu+1) by a backward
    difference of D^mu (unstable for mu > 1)."""
    _, _, _, _, adx, ady = ref
    h = law.dt
    ax = adx + law.alpha * ((dx - mem.d_prev_x) / h)
    ay = ady + law.alpha * ((dy - mem.d_prev_y) / h)
    mem.d_prev_x, mem.d_prev_y = dx, dy
    return ax, ay


@law
def a_paper(law, ref, px, py):
    """Eq. 13 as printed: A = eta_d_ddot + alpha mu D^(mu-1) e, given D^(mu-1) e."""
    _, _, _, _, adx, ady = ref
    am = law.alpha * law.mu
    return adx + am * px, ady + am * py


@law
def sliding_force(x, p, law, ex, ey, edx, edy, sx, sy, ax, ay):
    """(tau_X, tau_Y) of the FSMC / hybrid law for the commanded A, body frame."""
    psi = x[2]
    a0x, a0y = earth_a0(p, psi, x[3], x[4], x[5])
    c, s = math.cos(psi), math.sin(psi)
    fx, fy = switching_force(law, sx, sy)
    if law.hybrid != 0.0:
        hx, hy = hybrid_force(law, ex, ey, edx, edy)
        fx, fy = fx + law.hybrid * hx, fy + law.hybrid * hy
    qx, qy = ax - a0x, ay - a0y
    return (p.m_u * (c * qx + s * qy) + (c * fx + s * fy),
            p.m_v * (-s * qx + c * qy) + (-s * fx + c * fy))


@law
def free_sliding_force(p, R, u, v, w, wp, wq, wr, ax, ay, az, fx, fy, fz):
    """(X, Y, Z) of the sliding laws in three dimensions on the free vehicle, body frame:
    ``tau_1 = M_1 (R^T A - w x v) - f_1 + R^T F`` for the commanded earth-frame
    acceleration ``A`` and the earth-frame switching and hybrid force ``F``, with the
    nominal 6-DOF model's force ``f_1`` in still water (:func:`~.free.forces`; ``p`` its
    float vector, ``R`` the attitude, ``(u, v, w, wp, wq, wr)`` the body velocity); so
    that ``R (M_1^-1 (f_1 + tau_1) + w x v) = A + R M_1^-1 R^T F``."""
    f_x, f_y, f_z, _, _, _ = free_forces(p, R, u, v, w, wp, wq, wr, 0.0, 0.0)
    c0, c1, c2 = free_cross(wp, wq, wr, u, v, w)
    b0, b1, b2 = free_to_body(R, ax, ay, az)
    g0, g1, g2 = free_to_body(R, fx, fy, fz)
    return (p[M_U] * (b0 - c0) - f_x + g0, p[M_V] * (b1 - c1) - f_y + g1,
            p[M_W] * (b2 - c2) - f_z + g2)


@law
def sliding_tau(n, t, x, p, law, path, mem, op, op_paper):
    """The whole FSMC / hybrid law at step n with its operators' arrays (``op``: D^mu,
    ``op_paper``: D^(mu-1) for the printed Eq. 13). The pending sum of sample n+1 is
    kept in ``mem`` for the next step (unchanged in between: FastGL's block updates at
    count n+1 only touch outputs >= n+2)."""
    ref = reference_xy(path, t)
    ex, ey, edx, edy, vx, vy, gx, gy = tracking(n, t, x, law, mem, ref)
    if mem.pending_n == n:
        px, py = mem.pending_x, mem.pending_y
    else:
        px, py = gl_pending(op, n)
    dx, dy = gl_push(op, n, gx, gy, px, py)
    sx, sy = surface(law, edx, edy, dx, dy)
    if law.equivalent == DISCRETE:
        hx, hy = gl_pending(op, n + 1)
        mem.pending_n, mem.pending_x, mem.pending_y = n + 1, hx, hy
        ref_next = reference_xy(path, t + law.dt)
        ax, ay = a_discrete(t, x, vx, vy, sx, sy, law, mem, ref_next, hx, hy)
    elif law.equivalent == CONTINUOUS:
        ax, ay = a_continuous(law, mem, ref, dx, dy)
    else:
        qx, qy = gl_pending(op_paper, n)
        px2, py2 = gl_push(op_paper, n, gx, gy, qx, qy)
        ax, ay = a_paper(law, ref, px2, py2)
    return sliding_force(x, p, law, ex, ey, edx, edy, sx, sy, ax, ay)


@law
def tau(n, t, x, p, law, path, mem, op, op_paper):
    """tau = (X, Y, N) of the law of family ``law.kind`` at step n (the compiled loops'
    controller; ``p`` is the nominal vehicle the law knows)."""
    if law.kind == PD:
        t_x, t_y = pd_tau(x, law, reference_xy(path, t))
    else:
        t_x, t_y = sliding_tau(n, t, x, p, law, path, mem, op, op_paper)
    return yaw_and_limits(law, x[2], x[5], t_x, t_y)


@law
def recorded_tau(n, t, x, lim, p, law, path, mem, op, op_paper, eta, nu, out):
    """Row n of a compiled loop: record the state ``x`` in ``eta``/``nu``, check it
    against ``lim``, compute :func:`tau` and record it in ``out``, check it is finite.
    Returns ``(status, t_x, t_y, t_n)``: ``OK``, or ``STATE`` / ``TAU`` for the caller's
    error (the offending values are in row n)."""
    for i in range(3):
        eta[n, i] = x[i]
        nu[n, i] = x[3 + i]
    if not state_ok(x, lim):
        return STATE, 0.0, 0.0, 0.0
    t_x, t_y, t_n = tau(n, t[n], x, p, law, path, mem, op, op_paper)
    out[n, 0], out[n, 1], out[n, 2] = t_x, t_y, t_n
    if not (math.isfinite(t_x) and math.isfinite(t_y) and math.isfinite(t_n)):
        return TAU, t_x, t_y, t_n
    return OK, t_x, t_y, t_n


@law
def attitude_tau(law, z, phi, theta, w, wp, wq):
    """(Z, K, M) of the 6-DOF vehicle's depth and attitude regulator: PD toward z = 0,
    phi = theta = 0 on the body heave, roll and pitch rates, or nothing
    (``attitude = "restoring"``) [N, N m, N m]."""
    if law.attitude == RESTORING:
        return 0.0, 0.0, 0.0
    return (-law.depth_kp * z - law.depth_kd * w, -law.roll_kp * phi - law.roll_kd * wp,
            -law.pitch_kp * theta - law.pitch_kd * wq)


@law
def recorded_tau_free(n, t, s, lim, p, law, path, mem, op, op_paper, eta, nu, out, xp):
    """Row n of a 6-DOF compiled loop: record ``s`` = (eta, nu) (12), check it, compute
    the planar law on (x, y, psi, u, v, r) (in the scratch ``xp``) and the depth and
    attitude regulator, record tau (6) and check it. Returns ``(status, X, Y, Z, K, M,
    N)`` as :func:`recorded_tau`."""
    for i in range(6):
        eta[n, i] = s[i]
        nu[n, i] = s[6 + i]
    if not free_state_ok(s, lim):
        return STATE, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    xp[0], xp[1], xp[2], xp[3], xp[4], xp[5] = s[0], s[1], s[5], s[6], s[7], s[11]
    t_x, t_y, t_n = tau(n, t[n], xp, p, law, path, mem, op, op_paper)
    t_z, t_k, t_m = attitude_tau(law, s[2], s[3], s[4], s[8], s[9], s[10])
    out[n, 0], out[n, 1], out[n, 2], out[n, 3], out[n, 4], out[n, 5] = (
        t_x, t_y, t_z, t_k, t_m, t_n)
    for i in range(6):
        if not math.isfinite(out[n, i]):
            return TAU, t_x, t_y, t_z, t_k, t_m, t_n
    return OK, t_x, t_y, t_z, t_k, t_m, t_n
