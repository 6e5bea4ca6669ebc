"""numba kernels: the analytic engine's RK4 step and the fsmc / hybrid / pd laws.

Each kernel mirrors its pure-numpy reference operation by operation, in the same
order, so that the two paths agree to rounding (the model: ``dynamics.py`` and
``engines/analytic.py``; the laws: ``controllers/sliding.py``, ``pd.py``, ``base.py``;
the references: ``reference.py``). Vectors are passed as scalars (x, y) to avoid
small-array allocations in the loop.

Everything lives in this one module on purpose: numba's on-disk cache (``cache=True``)
is invalidated only by edits to the file that defines a function, so callees and the
array layout (the index constants below, compile-time globals) must sit beside the
loop that uses them. Every argument array has one fixed type (float64 or int64,
C order), so each kernel has a single specialisation. Helpers are inlined into the loop
(``inline="always"``): a call that passes arrays costs reference-count updates.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Vehicle array (plant or nominal): mass terms and damping (Table 1).
M_U, M_V, M_R, DL_U, DL_V, DL_R, DQ_U, DQ_V, DQ_R = range(9)
VEHICLE_SIZE = 9
# Float gains and scenario constants.
(G_DT, G_ALPHA, G_MU, G_KS_X, G_KS_Y, G_K1_X, G_K1_Y, G_K2_X, G_K2_Y, G_K3_X, G_K3_Y,
 G_YAW_KP, G_YAW_KD, G_PHI, G_SAT_X, G_SAT_Y, G_SAT_N, G_H_MU, G_SCALE1, G_SCALE2,
 G_HYBRID, G_POS_LIM, G_VEL_LIM) = range(23)
GAINS_SIZE = 23
# Integer options and codes.
O_LAW, O_SURFACE, O_EQUIV, O_YAW, O_SWITCH, O_SATURATE, O_REF, O_HEAD1, O_HEAD2 = range(9)
OPTIONS_SIZE = 9
LAW_PD, LAW_SLIDING = 0, 1
SURFACE_RL, SURFACE_CAPUTO = 0, 1
EQ_DISCRETE, EQ_CONTINUOUS, EQ_PAPER = 0, 1, 2
YAW_FREE, YAW_HOLD = 0, 1
SWITCH_SIGN, SWITCH_SAT = 0, 1
REF_SINE, REF_CIRCLE = 0, 1
# Controller memory: previous D^mu e (continuous form) and the Caputo offset.
# MEM_PEND_*: the discrete law's sum for sample n+1, reused by the next push (unchanged
# in between: block updates at count n+1 only touch outputs >= n+2).
(MEM_DPREV_X, MEM_DPREV_Y, MEM_E0_X, MEM_E0_Y, MEM_ED0_X, MEM_ED0_Y, MEM_HAS_OFFSET,
 MEM_PEND_N, MEM_PEND_X, MEM_PEND_Y) = range(10)
MEMORY_SIZE = 10
# Loop status codes.
STATUS_OK, STATUS_STATE, STATUS_TAU = 0, 1, 2
SAT_UNIT = 1.0  # sat(z) = clip(z, -1, 1)


# --- plant (Eqs. 1-2, RK4) ---------------------------------------------------------
@njit(cache=True, inline="always")
def body_acceleration(P, u, v, r, fX, fY, fN):
    """nu_dot = M^-1 (-C nu - D nu + f), body frame (``dynamics.body_acceleration``)."""
    m_u, m_v, m_r = P[M_U], P[M_V], P[M_R]
    d_u = P[DL_U] + P[DQ_U] * abs(u)
    d_v = P[DL_V] + P[DQ_V] * abs(v)
    d_r = P[DL_R] + P[DQ_R] * abs(r)
    return ((m_v * v * r - d_u * u + fX) / m_u, (-m_u * u * r - d_v * v + fY) / m_v,
            ((m_u - m_v) * u * v - d_r * r + fN) / m_r)


@njit(cache=True, inline="always")
def _derivative(P, y, fX, fY, fN, out):
    c, s = math.cos(y[2]), math.sin(y[2])
    u, v, r = y[3], y[4], y[5]
    out[0], out[1], out[2] = c * u - s * v, s * u + c * v, r
    out[3], out[4], out[5] = body_acceleration(P, u, v, r, fX, fY, fN)


@njit(cache=True, inline="always")
def rk4_step(P, x, fX, fY, fN, h, k, y):
    """One classical RK4 step of ``x = (eta, nu)`` in place, ``f`` held (``rk4_step``).

    ``k`` (4, 6) and ``y`` (6,) are scratch arrays.
    """
    half = 0.5 * h
    _derivative(P, x, fX, fY, fN, k[0])
    for stage, step in ((1, half), (2, half), (3, h)):
        for i in range(6):
            y[i] = x[i] + step * k[stage - 1, i]
        _derivative(P, y, fX, fY, fN, k[stage])
    sixth = h / 6.0
    for i in range(6):
        x[i] = x[i] + sixth * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])


@njit(cache=True, inline="always")
def earth_a0(P, psi, u, v, r):
    """(x, y) of ``a0 = R_dot nu + R M^-1 (-C nu - D nu)`` (Eqs. 5-7, the tau-free part)."""
    c, s = math.cos(psi), math.sin(psi)
    du, dv, _ = body_acceleration(P, u, v, r, 0.0, 0.0, 0.0)
    return (r * -s * u + r * -c * v) + (c * du - s * dv), (r * c * u + r * -s * v) + (
        s * du + c * dv)


# --- reference (Section 6) -------------------------------------------------------------
@njit(cache=True, inline="always")
def reference_xy(kind, RP, t):
    """(x, y) of eta_d, eta_d_dot, eta_d_ddot at t (``SineReference`` / ``CircleReference``)."""
    if kind == REF_SINE:
        ax, ay, w = RP[0], RP[1], RP[2]
        s, c = math.sin(w * t), math.cos(w * t)
        return ax * s, ay * s, ax * (w * c), ay * (w * c), ax * (-w * w * s), ay * (-w * w * s)
    R, w, cx, cy = RP[0], RP[1], RP[2], RP[3]
    s, c = math.sin(w * t), math.cos(w * t)
    return (cx + R * c, cy + R * s, -R * w * s, R * w * c, -R * w * w * c, -R * w * w * s)


# --- Grünwald–Letnikov (fractional/fast.py layout) -------------------------------------
@njit(cache=True, inline="always")
def gl_pending(xs, acc, w, head, n):
    """``sum_{j>=1} w_j x_{n-j}``: accumulator column n plus the head summed in four
    chains, lag j in chain (j-1) mod 4 (``FastGL.pending_sum``); samples in columns."""
    k = min(n, head)
    a0 = a1 = a2 = a3 = b0 = b1 = b2 = b3 = 0.0  # chains of x (a) and y (b)
    j = 1
    while j + 3 <= k:
        a0 += w[j] * xs[0, n - j]
        b0 += w[j] * xs[1, n - j]
        a1 += w[j + 1] * xs[0, n - j - 1]
        b1 += w[j + 1] * xs[1, n - j - 1]
        a2 += w[j + 2] * xs[0, n - j - 2]
        b2 += w[j + 2] * xs[1, n - j - 2]
        a3 += w[j + 3] * xs[0, n - j - 3]
        b3 += w[j + 3] * xs[1, n - j - 3]
        j += 4
    if j <= k:
        a0 += w[j] * xs[0, n - j]
        b0 += w[j] * xs[1, n - j]
    if j + 1 <= k:
        a1 += w[j + 1] * xs[0, n - j - 1]
        b1 += w[j + 1] * xs[1, n - j - 1]
    if j + 2 <= k:
        a2 += w[j + 2] * xs[0, n - j - 2]
        b2 += w[j + 2] * xs[1, n - j - 2]
    return acc[0, n] + ((a0 + a1) + (a2 + a3)), acc[1, n] + ((b0 + b1) + (b2 + b3))


@njit(cache=True, inline="always")
def gl_push(xs, acc, w, head, scale, n, gx, gy, mem):
    """Store sample n = (gx, gy) and return D^mu at it (``FastGL.push``).

    ``mem`` holds a pending sum cached for sample n (``MEM_PEND_*``) or is empty.
    """
    if mem.shape[0] > MEM_PEND_Y and mem[MEM_PEND_N] == n:
        px, py = mem[MEM_PEND_X], mem[MEM_PEND_Y]
    else:
        px, py = gl_pending(xs, acc, w, head, n)
    xs[0, n] = gx
    xs[1, n] = gy
    return (gx + px) * scale, (gy + py) * scale


# --- control laws (Eqs. 11-23) --------------------------------------------------------
@njit(cache=True, inline="always")
def _sign(z):
    return 1.0 if z > 0.0 else (-1.0 if z < 0.0 else (0.0 if z == 0.0 else z))


@njit(cache=True, inline="always")
def _clip(z, limit):
    return limit if z > limit else (-limit if z < -limit else z)


@njit(cache=True, inline="always")
def hybrid_force(G, ex, ey, edx, edy):
    """``u_h = K1 e + K2 e_dot + K3 sign(e)|e|^(1/2)`` (Eq. 23), earth frame [N]."""
    hx = G[G_K1_X] * ex + G[G_K2_X] * edx + G[G_K3_X] * _sign(ex) * math.sqrt(abs(ex))
    hy = G[G_K1_Y] * ey + G[G_K2_Y] * edy + G[G_K3_Y] * _sign(ey) * math.sqrt(abs(ey))
    return hx, hy


@njit(cache=True, inline="always")
def switching_force(G, opts, sx, sy):
    """``K_s sw(s)`` with sw = sign or sat(s / phi), earth frame [N]."""
    if opts[O_SWITCH] == SWITCH_SAT:
        phi = G[G_PHI]
        return G[G_KS_X] * _clip(sx / phi, SAT_UNIT), G[G_KS_Y] * _clip(sy / phi, SAT_UNIT)
    return G[G_KS_X] * _sign(sx), G[G_KS_Y] * _sign(sy)


@njit(cache=True, inline="always")
def _offset(mem, t):
    """Caputo offset e(0) + t e_dot(0) (zero for the RL surface)."""
    if mem[MEM_HAS_OFFSET] == 0.0:
        return 0.0, 0.0
    return mem[MEM_E0_X] + t * mem[MEM_ED0_X], mem[MEM_E0_Y] + t * mem[MEM_ED0_Y]


@njit(cache=True, inline="always")
def _a_discrete(n, t, x, vx, vy, sx, sy, G, opts, RP, mem, xs1, acc1, w1):
    """A making the one-step prediction s_{n+1} = s_n (``FSMCController._a_discrete``)."""
    h = G[G_DT]
    ah = G[G_ALPHA] * G[G_H_MU]
    pdx, pdy, vdx, vdy, _, _ = reference_xy(opts[O_REF], RP, t + h)
    Hx, Hy = gl_pending(xs1, acc1, w1, opts[O_HEAD1], n + 1)
    mem[MEM_PEND_N], mem[MEM_PEND_X], mem[MEM_PEND_Y] = n + 1, Hx, Hy
    ox, oy = _offset(mem, t + h)
    gfx = pdx - ox - x[0] - h * vx
    gfy = pdy - oy - x[1] - h * vy
    den = h + ah * h * h
    return (vdx - vx + ah * (gfx + Hx) - sx) / den, (vdy - vy + ah * (gfy + Hy) - sy) / den


@njit(cache=True, inline="always")
def sliding_tau(n, t, x, Pn, G, opts, RP, mem, xs1, acc1, w1, xs2, acc2, w2):
    """(tau_X, tau_Y) of the FSMC / hybrid law (``FSMCController.control``), body frame."""
    psi, u, v, r = x[2], x[3], x[4], x[5]
    alpha = G[G_ALPHA]
    pdx, pdy, vdx, vdy, adx, ady = reference_xy(opts[O_REF], RP, t)
    a0x, a0y = earth_a0(Pn, psi, u, v, r)
    c, s = math.cos(psi), math.sin(psi)
    vx, vy = c * u - s * v, s * u + c * v
    ex, ey = pdx - x[0], pdy - x[1]
    edx, edy = vdx - vx, vdy - vy
    if opts[O_SURFACE] == SURFACE_CAPUTO and n == 0:
        mem[MEM_E0_X], mem[MEM_E0_Y], mem[MEM_ED0_X], mem[MEM_ED0_Y] = ex, ey, edx, edy
        mem[MEM_HAS_OFFSET] = 1.0
    ox, oy = _offset(mem, t)
    gx, gy = ex - ox, ey - oy
    Dx, Dy = gl_push(xs1, acc1, w1, opts[O_HEAD1], G[G_SCALE1], n, gx, gy, mem)
    sx, sy = edx + alpha * Dx, edy + alpha * Dy
    equivalent = opts[O_EQUIV]
    if equivalent == EQ_DISCRETE:
        Ax, Ay = _a_discrete(n, t, x, vx, vy, sx, sy, G, opts, RP, mem, xs1, acc1, w1)
    elif equivalent == EQ_CONTINUOUS:  # A = a_d + alpha D^(mu+1) e, backward difference
        h = G[G_DT]
        Ax = adx + alpha * ((Dx - mem[MEM_DPREV_X]) / h)
        Ay = ady + alpha * ((Dy - mem[MEM_DPREV_Y]) / h)
        mem[MEM_DPREV_X], mem[MEM_DPREV_Y] = Dx, Dy
    else:  # EQ_PAPER, Eq. 13 as printed: A = a_d + alpha mu D^(mu-1) e
        Px, Py = gl_push(xs2, acc2, w2, opts[O_HEAD2], G[G_SCALE2], n, gx, gy, mem[:0])
        am = alpha * G[G_MU]
        Ax, Ay = adx + am * Px, ady + am * Py
    fx, fy = switching_force(G, opts, sx, sy)
    weight = G[G_HYBRID]
    if weight != 0.0:
        hx, hy = hybrid_force(G, ex, ey, edx, edy)
        fx, fy = fx + weight * hx, fy + weight * hy
    qx, qy = Ax - a0x, Ay - a0y
    return (Pn[M_U] * (c * qx + s * qy) + (c * fx + s * fy),
            Pn[M_V] * (-s * qx + c * qy) + (-s * fx + c * fy))


@njit(cache=True, inline="always")
def pd_tau(t, x, G, opts, RP):
    """(tau_X, tau_Y) = R2^T u_h(e, e_dot) (``PDController.control``), body frame."""
    pdx, pdy, vdx, vdy, _, _ = reference_xy(opts[O_REF], RP, t)
    c, s = math.cos(x[2]), math.sin(x[2])
    ex, ey = pdx - x[0], pdy - x[1]
    edx = vdx - (c * x[3] - s * x[4])
    edy = vdy - (s * x[3] + c * x[4])
    hx, hy = hybrid_force(G, ex, ey, edx, edy)
    return c * hx + s * hy, -s * hx + c * hy


@njit(cache=True, inline="always")
def yaw_and_limits(G, opts, x, tX, tY):
    """tau_N from the yaw mode, then the optional saturation (``Controller.__call__``)."""
    tN = 0.0
    if opts[O_YAW] == YAW_HOLD:
        wrapped = (x[2] + math.pi) % (2.0 * math.pi) - math.pi
        tN = -G[G_YAW_KP] * wrapped - G[G_YAW_KD] * x[5]
    if opts[O_SATURATE] != 0:
        tX, tY, tN = _clip(tX, G[G_SAT_X]), _clip(tY, G[G_SAT_Y]), _clip(tN, G[G_SAT_N])
    return tX, tY, tN


# --- the loop (simulate._run_loop) ------------------------------------------------------
@njit(cache=True, inline="always")
def _state_ok(x, pos_lim, vel_lim):
    """``check_state``'s test: |x|, |y| <= pos_lim, psi not NaN, |nu_i| <= vel_lim."""
    return (abs(x[0]) <= pos_lim and abs(x[1]) <= pos_lim and abs(x[2]) <= math.inf
            and abs(x[3]) <= vel_lim and abs(x[4]) <= vel_lim and abs(x[5]) <= vel_lim)


@njit(cache=True)
def run_steps(n0, n1, t, E, eta, nu, tau, x, mem, P, Pn, G, opts, RP,
              xs1, acc1, w1, xs2, acc2, w2):
    """Steps n0 .. n1-1 of the closed loop: record, check, control, RK4 (in place).

    Returns ``(status, n)``: ``STATUS_OK`` and n1, or the failing check and its step
    (the offending state or tau is recorded in row n for the caller's error).
    """
    k = np.empty((4, 6))
    y = np.empty(6)
    n_steps = t.shape[0] - 1
    for n in range(n0, n1):
        for i in range(3):
            eta[n, i] = x[i]
            nu[n, i] = x[3 + i]
        if not _state_ok(x, G[G_POS_LIM], G[G_VEL_LIM]):
            return STATUS_STATE, n
        if opts[O_LAW] == LAW_PD:
            tX, tY = pd_tau(t[n], x, G, opts, RP)
        else:
            tX, tY = sliding_tau(n, t[n], x, Pn, G, opts, RP, mem, xs1, acc1, w1, xs2, acc2, w2)
        tX, tY, tN = yaw_and_limits(G, opts, x, tX, tY)
        tau[n, 0], tau[n, 1], tau[n, 2] = tX, tY, tN
        if not (math.isfinite(tX) and math.isfinite(tY) and math.isfinite(tN)):
            return STATUS_TAU, n
        if n < n_steps:
            rk4_step(P, x, tX + E[n, 0], tY + E[n, 1], tN + E[n, 2], G[G_DT], k, y)
    return STATUS_OK, n1
