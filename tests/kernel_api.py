"""The laws of ``auv_mujoco.laws`` behind a positional, array-based calling convention
(float gains ``G`` and integer options indexed by ``G_<NAME>`` / ``O_<NAME>``), for the
oracle tests that state hand values that way. Each function builds the named records
and calls the one law; nothing here computes a law itself."""

import numpy as np

from auv_mujoco.laws import control, gl, options
from auv_mujoco.laws import planar as vehicle
from auv_mujoco.laws.records import GLArrays, LawParams, PathParams, Vehicle
from auv_mujoco.laws.reference import reference_xy as _reference_xy

_G = ("DT", "ALPHA", "MU", "KS_X", "KS_Y", "K1_X", "K1_Y", "K2_X", "K2_Y", "K3_X", "K3_Y",
      "YAW_KP", "YAW_KD", "PHI", "SAT_X", "SAT_Y", "SAT_N", "H_MU")
_O = ("LAW", "SURFACE", "EQUIV", "YAW", "SWITCH", "SATURATE", "REF")
(G_DT, G_ALPHA, G_MU, G_KS_X, G_KS_Y, G_K1_X, G_K1_Y, G_K2_X, G_K2_Y, G_K3_X, G_K3_Y,
 G_YAW_KP, G_YAW_KD, G_PHI, G_SAT_X, G_SAT_Y, G_SAT_N, G_H_MU) = range(len(_G))
O_LAW, O_SURFACE, O_EQUIV, O_YAW, O_SWITCH, O_SATURATE, O_REF = range(len(_O))
GAINS_SIZE, OPTIONS_SIZE = len(_G), len(_O)
YAW_FREE, YAW_HOLD = options.code(options.YAW_MODES, "free"), options.HOLD
SWITCH_SIGN, SWITCH_SAT = options.code(options.SWITCHING, "sign"), options.SAT
REF_SINE, REF_CIRCLE = options.SINE, options.code(options.REFERENCE_KINDS, "circle")
MEMORY_SIZE = 3
MEM_PEND_N, MEM_PEND_X, MEM_PEND_Y = range(3)

_sign, _clip = control.sign, control.clip


def _law(G, opts=None):
    o = np.zeros(OPTIONS_SIZE, dtype=np.int64) if opts is None else opts
    g = {name: float(G[i]) for i, name in enumerate(_G)}
    return LawParams(
        g["DT"], g["ALPHA"], g["MU"], g["H_MU"], g["KS_X"], g["KS_Y"], g["K1_X"], g["K1_Y"],
        g["K2_X"], g["K2_Y"], g["K3_X"], g["K3_Y"], g["PHI"], 0.0, g["YAW_KP"], g["YAW_KD"],
        g["SAT_X"], g["SAT_Y"], g["SAT_N"], int(o[O_LAW]), int(o[O_SURFACE]),
        int(o[O_EQUIV]), int(o[O_YAW]), int(o[O_SWITCH]), int(o[O_SATURATE]),
        0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # the 6-DOF attitude regulator: unused here


def _path(kind, RP):
    if kind == REF_SINE:
        return PathParams(kind, RP[0], RP[1], RP[2], 0.0, 0.0, 0.0)
    return PathParams(kind, 0.0, 0.0, RP[1], RP[0], RP[2], RP[3])


def _vehicle(P):
    return Vehicle(*map(float, P))


def hybrid_force(G, ex, ey, edx, edy):
    return control.hybrid_force(_law(G), ex, ey, edx, edy)


def switching_force(G, opts, sx, sy):
    return control.switching_force(_law(G, opts), sx, sy)


def yaw_and_limits(G, opts, x, t_x, t_y):
    return control.yaw_and_limits(_law(G, opts), x[2], x[5], t_x, t_y)


def pd_tau(t, x, G, opts, RP):
    return control.pd_tau(x, _law(G, opts), _reference_xy(_path(opts[O_REF], RP), t))


def reference_xy(kind, RP, t):
    return _reference_xy(_path(kind, RP), t)


def body_acceleration(P, u, v, r, f_x, f_y, f_n):
    return vehicle.body_acceleration(_vehicle(P), u, v, r, f_x, f_y, f_n)


def earth_a0(P, psi, u, v, r):
    return vehicle.earth_a0(_vehicle(P), psi, u, v, r)


def rk4_step(P, x, f_x, f_y, f_n, h, k, y):
    vehicle.rk4_step(_vehicle(P), x, f_x, f_y, f_n, h, k, y)


def gl_pending(xs, acc, w, head, n):
    return gl.gl_pending(GLArrays(xs, acc, w, head, 1.0), n)


def gl_push(xs, acc, w, head, scale, n, gx, gy, mem):
    """The compiled sliding law's push: a pending sum kept for sample n is reused."""
    op = GLArrays(xs, acc, w, head, scale)
    if mem.shape[0] > MEM_PEND_Y and mem[MEM_PEND_N] == n:
        px, py = mem[MEM_PEND_X], mem[MEM_PEND_Y]
    else:
        px, py = gl.gl_pending(op, n)
    return gl.gl_push(op, n, gx, gy, px, py)


def vehicle_array(params):
    return np.array([params.m_u, params.m_v, params.m_r, *params.linear_damping,
                     *params.quadratic_damping], dtype=float)

