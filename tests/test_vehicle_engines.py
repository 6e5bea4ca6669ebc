"""A vehicle is a value every engine takes: ``make_engine(..., vehicle=...)`` with the
registered vehicles or one built in a few lines, one registry ``ENGINES``."""

import dataclasses

import numpy as np
import pytest

from auv_mujoco import AUVParams, ConfigError
from auv_mujoco import engines as engines_module
from auv_mujoco.engines import ENGINES, make_engine
from auv_mujoco.mujoco.model import MODELS_DIR, load_model
from auv_mujoco.vehicles import FREE, PLANAR, VEHICLES

P = AUVParams()
DT = 1e-3


def _tau_sequence(dof: int, n: int = 150) -> np.ndarray:
    """A smooth, non-trivial control: every component moves."""
    t = np.arange(n)[:, None] * DT
    k = np.arange(1, dof + 1)[None, :]
    scale = np.where(np.arange(dof) < 3, 40.0, 4.0)[None, :]  # forces [N], moments [N m]
    return scale * np.sin(3.0 * t * k + k)


def _run(engine, taus) -> np.ndarray:
    """The engine's states (eta, nu) over the tau sequence, with E and current zero."""
    dof = engine.vehicle.dof
    out = []
    with engine.session():
        engine.reset(np.zeros(dof), np.r_[0.4, 0.1, np.zeros(dof - 2)])
        for tau in taus:
            engine.step(tau, np.zeros(3))
            out.append(np.concatenate(engine.state()))
    return np.array(out)


@pytest.mark.parametrize("base, atol", [(PLANAR, 1e-12), (FREE, 1e-10)],
                         ids=["planar-family", "free-family"])
def test_a_toy_vehicle_runs_on_both_engines_alike(base, atol):
    """A vehicle built in one line (a new name, the family's data) steps on both engines
    with the same tau sequence; they agree to round-off, and with the registered
    vehicle it copies bit for bit (the plant depends on the vehicle's data only)."""
    toy = dataclasses.replace(base, name="toy", description="a toy of the same hull")
    taus = _tau_sequence(toy.dof)
    runs = {}
    for name in ("analytic", "mujoco"):
        engine = make_engine(name, P, DT, vehicle=toy)
        assert engine.vehicle is toy
        runs[name] = _run(engine, taus)
        np.testing.assert_array_equal(runs[name], _run(make_engine(name, P, DT, vehicle=base),
                                                       taus))
    assert runs["analytic"].shape == (len(taus), 2 * toy.dof)
    assert np.abs(runs["analytic"][-1] - runs["analytic"][0]).min() > 1e-6  # all moved
    np.testing.assert_allclose(runs["mujoco"], runs["analytic"], rtol=0, atol=atol)


def test_the_dof_keyword_is_refused_naming_vehicle():
    for name in ENGINES:
        with pytest.raises(ConfigError) as err:
            make_engine(name, P, DT, dof=6)
        assert str(err.value) == ("dof=6 is invalid: expected vehicle= instead (a Vehicle "
                                  "or one of 'planar', 'free'); make_engine takes no dof")


def test_one_registry_whose_engines_take_every_vehicle():
    assert list(ENGINES) == ["analytic", "mujoco"]
    for retired in ("ENGINES6", "register_engine6", "AnalyticEngine6", "MujocoEngine6"):
        assert not hasattr(engines_module, retired)
    for name in ENGINES:
        for vehicle in VEHICLES.values():
            for given in (vehicle, vehicle.name):
                engine = make_engine(name, P, DT, vehicle=given)
                assert type(engine) is ENGINES[name] and engine.vehicle == vehicle
                engine.reset(np.zeros(vehicle.dof), np.zeros(vehicle.dof))
                eta, nu = engine.state()
                assert eta.shape == nu.shape == (vehicle.dof,)


def test_the_mujoco_engine_loads_the_vehicles_scene():
    for vehicle in VEHICLES.values():
        assert make_engine("mujoco", P, DT, vehicle=vehicle).model_path.name == vehicle.scene


def test_a_vehicle_the_engines_cannot_step_is_refused():
    odd = dataclasses.replace(PLANAR, name="odd", family="tracked")
    with pytest.raises(ConfigError) as err:
        make_engine("analytic", P, DT, vehicle=odd)
    assert str(err.value) == ("vehicle='odd' is invalid: expected a vehicle of dynamics "
                              "family 'planar' or 'free' (its family is 'tracked')")
    with pytest.raises(ConfigError) as err:
        make_engine("mujoco", P, DT, vehicle="submarine")
    assert str(err.value) == "vehicle='submarine' is invalid: expected one of 'planar', 'free'"
    with pytest.raises(ConfigError) as err:
        make_engine("analytic", P, DT, thrust_offset=(0.0, 0.0, -0.1))
    assert str(err.value) == ("thrust_offset=(0.0, 0.0, -0.1) is invalid: expected (0, 0, 0) "
                              "for the 'planar' vehicle (it models no thrust line off the "
                              "centre of gravity)")


@pytest.mark.parametrize("vehicle", [PLANAR, FREE], ids=["planar", "free"])
def test_the_engine_renderer_and_suite_place_a_family_alike(vehicle):
    """For the same (eta, nu), the MuJoCo engine's reset and the suite physics'
    set_state write the same qpos and qvel, the renderer's track of a result holds that
    qpos, and the engine and the suite read back the same (eta, nu): one description of
    how the vehicle's family sits in MuJoCo."""
    from auv_mujoco import suite  # noqa: F401  (first: it picks the off-screen GL backend)
    from auv_mujoco.mujoco.families import FAMILIES
    from auv_mujoco.render.scene import Track
    from auv_mujoco.render.settings import RenderSettings
    from auv_mujoco.result import Result
    from auv_mujoco.suite.physics import Physics

    n, dof = 12, vehicle.dof
    rng = np.random.default_rng(3)
    angle = np.isin(vehicle.slots, (3, 4, 5))
    eta = rng.uniform(-1.0, 1.0, (n, dof)) * np.where(angle, 1.5, 20.0)
    nu = rng.uniform(-1.0, 1.0, (n, dof))
    t = np.arange(n) * 0.1
    result = Result(t=t, eta=eta, nu=nu, eta_d=np.zeros((n, 3)), tau=np.zeros((n, dof)))
    track = Track.from_result(result, t, RenderSettings(width=64, height=48))
    engine = make_engine("mujoco", P, DT, vehicle=vehicle)
    physics = Physics.from_table1(vehicle=vehicle)
    qpos = FAMILIES[vehicle.family].qpos_addresses(engine.ids)
    heading = vehicle.slots.index(5)
    for k in range(n):
        engine.reset(eta[k], nu[k])
        physics.set_state(eta[k], nu[k])
        np.testing.assert_array_equal(physics.data.qpos, engine.data.qpos)
        np.testing.assert_array_equal(physics.data.qvel, engine.data.qvel)
        np.testing.assert_array_equal(track.qpos[k], engine.data.qpos[qpos])
        eta_e, nu_e = engine.state()
        eta_s, nu_s = physics.pose(), physics.body_velocity()
        np.testing.assert_array_equal(nu_s, nu_e)
        others = np.arange(dof) != heading
        np.testing.assert_array_equal(eta_s[others], eta_e[others])
        # the engine's heading is continuous from the reset's, the suite's in [-pi, pi)
        assert abs(eta_s[heading] - eta_e[heading]) <= 1e-15
        np.testing.assert_allclose(eta_e, eta[k], rtol=0, atol=1e-12)
        np.testing.assert_allclose(nu_e, nu[k], rtol=0, atol=1e-12)


def test_the_free_familys_tilt_is_the_angle_between_body_and_earth_z():
    """tilt = acos(cos(phi) cos(theta)) for a ZYX attitude; 0 level, pi upside down."""
    import math

    import mujoco

    from auv_mujoco.laws.free import quaternion
    from auv_mujoco.mujoco.families import FAMILIES

    family = FAMILIES["free"]
    model = load_model(MODELS_DIR / FREE.scene)
    ids = family.resolve(model)
    data = mujoco.MjData(model)
    for phi, theta, psi in ((0.0, 0.0, 1.0), (0.3, 0.2, -0.7), (0.0, 1.2, 0.0), (math.pi, 0.0,
                                                                                 0.0)):
        data.qpos[ids.qpos + 3: ids.qpos + 7] = getattr(quaternion, "py_func", quaternion)(
            phi, theta, psi)
        assert family.tilt(data, ids) == pytest.approx(math.acos(math.cos(phi)
                                                                 * math.cos(theta)), abs=1e-12)
