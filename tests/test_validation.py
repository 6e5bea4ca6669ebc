"""Every invalid field raises a ConfigError (a ValueError) naming it."""

import math

import pytest

from auv_mujoco import AUVParams, ConfigError, ControllerGains, Scenario, simulate
from auv_mujoco.noise import disturbance_sequence

PARAM_CASES = [("mass", -1.0), ("mass", 0.0), ("inertia_z", -5.0), ("mass", math.nan),
               ("mass", "heavy"), ("mass", True)]
PARAM_CASES += [(name, 1.0) for name in ("X_u", "Y_v", "N_r", "X_udot", "Y_vdot", "N_rdot",
                                         "X_uu", "Y_vv", "N_rr")]
PARAM_CASES += [("X_u", math.inf)]


@pytest.mark.parametrize("field, value", PARAM_CASES)
def test_auv_params_reject(field, value):
    with pytest.raises(ConfigError, match=rf"AUVParams\.{field}=") as info:
        AUVParams(**{field: value})
    assert isinstance(info.value, ValueError)
    assert "expected" in str(info.value)


GAIN_CASES = [("alpha", 0.0), ("alpha", -1.0), ("mu", 0.0), ("mu", 2.0), ("mu", 2.5),
              ("mu", -0.5), ("K_s", (1.0,)), ("K_s", (-1.0, 1.0)), ("K1", "big"),
              ("K2", (1.0, math.nan)), ("K3", (1, 2, 3)), ("surface", "grunwald"),
              ("equivalent", "exact"), ("hybrid_sign", "-"), ("yaw", "track"),
              ("yaw_kp", -1.0), ("yaw_kd", math.inf), ("switching", "tanh"),
              ("boundary_layer", 0.0), ("saturation", (1.0, 1.0, 0.0)),
              ("saturation", (1.0, 1.0)), ("memory_window", 0), ("memory_window", 1.5)]


@pytest.mark.parametrize("field, value", GAIN_CASES)
def test_controller_gains_reject(field, value):
    with pytest.raises(ConfigError, match=rf"ControllerGains\.{field}"):
        ControllerGains(**{field: value})


def test_mu_message_names_allowed_range():
    with pytest.raises(ConfigError, match=r"mu=2\.5 is invalid: expected a value in \(0, 2\)"):
        ControllerGains(mu=2.5)


SCENARIO_CASES = [("duration", 0.0), ("duration", -3.0), ("dt", 0.0), ("dt", -1e-3),
                  ("dt", 2.0), ("seed", -1), ("seed", 1.5), ("noise_std", -0.1),
                  ("reference", "spiral"), ("eta0", (0.0, 0.0)), ("nu0", (0, 0, math.nan)),
                  ("position_limit", 0.0), ("velocity_limit", -1.0)]


@pytest.mark.parametrize("field, value", SCENARIO_CASES)
def test_scenario_rejects(field, value):
    with pytest.raises(ConfigError, match=rf"Scenario\.{field}"):
        Scenario(**{field: value})


def test_dt_longer_than_duration():
    with pytest.raises(ConfigError, match=r"Scenario\.dt=0\.5 .*<= duration"):
        Scenario(duration=0.1, dt=0.5)


def test_perturbation_rejects_unknown_field_and_collapse():
    with pytest.raises(ConfigError, match=r"perturbation\.weight"):
        AUVParams().perturbed({"weight": 0.1})
    with pytest.raises(ConfigError, match=r"perturbation\.mass=-1\.0.*> -1"):
        AUVParams().perturbed({"mass": -1.0})
    assert AUVParams().perturbed({"mass": 0.2}).mass == pytest.approx(222.0)


def test_simulate_rejects_unknown_controller_engine_and_option():
    with pytest.raises(ConfigError, match=r"controller='lqr'.*'fsmc'.*'hybrid'.*'pd'"):
        simulate("lqr", duration=0.01)
    with pytest.raises(ConfigError, match=r"engine='bullet'.*'analytic'"):
        simulate("pd", "bullet", duration=0.01)
    with pytest.raises(ConfigError, match=r"gain=1.*an option of engine 'analytic'"):
        simulate("pd", duration=0.01, gain=1)
    with pytest.raises(ConfigError, match=r"controller.*shape"):
        simulate(lambda t, eta, nu: [1.0, 2.0], duration=0.01)


def test_noise_sigma_validated():
    with pytest.raises(ConfigError, match=r"noise_std\[1\]"):
        disturbance_sequence(10, (0.1, -1.0, 0.1), 0)


def test_registry_defers_imports_and_names_every_entry():
    from auv_mujoco.registry import Registry

    reg = Registry("widget")

    @reg.register("plain")
    class Plain:
        pass

    reg.defer("late", "fractions:Fraction")  # importable, but never registers itself
    assert sorted(reg) == ["late", "plain"] and not reg.loaded("late")
    with pytest.raises(ConfigError, match=r"widget='nope'.*'late', 'plain'"):
        reg.lookup("nope")
    with pytest.raises(RuntimeError, match="did not register itself as 'late'"):
        reg.lookup("late")
    assert reg.lookup("plain") is Plain and Plain.name == "plain"
