"""simulate() and the configuration dataclasses: a wrong type is a ConfigError naming the
field, never a raw TypeError/AttributeError/numpy error; numpy numbers and arrays are
accepted wherever a number or a vector is."""

from __future__ import annotations

import numpy as np
import pytest

from auv_mujoco import AUVParams, ConfigError, ControllerGains, Scenario, simulate
from auv_mujoco.validation import check_choice, check_int, check_nesting, check_vector

QUICK = {"duration": 0.05, "dt": 0.01}


@pytest.mark.parametrize("kwargs, message", [
    ({"params": {}}, "params={} is invalid: expected None or an AUVParams, e.g. "
                     "AUVParams(mass=200.0)"),
    ({"gains": "fast"}, "gains='fast' is invalid: expected None or a ControllerGains, e.g. "
                        "ControllerGains(alpha=5.0)"),
    ({"engine": ["analytic"]}, "engine=['analytic'] is invalid: expected one of 'analytic', "
                               "'mujoco'"),
    ({"engine": "mujoco", "model_path": 5}, "model_path=5 is invalid: expected a file path "
                                            "(a string)"),
    ({"reference": np.zeros(3)}, "Scenario.reference='array(shape=(3,), dtype=float64)' is "
                                 "invalid: expected one of 'paper', 'circle', 'helix', "
                                 "'lawnmower'"),
    ({"eta0": np.zeros((3, 1))}, "Scenario.eta0='array(shape=(3, 1), dtype=float64)' is "
                                 "invalid: expected a sequence of 3 numbers"),
    ({"seed": np.float64(3.0)}, "Scenario.seed=np.float64(3.0) is invalid: expected an "
                                "integer"),
])
def test_wrong_types_are_config_errors_naming_the_field(kwargs, message):
    with pytest.raises(ConfigError) as info:
        simulate("pd", **{**QUICK, **kwargs})
    assert str(info.value) == message
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("returned, message", [
    ("abc", "controller=\"returned 'abc'\" is invalid: expected tau of 3 real numbers, "
            "shape (3,)"),
    ([1j, 0, 0], "controller='returned [1j, 0, 0]' is invalid: expected tau of 3 real "
                 "numbers, shape (3,)"),
    ({"X": 1}, "controller=\"returned {'X': 1}\" is invalid: expected tau of 3 real numbers, "
               "shape (3,)"),
    ([1.0, 2.0], "controller='returned shape (2,)' is invalid: expected tau of shape (3,)"),
])
def test_a_callable_controller_returning_no_tau_is_a_config_error(returned, message):
    with pytest.raises(ConfigError) as info:
        simulate(lambda t, eta, nu: returned, **QUICK)
    assert str(info.value) == message


def test_numpy_numbers_and_arrays_are_accepted():
    plain = simulate("hybrid", duration=0.05, dt=0.01, seed=3, noise_std=0.5,
                     eta0=(0.1, 0.0, 0.0), K_s=(500.0, 500.0), memory_window=4,
                     params=AUVParams(mass=190.0))
    numpy = simulate("hybrid", duration=np.float64(0.05), dt=np.float64(0.01),
                     seed=np.int64(3), noise_std=np.float32(0.5),
                     eta0=np.array([0.1, 0.0, 0.0]), K_s=np.array([500.0, 500.0]),
                     memory_window=np.int32(4), params=AUVParams(mass=np.int64(190)))
    np.testing.assert_allclose(numpy.eta, plain.eta, rtol=1e-6, atol=1e-9)
    assert numpy.metadata["seed"] == 3 and type(numpy.metadata["seed"]) is int


def test_dataclasses_store_plain_python_values():
    gains = ControllerGains(mu=np.float32(1.25), K_s=np.array([1.0, 2.0]),
                            memory_window=np.int64(7), saturation=np.full(3, 9.0))
    assert (gains.mu, gains.K_s, gains.memory_window, gains.saturation) == (
        1.25, (1.0, 2.0), 7, (9.0, 9.0, 9.0))
    assert type(gains.memory_window) is int and type(gains.K_s[0]) is float
    scenario = Scenario(seed=np.uint8(4), eta0=np.arange(3), duration=np.array(2.0))
    assert (scenario.seed, scenario.eta0, scenario.duration) == (4, (0.0, 1.0, 2.0), 2.0)
    assert type(scenario.seed) is int


@pytest.mark.parametrize("call, message", [
    (lambda: check_int("n", np.bool_(True)), "n=np.True_ is invalid: expected an integer"),
    (lambda: check_int("n", True), "n=True is invalid: expected an integer"),
    (lambda: check_int("n", np.int64(-2), minimum=0),
     "n=np.int64(-2) is invalid: expected an integer >= 0"),
    (lambda: check_vector("v", np.zeros(2), 3),
     "v='array(shape=(2,), dtype=float64)' is invalid: expected a sequence of 3 numbers"),
    (lambda: check_vector("v", (1.0, 10**400), 2),
     "v[1]=100000000000000000...0000000000000000000 is invalid: expected a finite real "
     "number"),
    (lambda: check_choice("c", ["a"], ("a", "b")), "c=['a'] is invalid: expected one of "
                                                  "'a', 'b'"),
    (lambda: check_nesting("t", [[[1]]], 2),
     "t='<list nested deeper than 2>' is invalid: expected tables and arrays nested at "
     "most 2 deep"),
])
def test_validators_name_the_field(call, message):
    with pytest.raises(ConfigError) as info:
        call()
    assert str(info.value) == message


def test_nesting_is_measured_without_recursion():
    deep: list = []
    for _ in range(100_000):
        deep = [deep]
    with pytest.raises(ConfigError, match="nested at most 16 deep"):
        check_nesting("t", deep)
    assert check_nesting("t", {"a": [[1, 2], {"b": (3,)}]}, 4) == {"a": [[1, 2], {"b": (3,)}]}


@pytest.mark.parametrize("relative, message", [
    (5, "perturbation=5 is invalid: expected a mapping {parameter: relative change}"),
    ([["mass"], 0.1], "perturbation=[['mass'], 0.1] is invalid: expected a mapping "
                      "{parameter: relative change}"),
    ([(["mass"], 0.1)], "perturbation.['mass']=0.1 is invalid: expected a field of AUVParams: "
                        "K_p, K_pdot, K_pp, M_q, M_qdot, M_qq, N_r, N_rdot, N_rr, X_u, X_udot, "
                        "X_uu, Y_v, Y_vdot, Y_vv, Z_w, Z_wdot, Z_ww, buoyancy_ratio, gravity, "
                        "inertia_x, inertia_y, inertia_z, mass, metacentric_height"),
])
def test_perturbed_refuses_what_is_not_a_mapping_of_names(relative, message):
    with pytest.raises(ConfigError) as info:
        AUVParams().perturbed(relative)
    assert str(info.value) == message
    assert AUVParams().perturbed([("mass", np.float32(0.5))]).mass == 185.0 * 1.5


@pytest.mark.parametrize("kwargs, message", [
    ({"K_1": 5.0}, "K_1=5.0 is invalid: expected a ControllerGains field, a Scenario field or "
                   "an option of engine 'analytic' (none); did you mean 'K1'?"),
    ({"duraton": 3.0}, "did you mean 'duration'?"),
    ({"hydrodynamics": "fluid"}, "hydrodynamics='fluid' is invalid: expected an option of "
                                 "engine 'mujoco', not of 'analytic'"),
])
def test_a_misspelt_option_is_named_with_the_closest_name(kwargs, message):
    with pytest.raises(ConfigError) as info:
        simulate("hybrid", duration=0.01, **kwargs)
    assert message in str(info.value)
