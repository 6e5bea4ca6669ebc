"""Thrusters between the controller and the plant (``simulate(..., actuators=
"thrusters")``): the lag's step response is 1 - exp(-t/tau) at the sample times; the
dead band and the limits by hand; a thruster at efficiency 0 gives nothing and
allocation re-plans around it (the lost wrench reported); thrusters without lag or
limits reproduce the ideal forces' trajectory; the analytic and MuJoCo engines agree
with thrusters on both vehicles; the records survive a save and load bit for bit and
the run's hash is not the ideal run's; bad input is one line naming the field."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from auv_mujoco import Result, simulate
from auv_mujoco.actuation import PLANAR_LAYOUT, ThrusterLayout
from auv_mujoco.actuation.dynamics import Actuation
from auv_mujoco.engines import make_engine
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.vehicles import FREE, PLANAR

DT = 1e-3
B = PLANAR_LAYOUT.matrix(PLANAR.slots)


def _constant(w):
    def ctrl(t, eta, nu):
        return np.asarray(w, dtype=float)
    return ctrl


def test_the_lag_step_response_is_one_minus_exp_at_the_sample_times():
    w = (60.0, 20.0, 5.0)  # feasible: the pseudo-inverse's forces, held from t = 0
    r = simulate(_constant(w), duration=0.2, noise_std=0.0, actuators="thrusters")
    u = r.thrust_command[0]
    np.testing.assert_allclose(B @ u, w, atol=1e-12)
    assert np.all(np.abs(u) > 0.5)  # above the dead band
    tau = PLANAR_LAYOUT.thrusters[0].tau
    # the force over step n is the lag's value at its end, t_{n+1}
    expected = u * (1.0 - np.exp(-(r.t[:, None] + DT) / tau))
    np.testing.assert_allclose(r.thrust, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.unmet, 0.0, atol=1e-12)
    assert r.metadata["compiled"] is False
    m = r.metrics()
    assert m["unmet_share"] == 0.0 and m["rms_unmet_X"] < 1e-12
    assert m["max_abs_thrust"] == pytest.approx(np.abs(u).max() * (1 - math.exp(-0.201 / tau)),
                                                rel=1e-12)
    assert r.metadata["actuators"]["layout"]["thrusters"][0]["forward"] == 200.0


def test_dead_band_and_limits_by_hand():
    act = Actuation(PLANAR_LAYOUT, PLANAR.slots, DT, 2)
    # a tiny surge: 0.4 N, each of the four asked 0.4 / (4 cos 45) = 0.14 N < 0.5 N
    act.step(0, 0.0, (0.4, 0.0, 0.0))
    assert np.all(act.commanded[0] == 0.0) and np.all(act.thrust[0] == 0.0)
    # full astern: every thruster at its 160 N reverse limit, the rest reported unmet
    act.step(1, DT, (-5000.0, 0.0, 0.0))
    np.testing.assert_allclose(act.commanded[1], -160.0, atol=1e-9)
    alpha = -math.expm1(-DT / 0.1)
    np.testing.assert_allclose(act.thrust[1], -160.0 * alpha, atol=1e-9)
    np.testing.assert_allclose(act.unmet[1], [-5000 + 640 * math.sqrt(0.5), 0, 0],
                               atol=1e-9)


def test_a_dead_thruster_gives_nothing_and_the_others_take_over():
    w = (40.0, 0.0, 0.0)
    faults = [{"thruster": "front_port", "at": 0.1, "efficiency": 0.0}]
    r = simulate(_constant(w), duration=0.2, noise_std=0.0, actuators="thrusters",
                 thruster_faults=faults)
    after = r.t >= 0.1 - 1e-12
    assert np.all(r.thrust[after, 1] == 0.0) and np.all(r.thrust[~after, 1] > 0.0)
    # re-planned over the three left: they are asked for w exactly
    np.testing.assert_allclose(r.thrust_command[after] @ B.T, np.tile(w, (after.sum(), 1)),
                               atol=1e-12)
    np.testing.assert_allclose(r.unmet, 0.0, atol=1e-12)
    assert r.metadata["actuators"]["faults"] == [
        {"thruster": "front_port", "at": 0.1, "efficiency": 0.0}]
    # three dead thrusters cannot hold a sway and a yaw moment: the loss is reported
    dead = [{"thruster": i, "at": 0.0, "efficiency": 0.0} for i in (0, 1, 2)]
    r = simulate(_constant((0.0, 30.0, 10.0)), duration=0.01, noise_std=0.0,
                 actuators="thrusters", thruster_faults=dead)
    delivered = B[:, 3] * r.thrust_command[:, 3:4]
    np.testing.assert_allclose(r.unmet, np.array([0.0, 30.0, 10.0]) - delivered, atol=1e-9)
    assert np.abs(r.unmet).max() > 1.0


def test_thrusters_without_lag_or_limits_are_the_ideal_forces():
    free = ThrusterLayout("free_of_limits", tuple(
        dataclasses.replace(t, forward=1e9, reverse=1e9, tau=0.0, dead_band=0.0)
        for t in PLANAR_LAYOUT.thrusters))
    ideal = make_engine("analytic", AUVParams(), DT)
    thr = make_engine("analytic", AUVParams(), DT, thrusters=free)
    act = Actuation(free, PLANAR.slots, DT, 500)
    rng = np.random.default_rng(1)
    for e in (ideal, thr):
        e.reset(np.zeros(3), np.zeros(3))
    for n in range(500):
        w = rng.normal(0.0, 300.0, 3)
        ideal.step(w, np.zeros(3))
        thr.step_thrust(act.step(n, n * DT, w), np.zeros(3))
    np.testing.assert_allclose(np.concatenate(thr.state()), np.concatenate(ideal.state()),
                               rtol=0, atol=1e-12)
    assert np.abs(ideal.state()[1]).max() > 0.1  # it moved


@pytest.mark.parametrize("vehicle", [PLANAR, FREE], ids=lambda v: v.name)
def test_the_engines_agree_with_thrusters(vehicle):
    layout = vehicle.thrusters
    k = len(layout)
    rng = np.random.default_rng(2)
    forces = np.clip(np.cumsum(rng.normal(0, 12, (800, k)), axis=0), -160, 200)
    states = []
    for name in ("analytic", "mujoco"):
        e = make_engine(name, AUVParams(), DT, vehicle=vehicle, thrusters=layout)
        with e.session():
            e.reset(np.zeros(vehicle.dof), np.zeros(vehicle.dof))
            for f in forces:
                e.step_thrust(f, np.zeros(3))
        states.append(np.concatenate(e.state()))
    assert np.abs(states[0][:3]).max() > 0.1
    np.testing.assert_allclose(states[1], states[0], rtol=0, atol=1e-9)
    if vehicle is PLANAR:
        m = make_engine("mujoco", AUVParams(), DT, thrusters=layout).model
        ids = [i for i in range(m.nu) if m.actuator(i).name.startswith("thruster_")]
        np.testing.assert_array_equal(m.actuator_forcerange[ids], [[-160.0, 200.0]] * 4)


def test_the_paper_s_hybrid_law_through_thrusters_on_both_engines(tmp_path):
    runs = {e: simulate("hybrid", e, duration=0.3, actuators="thrusters")
            for e in ("analytic", "mujoco")}
    a, m = runs["analytic"], runs["mujoco"]
    np.testing.assert_allclose(m.eta, a.eta, rtol=0, atol=1e-9)
    lower, upper = PLANAR_LAYOUT.bounds()
    assert np.all(a.thrust_command >= lower) and np.all(a.thrust_command <= upper)
    assert np.abs(a.unmet).max() > 100.0  # the switching term saturates the thrusters
    m = a.metrics(t_from=0.1)
    window = a.t >= 0.1
    saturated = np.abs(a.unmet[window]).max(axis=1) > 1e-9 * np.maximum(
        1.0, np.abs(a.tau[window]).max(axis=1))
    assert m["unmet_share"] == saturated.mean() > 0.5
    assert m["rms_unmet_X"] == pytest.approx(np.sqrt(np.mean(a.unmet[window, 0] ** 2)))
    ideal = simulate("hybrid", duration=0.3)
    assert ideal.metadata["config_hash"] != a.metadata["config_hash"]
    assert ideal.thrust is None and "actuators" not in ideal.metadata
    for fmt in ("parquet", "csv"):
        back = Result.load(a.save(tmp_path / fmt, format=fmt))
        for name in ("eta", "tau", "thrust", "thrust_command", "unmet"):
            assert np.array_equal(getattr(back, name), getattr(a, name)), name
        assert back.metadata["config_hash"] == a.metadata["config_hash"]
        assert back.columns()[-1] == "unmet_N"


@pytest.mark.parametrize("kwargs, message", [
    (dict(actuators="real"), "actuators='real' is invalid: expected 'ideal' or 'thrusters' "
                             "(ideal body-frame forces, or the vehicle's thrusters)"),
    (dict(thruster_faults=[{"thruster": 0, "at": 0.0, "efficiency": 0.5}]),
     "thruster_faults=[{'at': 0.0, 'efficiency': 0.5, 'thruster': 0}] is invalid: expected "
     'None unless actuators="thrusters" (ideal forces have no thrusters)'),
    (dict(actuators="thrusters", thruster_faults=[{"thruster": "bow", "at": 0.0,
                                                   "efficiency": 0.5}]),
     "thruster_faults[0].thruster='bow' is invalid: expected a thruster of layout "
     "'vectored4': an index 0..3 or one of 'front_starboard', 'front_port', "
     "'rear_starboard', 'rear_port'"),
    (dict(actuators="thrusters", thruster_faults=[{"thruster": 1, "at": 0.0,
                                                   "efficiency": 1.5}]),
     "thruster_faults[0].efficiency=1.5 is invalid: expected a number in [0, 1] (the share "
     "of its force the thruster still gives)"),
    (dict(actuators="thrusters", thruster_faults=[{"thruster": 1, "at": -1.0,
                                                   "efficiency": 0.5}]),
     "thruster_faults[0].at=-1.0 is invalid: expected a finite time >= 0 [s]"),
    (dict(actuators="thrusters", thruster_faults=[{"thruster": 4, "at": 0.0,
                                                   "efficiency": 0.5, "x": 1}]),
     "thruster_faults[0]={'at': 0.0, 'efficiency': 0.5, 'thruster': 4, 'x': 1} is invalid: "
     'expected a dict with exactly the keys "thruster", "at" and "efficiency"'),
    (dict(actuators="thrusters", thruster_faults=[{"thruster": 1, "at": 0.06,
                                                   "efficiency": 0.5}]),
     "thruster_faults[0].at=0.06 is invalid: expected a time within the run, 0..0.05 s (a "
     "later fault has no effect)"),
    (dict(actuators="thrusters", compiled=True),
     "compiled=True is invalid: expected a supported case: thrusters are not compiled yet"),
    (dict(actuators="thrusters", vehicle="free", thrust_offset=(0.0, 0.0, 0.1)),
     "Scenario.thrust_offset=(0.0, 0.0, 0.1) is invalid: expected (0, 0, 0) with thrusters (each "
     "thruster has its own position)"),
])
def test_bad_actuation_input_is_one_line_before_the_run(kwargs, message):
    with pytest.raises(ConfigError) as err:
        simulate("pd", duration=0.05, **kwargs)
    assert str(err.value) == message


@pytest.mark.parametrize("vehicle, name", [(PLANAR, "auv_thrusters.xml"),
                                           (FREE, "auv6_thrusters.xml")],
                         ids=["planar", "free"])
def test_the_generated_thruster_models_are_the_engine_s(vehicle, name):
    import mujoco

    from auv_mujoco.mujoco.model import MODELS_DIR

    saved = mujoco.MjModel.from_xml_path(str(MODELS_DIR / name))
    built = make_engine("mujoco", vehicle.defaults, DT, vehicle=vehicle,
                        thrusters=vehicle.thrusters).model
    for th in vehicle.thrusters.thrusters:
        key = f"thruster_{th.name}"
        np.testing.assert_array_equal(saved.site(key).pos, th.position)
        np.testing.assert_array_equal(saved.actuator(key).forcerange, [-th.reverse, th.forward])
        # MuJoCo writes 6 significant digits
        np.testing.assert_allclose(saved.actuator(key).gear, built.actuator(key).gear,
                                   rtol=1e-5, atol=1e-6)
    assert saved.nu == built.nu == len(vehicle.actuators) + len(vehicle.thrusters)
