"""The named records the laws take: numba-typed namedtuples (read-only) and the
controller's memory (a numpy record, mutable), with builders from the readable types."""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from auv_mujoco.laws.options import (
    ATTITUDE_MODES,
    EQUIVALENT_FORMS,
    REFERENCE_KINDS,
    SURFACES,
    SWITCHING,
    YAW_MODES,
    code,
)

__all__ = ["GLArrays", "LawParams", "Limits", "MEMORY_DTYPE", "PathParams", "Vehicle",
           "free_vehicle", "gl_arrays", "law_params", "limits", "new_memory", "path_params",
           "vehicle"]

# Mass terms m_u, m_v, m_r and the damping d_i = lin_i + quad_i |nu_i| (Table 1, Eq. 2).
Vehicle = namedtuple("Vehicle", "m_u m_v m_r lin_u lin_v lin_r quad_u quad_v quad_r")
# A reference path (Section 6): sine (amplitudes, omega) or circle (radius, omega, centre);
# in depth, helix (the sine's amplitudes and omega, depth, omega_z) or lawnmower (speed,
# leg_length, spacing, depth).
PathParams = namedtuple("PathParams", "kind amplitude_x amplitude_y omega radius center_x "
                        "center_y depth omega_z speed leg_length spacing",
                        defaults=(0.0,) * 5)  # a path in the plane needs no depth fields
# Gains (floats) and option codes (ints) of one law; see ControllerGains for the meaning.
LawParams = namedtuple("LawParams", [
    "dt", "alpha", "mu", "h_mu", "ks_x", "ks_y", "k1_x", "k1_y", "k2_x", "k2_y", "k3_x",
    "k3_y", "phi", "hybrid", "yaw_kp", "yaw_kd", "sat_x", "sat_y", "sat_n",
    "kind", "surface", "equivalent", "yaw", "switching", "saturate",
    "attitude", "depth_kp", "depth_kd", "roll_kp", "roll_kd", "pitch_kp", "pitch_kd"])
# The closed loop's state limits [m, m/s and rad/s].
Limits = namedtuple("Limits", "position velocity")
# A Grünwald–Letnikov operator's arrays (fractional.FastGL's layout) and constants.
GLArrays = namedtuple("GLArrays", "samples accumulator weights head scale")
# What a sliding law remembers: D^mu e at the previous step (continuous form), the
# Caputo offset (e(0), e_dot(0)) once set, and a pending sum kept for sample pending_n.
MEMORY_DTYPE = np.dtype([(name, np.float64) for name in (
    "d_prev_x", "d_prev_y", "e0_x", "e0_y", "ed0_x", "ed0_y", "has_offset",
    "pending_n", "pending_x", "pending_y")])


def vehicle(params) -> Vehicle:
    """The planar vehicle's plant record of an ``AUVParams`` (:mod:`.planar`)."""
    lin, quad = params.linear_damping, params.quadratic_damping
    return Vehicle(float(params.m_u), float(params.m_v), float(params.m_r),
                   *map(float, lin), *map(float, quad))


def free_vehicle(params, thrust_offset=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The free vehicle's plant record of an ``AUVParams``: the float vector of
    :data:`~.free.PARAM_NAMES`, the thrust line through ``thrust_offset`` [m]."""
    from auv_mujoco.laws.free import PARAM_NAMES

    added = (-params.X_udot, -params.Y_vdot, -params.Z_wdot,
             -params.K_pdot, -params.M_qdot, -params.N_rdot)
    rigid = (params.inertia_x, params.inertia_y, params.inertia_z)
    lin = (params.X_u, params.Y_v, params.Z_w, params.K_p, params.M_q, params.N_r)
    quad = (params.X_uu, params.Y_vv, params.Z_ww, params.K_pp, params.M_qq, params.N_rr)
    weight = params.mass * params.gravity
    values = {
        "mass": params.mass,
        **{f"m_{a}": (params.mass if i < 3 else rigid[i - 3]) + added[i]
           for i, a in enumerate("uvwpqr")},
        **{f"a_{a}": added[i] for i, a in enumerate("uvw")},
        "I_x": rigid[0], "I_y": rigid[1], "I_z": rigid[2],
        **{f"a_{a}": added[3 + i] for i, a in enumerate("pqr")},
        **{f"lin_{a}": -lin[i] for i, a in enumerate("uvwpqr")},
        **{f"quad_{a}": -quad[i] for i, a in enumerate("uvwpqr")},
        "weight": weight, "buoyancy": params.buoyancy_ratio * weight,
        "z_b": params.metacentric_height,
        "thrust_x": thrust_offset[0], "thrust_y": thrust_offset[1],
        "thrust_z": thrust_offset[2],
    }
    return np.array([float(values[name]) for name in PARAM_NAMES])


def path_params(kind: str, **values: float) -> PathParams:
    """The record of a reference of ``kind`` (unnamed values are 0)."""
    fields = {name: float(values.get(name, 0.0)) for name in PathParams._fields[1:]}
    return PathParams(code(REFERENCE_KINDS, kind), **fields)


def law_params(gains, dt: float, *, kind: int, hybrid: float) -> LawParams:
    """The record of a ``ControllerGains`` at step ``dt`` for law family ``kind``."""
    sat = (0.0, 0.0, 0.0) if gains.saturation is None else gains.saturation
    return LawParams(
        float(dt), float(gains.alpha), float(gains.mu), float(dt) ** (-gains.mu),
        *map(float, gains.K_s), *map(float, gains.K1), *map(float, gains.K2),
        *map(float, gains.K3), float(gains.boundary_layer), float(hybrid),
        float(gains.yaw_kp), float(gains.yaw_kd), *map(float, sat),
        int(kind), code(SURFACES, gains.surface), code(EQUIVALENT_FORMS, gains.equivalent),
        code(YAW_MODES, gains.yaw), code(SWITCHING, gains.switching),
        int(gains.saturation is not None), code(ATTITUDE_MODES, gains.attitude),
        *(float(getattr(gains, f"{axis}_{k}")) for axis in ("depth", "roll", "pitch")
          for k in ("kp", "kd")))


def limits(scenario) -> Limits:
    return Limits(float(scenario.position_limit), float(scenario.velocity_limit))


def gl_arrays(gl) -> GLArrays:
    """The arrays of a ``FastGL`` (valid until it regrows: reserve first)."""
    return GLArrays(gl.samples, gl.accumulator, gl.head_weights, int(gl.head),
                    float(gl.scale))


def new_memory():
    """A zeroed controller memory (a numpy record; no pending sum kept)."""
    memory = np.zeros(1, MEMORY_DTYPE).view(np.recarray)[0]
    memory.pending_n = -1.0
    return memory
