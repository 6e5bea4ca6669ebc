"""One description of a run: simulate's metadata, the sweep's configurations and the
hash they share."""

from __future__ import annotations

import numpy as np
import pytest

from auv_mujoco import ConfigError, simulate
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.sweep import SweepSpec

SHORT = {"duration": 0.2, "dt": 1e-3}


def test_a_sweep_run_and_its_simulation_share_one_hash():
    spec = SweepSpec(controllers=("hybrid", "pd"), engines=("analytic", "mujoco"),
                     seeds=(0, 3), noise=(1.0,), perturb={"mass": (0.2,)},
                     gains={"K1": (300.0,)}, **SHORT)
    for config in spec.runs():
        result = simulate(config.controller, config.engine, **config.simulate_kwargs())
        assert result.metadata["config_hash"] == config.run_key()
        assert result.metadata["run"] == {**config.to_dict(), "t_from": 0.0}


def test_default_values_are_the_same_run_and_changed_ones_are_not():
    base = simulate("hybrid", **SHORT).metadata["config_hash"]
    assert simulate("hybrid", K_s=(1000.0, 1000.0), reference="paper", **SHORT).metadata[
        "config_hash"] == base
    for change in ({"K_s": (999.0, 1000.0)}, {"seed": 1}, {"reference": "circle"},
                   {"plant_perturbation": {"mass": 0.1}}):
        assert simulate("hybrid", **{**SHORT, **change}).metadata["config_hash"] != base
    assert simulate("pd", **SHORT).metadata["config_hash"] != base


def test_the_stored_run_reproduces_the_trajectory():
    first = simulate("fsmc", "mujoco", noise_std=2.0, seed=4, alpha=8.0, **SHORT)
    config = RunConfig.from_dict(first.metadata["run"])
    again = simulate(config.controller, config.engine, **config.simulate_kwargs())
    assert np.array_equal(first.table(), again.table())
    assert again.metadata["config_hash"] == first.metadata["config_hash"]


def test_simulate_runs_a_run_config_alone():
    config = RunConfig.from_options("pd", "analytic", noise_std=1.0, seed=2, K1=(350.0, 400.0),
                                    reference="circle", **SHORT)
    direct = simulate("pd", noise_std=1.0, seed=2, K1=(350.0, 400.0), reference="circle",
                      **SHORT)
    assert np.array_equal(simulate(config).table(), direct.table())
    with pytest.raises(ConfigError, match="expected a RunConfig alone"):
        simulate(config, duration=5.0)


def test_from_options_checks_like_simulate_and_with_options_changes_one_thing():
    with pytest.raises(ConfigError, match="did you mean 'K1'"):
        RunConfig.from_options("hybrid", K_1=(1.0, 1.0))
    with pytest.raises(ConfigError, match="an option of engine 'mujoco'"):
        RunConfig.from_options("hybrid", hydrodynamics="fluid")
    base = RunConfig.from_options("hybrid", **SHORT)
    fluid = base.with_options(engine="mujoco", hydrodynamics="fluid", noise_std=0.0)
    assert (fluid.engine, dict(fluid.engine_options), fluid.noise_std) == (
        "mujoco", {"hydrodynamics": "fluid"}, 0.0)
    assert (fluid.duration, fluid.dt, fluid.controller) == (0.2, 1e-3, "hybrid")
    assert base.with_options() == base


def test_a_study_builds_every_run_config_before_the_first_run():
    from auv_mujoco.run.plan import plan_study

    specs = plan_study(("fsmc", "hybrid"), ("analytic", "mujoco"), noise=0.1)
    base = RunConfig.from_options("hybrid", "analytic", **SHORT)
    configs = [s.config(base) for s in specs]
    assert [(c.controller, c.engine, c.noise_std) for c in configs] == [
        (s.controller, s.engine, s.noise_std) for s in specs]
    sat = next(c for s, c in zip(specs, configs, strict=True) if s.role == "boundary-layer")
    assert dict(sat.gains)["switching"] == "sat"
    assert len({c.run_key() for c in configs}) == len(configs)  # every run distinct
