"""The MuJoCo engine: exact Table 1 against the analytic engine, interface, callbacks.

Default suite: the 60 s open loop (tolerance 1e-9) and 3 s closed loops for
FSMC and hybrid (tolerance 1e-6). The 100 s closed loops are ``@pytest.mark.slow``.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from auv_mujoco import AUVParams, ConfigError, DivergenceError, simulate
from auv_mujoco.engines import ENGINES, MujocoEngine
from auv_mujoco.engines.analytic import AnalyticEngine
from auv_mujoco.mujoco import capi
from auv_mujoco.studies.comparison import OpenLoopProfile, compare

DT = 1e-3


def _engine(**options) -> MujocoEngine:
    engine = MujocoEngine(AUVParams(), DT, **options)
    engine.reset(np.zeros(3), np.zeros(3))
    return engine


def test_registered_and_reachable_through_simulate():
    assert ENGINES["mujoco"] is MujocoEngine
    r = simulate(OpenLoopProfile(), "mujoco", duration=0.05, noise_std=0.0)
    assert r.metadata["engine_info"]["hydrodynamics"] == "table1"
    assert r.metadata["engine_info"]["integrator"] == "RK4"


def test_open_loop_60s_matches_analytic_to_1e_9():
    dev, mj, an = compare(OpenLoopProfile(), duration=60.0, noise_std=0.1, seed=4)
    assert np.all(dev <= 1e-9), dev
    assert np.abs(mj.nu - an.nu).max() <= 1e-9
    assert np.abs(an.eta[:, :2]).max() > 0.5  # the vehicle really moved
    np.testing.assert_array_equal(mj.tau, an.tau)


@pytest.mark.parametrize("controller", ["fsmc", "hybrid"])
def test_closed_loop_short_matches_analytic(controller):
    dev, mj, an = compare(controller, duration=3.0, seed=2)
    assert np.all(dev <= 1e-6), dev
    assert np.abs(mj.tau - an.tau).max() / np.abs(an.tau).max() <= 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["fsmc", "hybrid"])
def test_closed_loop_100s_matches_analytic_to_1e_6(controller):
    dev, _, _ = compare(controller, duration=100.0, seed=0)
    assert np.all(dev <= 1e-6), dev


def test_exact_for_perturbed_plant_with_surge_heavier_than_sway():
    """m_u > m_v takes the other branch of the split (sway gear 1, surge gear < 1)."""
    pert = {"X_udot": 3.0, "mass": 0.1, "inertia_z": 0.2, "Y_vv": -0.5, "N_r": 0.4}
    assert AUVParams().perturbed(pert).m_u > AUVParams().perturbed(pert).m_v
    dev, _, _ = compare(OpenLoopProfile(), duration=5.0, plant_perturbation=pert)
    assert np.all(dev <= 1e-10), dev


def test_compiled_and_python_callbacks_agree():
    a, b = _engine(passive="compiled"), _engine(passive="python")
    assert (a.forces.kind, b.forces.kind) == ("compiled", "python")
    rng = np.random.default_rng(0)
    for _ in range(500):
        tau, E = rng.normal(0, 40, 3), rng.normal(0, 1, 3)
        a.step(tau, E)
        b.step(tau, E)
    for x, y in zip(a.state(), b.state(), strict=True):
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-14)


def test_disturbance_is_a_body_frame_force_like_tau():
    """E held over the step enters exactly as tau does (both body frame)."""
    f = np.array([20.0, -15.0, 2.0])
    a, b = _engine(), _engine()
    for _ in range(300):
        a.step(f, np.zeros(3))
        b.step(np.zeros(3), f)
    np.testing.assert_allclose(np.concatenate(a.state()), np.concatenate(b.state()),
                               rtol=0, atol=1e-13)
    np.testing.assert_array_equal(b.data.ctrl, 0.0)  # E never reaches the actuators


def test_controller_acts_only_through_the_actuators():
    e = _engine()
    tau = np.array([30.0, -12.0, 4.0])
    e.step(tau, np.zeros(3))
    np.testing.assert_array_equal(e.data.ctrl[list(e.ids.actuators)], tau)
    np.testing.assert_array_equal(e.data.actuator_force[list(e.ids.actuators)], tau)


def test_state_reads_mujoco_state_and_matches_sensors():
    e = MujocoEngine(AUVParams(), DT)
    eta0, nu0 = np.array([1.0, -2.0, 0.7]), np.array([0.3, -0.2, 0.1])
    e.reset(eta0, nu0)
    eta, nu = e.state()
    np.testing.assert_allclose(eta, eta0, atol=1e-15)
    np.testing.assert_allclose(nu, nu0, atol=1e-15)
    m, d = e.model, e.data
    vel = d.sensor("body_velocity").data
    gyro = d.sensor("body_angular_velocity").data
    np.testing.assert_allclose([vel[0], vel[1], gyro[2]], nu0, atol=1e-14)
    assert d.sensor("pose_yaw").data[0] == pytest.approx(0.7)
    assert m.sensor("pose_x").id >= 0


def test_callback_is_restored_and_other_models_untouched():
    """A C callback set by other code keeps serving other models while ours step, and is
    restored after; a Python one is refused with a clear error (it cannot be shared)."""
    calls = []
    sentinel = capi.HOOK(lambda model, data: calls.append(data))
    other = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint name='h' type='slide' damping='2'/>"
        "<geom size='.1'/></body></worldbody></mujoco>")
    other_data = mujoco.MjData(other)
    other_data.qvel[0] = 1.0
    for kind in ("compiled", "python"):
        e = _engine(passive=kind)
        calls.clear()
        mujoco.set_mjcb_passive(sentinel)
        try:
            e.step(np.ones(3), np.ones(3))
            assert mujoco.get_mjcb_passive() is sentinel and calls == []
            with e.forces.installed():
                assert mujoco.get_mjcb_passive() is not sentinel
                mujoco.mj_forward(other, other_data)  # not ours: the earlier callback
            assert calls == [capi.address(other_data)]
            assert mujoco.get_mjcb_passive() is sentinel
        finally:
            mujoco.set_mjcb_passive(None)
        np.testing.assert_array_equal(other_data.qfrc_passive, [-2.0])
    mujoco.set_mjcb_passive(lambda model, data: None)
    try:
        with pytest.raises(RuntimeError, match="mjcb_passive is set to a Python callback "
                           "by other code"):
            e.step(np.ones(3), np.ones(3))
    finally:
        mujoco.set_mjcb_passive(None)
    assert capi.active_vehicles() == 0


def test_interleaved_engines_each_keep_their_own_terms():
    a, b, ref = _engine(), _engine(), _engine()
    for n in range(200):
        tau = np.array([10.0 * np.sin(n * 1e-2), 5.0, 1.0])
        a.step(tau, np.zeros(3))
        b.step(-tau, np.zeros(3))
        ref.step(tau, np.zeros(3))
    np.testing.assert_array_equal(np.concatenate(a.state()), np.concatenate(ref.state()))
    assert not np.allclose(a.state()[0], b.state()[0])


def test_one_step_equals_analytic_rk4_step():
    p = AUVParams()
    mj, an = MujocoEngine(p, DT), AnalyticEngine(p, DT)
    eta0, nu0 = np.array([0.5, 0.2, 1.0]), np.array([0.8, -0.4, 0.3])
    mj.reset(eta0, nu0)
    an.reset(eta0, nu0)
    tau, E = np.array([60.0, -30.0, 8.0]), np.array([0.5, 0.2, -0.1])
    mj.step(tau, E)
    an.step(tau, E)
    np.testing.assert_allclose(np.concatenate(mj.state()), np.concatenate(an.state()),
                               rtol=0, atol=1e-15)


def test_unknown_hydrodynamics_lists_the_choices():
    with pytest.raises(ConfigError) as info:
        MujocoEngine(AUVParams(), DT, hydrodynamics="water")
    assert str(info.value) == ("hydrodynamics='water' is invalid: "
                               "expected one of 'table1', 'fluid'")
    with pytest.raises(ConfigError, match="'table1', 'fluid'"):
        simulate("hybrid", "mujoco", duration=0.01, hydrodynamics="water")


def test_bad_options_are_config_errors(tmp_path):
    with pytest.raises(ConfigError, match="integrator='RK5'"):
        MujocoEngine(AUVParams(), DT, integrator="RK5")
    with pytest.raises(ConfigError, match="passive='c'"):
        MujocoEngine(AUVParams(), DT, passive="c")
    with pytest.raises(ConfigError, match="an option of engine 'mujoco'"):
        MujocoEngine(AUVParams(), DT, density=3)
    missing = tmp_path / "missing.xml"
    with pytest.raises(ConfigError, match="missing.xml"):
        simulate("hybrid", "mujoco", duration=0.01, model_path=missing)


def test_mujoco_discarding_a_bad_value_is_a_divergence_error():
    """MuJoCo ignores a huge ctrl and resets on a huge state, with a warning only."""
    e = _engine()
    with pytest.raises(DivergenceError, match="BADCTRL"):
        e.step(np.array([1e300, 0.0, 0.0]), np.zeros(3))
    e = _engine()
    with pytest.raises(DivergenceError, match="BADQACC"):
        e.step(np.zeros(3), np.array([1e300, 0.0, 0.0]))  # E bypasses the ctrl check


def test_other_integrators_run_but_only_rk4_is_exact():
    dev_euler, mj, _ = compare(OpenLoopProfile(), duration=2.0,
                                 mujoco_options={"integrator": "Euler"})
    assert mj.metadata["engine_info"]["integrator"] == "Euler"
    assert 1e-9 < dev_euler.max() < 1e-2


def test_callback_is_installed_once_per_run_and_restored():
    """Inside a run's session the callback stays installed (no per-step swap) and the
    warning handler is ours; after it both are what they were, and no row is held."""
    e = _engine()
    before = mujoco.get_mjcb_passive(), mujoco.get_mju_user_warning()
    with e.session():
        installed = mujoco.get_mjcb_passive()
        assert installed is not None and capi.active_vehicles() == 1
        for _ in range(3):
            e.step(np.ones(3), np.zeros(3))
            assert mujoco.get_mjcb_passive() is installed
        assert mujoco.get_mju_user_warning() is not None
    assert (mujoco.get_mjcb_passive(), mujoco.get_mju_user_warning()) == before
    assert capi.active_vehicles() == 0
    # stepping inside a session or step by step (own session per step): same numbers
    f, g = _engine(), _engine()
    with f.session():
        for _ in range(100):
            f.step(np.array([5.0, 3.0, 1.0]), np.array([0.1, 0.2, 0.3]))
    for _ in range(100):
        g.step(np.array([5.0, 3.0, 1.0]), np.array([0.1, 0.2, 0.3]))
    np.testing.assert_array_equal(np.concatenate(f.state()), np.concatenate(g.state()))


def test_mujoco_is_imported_only_by_runs_that_use_it():
    """The analytic path (and a sweep worker's start) never pays for importing MuJoCo;
    the engine is listed from the start and loads on first use."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "import auv_mujoco, auv_mujoco.sweep.__main__\n"
        "from auv_mujoco.engines import ENGINES\n"
        "assert sorted(ENGINES) == ['analytic', 'mujoco'], sorted(ENGINES)\n"
        "r = auv_mujoco.simulate('hybrid', duration=0.05, dt=1e-2)\n"
        "assert 'mujoco' not in sys.modules and not ENGINES.loaded('mujoco')\n"
        "auv_mujoco.simulate('hybrid', 'mujoco', duration=0.05, dt=1e-2)\n"
        "from auv_mujoco.engines import MujocoEngine\n"
        "assert 'mujoco' in sys.modules and ENGINES['mujoco'] is MujocoEngine\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
