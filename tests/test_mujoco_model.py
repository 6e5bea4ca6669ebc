"""The MJCF files: they compile, step without warnings, name everything, carry Table 1."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from auv_mujoco import AUVParams, ConfigError
from auv_mujoco.engines import MujocoEngine
from auv_mujoco.mujoco import DEFAULT_MODEL, VEHICLE_MODEL, load_model, resolve_ids
from auv_mujoco.mujoco.hydrodynamics import table1_split

SCENES = [VEHICLE_MODEL, DEFAULT_MODEL]
NAMED = {
    "joint": (mujoco.mjtObj.mjOBJ_JOINT, "njnt"),
    "actuator": (mujoco.mjtObj.mjOBJ_ACTUATOR, "nu"),
    "site": (mujoco.mjtObj.mjOBJ_SITE, "nsite"),
    "camera": (mujoco.mjtObj.mjOBJ_CAMERA, "ncam"),
    "sensor": (mujoco.mjtObj.mjOBJ_SENSOR, "nsensor"),
    "geom": (mujoco.mjtObj.mjOBJ_GEOM, "ngeom"),
    "light": (mujoco.mjtObj.mjOBJ_LIGHT, "nlight"),
    "material": (mujoco.mjtObj.mjOBJ_MATERIAL, "nmat"),
    "texture": (mujoco.mjtObj.mjOBJ_TEXTURE, "ntex"),
    "key": (mujoco.mjtObj.mjOBJ_KEY, "nkey"),
}


def _warnings(data) -> dict[str, int]:
    return {mujoco.mjtWarning(i).name: w.number for i, w in enumerate(data.warning)
            if w.number}


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_file_steps_one_second_without_warnings(path):
    model = load_model(path)
    data = mujoco.MjData(model)
    data.ctrl[:] = (40.0, -20.0, 3.0)
    for _ in range(int(round(1.0 / model.opt.timestep))):
        mujoco.mj_step(model, data)
    assert data.time == pytest.approx(1.0)
    assert _warnings(data) == {}
    assert np.all(np.isfinite(data.qpos)) and np.abs(data.qvel).max() > 0


@pytest.mark.parametrize("mode", ["table1", "fluid"])
@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_engine_steps_one_second_without_warnings(path, mode):
    engine = MujocoEngine(AUVParams(), 1e-3, hydrodynamics=mode, model_path=path)
    engine.reset(np.zeros(3), np.zeros(3))
    for _ in range(1000):
        engine.step(np.array([40.0, -20.0, 3.0]), np.array([0.1, -0.1, 0.05]))
    assert engine.data.time == pytest.approx(1.0)
    assert _warnings(engine.data) == {}


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_every_element_is_named(path):
    model = load_model(path)
    for kind, (obj, count) in NAMED.items():
        names = [mujoco.mj_id2name(model, obj, i) for i in range(getattr(model, count))]
        assert all(names), f"unnamed {kind} in {path.name}: {names}"
        assert len(set(names)) == len(names), f"duplicate {kind} names: {names}"
    bodies = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(model.nbody)]
    assert all(bodies[1:])


def test_vehicle_elements_and_options():
    model = load_model(VEHICLE_MODEL)
    ids = resolve_ids(model, VEHICLE_MODEL)
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in ids.joints]
    assert names == ["x", "y", "yaw"]
    assert [model.jnt_type[j] for j in ids.joints] == [
        mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE]
    np.testing.assert_array_equal(model.jnt_axis[list(ids.joints)], np.eye(3))
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert model.opt.timestep == 1e-3
    np.testing.assert_array_equal(model.opt.gravity, 0.0)
    assert model.opt.density == 0.0 and model.opt.viscosity == 0.0
    # all three motors act on the thruster site (body frame), at the centre of mass
    assert all(model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_SITE for a in ids.actuators)
    assert set(model.actuator_trnid[list(ids.actuators), 0]) == {ids.thruster}
    np.testing.assert_array_equal(model.site_pos[ids.thruster], 0.0)
    sensor_types = {mujoco.mjtSensor(t).name for t in model.sensor_type}
    assert {"mjSENS_JOINTPOS", "mjSENS_VELOCIMETER", "mjSENS_GYRO"} <= sensor_types
    assert ids.home_key >= 0
    np.testing.assert_array_equal(model.key_qpos[ids.home_key], 0.0)
    assert model.geom_fluid[ids.hull, 0] == 1.0  # fluidshape="ellipsoid"


def test_mass_and_inertia_agree_with_table1():
    """The file's numbers are Table 1's (and what the engine would write for defaults)."""
    p = AUVParams()
    split = table1_split(p)
    model = load_model(VEHICLE_MODEL)
    ids = resolve_ids(model, VEHICLE_MODEL)
    assert model.body_mass[ids.body] == p.mass
    assert model.body_inertia[ids.body, 2] == p.inertia_z
    dof = list(ids.dof)
    np.testing.assert_array_equal(model.dof_armature[dof], [split.armature_xy,
                                                            split.armature_xy, -p.N_rdot])
    np.testing.assert_array_equal(model.dof_damping[dof], [split.damping_xy,
                                                           split.damping_xy, -p.N_r])
    np.testing.assert_array_equal(model.dof_dampingpoly[dof, 0], [0.0, 0.0, -p.N_rr])
    gears = model.actuator_gear[list(ids.actuators)]
    np.testing.assert_array_equal(np.diag(gears[:, [0, 1, 5]]), [1.0, split.gear[1], 1.0])
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    np.testing.assert_allclose(M[np.ix_(dof, dof)], np.diag([p.m_u, p.m_u, p.m_r]),
                               rtol=0, atol=1e-12)
    assert split.gear[1] * p.m_v == pytest.approx(p.m_u, rel=1e-15)


def test_scene_adds_cameras_markers_and_video_buffer():
    model = load_model(DEFAULT_MODEL)
    assert model.ncam >= 2
    modes = {mujoco.mjtCamLight(m).name for m in model.cam_mode}
    assert modes & {"mjCAMLIGHT_TRACK", "mjCAMLIGHT_TRACKCOM", "mjCAMLIGHT_TARGETBODY",
                    "mjCAMLIGHT_TARGETBODYCOM"}
    assert (model.vis.global_.offwidth, model.vis.global_.offheight) == (1280, 720)
    assert model.nmocap == 1
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "reference_path") >= 0
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "seabed") >= 0
    assert 1 <= model.nlight <= 2 and not any(model.light_castshadow)


def test_missing_model_path_names_the_path(tmp_path):
    missing = tmp_path / "nope.xml"
    with pytest.raises(ConfigError, match="nope.xml") as info:
        load_model(missing)
    assert str(missing) in str(info.value) and "missing" in str(info.value)
    with pytest.raises(ConfigError, match="directory"):
        load_model(tmp_path)


def test_invalid_model_names_the_path(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body><geom type='nosuch'/></body></worldbody></mujoco>")
    with pytest.raises(ConfigError) as info:
        load_model(bad)
    message = str(info.value)
    assert message.startswith(f"model_path={str(bad)!r} is invalid: expected a valid MJCF file")
    assert "MuJoCo:" in message


def test_model_without_the_vehicle_names_what_is_missing(tmp_path):
    other = tmp_path / "other.xml"
    other.write_text("<mujoco><worldbody><body name='auv'><joint name='x' type='slide'/>"
                     "<geom size='.1'/></body></worldbody></mujoco>")
    model = load_model(other)
    with pytest.raises(ConfigError, match="a model with a joint named 'y'") as info:
        resolve_ids(model, other)
    assert str(other) in str(info.value)


def test_the_free_vehicle_file_holds_what_the_engine_writes_for_the_defaults():
    """models/auv6.xml as filed is the engine's table1 model of the default parameters,
    but for the one value MJCF cannot hold: a free joint has one armature for its six
    dofs, so roll's -K_pdot is written by the engine (the file says so)."""
    from auv_mujoco.mujoco.free import configure_free, resolve_free_ids
    from auv_mujoco.mujoco.model import MODELS_DIR
    from auv_mujoco.vehicles import FREE

    path = MODELS_DIR / FREE.body
    as_filed, written = load_model(path), load_model(path)
    configure_free("table1", written, resolve_free_ids(written, path), AUVParams(),
                   (0.0, 0.0, 0.0))
    for field in ("body_mass", "body_inertia", "body_ipos", "dof_damping", "dof_dampingpoly",
                  "actuator_gear", "site_pos"):
        np.testing.assert_array_equal(getattr(written, field), getattr(as_filed, field),
                                      err_msg=field)
    for field in ("gravity", "density", "viscosity"):
        np.testing.assert_array_equal(getattr(written.opt, field), getattr(as_filed.opt, field),
                                      err_msg=field)
    p = AUVParams()
    np.testing.assert_array_equal(as_filed.dof_armature, 30.0)
    np.testing.assert_array_equal(written.dof_armature,
                                  [30.0, 30.0, 30.0, -p.K_pdot, -p.M_qdot, -p.N_rdot])
