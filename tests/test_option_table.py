"""Options act or are refused: the option table (auv_mujoco.vehicles.options) against the
physics, on every surface that takes options; a run's identity is never coerced; the
loop owns its state; a study's per-case fields belong to the study."""

from __future__ import annotations

import dataclasses
import json
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from auv_mujoco import ConfigError, simulate
from auv_mujoco import runconfig as runconfig_module
from auv_mujoco.controllers import CONTROLLERS, ControllerGains
from auv_mujoco.params import AUVParams
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.study import RunSpec, check_study_options
from auv_mujoco.sweep.grid import SweepSpec
from auv_mujoco.vehicles import FREE, PLANAR, VEHICLES, vehicle_named, vehicle_of_dof
from auv_mujoco.vehicles.options import FOUR_AXIS_GAINS, GAIN_MODES, inactive_options

# 20 steps from a start on the path (so that the sliding surface is inside the boundary
# layer) but turned, rolled, pitched and below it, so that every gain that acts moves
# the numbers.
EXCITED = {3: {"eta0": (0.0, 0.0, 0.4), "nu0": (0.0, 0.0, -0.1)},
           6: {"eta0": (0.0, 0.0, 0.1, 0.1, 0.05, 0.4),
               "nu0": (0.0, 0.0, 0.02, 0.03, -0.02, -0.1)}}
SHORT = {"duration": 0.2, "dt": 0.01, "noise_std": 1.0, "compiled": False}  # no kernel to compile
# Each gate both ways: the defaults (sign, yaw free, attitude PD), then the others.
MODES = [{}, {"switching": "sat", "yaw": "hold", "attitude": "restoring"}]


def _changed(name: str, value):
    """A valid value of a gain or parameter other than ``value`` (its default)."""
    if isinstance(value, str):
        from auv_mujoco.laws import options as law_options

        choices = {"surface": law_options.SURFACES, "equivalent": law_options.EQUIVALENT_FORMS,
                   "hybrid_sign": law_options.HYBRID_SIGNS, "yaw": law_options.YAW_MODES,
                   "switching": law_options.SWITCHING,
                   "attitude": law_options.ATTITUDE_MODES,
                   "observer": ("none", "disturbance")}[name]
        # "paper" needs the second operator; "continuous" is the textbook law
        return next(c for c in choices if c != value and c != "continuous")
    if value is None:
        return (20.0, 20.0, 2.0) if name == "saturation" else 3
    if isinstance(value, tuple):
        return tuple(1.5 * v for v in value)
    if name == "mu":
        return 1.2
    if name == "buoyancy_ratio":
        return 1.02
    return 1.5 * value if value else 0.3


def _unchecked(monkeypatch):
    """simulate() with the option table switched off: the ground truth."""
    monkeypatch.setattr(runconfig_module, "_check_active", lambda *args: None)


def _same(a, b) -> bool:
    return all(np.array_equal(getattr(a, f), getattr(b, f)) for f in ("eta", "nu", "tau"))


def _verdict(vehicle, controller, gains, **given):
    g = {k: v for k, v in given.items() if k in ControllerGains.field_names()}
    return inactive_options(vehicle=vehicle, engine="analytic", controller=controller,
                            gains=gains, gain_overrides=g, seed=given.get("seed", 0),
                            noise_std=SHORT["noise_std"])


@pytest.mark.parametrize("dof", [3, 6])
@pytest.mark.parametrize("controller", sorted(set(CONTROLLERS) - {"pid"}))  # pid: in depth
def test_the_gain_table_says_exactly_which_gains_move_the_numbers(dof, controller,
                                                                   monkeypatch):
    vehicle = vehicle_of_dof(dof)
    default = ControllerGains()
    reads = CONTROLLERS.lookup(controller).gains_used + vehicle.gains
    modes = [m for m in ({k: v for k, v in m.items() if k in reads} for m in MODES)]
    modes = [m for i, m in enumerate(modes) if i == 0 or m]
    checked = 0
    for mode in modes:
        kwargs = dict(SHORT, dof=dof, **EXCITED[dof], **mode)
        monkeypatch.undo()
        base = simulate(controller, **kwargs)
        _unchecked(monkeypatch)
        gains = default.replace(**mode)
        for name in ControllerGains.field_names():
            if name in mode:
                continue
            value = _changed(name, getattr(default, name))
            if name in FOUR_AXIS_GAINS:  # a law in depth only: refused here, checked or not
                assert _verdict(vehicle, controller, gains, **{name: value})
                if name == "observer":
                    with pytest.raises(ConfigError, match="observer"):
                        simulate(controller, **kwargs, **{name: value})
                checked += 1
                continue
            ran = simulate(controller, **kwargs, **{name: value})
            said_inactive = bool(_verdict(vehicle, controller, gains, **{name: value}))
            assert said_inactive == _same(base, ran), (dof, controller, mode, name)
            checked += 1
    assert checked == sum(len(ControllerGains.field_names()) - len(m) for m in modes)


@pytest.mark.parametrize("dof", [3, 6])
@pytest.mark.parametrize("controller", ["pd", "hybrid"])
def test_the_parameter_table_says_which_parameters_and_perturbations_act(dof, controller,
                                                                         monkeypatch):
    vehicle = vehicle_of_dof(dof)
    kwargs = dict(SHORT, dof=dof, **EXCITED[dof])
    base = simulate(controller, **kwargs)
    _unchecked(monkeypatch)
    defaults = AUVParams()
    for name in AUVParams.field_names():
        value = _changed(name, getattr(defaults, name))
        nominal = simulate(controller, **kwargs,
                           params=dataclasses.replace(defaults, **{name: value}))
        perturbed = simulate(controller, **kwargs, plant_perturbation={name: 0.5})
        found = inactive_options(vehicle=vehicle, engine="analytic", controller=controller,
                                 gains=ControllerGains(), gain_overrides={},
                                 param_overrides={name: value}, perturbation={name: 0.5},
                                 noise_std=1.0)
        fields = {f.field for f in found}
        assert (f"params.{name}" in fields) == _same(base, nominal), (dof, controller, name)
        assert (f"plant_perturbation.{name}" in fields) == _same(base, perturbed), name


def test_under_mujocos_fluid_model_table1_damping_does_not_act(monkeypatch):
    kwargs = dict(SHORT, **EXCITED[3], hydrodynamics="fluid", compiled=False)
    with pytest.raises(ConfigError, match=r"^plant_perturbation\.X_u=0\.5 is invalid: "
                       r"expected an option that acts on this run: the 'planar' vehicle's "
                       r"plant under MuJoCo's fluid model \(hydrodynamics='fluid'\) does "
                       r"not read X_u"):
        simulate("pd", "mujoco", plant_perturbation={"X_u": 0.5}, **kwargs)
    base = simulate("pd", "mujoco", **kwargs)
    heavier = simulate("pd", "mujoco", plant_perturbation={"mass": 0.5}, **kwargs)
    assert not _same(base, heavier)
    _unchecked(monkeypatch)
    assert _same(base, simulate("pd", "mujoco", plant_perturbation={"X_u": 0.5}, **kwargs))
    hull = {"fluid_hull": None}
    assert _same(base, simulate("pd", "mujoco", **kwargs, **hull))
    # the sliding laws' model still reads Table 1's damping: a nominal change acts there
    monkeypatch.undo()
    with pytest.raises(ConfigError, match=r"^params\.X_u=-100\.0 is invalid: .*does not read "
                                          r"X_u, the controller reads no nominal model"):
        simulate("pd", "mujoco", params=AUVParams(X_u=-100.0), **kwargs)
    hybrid = simulate("hybrid", "mujoco", **kwargs)
    assert not _same(hybrid, simulate("hybrid", "mujoco", params=AUVParams(X_u=-100.0),
                                      **kwargs))


def test_the_seed_acts_only_when_something_random_is_drawn():
    with pytest.raises(ConfigError, match=r"^seed=3 is invalid: expected an option that acts "
                       r"on this run: the seed draws the disturbance and a Gauss-Markov "
                       r"current, and this run has noise_std=0 and no random current"):
        simulate("pd", duration=0.05, dt=0.01, noise_std=0.0, seed=3)
    with pytest.raises(ConfigError, match=r"^seed=3 is invalid"):  # a steady current
        simulate("pd", duration=0.05, dt=0.01, noise_std=0.0, seed=3, current={"speed": 0.1})
    a = simulate("pd", duration=0.05, dt=0.01, noise_std=0.0, seed=0,
                 current={"speed": 0.1, "std": 0.05}, compiled=False)
    b = simulate("pd", duration=0.05, dt=0.01, noise_std=0.0, seed=3,
                 current={"speed": 0.1, "std": 0.05}, compiled=False)
    assert not _same(a, b)


@pytest.mark.parametrize("call, line", [
    (lambda: simulate("fsmc", duration=0.05, K1=(1.0, 1.0)),
     "K1=(1.0, 1.0) is invalid: expected an option that acts on this run: K1 is read by "
     "the 'pd', 'hybrid' controller(s), not by 'fsmc', so it would have no effect"),
    (lambda: simulate("hybrid", duration=0.05, roll_kp=3.0),
     "roll_kp=3.0 is invalid: expected an option that acts on this run: roll_kp acts on "
     "the free vehicle only, and this run's vehicle is 'planar', so it would have no effect"),
    (lambda: simulate("hybrid", duration=0.05, boundary_layer=0.5),
     "boundary_layer=0.5 is invalid: expected an option that acts on this run: "
     "boundary_layer acts only with switching='sat', and this run has switching='sign', "
     "so it would have no effect"),
    (lambda: simulate(lambda t, eta, nu: np.zeros(3), duration=0.05, alpha=3.0),
     "alpha=3.0 is invalid: expected an option that acts on this run: alpha is a gain of "
     "the registered controllers ('pd', 'pid', 'fsmc', 'hybrid') and a callable controller reads "
     "none, so it would have no effect"),
    (lambda: simulate("pd", duration=0.05, params=AUVParams(Z_w=-50.0)),
     "params.Z_w=-50.0 is invalid: expected an option that acts on this run: the 'planar' "
     "vehicle's plant does not read Z_w, the controller reads no nominal model, so it "
     "would have no effect"),
    (lambda: simulate("hybrid", duration=0.05, params=AUVParams(K_pp=-1.0)),
     "params.K_pp=-1.0 is invalid: expected an option that acts on this run: the 'planar' "
     "vehicle's plant does not read K_pp, nor does the controller's model (Table 1), so it "
     "would have no effect"),
    (lambda: simulate("hybrid", "mujoco", duration=0.05, fluid_hull=_hull()),
     "fluid_hull=(('fluidcoef', (0.5, 0.25, 1.5, 1.0, 1.0)), ('semi_axes', (0.75, 0.25, "
     "0.25))) is invalid: expected an option that acts on this run: fluid_hull acts only "
     "with hydrodynamics='fluid', and this run has hydrodynamics='table1', so it would "
     "have no effect"),
    (lambda: RunConfig("fsmc", gains={"hybrid_sign": "paper"}),
     "hybrid_sign='paper' is invalid: expected an option that acts on this run: "
     "hybrid_sign is read by the 'hybrid' controller(s), not by 'fsmc', so it would have "
     "no effect"),
    (lambda: RunConfig.from_options("hybrid", dof=3, depth_kd=1.0),
     "depth_kd=1.0 is invalid: expected an option that acts on this run: depth_kd acts on "
     "the free vehicle only, and this run's vehicle is 'planar', so it would have no "
     "effect"),
])
def test_an_option_without_effect_is_one_message_naming_it_and_why(call, line):
    with pytest.raises(ConfigError) as info:
        call()
    assert str(info.value) == line


def _hull():
    from auv_mujoco.mujoco.hydrodynamics import FluidHull

    return FluidHull((0.75, 0.25, 0.25), (0.5, 0.25, 1.5, 1.0, 1.0))


def test_the_vehicles_are_values_and_vehicle_is_the_alias_of_dof():
    assert set(VEHICLES) == {"planar", "free"}
    assert PLANAR.slots == (0, 1, 5) and PLANAR.planar_slots == (0, 1, 2)
    assert FREE.planar_slots == (0, 1, 5)
    assert PLANAR.eta_names == ("x", "y", "psi") and FREE.tau_names[2] == "Z"
    assert vehicle_named("free") is FREE and vehicle_of_dof(3) is PLANAR
    a = simulate("hybrid", duration=0.05, dt=0.01, vehicle="free", compiled=False)
    b = simulate("hybrid", duration=0.05, dt=0.01, dof=6, compiled=False)
    assert a.eta.shape == (6, 6) and _same(a, b)
    assert a.metadata["config_hash"] == b.metadata["config_hash"]
    # vehicle is a Scenario field, named as each of them is
    with pytest.raises(ConfigError, match=r"^Scenario\.vehicle='boat' is invalid: expected "
                                          r"one of 'planar', 'free'$"):
        simulate("hybrid", duration=0.05, vehicle="boat")
    with pytest.raises(ConfigError, match=r"^Scenario\.dof=3 is invalid: expected 6 for "
                                          r"vehicle='free'"):
        RunConfig.from_options("hybrid", vehicle="free", dof=3)


# --- a run's identity is never coerced ----------------------------------------------------
@pytest.mark.parametrize("fields, line", [
    ({"seed": 2.9}, "RunConfig.seed=2.9 is invalid: expected an integer"),
    ({"seed": True}, "RunConfig.seed=True is invalid: expected an integer"),
    ({"duration": True}, "RunConfig.duration=True is invalid: expected a real number"),
    ({"duration": "1.0"}, "RunConfig.duration='1.0' is invalid: expected a real number"),
    ({"noise_std": 1j}, "RunConfig.noise_std=1j is invalid: expected a real number"),
    ({"dt": math.nan}, "RunConfig.dt=nan is invalid: expected a finite real number"),
    ({"scenario": {"dof": 6.0}},
     "RunConfig.dof=6.0 is invalid: expected 3 (planar) or 6 (free), an integer"),
    ({"controller": "hybird"},
     "RunConfig.controller='hybird' is invalid: expected one of 'fsmc', 'hybrid', 'pd', "
     "'pid'; "
     "did you mean 'hybrid'?"),
    ({"engine": "mujocoo"},
     "RunConfig.engine='mujocoo' is invalid: expected one of 'analytic', 'mujoco'"),
    ({"gains": {"K_ss": 1.0}}, "RunConfig.gains.K_ss=1.0 is invalid: expected one of "),
    ({"gains": {1: 2}}, "RunConfig.gains=1 is invalid: expected string names"),
    ({"vehicle": {"mass": "185"}},
     "RunConfig.vehicle.mass='185' is invalid: expected a real number"),
    ({"t_from": 100.0}, "RunConfig.t_from=100.0 is invalid: expected a start of the metrics "
                        "window in [0, 100) s (inside the run)"),
    ({"t_from": math.inf}, "RunConfig.t_from=inf is invalid: expected a finite real number"),
    ({"engine_options": {"hydrodynamics": "fluid"}},
     "RunConfig.engine_options.hydrodynamics='fluid' is invalid: expected an option of "
     "engine 'mujoco', not of 'analytic'"),
])
def test_runconfig_refuses_what_simulate_refuses_without_coercion(fields, line):
    with pytest.raises(ConfigError) as info:
        RunConfig(**{"controller": "hybrid", **fields})
    assert str(info.value).startswith(line)


def test_one_run_has_one_canonical_form_and_one_hash():
    plain = RunConfig("hybrid")
    spelled = RunConfig("hybrid", gains={"K1": [400, 400.0], "alpha": 10},
                        vehicle={"mass": 185}, perturbation={"mass": 0.0},
                        scenario={"reference": "paper", "dof": 3})
    assert spelled == plain and spelled.run_key() == plain.run_key()
    given = RunConfig("hybrid", gains={"K1": [500, 500]}, duration=10)
    assert given.gains == (("K1", (500.0, 500.0)),) and type(given.duration) is float
    assert RunConfig.from_dict(given.to_dict()) == given
    assert RunConfig.from_options("hybrid", K1=(500, 500), duration=10.0) == given
    with pytest.raises(ConfigError, match=r"^RunConfig\.gain=\{\} is invalid: expected a "
                                          r"RunConfig field .*; did you mean 'gains'\?$"):
        RunConfig.from_dict({"controller": "hybrid", "gain": {}})


_ANY = st.one_of(st.none(), st.booleans(), st.integers(-5, 10**6), st.floats(allow_nan=True),
                 st.text(max_size=4), st.complex_numbers(max_magnitude=5),
                 st.lists(st.floats(-5, 5), max_size=3))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(field=st.sampled_from(["duration", "dt", "seed", "noise_std", "t_from"]), value=_ANY)
def test_runconfig_accepts_exactly_what_the_scenario_accepts(field, value):
    from auv_mujoco.scenario import Scenario
    from auv_mujoco.validation import check_finite

    try:
        if field == "t_from":
            accepted = check_finite("t", value) >= 0 and check_finite("t", value) < 100.0
        else:
            Scenario(**{field: value})  # noise_std is 0.1 by default: any seed acts
            accepted = True
    except ConfigError:
        accepted = False
    try:
        config = RunConfig("hybrid", **{field: value})
    except ConfigError:
        assert not accepted
        return
    assert accepted
    assert getattr(config, field) == value and type(getattr(config, field)) in (int, float)
    assert RunConfig.from_dict(config.to_dict()) == config


def test_metrics_refuse_a_window_outside_the_run():
    result = simulate("pd", duration=1.0, dt=0.01, compiled=False)
    for t_from in (1.5, 1.0, -0.1, math.nan, math.inf):
        with pytest.raises(ConfigError, match=r"^t_from="):
            result.metrics(t_from=t_from)
    assert result.metrics(t_from=0.5)["t_from"] == 0.5


# --- the loop owns its state ----------------------------------------------------------------
def test_a_controller_cannot_rewrite_the_recorded_state():
    def vandal(t, eta, nu):
        eta[0] = 1e9
        return np.zeros(3)

    with pytest.raises(ConfigError, match=r"^controller=.* is invalid: expected a controller "
                                          r"that leaves eta and nu unchanged"):
        simulate(vandal, duration=0.05, dt=0.01)
    seen = []

    def keeper(t, eta, nu):
        seen.append((eta, nu))
        return np.full(3, 10.0)

    result = simulate(keeper, duration=0.1, dt=0.01, noise_std=0.0)
    assert np.array_equal(np.array([e for e, _ in seen]), result.eta)
    assert np.array_equal(np.array([n for _, n in seen]), result.nu)
    assert not seen[0][0].flags.writeable and result.eta.flags.writeable
    honest = simulate(lambda t, eta, nu: np.array([5.0, 0.0, 0.0]), duration=0.05, dt=0.01,
                      noise_std=0.0)

    def through_the_base(t, eta, nu):
        if eta.base is not None:
            eta.base[...] = 42.0
        return np.array([5.0, 0.0, 0.0])

    def writes_turned_on(t, eta, nu):
        eta.flags.writeable = True  # its own copy: allowed, and reaches nothing
        eta[0] = 99.0
        return np.array([5.0, 0.0, 0.0])

    for vandal in (through_the_base, writes_turned_on):
        assert _same(simulate(vandal, duration=0.05, dt=0.01, noise_std=0.0), honest)


@pytest.mark.parametrize("tau", [np.array([1j, 0, 0]), ["1", "0", "0"], [True, False, False],
                                 [object(), 0, 0]])
def test_a_control_that_is_not_real_numbers_is_refused_not_coerced(tau):
    with pytest.raises(ConfigError, match=r"^controller=.returned .* is invalid: expected "
                                          r"tau of 3 real numbers"):
        simulate(lambda t, eta, nu: tau, duration=0.05, dt=0.01)


# --- a study's per-case fields belong to the study --------------------------------------------
@pytest.mark.parametrize("text, field", [
    ("[scenario]\ndof = 6\n", "vehicle"),  # dof is the vehicle's alias
    ("[scenario]\nvehicle = \"free\"\n", "vehicle"),
    ("[scenario]\nthrust_offset = [0.0, 0.0, -0.1]\n", "thrust_offset"),
    ("[scenario]\ncurrent = {speed = 0.2}\n", "current"),
    ("[controller]\nswitching = \"sat\"\n", "switching"),
])
def test_a_config_file_cannot_set_what_the_study_sets_per_case(text, field, tmp_path,
                                                               capsys):
    from auv_mujoco.run import execute as execute_module
    from auv_mujoco.run import main

    path = tmp_path / "study.toml"
    path.write_text(text)
    monkey = pytest.MonkeyPatch()
    monkey.setattr(execute_module, "simulate", lambda *a, **k: pytest.fail("simulated"))
    try:
        status = main(["--config", str(path), "--out", str(tmp_path / "out"), "--no-video"])
    finally:
        monkey.undo()
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1, err
    assert err.startswith(f"error: {path}: {field}=") and "no value for the whole study" in err \
        or field == "thrust_offset" and "needs the 6-DOF vehicle" in err


def test_a_study_option_must_act_on_some_run_and_is_left_out_where_it_does_not():
    specs = [RunSpec("fsmc"), RunSpec("hybrid")]
    kwargs = {"duration": 1.0, "K1": (500.0, 500.0)}
    configs = [s.config(kwargs) for s in specs]
    assert configs[0].gains == () and configs[1].gains == (("K1", (500.0, 500.0)),)
    check_study_options(kwargs, configs)
    with pytest.raises(ConfigError, match=r"^options: K1=\(500.0, 500.0\) is invalid: "
                                          r"expected an option that acts on at least one run"):
        check_study_options(kwargs, configs[:1])


def test_a_sweep_axis_acts_on_some_run_or_is_refused():
    spec = SweepSpec(controllers=("fsmc",), gains={"K1": (100.0, 200.0)}, duration=1.0,
                     dt=0.01)
    with pytest.raises(ConfigError, match=r"^sweep\.gains\.K1=\(100\.0, 100\.0\) is invalid: "
                                          r"expected an option that acts on at least one run "
                                          r"of the sweep \(K1 is read by the 'pd', 'hybrid' "):
        spec.runs()
    spec = SweepSpec(controllers=("pd",), seeds=(0, 1), noise=(0.0,), duration=1.0, dt=0.01)
    with pytest.raises(ConfigError, match=r"^sweep\.seeds=\(0, 1\) is invalid"):
        spec.runs()
    mixed = SweepSpec(controllers=("fsmc", "hybrid"), gains={"K1": (100.0, 200.0)},
                      duration=1.0, dt=0.01).runs()
    assert [r.controller for r in mixed] == ["fsmc", "hybrid", "hybrid"]


def test_gain_modes_name_real_modes():
    for name, (mode, values) in GAIN_MODES.items():
        assert name in ControllerGains.field_names() and mode in ControllerGains.field_names()
        assert all(isinstance(getattr(ControllerGains(), mode), str) for _ in values)


# --- every error a user can provoke is a package error -----------------------------------
@pytest.mark.parametrize("kwargs, line", [
    ({"current": {1: 2, "speed": 0.1}},
     "current=1 is invalid: expected a mapping with string field names: speed, direction, "
     "std, time_constant"),
    ({"plant_perturbation": [("mass", 0.1), ("mass", 0.2)]},
     "Scenario.plant_perturbation.mass=[0.1, 0.2] is invalid: expected one relative change "
     "per parameter"),
    ({"plant_perturbation": {3: 0.1}},
     "Scenario.plant_perturbation.3=0.1 is invalid: expected a parameter name (a string)"),
    ({"dt": 1e-300, "duration": 1e-299}, "Scenario.dt=1e-300 is invalid: expected a step in "
                                         "[1e-06, 1] s"),
    ({"noise_std": 1e308}, "Scenario.noise_std=1e+308 is invalid: expected a disturbance "
                           "sigma in [0, 1e+15] N"),
    ({"memory_window": 5}, "memory_window=5 is invalid: expected an option that acts on this "
                           "run: a window of 5 past samples spans the whole run (5 steps): "
                           "the same run as full memory (memory_window=None), so it would "
                           "have no effect"),
])
def test_odd_api_inputs_are_one_package_error(kwargs, line):
    with pytest.raises(ConfigError) as info:
        simulate("hybrid", **{"duration": 0.05, "dt": 0.01, **kwargs})
    assert str(info.value) == line
    assert simulate("hybrid", duration=0.05, dt=0.01, memory_window=4,
                    compiled=False).metadata["gains"]["memory_window"] == 4


# The laws a sweep on the paper's path can run (pid acts on paths in depth only).
_PLANE_LAWS = sorted(c for c in CONTROLLERS
                     if not getattr(CONTROLLERS.lookup(c), "in_depth_only", False))
_GAIN_VALUES = {name: [_changed(name, getattr(ControllerGains(), name)),
                       getattr(ControllerGains(), name)]
                for name in ControllerGains.field_names()}


@settings(max_examples=40, deadline=None)
@given(controllers=st.lists(st.sampled_from(_PLANE_LAWS), min_size=1, max_size=3,
                            unique=True),
       name=st.sampled_from(sorted(_GAIN_VALUES)), dof=st.sampled_from([3, 6]),
       both=st.booleans())
def test_a_sweep_over_a_gain_runs_it_where_it_acts_and_only_there(controllers, name, dof,
                                                                  both):
    changed, default = _GAIN_VALUES[name]
    values = (changed, default) if both else (changed,)
    tilted = {"dof": 6, "eta0": (0.0, 0.0, 0.0, 0.05, 0.0, 0.0)}  # it leaves the plane
    spec = SweepSpec(controllers=tuple(controllers), gains={name: values}, duration=1.0,
                     dt=0.01, scenario=tilted if dof == 6 else {})
    vehicle = vehicle_of_dof(dof)
    acts_on = [c for c in controllers
               if not _verdict(vehicle, c, ControllerGains(), **{name: changed})]
    try:
        runs = spec.runs()
    except ConfigError as exc:
        assert not acts_on and exc.field == f"sweep.gains.{name}"
        return
    assert acts_on
    for run in runs:  # every run is one RunConfig would accept as it is
        assert RunConfig(**{f.name: getattr(run, f.name) for f in dataclasses.fields(run)})
        assert (name in dict(run.gains)) <= (run.controller in acts_on)
    per_controller = {c: sum(r.controller == c for r in runs) for c in controllers}
    assert per_controller == {c: len(values) if c in acts_on else 1 for c in controllers}



def test_a_free_run_that_never_leaves_the_plane_refuses_its_out_of_plane_options(monkeypatch):
    level = dict(SHORT, dof=6, eta0=(0.0, 0.0, 0.4), nu0=(0.0, 0.0, -0.1),
                 current={"speed": 0.2, "direction": 0.8, "std": 0.05})
    for options, field in (({"depth_kp": 10.0}, "depth_kp"),
                           ({"attitude": "restoring"}, "attitude"),
                           ({"params": AUVParams(Z_w=-30.0)}, "params.Z_w"),
                           ({"plant_perturbation": {"metacentric_height": 0.5}},
                            "plant_perturbation.metacentric_height")):
        with pytest.raises(ConfigError, match=rf"^{field}=.*this run never leaves the plane"):
            simulate("hybrid", **level, **options)
        # a tilted start, a thrust line below the centre of gravity, a heavier plant or a
        # callable leave it: the same options act
        for leave in ({"eta0": (0.0, 0.0, 0.0, 0.05, 0.0, 0.4)},
                      {"thrust_offset": (0.0, 0.0, -0.1)},
                      {"params": AUVParams(buoyancy_ratio=0.98)}):
            if "params" in leave and "params" in options:
                continue
            simulate("hybrid", **{**level, **leave, **options})
    base = simulate("hybrid", **level)
    _unchecked(monkeypatch)
    for options in ({"depth_kp": 10.0, "roll_kd": 3.0}, {"attitude": "restoring"},
                    {"params": AUVParams(Z_w=-30.0, inertia_x=9.0, gravity=9.0)},
                    {"plant_perturbation": {"metacentric_height": 0.5, "K_pdot": 0.4}}):
        assert _same(base, simulate("hybrid", **level, **options)), options
    assert not _same(base, simulate("hybrid", **{**level, "eta0": (0, 0, 0, 0.05, 0, 0.4)},
                                    depth_kp=10.0, roll_kp=3.0))


def test_current_fields_without_effect_and_a_one_step_gauss_markov_seed():
    with pytest.raises(ConfigError, match=r"^current\.time_constant=5\.0 is invalid: .*this "
                                          r"current is steady \(std=0\)"):
        simulate("pd", duration=0.05, dt=0.01, current={"speed": 0.2, "time_constant": 5.0})
    with pytest.raises(ConfigError, match=r"^current\.direction=1\.0 is invalid: .*still "
                                          r"water"):
        simulate("pd", duration=0.05, dt=0.01, current={"direction": 1.0})
    with pytest.raises(ConfigError, match=r"^seed=3 is invalid"):
        simulate("pd", duration=0.01, dt=0.01, noise_std=0.0, seed=3,
                 current={"speed": 0.2, "std": 0.05})
    study = [s.config({"duration": 1.0, "current": {"speed": 0.0, "direction": 1.0}})
             for s in (RunSpec("pd"),)]
    assert dict(study[0].scenario)["current"] == (("direction", 0.0), ("speed", 0.0),
                                                  ("std", 0.0), ("time_constant", 60.0))


def test_one_run_one_hash_across_spellings_of_engine_options_and_starts():
    from pathlib import Path

    from auv_mujoco.mujoco.hydrodynamics import FluidHull
    from auv_mujoco.mujoco.model import DEFAULT_MODEL

    key = RunConfig("hybrid", "mujoco").run_key()
    for options in ({"integrator": "RK4"}, {"hydrodynamics": "table1"}, {"passive": "python"},
                    {"fluid_hull": None}, {"model_path": DEFAULT_MODEL},
                    {"model_path": str(DEFAULT_MODEL)}):
        assert RunConfig.from_options("hybrid", "mujoco", **options).run_key() == key, options
    # The default model is the vehicle's own: the free vehicle's scene is its default,
    # the planar scene is not.
    free = RunConfig.from_options("hybrid", "mujoco", vehicle="free").run_key()
    assert RunConfig.from_options("hybrid", "mujoco", vehicle="free",
                                  model_path=DEFAULT_MODEL.parent / "scene6.xml").run_key() == free
    assert RunConfig.from_options("hybrid", "mujoco", vehicle="free",
                                  model_path=DEFAULT_MODEL).run_key() != free
    rel = os.path.relpath(DEFAULT_MODEL)
    assert RunConfig.from_options("hybrid", "mujoco", model_path=rel).run_key() == key
    assert RunConfig.from_options("hybrid", "mujoco", model_path=Path(rel)).run_key() == key
    assert RunConfig("hybrid", noise_std=-0.0).run_key() == RunConfig("hybrid",
                                                                      noise_std=0.0).run_key()
    assert RunConfig("hybrid", gains={"yaw": "hold", "yaw_kp": -0.0}).run_key() == \
        RunConfig("hybrid", gains={"yaw": "hold", "yaw_kp": 0.0}).run_key()
    six = RunConfig("hybrid", scenario={"dof": 6, "eta0": (1.0, 2.0, 0.5)})
    assert six == RunConfig("hybrid", scenario={"dof": 6, "eta0": (1, 2, 0, 0, 0, 0.5)})
    assert RunConfig("hybrid", scenario={"dof": 6, "eta0": (0.0,) * 6}).scenario == (
        ("vehicle", "free"),)  # the vehicle by its name, dof its alias
    # a run with a hull is rerun from its own record, to the same hash
    run = RunConfig.from_options("pd", "mujoco", hydrodynamics="fluid", duration=0.05,
                                 dt=0.01, fluid_hull=FluidHull(semi_axes=(0.7, 0.25, 0.25)))
    result = simulate(run, compiled=False)
    again = RunConfig.from_dict(json.loads(json.dumps(result.metadata["run"])))
    assert again.run_key() == result.metadata["config_hash"] == run.run_key()
    assert _same(simulate(again, compiled=False), result)
    for options, line in (({"integrator": "rk4"}, "RunConfig.engine_options.integrator='rk4'"),
                          ({"hydrodynamics": "Fluid"},
                           "RunConfig.engine_options.hydrodynamics='Fluid'"),
                          ({"passive": 1}, "RunConfig.engine_options.passive=1"),
                          ({"model_path": "/nonexistent.xml"},
                           "RunConfig.engine_options.model_path='/nonexistent.xml'")):
        with pytest.raises(ConfigError) as info:
            RunConfig.from_dict({"controller": "hybrid", "engine": "mujoco",
                                 "engine_options": options})
        assert str(info.value).startswith(line + " is invalid: expected")


def test_a_random_perturbation_that_acts_on_no_run_is_refused():
    from auv_mujoco.sweep.draws import RandomDraws

    with pytest.raises(ConfigError, match=r"^sweep\.random\.perturb\.Z_w=0\.5 is invalid"):
        SweepSpec(controllers=("pd",), random=RandomDraws(draws=3, perturb={"Z_w": 0.5}),
                  duration=0.05, dt=0.01).runs()



def test_a_scenario_field_of_another_vehicle_is_named_by_the_table():
    found = inactive_options(vehicle=PLANAR, engine="analytic", controller="hybrid",
                             gains=ControllerGains(), gain_overrides={},
                             scenario_overrides={"thrust_offset": (0.0, 0.0, -0.1)})
    assert [(f.field, f.why) for f in found] == [
        ("thrust_offset", "thrust_offset acts on the free vehicle only, and this run's "
                          "vehicle is 'planar'")]
    assert inactive_options(vehicle=FREE, engine="analytic", controller="hybrid",
                            gains=ControllerGains(), gain_overrides={},
                            scenario_overrides={"thrust_offset": (0.0, 0.0, -0.1)}) == []
