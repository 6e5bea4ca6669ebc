"""The run's vehicle is a field of its identity: ``Scenario.vehicle`` (``dof`` its alias),
registered vehicles with their own nominal parameters, one hash per run, and one reader
of configuration files."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from auv_mujoco import AUVParams, simulate
from auv_mujoco.errors import ConfigError
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.scenario import Scenario

SHORT = {"duration": 0.05, "dt": 0.01}
ALIAS_CLASH = ("Scenario.dof=3 is invalid: expected 6 for vehicle='free' (dof is the "
               "vehicle's alias: give one of them)")


def test_the_vehicle_is_a_scenario_field_and_dof_its_read_only_alias():
    assert Scenario().vehicle == "planar" and Scenario().dof == 3
    free = Scenario(vehicle="free")
    assert free.dof == 6 and free == Scenario(dof=6) and hash(free) == hash(Scenario(dof=6))
    assert Scenario(dof=3) == Scenario() and Scenario(vehicle="free", dof=6) == free
    assert dataclasses.asdict(free)["vehicle"] == "free" and "dof" not in dataclasses.asdict(free)
    assert dataclasses.replace(Scenario(), vehicle="free") == free
    assert dataclasses.replace(free, duration=5.0).dof == 6
    assert "vehicle" in Scenario.field_names() and "dof" in Scenario.field_names()
    with pytest.raises(AttributeError):
        free.dof = 3


def test_a_vehicle_and_a_contradicting_dof_are_one_error():
    with pytest.raises(ConfigError) as info:
        Scenario(vehicle="free", dof=3)
    assert str(info.value) == ALIAS_CLASH
    with pytest.raises(ConfigError) as info:
        simulate("hybrid", vehicle="free", dof=3, **SHORT)
    assert str(info.value) == ALIAS_CLASH
    with pytest.raises(ConfigError) as info:
        RunConfig("hybrid", scenario={"vehicle": "boat"})
    assert str(info.value) == ("RunConfig.scenario.vehicle='boat' is invalid: expected one "
                               "of 'planar', 'free'")


def test_the_registry_refuses_a_name_taken():
    from auv_mujoco.vehicles import PLANAR, VEHICLES, register_vehicle

    twin = dataclasses.replace(PLANAR, description="another planar vehicle")
    with pytest.raises(ValueError) as info:
        register_vehicle(twin)
    assert str(info.value) == ("a vehicle named 'planar' is already registered (the "
                               "registered ones: 'planar', 'free'): give the new vehicle "
                               "another name")
    assert VEHICLES["planar"] is PLANAR
    assert PLANAR.defaults == VEHICLES["free"].defaults == AUVParams()


@pytest.fixture
def toy():
    """A third vehicle: the planar hull, 200 kg instead of Table 1's 185."""
    from auv_mujoco.vehicles import PLANAR, VEHICLES, register_vehicle

    vehicle = register_vehicle(dataclasses.replace(PLANAR, name="toy",
                                                   defaults=AUVParams(mass=200.0)))
    try:
        yield vehicle
    finally:
        VEHICLES.pop("toy")


def test_a_registered_vehicle_is_a_run_identity_with_its_own_defaults(toy):
    run = RunConfig.from_options("hybrid", vehicle="toy", **SHORT)
    assert run.to_dict()["scenario"] == {"vehicle": "toy"} and run.vehicle == ()
    assert RunConfig.from_dict(run.to_dict()) == run
    assert run.run_key() != RunConfig.from_options("hybrid", **SHORT).run_key()
    assert run.parts().params == toy.defaults
    assert run.simulate_kwargs()["params"] == toy.defaults
    # the nominal parameters are stored as changes of the vehicle's defaults
    assert RunConfig.from_options("hybrid", vehicle="toy", params=AUVParams(),
                                  **SHORT).vehicle == (("mass", 185.0),)
    assert RunConfig.from_options("hybrid", vehicle="toy", params=AUVParams(mass=200.0),
                                  **SHORT) == run
    result = simulate("hybrid", vehicle="toy", compiled=False, **SHORT)
    heavy = simulate("hybrid", params=AUVParams(mass=200.0), compiled=False, **SHORT)
    assert result.metadata["params"]["mass"] == 200.0
    np.testing.assert_array_equal(result.eta, heavy.eta)
    assert result.metadata["config_hash"] == run.run_key()


def test_a_config_file_names_the_vehicle_and_its_table_changes_its_defaults(toy, tmp_path):
    from auv_mujoco.config import load_config

    path = tmp_path / "toy.toml"
    path.write_text('[scenario]\nvehicle = "toy"\n[vehicle]\ninertia_z = 60.0\n')
    config = load_config(path)
    assert config.scenario.vehicle == "toy"
    assert (config.params.mass, config.params.inertia_z) == (200.0, 60.0)
    path.write_text("[scenario]\ndof = 6\n")
    assert load_config(path).scenario.vehicle == "free"


def test_the_built_in_vehicles_keep_their_hashes():
    """Hashes of runs saved before the vehicle had a name (the planar and the free
    vehicle, then spelled dof=3 / dof=6)."""
    planar = RunConfig.from_options("hybrid", duration=1.0)
    assert (planar.run_key(), planar.key()) == ("bcad9a27d3004118", "8069e1a99280bb23")
    free = RunConfig("hybrid", duration=1.0, scenario={"vehicle": "free"})
    assert free.to_dict()["scenario"] == {"vehicle": "free"}
    assert (free.run_key(), free.key()) == ("ca8205c33311fdfa", "6d7648726717016c")
    saved = {**free.to_dict(), "scenario": {"dof": 6}}  # a record written before
    assert RunConfig.from_dict(saved) == free
    lifted = RunConfig("hybrid", duration=1.0, scenario={"vehicle": "free",
                                                         "eta0": (1.0, 2.0, 0.5)})
    assert lifted.run_key() == "89573b840085ed1a"


def _refusals(path) -> list[str]:
    """How the run's, the sweep's and the tuner's readers refuse the file ``path``."""
    from auv_mujoco.config import load_config
    from auv_mujoco.sweep.spec_file import load_sweep_file
    from auv_mujoco.tune.cli import build_parser, spec_from_args

    out = []
    for read in (load_config, load_sweep_file,
                 lambda p: spec_from_args(build_parser().parse_args(["--config", str(p)]))):
        with pytest.raises(ConfigError) as info:
            read(path)
        out.append(str(info.value))
    return out


def test_the_three_config_readers_refuse_a_bad_file_with_one_message(tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text("[tune]\nx = " + "[" * 3000 + "]" * 3000 + "\n")
    malformed = tmp_path / "bad.toml"
    malformed.write_text("[tune\nx = 1\n")
    for path, line in [
        (deep, f"{deep}: nesting='<TOML nested deeper than 16>' is invalid: expected tables "
               "and arrays nested at most 16 deep"),
        (malformed, f"--config='{malformed}' is invalid: expected valid TOML (Expected ']' "
                    "at the end of a table declaration (at line 1, column 6))"),
        (tmp_path, f"--config='{tmp_path}' is invalid: expected a regular UTF-8 TOML file "
                   "of at most 1024 KiB (this is not a regular file)"),
    ]:
        assert _refusals(path) == [line] * 3


def test_a_vehicle_name_where_its_parameters_go_says_where_it_belongs():
    with pytest.raises(ConfigError) as err:
        RunConfig("hybrid", vehicle="free")
    assert str(err.value) == (
        "RunConfig.vehicle='free' is invalid: expected a mapping {name: value} of AUVParams "
        "changes (the vehicle itself is scenario={'vehicle': 'free'}, or "
        "RunConfig.from_options(..., vehicle='free'))")
    assert RunConfig("hybrid", scenario={"vehicle": "free"}) == \
        RunConfig.from_options("hybrid", vehicle="free")


def test_a_vehicle_reads_in_one_short_line():
    from auv_mujoco.vehicles import FREE, PLANAR

    assert repr(PLANAR) == "Vehicle('planar', family='planar', dof=3)"
    assert repr(FREE) == "Vehicle('free', family='free', dof=6)"


def test_a_result_names_the_vehicle_it_ran_saved_or_not(toy, tmp_path):
    from auv_mujoco import Result

    r = simulate("pd", vehicle="toy", duration=0.2)
    assert r.vehicle is toy and repr(r).startswith("Result(controller='pd', engine='analytic', "
                                                   "vehicle='toy',")
    r.save(tmp_path / "run")
    assert Result.load(tmp_path / "run").vehicle is toy
    assert simulate("pd", duration=0.1).vehicle.name == "planar"


def test_a_vehicle_registered_again_with_other_data_is_another_run(toy, tmp_path):
    from auv_mujoco import Result
    from auv_mujoco.vehicles import PLANAR, VEHICLES, register_vehicle

    key = RunConfig.from_options("pd", vehicle="toy", duration=0.3).key()
    simulate("pd", vehicle="toy", duration=0.2).save(tmp_path / "run")
    VEHICLES.pop("toy")
    register_vehicle(dataclasses.replace(PLANAR, name="toy", defaults=AUVParams(mass=50.0)))
    assert RunConfig.from_options("pd", vehicle="toy", duration=0.3).key() != key
    with pytest.raises(ConfigError, match=r"config_hash.*is invalid: expected"):
        Result.load(tmp_path / "run")  # its run is not the one "toy" now names


def test_a_vehicle_value_is_checked_when_it_is_made():
    from auv_mujoco.vehicles import PLANAR, vehicle_of

    refused = {
        "name": (3, "vehicle name 3: a non-empty identifier (letters, digits, underscores), "
                    "as runs and files name it"),
        "slots": ((0, 0, 5), "vehicle 'planar': slots (0, 0, 5) must be distinct indices "
                             "0..5 of Fossen's 6-vectors, in increasing order"),
        "family": ("free", "vehicle 'planar': the 'free' family moves slots (0, 1, 2, 3, 4, "
                           "5), not (0, 1, 5)"),
    }
    for field, (value, message) in refused.items():
        with pytest.raises(ValueError) as err:
            dataclasses.replace(PLANAR, **{field: value})
        assert str(err.value) == message
    with pytest.raises(ConfigError) as err:
        vehicle_of(5)
    assert str(err.value) == ("vehicle=5 is invalid: expected a Vehicle, a registered "
                              "vehicle's name ('planar', 'free') or a run description")


def test_the_dof_alias_is_an_integer_3_or_6_not_a_float_or_a_bool():
    from auv_mujoco.vehicles import FREE, PLANAR, vehicle_of_dof

    assert vehicle_of_dof(3) is PLANAR and vehicle_of_dof(np.int64(6)) is FREE
    for bad in (3.0, True, 4):
        with pytest.raises(ConfigError) as err:
            vehicle_of_dof(bad)
        assert str(err.value) == (f"dof={bad!r} is invalid: expected 3 (planar) or 6 (free), "
                                  "an integer")
