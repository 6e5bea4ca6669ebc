"""MuJoCo's fluid model: it runs, it omits the acceleration part of added mass, and the
least-squares calibration moves its damping toward Table 1."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from auv_mujoco import AUVParams, ConfigError, simulate
from auv_mujoco.engines import AnalyticEngine, MujocoEngine
from auv_mujoco.mujoco import FLUID, FluidHull
from auv_mujoco.studies.calibration import CalibrationSettings, calibrate, hull_residual
from auv_mujoco.studies.fluid import (
    apparent_inertia,
    decelerating_force,
    fluid_drag,
    rms,
    table1_drag,
)

P = AUVParams()
DT = 1e-3


def test_fluid_mode_runs_closed_loop():
    r = simulate("hybrid", "mujoco", duration=1.0, hydrodynamics="fluid")
    assert np.all(np.isfinite(r.eta)) and np.abs(r.error[:, :2]).max() < 0.05
    assert r.metadata["engine_info"]["hydrodynamics"] == "fluid"


def test_fluid_mode_sets_medium_and_rigid_body():
    e = MujocoEngine(P, DT, hydrodynamics="fluid")
    m = e.model
    assert (m.opt.density, m.opt.viscosity) == (FLUID.density, FLUID.viscosity) == (1000.0,
                                                                                     0.0009)
    assert m.geom_fluid[e.ids.hull, 0] == 1.0  # fluidshape="ellipsoid"
    np.testing.assert_array_equal(m.dof_armature[list(e.ids.dof)], 0.0)
    np.testing.assert_array_equal(m.dof_damping[list(e.ids.dof)], 0.0)
    np.testing.assert_array_equal(m.actuator_gear[list(e.ids.actuators)][:, [0, 1, 5]],
                                  np.eye(3))


def test_apparent_sway_mass_is_the_rigid_mass_in_fluid_mode():
    """MuJoCo omits -rho V_m v_dot: a force step sees only m (and I_z in yaw)."""
    e = MujocoEngine(P, DT, hydrodynamics="fluid")
    assert apparent_inertia(e, 1) == pytest.approx(P.mass, rel=1e-12)
    assert apparent_inertia(e, 0) == pytest.approx(P.mass, rel=1e-12)
    assert apparent_inertia(e, 2) == pytest.approx(P.inertia_z, rel=1e-12)
    # ... although the compiler did give the hull a sway virtual mass (velocity terms)
    assert FLUID.density * e.model.geom_fluid[e.ids.hull, 7] > 100.0


def test_apparent_inertia_in_table1_mode_is_M():
    e = MujocoEngine(P, DT, hydrodynamics="table1")
    got = [apparent_inertia(e, axis) for axis in range(3)]
    np.testing.assert_allclose(got, [P.m_u, P.m_v, P.m_r], rtol=1e-12)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_drag_measurements_agree(axis):
    fluid = MujocoEngine(P, DT, hydrodynamics="fluid")
    table1 = MujocoEngine(P, DT, hydrodynamics="table1")
    for speed in (0.1, 1.0):
        direct = fluid_drag(fluid.model, fluid.data, fluid.ids.dof, axis, [speed])[0]
        via_qacc = decelerating_force(fluid, axis, speed, apparent_inertia(fluid, axis))
        assert via_qacc == pytest.approx(direct, rel=1e-9)
        m_i = apparent_inertia(table1, axis)
        assert decelerating_force(table1, axis, speed, m_i) == pytest.approx(
            table1_drag(P, axis, speed), rel=1e-12)
    assert table1_drag(P, axis, -0.5) == -table1_drag(P, axis, 0.5)


def test_calibration_lowers_the_damping_residual():
    cal = calibrate(settings=CalibrationSettings(max_iterations=12))
    assert cal.residual < 0.7 * cal.residual_initial
    assert cal.residual == pytest.approx(rms(hull_residual(cal.hull)), rel=1e-9)
    assert cal.hull.fluidcoef[3:] == cal.initial.fluidcoef[3:]  # lift: not identifiable


def test_fluid_hull_option_recompiles_the_hull():
    hull = FluidHull(semi_axes=(0.8, 0.3, 0.2), fluidcoef=(0.4, 0.1, 1.0, 1.0, 1.0))
    e = MujocoEngine(P, DT, hydrodynamics="fluid", fluid_hull=hull)
    default = MujocoEngine(P, DT, hydrodynamics="fluid")
    np.testing.assert_allclose(e.model.geom_size[e.ids.hull], hull.semi_axes)
    np.testing.assert_allclose(e.model.geom_fluid[e.ids.hull, 1:6], hull.fluidcoef)
    # the compiler recomputed the virtual mass from the new shape
    assert e.model.geom_fluid[e.ids.hull, 7] != default.model.geom_fluid[default.ids.hull, 7]
    assert e.metadata()["fluid_hull"]["semi_axes"] == [0.8, 0.3, 0.2]


def test_fluid_hull_is_validated():
    with pytest.raises(ConfigError, match=r"FluidHull.semi_axes\[1\]"):
        FluidHull(semi_axes=(0.8, -0.3, 0.2))
    with pytest.raises(ConfigError, match="fluid_hull"):
        MujocoEngine(P, DT, hydrodynamics="fluid", fluid_hull=(0.8, 0.3, 0.2))


def test_fluid_forces_vanish_at_rest():
    e = MujocoEngine(P, DT, hydrodynamics="fluid")
    e.reset(np.zeros(3), np.zeros(3))
    mujoco.mj_forward(e.model, e.data)
    np.testing.assert_array_equal(e.data.qfrc_fluid, 0.0)


def test_fluid_mode_without_medium_is_the_analytic_rigid_body():
    """With density = viscosity = 0 the fluid mode is the bare rigid body (m, I_z), with
    tau and E entering unscaled: it must match the analytic model with zero hydrodynamics."""
    zero = {name: 0.0 for name in ("X_u", "Y_v", "N_r", "X_udot", "Y_vdot", "N_rdot",
                                   "X_uu", "Y_vv", "N_rr")}
    rigid = AUVParams(**zero)
    mj = MujocoEngine(P, DT, hydrodynamics="fluid")
    mj.model.opt.density = mj.model.opt.viscosity = 0.0
    an = AnalyticEngine(rigid, DT)
    eta0, nu0 = np.array([0.3, -0.1, 0.5]), np.array([0.4, 0.2, 0.3])
    mj.reset(eta0, nu0)
    an.reset(eta0, nu0)
    rng = np.random.default_rng(1)
    for _ in range(2000):
        tau, E = rng.normal(0, 20, 3), rng.normal(0, 1, 3)
        mj.step(tau, E)
        an.step(tau, E)
    np.testing.assert_allclose(np.concatenate(mj.state()), np.concatenate(an.state()),
                               rtol=0, atol=1e-12)
