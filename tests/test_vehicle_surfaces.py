"""The surfaces read the vehicle as a value: a result's planar columns, the render
scene's qpos, the suite's physics and tasks, the policy's state and the study's
comparison all come from the :class:`~auv_mujoco.vehicles.Vehicle`'s data (its slots,
joint, scene, motors), not from a test of ``dof``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auv_mujoco import suite  # first: it picks the off-screen GL backend
from auv_mujoco.result import COLUMNS, Result
from auv_mujoco.suite.policy import ControllerPolicy
from auv_mujoco.vehicles import FREE, PLANAR, VEHICLES, vehicle_of

# The explicit columns of (x, y, psi), (u, v, r), (X, Y, N) in each vehicle's state.
PLANAR_COLUMNS = {"planar": [0, 1, 2], "free": [0, 1, 5]}


def _result(vehicle, n=5, seed=0):
    rng = np.random.default_rng(seed)
    w = vehicle.dof
    return Result(t=np.arange(n) * 0.1, eta=rng.normal(size=(n, w)),
                  nu=rng.normal(size=(n, w)), eta_d=rng.normal(size=(n, 3)),
                  tau=rng.normal(size=(n, w)))


@pytest.mark.parametrize("name", list(VEHICLES))
def test_result_planar_projection_is_the_vehicles_planar_slots(name):
    from auv_mujoco.result import columns_of

    vehicle = VEHICLES[name]
    r = _result(vehicle)
    assert r.vehicle is vehicle and vehicle_of(r) is vehicle
    cols = PLANAR_COLUMNS[name]
    for view, field in ((r.planar_eta, "eta"), (r.planar_nu, "nu"), (r.planar_tau, "tau")):
        np.testing.assert_array_equal(view(), getattr(r, field)[:, cols])
    assert r.columns() == COLUMNS[vehicle.dof] == columns_of(vehicle)
    assert set(r.metrics()) - set(_result(PLANAR).metrics()) == {
        f"max_abs_{n}" for n, s in zip(vehicle.eta_names, vehicle.slots, strict=True)
        if s in (2, 3, 4)}


def test_result_projection_follows_the_vehicle_data(monkeypatch):
    """A free vehicle whose planar slots were elsewhere would project elsewhere: the
    projection reads the data, not the width."""
    import types

    # (a Vehicle refuses slots out of order: the stand-in has only what the result reads)
    from auv_mujoco.vehicles.base import ETA_NAMES

    slots = (0, 1, 5, 2, 3, 4)
    moved = types.SimpleNamespace(name="moved", dof=6, slots=slots, planar_slots=(0, 1, 2),
                                  eta_names=tuple(ETA_NAMES[i] for i in slots))
    r = _result(FREE)
    monkeypatch.setattr(Result, "vehicle", property(lambda self: moved))
    np.testing.assert_array_equal(r.planar_eta(), r.eta[:, [0, 1, 2]])
    assert set(r.metrics()) >= {"max_abs_z", "max_abs_phi", "max_abs_theta"}
    assert r.metrics()["max_abs_z"] == float(np.abs(r.eta[:, 3]).max())


def test_render_track_writes_the_free_joints_quaternion_from_the_vehicle():
    from auv_mujoco.laws.free import quaternion
    from auv_mujoco.mujoco.families import FAMILIES
    from auv_mujoco.render.scene import Track
    from auv_mujoco.render.settings import RenderSettings

    for vehicle in VEHICLES.values():
        r = _result(vehicle, n=4)
        track = Track.from_result(r, r.t, RenderSettings(width=64, height=48))
        assert track.vehicle is vehicle
        expected = FAMILIES[vehicle.family].pose_to_qpos(vehicle, r.eta)
        np.testing.assert_array_equal(track.qpos, expected)
    # The free joint: position then the unit quaternion of (phi, theta, psi).
    q = getattr(quaternion, "py_func", quaternion)
    free = _result(FREE, n=3)
    qpos = FAMILIES["free"].pose_to_qpos(FREE, free.eta)
    assert qpos.shape == (3, 7)
    np.testing.assert_array_equal(qpos[:, :3], free.eta[:, :3])
    np.testing.assert_array_equal(qpos[:, 3:], [q(*row[3:6]) for row in free.eta])
    np.testing.assert_allclose(np.linalg.norm(qpos[:, 3:], axis=1), 1.0, rtol=1e-14)
    assert (PLANAR.family, FREE.family) == ("planar", "free")


@pytest.mark.parametrize("task", list(suite.ALL_TASKS))
def test_suite_builds_each_task_from_its_vehicle(task):
    env = suite.load(task, {"random": 1, "time_limit": 0.02})
    vehicle = vehicle_of(suite.TASK_VEHICLES[task])
    assert env.task.vehicle is vehicle and env.physics.vehicle is vehicle
    assert env.action_spec().name == ",".join(vehicle.actuators)
    assert env.task.limits.names == vehicle.actuators
    names = [env.physics.model.id2name(i, "actuator") for i in range(env.physics.model.nu)]
    assert names == list(vehicle.actuators)
    time_step = env.reset()
    eta, nu = ControllerPolicy.state(time_step.observation, vehicle)
    assert eta.shape == nu.shape == (vehicle.dof,)
    wrapped = np.angle(np.exp(1j * (eta - env.physics.pose())))  # psi modulo 2 pi
    np.testing.assert_allclose(wrapped, 0.0, rtol=0, atol=1e-12)
    unit = env.physics.pose_units()
    pose = time_step.observation["pose"]
    assert len(pose) == 4 + sum(2 if s in (3, 4) else 1 for s in vehicle.slots
                                if s in (2, 3, 4))
    assert all(abs(pose[i]) <= 1.0 for i in unit) and set(unit) >= {2, 3}


def test_depth_track_refuses_a_vehicle_in_the_plane():
    from auv_mujoco.errors import ConfigError
    from auv_mujoco.reference import SineReference
    from auv_mujoco.suite.auv import DepthTrack

    with pytest.raises(ConfigError, match=r"^vehicle='planar' is invalid: expected a vehicle "
                       r"that moves in depth, roll and pitch \(depth_track holds them\)$"):
        DepthTrack(SineReference(), vehicle=PLANAR)


def test_policy_state_inverts_the_bounded_pose_of_each_vehicle():
    from auv_mujoco.suite.physics import pose_layout

    for vehicle in VEHICLES.values():
        eta = np.array([0.3, -1.2, 0.4, 0.2, -0.1, 2.5])[:vehicle.dof]
        pose = [eta[i] if k == "value" else getattr(math, k)(eta[i])
                for i, k in pose_layout(vehicle)]
        got, _ = ControllerPolicy.state({"pose": pose, "velocity": np.zeros(vehicle.dof)})
        np.testing.assert_allclose(got, eta, rtol=0, atol=1e-15)


def test_comparison_takes_the_vehicle():
    from auv_mujoco.studies.comparison import OPEN_LOOPS, compare, position_angle

    for vehicle in VEHICLES.values():
        dev, mj, an = compare(OPEN_LOOPS[vehicle.name], vehicle=vehicle, duration=0.01)
        assert mj.vehicle is an.vehicle is vehicle and dev.shape == (vehicle.dof,)
    assert position_angle([1, 2, 3, 4, 5, 6], FREE) == [3.0, 6.0]
    assert position_angle([1, 2, 3], PLANAR) == [2.0, 3.0]
