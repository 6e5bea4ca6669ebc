"""What the mutation run found unpinned in controllers/observer.py: the history keeps
the first ``capacity`` estimates and estimating past it goes on without recording (no
IndexError); a reset starts over at d_hat = 0 with an empty record; the gain's range
(0, 1/dt] includes 1/dt itself, and the settling time of another fraction by hand."""

import math

import numpy as np
import pytest

from auv_mujoco import AUVParams
from auv_mujoco.controllers.observer import DisturbanceObserver, check_gain, settling_time
from auv_mujoco.errors import ConfigError
from auv_mujoco.laws import free as free_law
from auv_mujoco.laws.records import free_vehicle

V = np.array([0.3, -0.1, 0.2])
LEVEL = free_law.rotation(*free_law.quaternion(0.0, 0.0, 0.0))


def _observer(capacity):
    return DisturbanceObserver(free_vehicle(AUVParams()), (5.0, 5.0, 5.0), 1e-3, capacity)


def test_estimates_past_the_capacity_are_given_but_not_recorded():
    obs = _observer(1)
    first = obs.estimate(V).copy()
    obs.update(LEVEL, np.zeros(6), np.full(3, 10.0))
    second = obs.estimate(V)  # past the capacity: no error
    # at rest, level and neutral f_1 = 0: d_hat_1 = -h L tau_0 = -1e-3 * 5 * 10
    assert first.tolist() == [0.0, 0.0, 0.0]
    np.testing.assert_allclose(second, [-0.05] * 3, rtol=1e-12)
    assert obs.n == 2
    np.testing.assert_array_equal(obs.recorded(), [first])


def test_a_reset_starts_over_at_zero_with_an_empty_record():
    obs = _observer(3)
    obs.estimate(V)
    obs.update(LEVEL, np.zeros(6), np.full(3, 10.0))
    obs.estimate(V)
    obs.reset()
    assert obs.recorded().shape == (0, 3) and obs.n == 0
    assert obs.history.tolist() == [[0.0] * 3] * 3
    assert obs.estimate(2 * V).tolist() == [0.0, 0.0, 0.0]


def test_the_gain_may_reach_one_over_dt_and_not_beyond():
    assert check_gain((1000, 1.0, 0.5), 1e-3) == (1000.0, 1.0, 0.5)
    with pytest.raises(ConfigError) as err:
        check_gain((1.0, 1000.5, 1.0), 1e-3)
    assert str(err.value) == (
        "ControllerGains.observer_gain[1]=1000.5 is invalid: expected a gain in (0, 1000] "
        "1/s at dt = 0.001 s (the observer's step dt * gain must not exceed 1)")


def test_settling_time_of_another_fraction_by_hand():
    assert settling_time(2.0, 0.5) == pytest.approx(math.log(2.0) / 2.0, rel=1e-15)
    assert settling_time(10.0) == pytest.approx(math.log(100.0) / 10.0, rel=1e-15)
