"""One description of a run: simulate's metadata, the sweep's configurations and the
hash they share."""

from __future__ import annotations

import numpy as np

from auv_mujoco import simulate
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
