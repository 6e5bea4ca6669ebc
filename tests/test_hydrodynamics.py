"""MuJoCo's applied hydrodynamic terms against hand values, on the numpy function and on
the compiled ``mjcb_passive`` read back after an ``mj_forward`` with known qpos/qvel."""

import math

import mujoco
import numpy as np
import pytest

from auv_mujoco import AUVParams
from auv_mujoco.dynamics import earth_acceleration_split
from auv_mujoco.engines import make_engine
from auv_mujoco.errors import ConfigError
from auv_mujoco.mujoco import capi
from auv_mujoco.mujoco.hydrodynamics import (
    COEF_NAMES,
    DISTURBANCE,
    FluidHull,
    applied_force,
    table1_split,
)

P = AUVParams()
S_V = 215.0 / 265.0  # sway scale m_ref / m_v (m_ref = min(m_u, m_v) = m_u)
# Table 1 split by hand (models/README.md): k_xvr = s_u m_v - m_ref = 265 - 215,
# k_yur = m_ref - s_v m_u, k_uv = m_u - m_v; linear damping 70 (surge) is native on both
# slides (b = min(70, 100 s_v) = 70), the rest of sway's 100 s_v is applied.
TABLE1 = np.array([50.0, 215.0 - S_V * 215.0, -50.0, 0.0, 100.0 * S_V - 70.0, 100.0,
                   200.0 * S_V, 1.0, S_V, 0.0, 0.0, 0.0])
# simple coefficients to check each term of applied_force separately
COEF = np.array([2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 0.5, 0.25, 4.0, 8.0, 9.0])


def test_table1_split_hand_values():
    split = table1_split(P)
    np.testing.assert_allclose(split.coefficients, TABLE1, rtol=1e-14, atol=1e-13)
    assert split.m_ref == 215.0 and split.armature_xy == 30.0
    assert split.armature_yaw == 30.0 and split.damping_xy == 70.0
    assert split.damping_yaw == (50.0, 100.0)
    assert split.gear == pytest.approx((1.0, S_V), rel=1e-15)
    # a vehicle heavier in surge than in sway: m_ref is m_v, the surge axis is scaled
    heavy = table1_split(AUVParams(X_udot=-120.0))  # m_u = 305, m_v = 265
    s_u = 265.0 / 305.0
    assert heavy.m_ref == 265.0 and heavy.gear == pytest.approx((s_u, 1.0), rel=1e-15)
    b = min(70.0 * s_u, 100.0)
    np.testing.assert_allclose(heavy.coefficients[:9],
                               [s_u * 265 - 265, 265 - 305.0, 40.0, 70 * s_u - b, 100 - b,
                                100 * s_u, 200.0, s_u, 1.0], rtol=1e-14, atol=1e-12)


def _by_hand(coef, psi, w_x, w_y, r):
    """Body-frame terms of the module docstring, rotated by R2(psi)."""
    k_xvr, k_yur, k_uv, lin_x, lin_y, quad_x, quad_y, s_u, s_v, e_x, e_y, e_n = coef
    R2 = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    u, v = R2.T @ [w_x, w_y]
    f = np.array([k_xvr * v * r - lin_x * u - quad_x * abs(u) * u + s_u * e_x,
                  k_yur * u * r - lin_y * v - quad_y * abs(v) * v + s_v * e_y])
    return (*(R2 @ f), k_uv * u * v + e_n)


def test_applied_force_hand_values():
    # psi = 0: u = 0.3, v = -0.2, r = 0.4
    # F_X = 2 (-0.2)(0.4) - 7 (0.3) - 13 (0.3)(0.3) + 0.5 (4) = -0.16 - 2.1 - 1.17 + 2
    # F_Y = 3 (0.3)(0.4) - 11 (-0.2) - 17 (0.2)(-0.2) + 0.25 (8) = 0.36 + 2.2 + 0.68 + 2
    # F_N = 5 (0.3)(-0.2) + 9
    np.testing.assert_allclose(applied_force(COEF, 0.0, 0.3, -0.2, 0.4),
                               [-1.43, 5.24, 8.7], rtol=1e-14)
    # psi = pi/2: earth (0.3, -0.2) is body (u, v) = (-0.2, -0.3); F_X = -0.24 + 1.4 + 0.52 + 2
    # = 3.68, F_Y = -0.24 + 3.3 + 1.53 + 2 = 6.59; earth (-F_Y, F_X); F_N = 0.3 + 9
    np.testing.assert_allclose(applied_force(COEF, math.pi / 2, 0.3, -0.2, 0.4),
                               [-6.59, 3.68, 9.3], rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("psi, w", [(0.7, (0.3, -0.2, 0.4)), (-2.9, (-1.1, 0.6, -0.8)),
                                    (4.0, (0.0, 0.0, 1.0)), (1.0, (0.5, 0.5, 0.0))])
def test_applied_force_matches_formula(psi, w):
    for coef in (COEF, TABLE1, -COEF):
        np.testing.assert_allclose(applied_force(coef, psi, *w), _by_hand(coef, psi, *w),
                                   rtol=1e-13, atol=1e-14)


@pytest.mark.parametrize("psi, nu", [(0.0, (0.4, 0.0, 0.0)), (0.9, (0.5, -0.3, 0.2)),
                                     (-2.2, (-1.0, 0.7, -0.6))])
def test_table1_terms_reproduce_the_analytic_model(psi, nu):
    # with the applied terms, the whole MuJoCo table1 model accelerates as Eqs. 1-2:
    # m_ref R2 diag(s) (body terms) = R2 M2^-1 (Table 1 body forces), plus the frame term
    a0, _ = earth_acceleration_split(P, np.array([0.0, 0.0, psi]), np.array(nu))
    engine = make_engine("mujoco", P, 1e-3, passive="python")
    engine.reset((0.0, 0.0, psi), nu)
    engine.forward()
    np.testing.assert_allclose(engine.data.qacc, a0, rtol=1e-10, atol=1e-12)


def _forces_read_back(kind, psi, w, coef):
    """qfrc_passive added by the callback in an mj_forward at qpos = (1, 2, psi), qvel = w."""
    engine = make_engine("mujoco", P, 1e-3, passive=kind)
    model, data, forces = engine.model, engine.data, engine.forces
    forces.coefficients[:] = coef
    data.qpos[list(engine.ids.qpos)] = (1.0, 2.0, psi)
    data.qvel[list(engine.ids.dof)] = w
    assert mujoco.get_mjcb_passive() is None
    mujoco.mj_forward(model, data)  # no callback: MuJoCo's native passive forces only
    native = data.qfrc_passive[list(engine.ids.dof)].copy()
    forces.forward(model)
    assert mujoco.get_mjcb_passive() is None  # restored
    return data.qfrc_passive[list(engine.ids.dof)] - native


@pytest.mark.parametrize("kind", ["python", "compiled"])
def test_callback_applies_the_terms(kind):
    if kind == "compiled":
        pytest.importorskip("numba", reason="the compiled callback needs numba")
    got = _forces_read_back(kind, math.pi / 2, (0.3, -0.2, 0.4), COEF)
    np.testing.assert_allclose(got, [-6.59, 3.68, 9.3], rtol=1e-13, atol=1e-14)
    for psi, w in ((0.7, (0.3, -0.2, 0.4)), (-2.9, (-1.1, 0.6, -0.8))):
        for coef in (COEF, TABLE1):
            np.testing.assert_allclose(_forces_read_back(kind, psi, w, coef),
                                       _by_hand(coef, psi, *w), rtol=1e-13, atol=1e-14)


def test_compiled_callback_leaves_other_data_alone():
    pytest.importorskip("numba", reason="the compiled callback needs numba")
    engine = make_engine("mujoco", P, 1e-3, passive="compiled")
    other = mujoco.MjData(engine.model)
    other.qvel[:3] = (0.3, -0.2, 0.4)
    engine.forces.coefficients[:] = COEF
    mujoco.mj_forward(engine.model, other)
    native = other.qfrc_passive.copy()
    with engine.forces.installed():
        mujoco.mj_forward(engine.model, other)
    np.testing.assert_array_equal(other.qfrc_passive, native)


def test_disturbance_slot_and_names():
    assert COEF_NAMES[DISTURBANCE] == ("E_X", "E_Y", "E_N")
    assert len(COEF_NAMES) == 12
    engine = make_engine("mujoco", P, 1e-3, passive="python")
    engine.forces.set_disturbance((1.0, 2.0, 3.0))
    np.testing.assert_array_equal(engine.forces.coefficients[DISTURBANCE], [1.0, 2.0, 3.0])


@pytest.mark.parametrize("mode, armature, damping, poly, gear_y", [
    ("table1", (30.0, 30.0, 30.0), (70.0, 70.0, 50.0), 100.0, S_V),
    ("fluid", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, 1.0),
])
def test_model_fields_of_each_mode(mode, armature, damping, poly, gear_y):
    engine = make_engine("mujoco", P, 1e-3, hydrodynamics=mode)
    model, ids = engine.model, engine.ids
    dofs = list(ids.dof)
    np.testing.assert_allclose(model.dof_armature[dofs], armature, rtol=1e-15)
    np.testing.assert_allclose(model.dof_damping[dofs], damping, rtol=1e-15)
    np.testing.assert_allclose(model.dof_dampingpoly[dofs], [[0, 0], [0, 0], [poly, 0]])
    gear_x = 1.0
    np.testing.assert_allclose(model.actuator_gear[list(ids.actuators)],
                               [[gear_x, 0, 0, 0, 0, 0], [0, gear_y, 0, 0, 0, 0],
                                [0, 0, 0, 0, 0, 1]], rtol=1e-15)
    assert model.body_mass[ids.body] == 185.0 and model.body_inertia[ids.body, 2] == 50.0
    assert tuple(model.opt.gravity) == (0.0, 0.0, 0.0)
    fluid = mode == "fluid"
    assert (model.opt.density, model.opt.viscosity) == ((1000.0, 0.0009) if fluid else (0, 0))


def test_actuators_accelerate_as_the_analytic_model():
    # tau through the actuators (gear s_v on sway) gives eta_ddot = a0 + R M^-1 tau
    psi, nu, tau = 0.6, np.array([0.3, -0.2, 0.1]), np.array([40.0, -25.0, 6.0])
    a0, Q = earth_acceleration_split(P, np.array([0.0, 0.0, psi]), nu)
    engine = make_engine("mujoco", P, 1e-3)
    engine.reset((0.0, 0.0, psi), nu)
    engine.apply(tau, (0.0, 0.0, 0.0))
    engine.forward()
    np.testing.assert_allclose(engine.data.qacc, a0 + Q @ tau, rtol=1e-10, atol=1e-12)
    engine.apply((0.0, 0.0, 0.0), tau)  # the same as a disturbance E
    engine.forward()
    np.testing.assert_allclose(engine.data.qacc, a0 + Q @ tau, rtol=1e-10, atol=1e-12)


def test_fluid_mode_is_a_bare_rigid_body_at_rest():
    engine = make_engine("mujoco", P, 1e-3, hydrodynamics="fluid")
    engine.reset((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    engine.apply((37.0, -18.5, 5.0), (0.0, 0.0, 0.0))
    engine.forward()
    np.testing.assert_allclose(engine.data.qacc, [37.0 / 185.0, -18.5 / 185.0, 5.0 / 50.0],
                               rtol=1e-10)


def test_fluid_hull_validation():
    hull = FluidHull(semi_axes=[1, 0.5, 0.5])
    assert hull.semi_axes == (1.0, 0.5, 0.5) and isinstance(hull.semi_axes, tuple)
    assert FluidHull().fluidcoef == (0.5, 0.25, 1.5, 1.0, 1.0)
    assert FluidHull(fluidcoef=(0, 0, 0, 0, 0)).fluidcoef == (0.0,) * 5
    for bad in (dict(semi_axes=(1.0, 0.0, 0.5)), dict(semi_axes=(1.0, -0.2, 0.5)),
                dict(semi_axes=(1.0, 0.5)), dict(fluidcoef=(0.5, -0.25, 1.5, 1.0, 1.0)),
                dict(fluidcoef=(0.5, 0.25, 1.5, 1.0))):
        with pytest.raises(ConfigError, match="FluidHull"):
            FluidHull(**bad)


def test_two_vehicles_at_once_each_get_their_own_terms():
    kinds = ("compiled", "python")
    engines = [make_engine("mujoco", P, 1e-3, passive=k) for k in kinds]
    states = [(0.7, (0.3, -0.2, 0.4)), (-2.9, (-1.1, 0.6, -0.8))]
    for engine, (psi, w) in zip(engines, states, strict=True):
        engine.forces.coefficients[:] = COEF
        engine.data.qpos[list(engine.ids.qpos)] = (1.0, 2.0, psi)
        engine.data.qvel[list(engine.ids.dof)] = w
    natives = []
    for engine in engines:
        mujoco.mj_forward(engine.model, engine.data)
        natives.append(engine.data.qfrc_passive[list(engine.ids.dof)].copy())
    with engines[0].forces.installed(), engines[1].forces.installed():
        assert capi.active_vehicles() == 2
        for engine, native, (psi, w) in zip(engines, natives, states, strict=True):
            mujoco.mj_forward(engine.model, engine.data)
            np.testing.assert_allclose(engine.data.qfrc_passive[list(engine.ids.dof)] - native,
                                       _by_hand(COEF, psi, *w), rtol=1e-13, atol=1e-14)
        with pytest.raises(RuntimeError, match="already stepping"):  # one row per mjData
            with capi.passive_hook(engines[0].forces.data_address, object(), (0,) * 8):
                pass
    assert capi.active_vehicles() == 0 and mujoco.get_mjcb_passive() is None


def test_warning_handler_is_installed_and_restored():
    # runs after engines have come and gone in this process: each must have ended its
    # capture, so a handler set now is the one replaced and then put back
    before = mujoco.get_mju_user_warning()

    def mine(text):
        pass

    mujoco.set_mju_user_warning(mine)
    try:
        with capi.warnings_captured():
            assert mujoco.get_mju_user_warning() is capi._on_warning
            with capi.warnings_captured():
                pass
            assert mujoco.get_mju_user_warning() is capi._on_warning  # counted, not removed
        assert mujoco.get_mju_user_warning() is mine
    finally:
        mujoco.set_mju_user_warning(before)
