"""Sensors between the plant and the controller: the noise's statistics, the rate
(hold), the latency, the seeded streams, both engines, the default exact state, the
record, the hash, and every refused input."""

import numpy as np
import pytest

from auv_mujoco import Result, RunConfig, simulate
from auv_mujoco.errors import ConfigError
from auv_mujoco.sensing import Sensing, check_sensors
from auv_mujoco.vehicles import VEHICLES

PLANAR, FREE = VEHICLES["planar"], VEHICLES["free"]
DT = 1e-3


def _sensing(sensors, n, seed=0, vehicle=PLANAR):
    return Sensing(check_sensors(sensors, vehicle, DT), vehicle, n, seed)


def _measure_all(sensing, eta, nu):
    for n in range(len(eta)):
        sensing.measure(n, eta, nu)
    return sensing.measured


def _zero(t, eta, nu):
    return np.zeros(3)


def test_noise_is_zero_mean_with_the_given_std():
    # 20000 samples a component: the sample std's standard error is std/sqrt(2N) =
    # 0.5 %, the mean's std/sqrt(N) = 0.7 % of std; tolerances ~5 and ~4.5 of those.
    n = 20000
    eta, nu = np.zeros((n, 3)), np.zeros((n, 3))
    m = _measure_all(_sensing({"position": {"std": 0.05}, "velocity": {"std": 0.01}},
                              n, seed=7), eta, nu)
    for j, std in enumerate((0.05, 0.05, 0.01, 0.01)):
        assert abs(m[:, j].std() / std - 1) < 0.025
        assert abs(m[:, j].mean()) < 0.03 * std
    # the components are independent of one another
    assert abs(np.corrcoef(m[:, 0], m[:, 1])[0, 1]) < 0.03


def test_value_changes_only_at_sample_instants_and_is_held():
    n, period, delay = 3000, 500, 200  # 2 Hz, 0.2 s at dt = 1 ms
    rng = np.random.default_rng(1)
    eta, nu = rng.standard_normal((n, 3)), rng.standard_normal((n, 3))
    s = _sensing({"position": {"std": 0.05, "rate": 2.0, "latency": 0.2}}, n)
    m = _measure_all(s, eta, nu)
    changes = np.flatnonzero(np.any(np.diff(m, axis=0) != 0, axis=1)) + 1
    np.testing.assert_array_equal(changes, np.arange(delay + period, n, period))
    # between changes, the value of the sample instant it shows, plus that instant's noise
    noise = m - eta[[s.instant(s.specs[0], k) for k in range(n)], :2]
    assert len({tuple(row) for row in np.round(noise[delay:delay + period], 15)}) == 1


def test_latency_with_std_zero_is_the_true_state_that_many_steps_before():
    r = simulate("pd", duration=0.2, sensors={"position": {"latency": 0.05},
                                              "heading": {"latency": 0.01}})
    np.testing.assert_array_equal(r.measured[50:, :2], r.eta[:-50, :2])
    np.testing.assert_array_equal(r.measured[10:, 2], r.eta[:-10, 2])
    # before the first delayed sample arrives: sample 0
    np.testing.assert_array_equal(r.measured[:50, :2], np.tile(r.eta[0, :2], (50, 1)))
    assert r.measured_names == ("x", "y", "psi")
    # the controller saw the measured state: its first command is that of the exact
    # state at t = 0, and differs once the true state has moved
    exact = simulate("pd", duration=0.2)
    assert np.array_equal(r.tau[0], exact.tau[0]) and not np.allclose(r.tau, exact.tau)


def test_latency_plus_noise_is_the_delayed_true_state_plus_that_sensors_stream():
    n = 400
    rng = np.random.default_rng(2)
    eta, nu = rng.standard_normal((n, 3)), rng.standard_normal((n, 3))
    delayed = _measure_all(_sensing({"velocity": {"std": 0.1, "latency": 0.03}}, n), eta, nu)
    prompt = _measure_all(_sensing({"velocity": {"std": 0.1}}, n), eta, nu)
    # measured[n] = nu[n - 30] + z_(n - 30): the noise travels with its sample
    np.testing.assert_allclose(delayed[30:] - nu[:-30, :2], prompt[:-30] - nu[:-30, :2],
                               rtol=0, atol=1e-15)


def test_same_seed_same_numbers_and_streams_independent_of_the_disturbance():
    sensors = {"position": {"std": 0.05, "rate": 20.0}, "heading": {"std": 0.01}}
    a = simulate(_zero, duration=0.3, seed=4, sensors=sensors)
    b = simulate(_zero, duration=0.3, seed=4, sensors=sensors)
    assert np.array_equal(a.measured, b.measured) and np.array_equal(a.eta, b.eta)
    other = simulate(_zero, duration=0.3, seed=5, sensors=sensors)
    assert not np.allclose(a.measured - a.eta[:, :3], other.measured - other.eta[:, :3])
    # a controller that ignores the state: the true run is bit for bit the run without
    # sensors (the disturbance E keeps its numbers)
    plain = simulate(_zero, duration=0.3, seed=4)
    assert np.array_equal(a.eta, plain.eta) and np.array_equal(a.nu, plain.nu)
    # adding the heading sensor leaves the position sensor's noise as it was
    alone = simulate(_zero, duration=0.3, seed=4, sensors={"position": sensors["position"]})
    assert np.array_equal(alone.measured, a.measured[:, :2])


def test_engines_give_the_same_measurements_of_the_same_state():
    sensors = {"position": {"std": 0.05, "rate": 10.0, "latency": 0.02},
               "velocity": {"std": 0.01, "rate": 50.0}, "attitude": {"std": 0.01}}
    runs = [simulate("pd", engine, duration=0.3, dof=6, sensors=sensors)
            for engine in ("analytic", "mujoco")]
    a, m = runs
    assert a.measured_names == ("x", "y", "z", "phi", "theta", "u", "v", "w")
    true = [np.hstack([r.eta[:, :5], r.nu[:, :3]]) for r in runs]
    assert np.abs(true[0] - true[1]).max() < 1e-9      # the engines agree on the state
    assert np.abs(a.measured - m.measured).max() < 1e-9  # and on what was measured
    assert np.abs(a.measured - true[0]).max() > 1e-3     # which is not the state


def test_default_is_the_exact_state():
    r = simulate("hybrid", duration=0.05, sensors=None)
    plain = simulate("hybrid", duration=0.05)
    assert r.measured is None and "sensors" not in r.metadata
    assert r.metadata["config_hash"] == plain.metadata["config_hash"]
    for field in ("eta", "nu", "tau"):
        assert np.array_equal(getattr(r, field), getattr(plain, field))


def test_saved_and_loaded_with_the_run_and_hashed(tmp_path):
    sensors = {"position": {"std": 0.05, "rate": 100.0, "latency": 0.01}}
    r = simulate("pd", duration=0.1, sensors=sensors)
    for fmt in ("parquet", "csv"):
        back = Result.load(r.save(tmp_path / fmt, format=fmt))
        assert np.array_equal(back.measured, r.measured)
        assert back.measured_names == ("x", "y")
        assert "measured_x" in back.columns()
    keys = {simulate("pd", duration=0.1, sensors=s).metadata["config_hash"]
            for s in (None, sensors, {"position": {**sensors["position"], "std": 0.06}})}
    assert len(keys) == 3
    # a seed that draws only the sensors' noise acts, and is in the hash
    seeded = [simulate("pd", duration=0.1, noise_std=0.0, seed=s, sensors=sensors)
              for s in (1, 2)]
    assert seeded[0].metadata["config_hash"] != seeded[1].metadata["config_hash"]
    assert not np.array_equal(seeded[0].measured, seeded[1].measured)


def test_compiled_loop_says_sensors_are_not_compiled():
    with pytest.raises(ConfigError, match="sensors are not compiled yet"):
        simulate("hybrid", duration=0.01, compiled=True, sensors={"heading": {"std": 0.1}})


@pytest.mark.parametrize("sensors, vehicle, message", [
    ({"gps": {}}, PLANAR, "sensors='gps' is invalid: expected a sensor name: position, "
     "heading, attitude, velocity, angular_rate"),
    ({"positon": {"std": 1.0}}, PLANAR, "did you mean 'position'?"),
    ({"attitude": {"std": 0.1}}, PLANAR, "sensors.attitude={'std': 0.1} is invalid: "
     "expected a sensor of vehicle 'planar' (position, heading, velocity, angular_rate): "
     "it has no roll phi and pitch theta"),
    ({"position": {"std": -0.1}}, PLANAR, "sensors.position.std=-0.1 is invalid: expected "
     "a standard deviation >= 0"),
    ({"position": {"rate": 2000.0}}, PLANAR, "sensors.position.rate=2000.0 is invalid: "
     "expected a rate in (0, 1000] Hz (at most one sample per step of dt=0.001 s)"),
    ({"position": {"rate": 0.0}}, PLANAR, "sensors.position.rate=0.0 is invalid"),
    ({"position": {"rate": 3.0}}, PLANAR, "sensors.position.rate=3.0 is invalid: expected "
     "a rate whose period 1/rate is a whole number of steps of dt=0.001 s (the nearest: "
     "3.003 or 2.994 Hz)"),
    ({"velocity": {"latency": -0.1}}, PLANAR, "sensors.velocity.latency=-0.1 is invalid: "
     "expected a delay >= 0 [s]"),
    ({"velocity": {"latency": 0.0005}}, PLANAR, "sensors.velocity.latency=0.0005 is "
     "invalid: expected a latency of a whole number of steps of dt=0.001 s"),
    ({"heading": {"std": "0.1"}}, PLANAR, "sensors.heading.std='0.1' is invalid: expected "
     "a finite number"),
    ({"heading": {"std": float("nan")}}, PLANAR, "sensors.heading.std=nan is invalid"),
    ({"heading": {"sd": 0.1}}, PLANAR, "sensors.heading=['sd'] is invalid: expected a dict "
     "with the keys std, rate and latency (each optional)"),
    ({"heading": {}}, PLANAR, "sensors.heading={} is invalid: expected a sensor with noise, "
     "a rate below 1/dt or a latency (this one gives the exact state: leave it out)"),
    ({}, PLANAR, "sensors={} is invalid: expected None (the exact state) or a dict"),
    ("position", FREE, "sensors='position' is invalid"),
])
def test_bad_sensor_input_is_one_line_naming_the_field(sensors, vehicle, message):
    with pytest.raises(ConfigError) as info:
        check_sensors(sensors, vehicle, DT)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_bad_sensor_input_is_refused_before_the_run():
    with pytest.raises(ConfigError, match=r"sensors\.attitude="):
        simulate("pd", duration=1e4, sensors={"attitude": {"std": 0.1}})  # refused at once


def test_sensors_beside_a_run_config_name_the_way_that_works():
    config = RunConfig.from_options("pd", duration=0.05)
    with pytest.raises(ConfigError) as info:
        simulate(config, sensors={"position": {"std": 0.1, "rate": 100.0}})
    assert str(info.value) == (
        "sensors='given with a RunConfig' is invalid: expected None with a RunConfig "
        "(sensors are not part of one: run simulate(config.controller, config.engine, "
        "**config.simulate_kwargs(), sensors=...))")
    run = simulate(config.controller, config.engine, **config.simulate_kwargs(),
                   sensors={"position": {"std": 0.1, "rate": 100.0}})
    assert run.measured.shape == (51, 2)


def test_two_spellings_of_one_sensor_are_one_run_and_a_latency_past_the_run_is_refused():
    runs = [simulate("pd", duration=0.02, seed=1, sensors={"position": {
        "std": 0.01, "rate": rate, "latency": latency}})
        for rate, latency in ((500.0, 0.002), (500.0000001, 0.0020000000001))]
    assert runs[0].metadata["config_hash"] == runs[1].metadata["config_hash"]
    assert np.array_equal(runs[0].measured, runs[1].measured)
    assert runs[1].metadata["sensors"]["sensors"]["position"]["rate"] == 500.0
    with pytest.raises(ConfigError) as info:
        simulate("pd", duration=0.02, sensors={"position": {"std": 0.01, "latency": 0.05}})
    assert str(info.value) == ("sensors.position.latency=0.05 is invalid: expected a latency "
                               "shorter than the run (0.02 s): no sample of this one would "
                               "ever arrive")
