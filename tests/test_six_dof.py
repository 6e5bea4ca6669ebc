"""The 6-DOF vehicle: the laws by hand, the two engines against each other, the planar
reduction, currents, the thrust line, validation and the compiled loops."""

import dataclasses
import math
import threading

import numpy as np
import pytest

from auv_mujoco import AUVParams, ConfigError, simulate
from auv_mujoco.current import Current, current_sequence
from auv_mujoco.engines import make_engine
from auv_mujoco.laws import free as free_law
from auv_mujoco.laws.control import attitude_tau
from auv_mujoco.laws.records import free_vehicle
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.studies.comparison import CURRENT, THRUST_OFFSET, OpenLoop6, OpenLoopProfile

P = AUVParams()
LEVEL = free_law.rotation(1.0, 0.0, 0.0, 0.0)


def _rot_x(phi):
    return free_law.rotation(*free_law.quaternion(phi, 0.0, 0.0))


# --- the laws by hand -------------------------------------------------------------------
def test_surge_alone_is_table1_damping():
    f = free_law.forces(free_vehicle(P), LEVEL, 0.5, 0, 0, 0, 0, 0, 0.0, 0.0)
    assert f == pytest.approx((-(70 + 100 * 0.5) * 0.5, 0, 0, 0, 0, 0), abs=1e-15)


@pytest.mark.parametrize("axis", range(6))
def test_each_axis_damps_linearly_plus_quadratically(axis):
    """One velocity component alone: that axis feels -(lin + quad |x|) x, by hand."""
    lin = (70, 100, 100, 5, 50, 50)
    quad = (100, 200, 200, 2, 100, 100)
    nu = [0.0] * 6
    nu[axis] = -0.5
    f = free_law.forces(free_vehicle(P), LEVEL, *nu, 0.0, 0.0)
    assert f[axis] == pytest.approx((lin[axis] + quad[axis] * 0.5) * 0.5, rel=1e-14)


def test_planar_terms_are_eq_2():
    """In the plane the 6-DOF right-hand side is the 3-DOF model's Eq. 2."""
    u, v, r = 0.7, -0.2, 0.1
    fx, fy, fz, mx, my, mz = free_law.forces(free_vehicle(P), LEVEL, u, v, 0, 0, 0, r, 0.0, 0.0)
    assert fx == pytest.approx(265 * v * r - (70 + 100 * abs(u)) * u, rel=1e-14)
    assert fy == pytest.approx(-215 * u * r - (100 + 200 * abs(v)) * v, rel=1e-14)
    assert mz == pytest.approx((215 - 265) * u * v - (50 + 100 * abs(r)) * r, rel=1e-14)
    assert (fz, mx, my) == (0.0, 0.0, 0.0)


def test_restoring_moment_is_b_bg_sin_phi_and_theta():
    b_bg = 185 * 9.81 * 0.05
    for phi in (0.1, -0.3):
        f = free_law.forces(free_vehicle(P), _rot_x(phi), 0, 0, 0, 0, 0, 0, 0.0, 0.0)
        assert f[3] == pytest.approx(-b_bg * math.sin(phi), rel=1e-12)
        assert f[:3] == pytest.approx((0, 0, 0), abs=1e-12)  # W = B: no net force
    R = free_law.rotation(*free_law.quaternion(0.0, 0.2, 0.0))
    assert free_law.forces(free_vehicle(P), R, 0, 0, 0, 0, 0, 0, 0, 0)[4] == pytest.approx(
        -b_bg * math.sin(0.2), rel=1e-12)


def test_net_buoyancy_lifts_along_earth_z():
    heavy = dataclasses.replace(P, buoyancy_ratio=0.9)
    f = free_law.forces(free_vehicle(heavy), LEVEL, 0, 0, 0, 0, 0, 0, 0, 0)
    assert f[2] == pytest.approx(-0.1 * 185 * 9.81, rel=1e-12)
    R = free_law.rotation(*free_law.quaternion(0.3, -0.4, 0.5))  # tilted: k = R^T e_z
    k = np.array(R).reshape(3, 3).T @ [0.0, 0.0, 1.0]
    f = free_law.forces(free_vehicle(heavy), R, 0, 0, 0, 0, 0, 0, 0, 0)
    np.testing.assert_allclose(f[:3], -0.1 * 185 * 9.81 * k, rtol=1e-12)


def test_current_enters_as_relative_velocity():
    """A vehicle drifting with the water feels no drag; one at rest in a current feels
    the damping of the relative velocity."""
    p = free_vehicle(P)
    assert free_law.forces(p, LEVEL, 0.3, 0.2, 0, 0, 0, 0, 0.3, 0.2) == pytest.approx((0,) * 6)
    f = free_law.forces(p, LEVEL, 0, 0, 0, 0, 0, 0, 0.4, 0.0)
    assert f[0] == pytest.approx((70 + 100 * 0.4) * 0.4, rel=1e-14)


def test_thrust_line_below_the_cg_pitches():
    p = free_vehicle(P, (0.0, 0.0, -0.1))
    assert free_law.thrust_wrench(p, 100.0, 0, 0, 0, 0, 0) == pytest.approx(
        (100, 0, 0, 0, -10.0, 0))
    p = free_vehicle(P, (0.2, 0.1, 0.0))
    assert free_law.thrust_wrench(p, 0, 50.0, 0, 1.0, 2.0, 3.0) == pytest.approx(
        (0, 50, 0, 1.0, 2.0, 3.0 + 0.2 * 50))


def test_attitude_regulator_by_hand():
    from auv_mujoco.controllers import ControllerGains
    from auv_mujoco.laws.records import law_params

    g = ControllerGains(depth_kp=2.0, depth_kd=3.0, roll_kp=5.0, roll_kd=7.0,
                        pitch_kp=11.0, pitch_kd=13.0)
    law = law_params(g, 1e-3, kind=1, hybrid=1.0)
    assert attitude_tau(law, 0.5, 0.1, -0.2, 0.3, -0.4, 0.6) == pytest.approx(
        (-2 * 0.5 - 3 * 0.3, -5 * 0.1 + 7 * 0.4, 11 * 0.2 - 13 * 0.6))
    free = law_params(dataclasses.replace(g, attitude="restoring"), 1e-3, kind=1, hybrid=1.0)
    assert attitude_tau(free, 0.5, 0.1, -0.2, 0.3, -0.4, 0.6) == (0.0, 0.0, 0.0)


def test_quaternion_step_normalises_its_input():
    unit = np.array([0.0, 0.0, 0.0, *free_law.quaternion(0.1, 0.2, 0.3)])
    scaled = unit.copy()
    scaled[3:] *= 1.5
    free_law.quat_integrate(unit, 3, 0.3, -0.2, 0.1, 0.01)
    free_law.quat_integrate(scaled, 3, 0.3, -0.2, 0.1, 0.01)
    np.testing.assert_allclose(scaled, unit, rtol=0, atol=1e-15)


def test_euler_quaternion_round_trip_and_unwrap():
    for angles in ((0.1, -0.2, 0.3), (-1.0, 1.2, -3.0), (0.0, 0.0, math.pi - 1e-9)):
        q = free_law.quaternion(*angles)
        assert math.fsum(c * c for c in q) == pytest.approx(1.0, abs=1e-15)
        assert free_law.euler(*q) == pytest.approx(angles, abs=1e-12)
    assert free_law.unwrap(-math.pi + 0.1, math.pi - 0.1) == pytest.approx(math.pi + 0.1)


def test_roll_oscillates_at_the_metacentric_frequency():
    """Small free roll: period 2 pi sqrt((I_x - K_pdot) / (B BG)), damped by K_p."""
    still = dataclasses.replace(P, K_p=0.0, K_pp=0.0)
    e = make_engine("analytic", still, 1e-3, vehicle="free")
    e.reset((0, 0, 0, 0.01, 0, 0), (0,) * 6)
    phi = []
    for _ in range(3000):
        phi.append(e.state()[0][3])
        e.step(np.zeros(6), np.zeros(3))
    phi = np.array(phi)
    crossings = np.flatnonzero(np.diff(np.sign(phi)) != 0) * 1e-3
    period = 2.0 * np.mean(np.diff(crossings))
    expected = 2 * math.pi * math.sqrt(5.5 / (185 * 9.81 * 0.05))
    assert period == pytest.approx(expected, rel=2e-3)


def test_energy_decays_without_forces():
    """Kinetic energy (rigid body plus added mass) plus the metacentric potential
    never grows with tau = E = 0 in still water."""
    e = make_engine("analytic", P, 1e-3, vehicle="free")
    e.reset((0, 0, 0, 0.2, -0.1, 0), (0.8, 0.3, -0.2, 0.4, 0.2, -0.3))
    m = np.array([215, 265, 265, 5.5, 80, 80])
    b_bg = 185 * 9.81 * 0.05
    energy = []
    for _ in range(3000):
        eta, nu = e.state()
        k_up = math.cos(eta[3]) * math.cos(eta[4])  # body z . earth z
        energy.append(0.5 * np.sum(m * nu * nu) + b_bg * (1 - k_up))
        e.step(np.zeros(6), np.zeros(3))
    assert np.all(np.diff(energy) <= 1e-12) and energy[-1] < 0.5 * energy[0]


# --- the engines against each other ------------------------------------------------------
@pytest.mark.parametrize("current", [None, CURRENT], ids=["still", "current"])
def test_mujoco_agrees_with_the_analytic_model_open_loop(current):
    """30 s at 1 ms, all six forces varying, a thrust line off the CG: <= 1e-8 m."""
    kw = {"duration": 30.0, "dof": 6, "thrust_offset": THRUST_OFFSET, "current": current}
    mj, an = simulate(OpenLoop6(), "mujoco", **kw), simulate(OpenLoop6(), "analytic", **kw)
    assert np.abs(mj.eta[:, :3] - an.eta[:, :3]).max() <= 1e-8
    assert np.abs(mj.eta[:, 3:] - an.eta[:, 3:]).max() <= 1e-8
    assert np.abs(mj.nu - an.nu).max() <= 1e-8
    assert np.abs(an.eta[:, 2:5]).max() > 1e-2  # it did leave the plane


def test_planar_vehicle_in_a_current_agrees_across_engines():
    kw = {"duration": 20.0, "current": CURRENT}
    mj, an = simulate(OpenLoopProfile(), "mujoco", **kw), simulate(OpenLoopProfile(),
                                                                   "analytic", **kw)
    still = simulate(OpenLoopProfile(), "analytic", duration=20.0)
    assert np.abs(mj.eta - an.eta).max() <= 1e-8
    assert np.abs(an.eta[:, :2] - still.eta[:, :2]).max() > 1.0  # the current moved it


@pytest.mark.parametrize("engine", ["analytic", "mujoco"])
def test_planar_reduction_of_the_paper_scenario(engine):
    planar = simulate("hybrid", engine, duration=30.0)
    free = simulate("hybrid", engine, duration=30.0, dof=6)
    assert free.eta.shape == (30001, 6) and free.tau.shape == (30001, 6)
    assert np.abs(free.eta[:, :2] - planar.eta[:, :2]).max() <= 1e-9
    assert np.abs(free.eta[:, 2:5]).max() <= 1e-9
    # tau starts at ~3e4 N (the sign switching): equal to ~1e-10 of it
    assert np.abs(free.tau[:, [0, 1, 5]] - planar.tau).max() <= 1e-9 * np.abs(planar.tau).max()


@pytest.mark.parametrize("engine", ["analytic", "mujoco"])
def test_compiled_6dof_loop_is_the_pure_loop(engine):
    kw = {"duration": 3.0, "dof": 6, "thrust_offset": (0, 0, -0.1), "current": CURRENT}
    fast = simulate("hybrid", engine, compiled=True, **kw)
    pure = simulate("hybrid", engine, compiled=False, **kw)
    assert fast.metadata["compiled"] and not pure.metadata["compiled"]
    for name in ("eta", "nu", "tau"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(pure, name))


def test_python_passive_hook_is_the_compiled_one():
    kw = {"duration": 2.0, "dof": 6, "thrust_offset": THRUST_OFFSET}
    a = simulate(OpenLoop6(), "mujoco", passive="python", **kw)
    b = simulate(OpenLoop6(), "mujoco", **kw)
    np.testing.assert_array_equal(a.eta, b.eta)


def test_6dof_mujoco_runs_in_threads_as_serially():
    kw = {"duration": 2.0, "dof": 6, "current": CURRENT}
    serial = [simulate(c, "mujoco", compiled=False, **kw).eta for c in ("hybrid", "pd")]
    out = {}

    def run(i, c):
        out[i] = simulate(c, "mujoco", compiled=False, **kw).eta

    threads = [threading.Thread(target=run, args=(i, c)) for i, c in
               enumerate(("hybrid", "pd"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in range(2):
        np.testing.assert_array_equal(out[i], serial[i])


def test_fluid_mode_is_neutral_at_rest_and_drags_in_motion():
    e = make_engine("mujoco", P, 1e-3, vehicle="free", hydrodynamics="fluid")
    with e.session():
        e.reset((0,) * 6, (0,) * 6)
        for _ in range(500):
            e.step(np.zeros(6), np.zeros(3))
        assert np.abs(e.state()[0]).max() < 1e-12  # weight and buoyancy cancel
        e.reset((0,) * 6, (1.0, 0, 0, 0, 0, 0))
        for _ in range(1000):
            e.step(np.zeros(6), np.zeros(3))
        assert 0.0 < e.state()[1][0] < 1.0


def test_thrust_offset_pitches_the_vehicle_and_regulator_holds_it():
    kw = {"duration": 20.0, "dof": 6, "thrust_offset": (0.0, 0.0, -0.1)}
    held = simulate("hybrid", "mujoco", **kw)
    free = simulate("hybrid", "mujoco", attitude="restoring", **kw)
    assert 0 < np.abs(held.eta[:, 4]).max() < np.abs(free.eta[:, 4]).max()


def test_gauss_markov_current_is_seeded_and_has_its_statistics():
    c = Current(speed=0.3, direction=0.5, std=0.05, time_constant=10.0)
    a = current_sequence(c, 500_000, 0.1, seed=3)  # 5000 time constants
    assert np.array_equal(a, current_sequence(c, 500_000, 0.1, seed=3))
    assert not np.array_equal(a, current_sequence(c, 500_000, 0.1, seed=4))
    speed = np.hypot(a[:, 0], a[:, 1])
    assert speed.mean() == pytest.approx(0.3, abs=0.01)
    assert speed.std() == pytest.approx(0.05, rel=0.06)
    for steps in (1, 99):  # odd lags: a sign flip of the recursion shows
        lag = np.corrcoef(speed[:-steps], speed[steps:])[0, 1]
        assert lag == pytest.approx(math.exp(-steps * 0.1 / 10.0), abs=0.05)
    assert np.allclose(a[:, 1] / a[:, 0], math.tan(0.5))
    assert current_sequence(None, 10, 0.01, 0) is None
    const = current_sequence(Current(speed=0.2), 5, 0.01, 0)
    assert np.all(const == [0.2, 0.0])


def test_the_disturbance_keeps_its_numbers_with_a_current():
    a = simulate("hybrid", "analytic", duration=1.0, dof=6)
    b = simulate("hybrid", "analytic", duration=1.0, dof=6, current={"speed": 0.0})
    np.testing.assert_array_equal(a.eta, b.eta)


# --- configuration and validation ---------------------------------------------------------
@pytest.mark.parametrize("options, message", [
    ({"dof": 4}, "Scenario.dof=4 is invalid: expected 3 (planar) or 6 (free), an integer"),
    ({"thrust_offset": (0, 0, 0.1)}, "Scenario.thrust_offset=(0.0, 0.0, 0.1) is invalid: "
     "expected (0, 0, 0) for dof=3 (a thrust line off the centre of gravity needs the "
     "6-DOF vehicle: dof=6)"),
    ({"dof": 6, "thrust_offset": (0, 2.0, 0)},
     "Scenario.thrust_offset[1]=2.0 is invalid: expected in [-1, 1] m"),
    ({"dof": 6, "eta0": (1, 2, 3, 4)},
     "Scenario.eta0=(1, 2, 3, 4) is invalid: expected a sequence of 6 numbers"),
    ({"current": {"speed": 9.0}}, "current.speed=9.0 is invalid: expected a value in [0, 5]"),
    ({"current": {"sped": 0.1}}, "current.sped=0.1 is invalid: expected a field of "
     "Current: speed, direction, std, time_constant"),
    ({"current": 0.3}, "current=0.3 is invalid: expected None, a Current(speed, direction, "
     "std, time_constant) or a mapping of those fields"),
    ({"attitude": "hover"}, "ControllerGains.attitude='hover' is invalid: expected one of "
     "'pd', 'restoring'"),
])
def test_bad_6dof_options_name_the_field(options, message):
    with pytest.raises(ConfigError) as info:
        simulate("hybrid", duration=0.01, **options)
    assert str(info.value) == message


def test_a_callable_controller_gets_and_returns_six_values():
    seen = []

    def ctrl(t, eta, nu):
        seen.append((eta.shape, nu.shape))
        return np.zeros(6)

    r = simulate(ctrl, "analytic", duration=0.01, dof=6, eta0=(0, 0, -1.0, 0, 0, 0.5))
    assert seen[0] == ((6,), (6,)) and r.eta[0, 2] == -1.0 and r.eta[0, 5] == 0.5
    with pytest.raises(ConfigError, match=r"returned shape \(3,\).*tau of shape \(6,\)"):
        simulate(lambda t, e, n: np.zeros(3), "analytic", duration=0.01, dof=6)


def test_run_config_carries_the_6dof_options():
    run = RunConfig.from_options("hybrid", "mujoco", duration=5.0, dof=6,
                                 thrust_offset=(0, 0, -0.1), current=CURRENT)
    assert RunConfig.from_dict(run.to_dict()) == run
    assert run.run_key() == RunConfig.from_dict(run.to_dict()).run_key()
    r = simulate(run)
    assert r.metadata["config_hash"] == run.run_key() and r.eta.shape[1] == 6
    # The planar run's key is what it was before the 6-DOF options existed.
    assert RunConfig.from_options("hybrid").run_key() == RunConfig("hybrid").run_key()
    assert dict(RunConfig.from_options("hybrid").scenario) == {}


def test_a_regular_install_carries_every_model_file():
    """scene.xml and scene6.xml include their parts: all of them must be installed."""
    import tomllib
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    config = tomllib.loads((root / "pyproject.toml").read_text())
    listed = config["tool"]["setuptools"]["data-files"]["share/auv_mujoco/models"]
    assert sorted(listed) == sorted(f"models/{p.name}" for p in (root / "models").glob("*.xml"))


def test_mujoco_turns_a_free_joint_as_the_analytic_step():
    """One RK4 step of a spinning free body: MuJoCo's attitude is the analytic step's
    (``h sum b_j w_j + h^2/12 w_1 x w_4``) to rounding, with no force but the
    gyroscopic one (a MuJoCo whose RK4 moves free joints otherwise fails here first)."""
    still = dataclasses.replace(P, metacentric_height=0.0)
    nu0 = (0.0, 0.0, 0.0, 0.3, -0.5, 0.7)
    a = make_engine("analytic", still, 1e-3, vehicle="free")
    m = make_engine("mujoco", still, 1e-3, vehicle="free")
    a.reset((0,) * 6, nu0)
    with m.session():
        m.reset((0,) * 6, nu0)
        m.step(np.zeros(6), np.zeros(3))
    a.step(np.zeros(6), np.zeros(3))
    assert np.abs(a.plant.x[3:7] - m.data.qpos[3:7]).max() <= 1e-16


@pytest.mark.parametrize("engine, options", [("analytic", {}), ("mujoco", {}),
                                             ("mujoco", {"hydrodynamics": "fluid"})],
                         ids=["analytic", "mujoco", "fluid"])
def test_compiled_planar_loop_in_a_current_is_the_pure_loop(engine, options):
    kw = {"duration": 2.0, "current": CURRENT, **options}
    fast = simulate("hybrid", engine, compiled=True, **kw)
    pure = simulate("hybrid", engine, compiled=False, **kw)
    assert fast.metadata["compiled"] and fast.eta.shape == (2001, 3)
    for name in ("eta", "nu", "tau"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(pure, name))


def test_fluid_mode_leaves_the_inertia_and_the_motors_to_mujoco():
    """In fluid mode MuJoCo's fluid model carries the added mass: no armature, unit
    gears; a surge command is that force along body x."""
    e = make_engine("mujoco", P, 1e-3, vehicle="free", hydrodynamics="fluid")
    d = e.ids.dof
    assert np.all(e.model.dof_armature[d: d + 6] == 0.0)
    assert np.all(e.model.dof_damping[d: d + 6] == 0.0)
    t = make_engine("mujoco", P, 1e-3, vehicle="free")
    assert t.model.dof_armature[d: d + 6] == pytest.approx([30, 30, 30, 0.5, 30, 30])
    with e.session():
        e.reset((0, 0, 0, 0.0, 0.0, 0.6), (0,) * 6)
        e.apply(np.array([10.0, 20.0, 30.0, 0, 0, 0]), (0.0, 0.0, 0.0), (0.0, 0.0))
        e.forward()
        c, s = math.cos(0.6), math.sin(0.6)
        np.testing.assert_allclose(e.data.qfrc_actuator[d: d + 3],
                                   [10 * c - 20 * s, 10 * s + 20 * c, 30.0], atol=1e-12)
    # configure_free owns the free joint's damping, whatever the file says
    from auv_mujoco.mujoco.free import configure_free

    t.model.dof_damping[d: d + 6] = 5.0
    configure_free("table1", t.model, t.ids, P, (0.0, 0.0, 0.0))
    assert np.all(t.model.dof_damping[d: d + 6] == 0.0)


def test_the_observed_velocity_is_the_state_s():
    """nu = (R^T v_earth, w) of the analytic state and of MuJoCo's qvel, every entry."""
    a = make_engine("analytic", P, 1e-3, vehicle="free")
    m = make_engine("mujoco", P, 1e-3, vehicle="free")
    tau = np.array([30.0, 20.0, 10.0, 2.0, 3.0, 4.0])
    a.reset((0,) * 6, (0,) * 6)
    with m.session():
        m.reset((0,) * 6, (0,) * 6)
        for _ in range(200):
            a.step(tau, np.zeros(3))
            m.step(tau, np.zeros(3))
        nu_m = m.state()[1]
        qvel = m.data.qvel[:6].copy()
    eta_a, nu_a = a.state()
    eta_m = m.state()[0]
    for eta, q in ((eta_a, a.plant.x[:7]), (eta_m, m.data.qpos[:7])):
        np.testing.assert_array_equal(eta[:3], q[:3])
        np.testing.assert_allclose(eta[3:], free_law.euler(*q[3:7]), rtol=0, atol=1e-15)
    R = np.array(free_law.rotation(*a.plant.x[3:7])).reshape(3, 3)
    np.testing.assert_allclose(nu_a, [*(R.T @ a.plant.x[7:10]), *a.plant.x[10:13]], rtol=1e-14)
    np.testing.assert_array_equal(nu_m[3:], qvel[3:])
    assert np.all(np.abs(nu_a) > 1e-4)  # every component moved


def test_fluid_mode_applies_buoyancy_at_the_centre_of_buoyancy_and_e():
    """At rest MuJoCo's fluid model gives no force, so qfrc_passive is the applied terms:
    B up (earth frame), the moment B r_b x k (body frame) and E (X, Y in the body frame
    rotated to the earth, N about body z)."""
    e = make_engine("mujoco", P, 1e-3, vehicle="free", hydrodynamics="fluid")
    phi, theta, psi = 0.1, -0.2, 0.7
    E = (1.0, 2.0, 3.0)
    with e.session():
        e.reset((0, 0, 0, phi, theta, psi), (0,) * 6)
        e.apply(np.zeros(6), E, (0.0, 0.0))
        e.forward()
        frc = e.data.qfrc_passive[:6].copy()
    R = np.array(free_law.rotation(*free_law.quaternion(phi, theta, psi))).reshape(3, 3)
    k = R.T @ [0.0, 0.0, 1.0]
    b, bg = 185 * 9.81, 0.05
    np.testing.assert_allclose(frc[:3], R @ [1.0, 2.0, 0.0] + [0.0, 0.0, b], rtol=1e-12)
    np.testing.assert_allclose(frc[3:], np.cross([0.0, 0.0, bg], b * k) + [0, 0, 3.0],
                               rtol=1e-12, atol=1e-12)


def test_the_heading_stays_continuous_past_pi():
    """A steady yaw moment turns the vehicle through more than a full turn: psi is
    continuous (not wrapped) and the 6-DOF run keeps the planar one's heading."""
    def turn(t, eta, nu):
        return np.array([0, 0, 100.0] if len(eta) == 3 else [0, 0, 0, 0, 0, 100.0])

    planar = simulate(turn, "analytic", duration=10.0, noise_std=0.0)
    free = simulate(turn, "analytic", duration=10.0, noise_std=0.0, dof=6)
    assert planar.eta[-1, 2] > 2 * math.pi
    np.testing.assert_allclose(free.eta[:, 5], planar.eta[:, 2], rtol=0, atol=1e-9)


def test_a_new_6dof_engine_holds_no_disturbance_and_no_current():
    from auv_mujoco.laws.hydro import FREE_CURRENT, FREE_DISTURBANCE

    for mode in ("table1", "fluid"):
        engine = make_engine("mujoco", P, 1e-3, vehicle="free", hydrodynamics=mode)
        coef = engine.forces.coefficients
        assert np.all(coef[FREE_DISTURBANCE] == 0.0) and np.all(coef[FREE_CURRENT] == 0.0)


def test_gauss_markov_steps_by_hand():
    """V_0 = speed, V_n = speed + a (V_(n-1) - speed) + std sqrt(1 - a^2) xi_(n-1), the
    xi drawn in order from the current's own stream."""
    from auv_mujoco import current as current_module

    c = Current(speed=0.3, direction=0.0, std=0.1, time_constant=2.0)
    got = current_sequence(c, 4, 0.5, seed=7)[:, 0]
    a = math.exp(-0.5 / 2.0)
    xi = np.random.default_rng(np.random.SeedSequence([7, current_module._STREAM])
                               ).standard_normal(3)
    expected = [0.3]
    for n in range(3):
        expected.append(0.3 + a * (expected[-1] - 0.3) + 0.1 * math.sqrt(1 - a * a) * xi[n])
    np.testing.assert_allclose(got, expected, rtol=1e-15)


def test_current_bounds_and_the_first_steps():
    assert Current(std=5.0).std == 5.0
    with pytest.raises(ConfigError, match="current.std=5.01 is invalid"):
        Current(std=5.01)
    c = Current(speed=0.3, std=0.1, time_constant=1.0)
    two = current_sequence(c, 2, 0.1, seed=0)
    assert two[0, 0] == 0.3 and two[1, 0] != 0.3  # the speed moves from the second step
