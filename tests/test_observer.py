"""The free vehicle's disturbance observer (Chen 2000): a constant force disturbance (a
plant 1 % lighter than its buoyancy) estimated to 1 % within ln(100)/L, with the discrete
first-order error (1 - h L)^n; its gains checked with the range they accept; refused where
it would act on nothing; and, as a study, the hybrid law in a current with and without it."""

import math

import numpy as np
import pytest

from auv_mujoco import AUVParams, Result, simulate
from auv_mujoco.controllers import ControllerGains, make_controller
from auv_mujoco.controllers.observer import settling_time
from auv_mujoco.controllers.six_dof import on_vehicle
from auv_mujoco.errors import ConfigError
from auv_mujoco.laws import free as free_law
from auv_mujoco.laws.records import free_vehicle
from auv_mujoco.reference import make_reference
from auv_mujoco.vehicles import FREE

L = 20.0  # 1/s: to 1 % in ln(100) / 20 = 0.23 s
GAINS = ControllerGains(observer="disturbance", observer_gain=(L, L, L))


@pytest.fixture(scope="module")
def heavy():
    """0.4 s on the helix with buoyancy 1 % above the weight, which the law's model
    does not know: a constant upward force (B - W) in heave while the hull is level."""
    return simulate("hybrid", "analytic", duration=0.4, vehicle="free", reference="helix",
                    gains=GAINS, plant_perturbation={"buoyancy_ratio": 0.01})


def test_a_constant_disturbance_is_estimated_to_one_percent_in_its_settling_time(heavy):
    p = AUVParams()
    d = 0.01 * p.mass * p.gravity  # N, up: body +z while level
    est = heavy.disturbance_estimate
    assert est.shape == (heavy.t.shape[0], 3)
    assert est[0] == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)  # it starts at 0
    h, n = 1e-3, np.arange(heavy.t.shape[0])
    # the discrete closed form: the error falls by (1 - h L) a step (to 0.2 % of d, measured
    # 0.13 %: the drag changes within each step while the model holds it)
    np.testing.assert_allclose(est[:, 2], d * (1.0 - (1.0 - h * L) ** n), rtol=0,
                               atol=2e-3 * d)  # 0.2 %: the drag moves within each step
    after = heavy.t >= settling_time(L)
    assert settling_time(L) == pytest.approx(math.log(100.0) / L)
    assert np.abs(est[after, 2] - d).max() <= 0.01 * d
    assert np.abs(est[heavy.t <= 0.5 * settling_time(L), 2] - d).max() > 0.05 * d
    assert np.abs(est[:, :2]).max() <= 0.01 * d  # level: little in surge or sway


def test_the_estimate_is_compensated_in_the_force_by_hand():
    """Two calls at the same state: the first estimate is 0 (the same force as without
    the observer); the second, by the auxiliary-variable step from z_0 = -L M v,
    d_hat_1 = -h L (f_1 + tau_0), is subtracted from (X, Y, Z) and nothing else."""
    h, p = 1e-3, free_vehicle(AUVParams())
    plain, observed = (on_vehicle(make_controller("hybrid", AUVParams(), g,
                                                  make_reference("helix"), h), FREE)
                       for g in (ControllerGains(), GAINS))
    eta = np.array([0.1, -0.2, 0.3, 0.05, -0.04, 0.2])
    nu = np.array([0.3, 0.1, -0.05, 0.02, 0.03, 0.04])
    tau0 = observed(0.0, eta, nu)
    np.testing.assert_array_equal(tau0, plain(0.0, eta, nu))
    R = free_law.rotation(*free_law.quaternion(*eta[3:]))
    f0 = np.array(free_law.forces(p, R, *nu, 0.0, 0.0)[:3])
    d1 = -h * L * (f0 + tau0[:3])
    diff = observed(h, eta, nu) - plain(h, eta, nu)
    np.testing.assert_allclose(diff[:3], -d1, rtol=1e-12, atol=1e-12)
    assert diff[3:].tolist() == [0.0, 0.0, 0.0]
    np.testing.assert_allclose(observed.disturbance_estimate, [(0, 0, 0), d1], atol=1e-12)


@pytest.mark.parametrize(("gain", "message"), [
    ((5.0, 0.0, 5.0), "ControllerGains.observer_gain[1]=0.0 is invalid: expected > 0"),
    ((5.0, 5.0), "ControllerGains.observer_gain=(5.0, 5.0) is invalid: expected a sequence "
                 "of 3 numbers"),
])
def test_bad_gains_are_one_line(gain, message):
    with pytest.raises(ConfigError) as err:
        ControllerGains(observer="disturbance", observer_gain=gain)
    assert str(err.value) == message


def test_a_gain_beyond_the_step_names_its_range():
    with pytest.raises(ConfigError) as err:
        simulate("hybrid", vehicle="free", reference="helix", duration=0.01,
                 gains=ControllerGains(observer="disturbance", observer_gain=(5, 5, 1500)))
    assert str(err.value) == (
        "ControllerGains.observer_gain[2]=1500.0 is invalid: expected a gain in (0, 1000] "
        "1/s at dt = 0.001 s (the observer's step dt * gain must not exceed 1)")


def test_an_unknown_observer_is_refused():
    with pytest.raises(ConfigError) as err:
        ControllerGains(observer="luenberger")
    assert str(err.value) == ("ControllerGains.observer='luenberger' is invalid: expected "
                              "one of 'none', 'disturbance'")


@pytest.mark.parametrize("kw", [{}, {"vehicle": "free"}])
def test_the_observer_where_it_acts_on_nothing_is_refused(kw):
    """The planar vehicle, and the free vehicle on a reference in the plane (whose laws
    are the planar ones), have no observer: one error before the run."""
    with pytest.raises(ConfigError) as err:
        simulate("hybrid", duration=0.01, gains=GAINS, **kw)
    assert str(err.value) == (
        "observer='disturbance' is invalid: expected an option that acts on this run: "
        "observer acts on the free vehicle tracking a reference in depth ('helix' or "
        "'lawnmower'), so it would have no effect")


def test_a_result_with_an_estimate_of_another_shape_is_refused(heavy):
    with pytest.raises(ConfigError, match=r"Result.disturbance_estimate=.*shape \(401, 3\)"):
        Result(t=heavy.t, eta=heavy.eta, nu=heavy.nu, eta_d=heavy.eta_d, tau=heavy.tau,
               disturbance_estimate=heavy.disturbance_estimate[:-1])


def _rms(r, t_from=5.0):
    e = make_reference("helix").sample_xyz(r.t) - r.eta[:, :3]
    return math.sqrt(np.mean(np.sum(e[r.t >= t_from] ** 2, axis=1)))


@pytest.mark.slow
@pytest.mark.parametrize("current", [{"speed": 0.2},
                                     {"speed": 0.2, "std": 0.05, "time_constant": 30.0}])
def test_in_a_current_the_observer_keeps_the_still_water_tracking(current):
    """20 s on the helix, RMS of the 3-D error over t >= 5 s: with the observer (default
    gains, 5 1/s) at most twice the still-water RMS plus 1 mm (measured: still 0.124 mm;
    constant 0.2 m/s current 0.124 mm, Gauss-Markov 0.180 mm; without the observer
    17.9 mm and 72.2 mm)."""
    kw = {"duration": 20.0, "vehicle": "free", "reference": "helix"}
    still = simulate("hybrid", **kw)
    observed = simulate("hybrid", current=current, gains=ControllerGains(
        observer="disturbance"), **kw)
    blind = simulate("hybrid", current=current, **kw)
    assert _rms(observed) <= 2 * _rms(still) + 1e-3
    assert _rms(blind) > 5 * _rms(observed)
