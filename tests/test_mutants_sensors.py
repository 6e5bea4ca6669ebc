"""Hand values that the mutation run found unpinned in sensing/sensors.py: each
sensor's noise is its own documented stream, ``SeedSequence([seed, 0x73656E73, code])``
with the codes position 1, heading 2, attitude 3, velocity 4, angular_rate 5 (never
renumbered: a saved run's measurements depend on them); a latency within 1e-9 of a
whole number of steps (relative, inclusive) is that many steps, and beyond it refused; and the
nearest rates suggested for a rate above half of 1/dt."""

import numpy as np
import pytest

from auv_mujoco.errors import ConfigError
from auv_mujoco.sensing import Sensing, check_sensors
from auv_mujoco.vehicles import VEHICLES

FREE = VEHICLES["free"]
DT = 1e-3
CODES = {"position": 1, "heading": 2, "attitude": 3, "velocity": 4, "angular_rate": 5}
WIDTH = {"position": 3, "heading": 1, "attitude": 2, "velocity": 3, "angular_rate": 3}


def test_each_sensor_s_noise_is_its_own_documented_stream():
    n, seed, std = 4, 11, 0.5
    sensors = {name: {"std": std} for name in CODES}
    s = Sensing(check_sensors(sensors, FREE, DT), FREE, n, seed)
    for k in range(n):
        s.measure(k, np.zeros((n, 6)), np.zeros((n, 6)))
    col = 0
    for name, code in CODES.items():
        rng = np.random.default_rng(np.random.SeedSequence([seed, 0x73656E73, code]))
        expected = rng.standard_normal((n, WIDTH[name])) * std
        np.testing.assert_array_equal(s.measured[:, col:col + WIDTH[name]], expected, name)
        col += WIDTH[name]
    assert col == s.measured.shape[1] == 12


def test_a_latency_within_1e_9_of_whole_steps_is_that_many_steps():
    (spec,) = check_sensors({"velocity": {"latency": 0.1 * (1 + 5e-10)}}, FREE, DT)
    assert spec.delay == 100
    with pytest.raises(ConfigError) as err:
        check_sensors({"velocity": {"latency": 0.1 * (1 + 2e-9)}}, FREE, DT)
    assert str(err.value).endswith("is invalid: expected a latency of a whole number of "
                                   "steps of dt=0.001 s")


def test_the_nearest_rates_above_half_of_one_over_dt():
    # 700 Hz at dt = 1 ms: a period of 1.43 steps, between 1 (1000 Hz) and 2 (500 Hz)
    with pytest.raises(ConfigError) as err:
        check_sensors({"position": {"rate": 700.0}}, FREE, DT)
    assert str(err.value) == (
        "sensors.position.rate=700.0 is invalid: expected a rate whose period 1/rate is a "
        "whole number of steps of dt=0.001 s (the nearest: 1000 or 500 Hz)")


def test_the_whole_step_tolerance_is_inclusive():
    # at dt = 1 s a latency of 1e-9 s is exactly 1e-9 of a step from 0 steps: accepted
    (spec,) = check_sensors({"velocity": {"std": 0.1, "latency": 1e-9}}, FREE, 1.0)
    assert spec.delay == 0
