"""Thrusters through every layer that takes a scenario: a TOML ``[scenario]`` with
``actuators`` and ``thruster_faults`` reaches the run (a bad fault named by file, table
and key); a RunConfig with thrusters round-trips through its JSON, its ``run_key`` is the
run's ``config_hash`` (a run saved with the older ``actuation`` entry reads back as the
same run), and its keys change with the faults and not with how a thruster is spelled;
a sweep's scenario carries them into every run's key; the run command's
``--actuators`` and ``--thruster-fault`` (bad input: one line naming the option, exit 2,
nothing simulated; a good one: the saved run records its thrusters)."""

from __future__ import annotations

import json

import pytest

from auv_mujoco import simulate
from auv_mujoco.config import load_config
from auv_mujoco.errors import ConfigError
from auv_mujoco.run import execute as execute_module
from auv_mujoco.run import main
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.sweep.grid import SweepSpec

FAULT = {"thruster": "front_port", "at": 0.1, "efficiency": 0.5}
STORED = ((("at", 0.1), ("efficiency", 0.5), ("thruster", "front_port")),)


def _toml(tmp_path, scenario: str):
    path = tmp_path / "study.toml"
    path.write_text("[scenario]\nduration = 0.2\nnoise_std = 0.0\n" + scenario)
    return path


def test_a_toml_scenario_with_thrusters_and_a_fault_reaches_the_run(tmp_path):
    config = load_config(_toml(tmp_path, 'actuators = "thrusters"\nthruster_faults = '
                                         '[{thruster = "front_port", at = 0.1, '
                                         'efficiency = 0.5}]\n'))
    assert config.scenario.actuators == "thrusters"
    assert config.scenario.thruster_faults == STORED
    r = simulate("pd", **config.simulate_kwargs())
    direct = simulate("pd", duration=0.2, noise_std=0.0, actuators="thrusters",
                      thruster_faults=[{**FAULT, "thruster": 1}])  # front_port is index 1
    assert r.metadata["actuators"]["faults"] == [FAULT]
    assert r.thrust.shape == (201, 4)
    assert r.metadata["config_hash"] == direct.metadata["config_hash"]
    assert (r.thrust == direct.thrust).all()


def test_a_bad_fault_in_a_toml_file_names_the_file_table_and_key(tmp_path):
    path = _toml(tmp_path, 'actuators = "thrusters"\nthruster_faults = '
                           '[{thruster = "bow", at = 0.1, efficiency = 0.5}]\n')
    with pytest.raises(ConfigError) as err:
        load_config(path)
    assert str(err.value) == (
        f"{path}: [scenario] thruster_faults[0].thruster='bow' is invalid: expected a "
        "thruster of layout 'vectored4': an index 0..3 or one of 'front_starboard', "
        "'front_port', 'rear_starboard', 'rear_port'")
    with pytest.raises(ConfigError, match=r"\[scenario\] thruster_faults=.* expected none "
                                          'unless actuators="thrusters"'):
        load_config(_toml(tmp_path, 'thruster_faults = [{thruster = 0, at = 0.1, '
                                    'efficiency = 0.5}]\n'))


def test_a_runconfig_with_thrusters_is_one_run_with_one_key():
    config = RunConfig.from_options("pd", duration=0.2, noise_std=0.0, actuators="thrusters",
                                    thruster_faults=[FAULT])
    assert RunConfig.from_dict(json.loads(json.dumps(config.to_dict()))) == config
    by_index = RunConfig.from_options("pd", duration=0.2, noise_std=0.0,
                                      actuators="thrusters",
                                      thruster_faults=[{**FAULT, "thruster": 1}])
    assert by_index == config and by_index.key() == config.key()
    ideal = RunConfig.from_options("pd", duration=0.2, noise_std=0.0)
    other = RunConfig.from_options("pd", duration=0.2, noise_std=0.0, actuators="thrusters",
                                   thruster_faults=[{**FAULT, "efficiency": 0.25}])
    assert len({ideal.key(), config.key(), other.key()}) == 3
    assert len({ideal.run_key(), config.run_key(), other.run_key()}) == 3
    r = simulate(config)
    assert r.metadata["config_hash"] == config.run_key()
    assert RunConfig.from_dict(r.metadata["run"]) == config
    # a run saved when thrusters were simulate() keywords only: its run as an ideal one
    # plus an "actuation" entry, read back as the same run, with the same hash
    legacy = {**ideal.to_dict(), "actuation": r.metadata["actuators"]}
    assert RunConfig.from_dict(legacy).run_key() == r.metadata["config_hash"]


def test_a_sweeps_scenario_carries_the_thrusters_into_every_run_key():
    base = dict(controllers=("pd", "hybrid"), seeds=(0, 1), duration=0.2)
    ideal = SweepSpec(**base).runs()
    thrust = SweepSpec(**base, scenario={"actuators": "thrusters",
                                         "thruster_faults": [FAULT]}).runs()
    assert len(thrust) == len(ideal) == 4
    assert all(dict(c.scenario)["thruster_faults"] == STORED for c in thrust)
    assert not {c.key() for c in ideal} & {c.key() for c in thrust}
    with pytest.raises(ConfigError, match=r"thruster_faults\[0\]\.at=5\.0 is invalid: "
                                          r"expected a time within the run, 0\.\.0\.2 s"):
        SweepSpec(**base, scenario={"actuators": "thrusters",
                                    "thruster_faults": [{**FAULT, "at": 5.0}]})


def _must_not_simulate(*args, **kwargs):
    raise AssertionError("simulated before the options were checked")


RUN = ["--controller", "pd", "--engine", "analytic", "--dof", "3", "--duration", "0.2",
       "--no-video", "--no-figures", "--quiet"]


@pytest.mark.parametrize("argv, line", [
    (["--actuators", "thrusters", "--thruster-fault", "front_port@0.1"],
     "error: argument --thruster-fault: 'front_port@0.1': expected THRUSTER@T:EFFICIENCY, "
     "a thruster's name or index, a time [s] and a share of its force in [0, 1] (e.g. "
     "front_port@10:0.5)"),
    (["--thruster-fault", "front_port@0.1:0.5"],
     "error: --thruster-fault='front_port@0.1:0.5' is invalid: expected a fault of a run "
     "with thrusters (add --actuators thrusters)"),
    (["--actuators", "thrusters", "--thruster-fault", "0@0:1", "--thruster-fault",
      "bow@0.1:0.5"],
     "error: --thruster-fault='bow@0.1:0.5' is invalid: expected a thruster of layout "
     "'vectored4': an index 0..3 or one of 'front_starboard', 'front_port', "
     "'rear_starboard', 'rear_port' (thruster, on the planar vehicle)"),
    (["--actuators", "thrusters", "--thruster-fault", "1@0.1:1.5"],
     "error: --thruster-fault='1@0.1:1.5' is invalid: expected a number in [0, 1] (the "
     "share of its force the thruster still gives) (efficiency, on the planar vehicle)"),
    (["--actuators", "thrusters", "--thruster-fault", "1@5:0.5"],
     "error: --thruster-fault='1@5:0.5' is invalid: expected a time within the run, "
     "0..0.2 s (a later fault has no effect) (at, on the planar vehicle)"),
    (["--actuators", "real"],
     "error: argument --actuators: invalid choice: 'real' (choose from 'ideal', "
     "'thrusters')"),
])
def test_bad_thruster_options_are_one_line_naming_the_option_and_exit_2(
        argv, line, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(execute_module, "simulate", _must_not_simulate)
    assert main([*RUN, *argv, "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.splitlines() == [line]
    assert not (tmp_path / "out").exists()


def test_ideal_forces_over_a_files_faults_name_the_option(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(execute_module, "simulate", _must_not_simulate)
    path = _toml(tmp_path, 'actuators = "thrusters"\nthruster_faults = [{thruster = 0, '
                           'at = 0.1, efficiency = 0.5}]\n')
    assert main([*RUN, "--actuators", "ideal", "--config", str(path),
                 "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"error: --actuators='ideal' is invalid: expected 'thrusters' with the "
        f"thruster_faults of {path} (ideal forces have no thrusters)"]


def test_a_run_with_thrusters_and_a_fault_saves_them_with_its_hash(tmp_path):
    out = tmp_path / "out"
    assert main([*RUN, "--actuators", "thrusters", "--thruster-fault", "front_port@0.1:0.5",
                 "--out", str(out)]) == 0
    meta = json.loads((out / "analytic-pd" / "metadata.json").read_text())
    assert meta["actuators"]["faults"] == [FAULT]
    assert RunConfig.from_dict(meta["run"]).run_key() == meta["config_hash"]
