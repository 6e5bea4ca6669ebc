"""TOML configuration files."""

import pytest

from auv_mujoco import ConfigError, Result, simulate
from auv_mujoco.config import config_from_dict, load_config


def _write(tmp_path, text):
    path = tmp_path / "c.toml"
    path.write_text(text)
    return path


def test_full_file_round_trip(tmp_path):
    path = _write(tmp_path, """
[vehicle]
mass = 200.0
Y_vv = -150.0

[controller]
K_s = [500.0, 400.0]
switching = "sat"
boundary_layer = 2.0
saturation = [3000.0, 3000.0, 100.0]

[scenario]
duration = 0.5
dt = 0.01
seed = 4
noise_std = 1.5
plant_perturbation = { mass = 0.1 }
""")
    config = load_config(path)
    assert config.params.mass == 200.0 and config.params.m_u == 230.0
    assert config.gains.K_s == (500.0, 400.0)
    assert config.gains.saturation == (3000.0, 3000.0, 100.0)
    assert config.scenario.plant_perturbation == (("mass", 0.1),)
    result = simulate("hybrid", **config.simulate_kwargs())
    assert result.t.shape == (51,)
    assert result.metadata["plant_params"]["mass"] == pytest.approx(220.0)
    assert result.metadata["params"]["mass"] == 200.0  # the controller keeps the nominal


@pytest.mark.parametrize("doc, message", [
    ({"vehicle": {"mas": 1.0}}, r"^config: \[vehicle\] mas=1\.0 .*did you mean 'mass'\?"),
    ({"controler": {}}, r"^config: \[controler\]=.*did you mean 'controller'\?"),
    ({"controller": {"Ks": [1.0, 1.0]}}, r"^config: \[controller\] Ks=.*did you mean 'K_s'\?"),
    ({"scenario": {"durration": 5.0}}, r"did you mean 'duration'\?"),
    ({"scenario": {"zzz": 5.0}}, r"^config: \[scenario\] zzz=5\.0 is invalid: expected one of"),
    ({"vehicle": {"mass": "heavy"}}, r"^config: \[vehicle\] mass='heavy' .*a real number"),
    ({"vehicle": {"mass": -3.0}}, r"^config: \[vehicle\] mass=-3\.0 .*> 0"),
    ({"controller": {"mu": 2.5}}, r"^config: \[controller\] mu=2\.5 .*\(0, 2\)"),
    ({"controller": {"K1": [1.0]}}, r"^config: \[controller\] K1=.*2 numbers"),
    ({"controller": {"equivalent": "exact"}}, r"'discrete', 'continuous', 'paper'"),
    ({"scenario": {"dt": 0}}, r"^config: \[scenario\] dt=0 .*\(0, 1\]"),
    ({"scenario": {"seed": 1.5}}, r"^config: \[scenario\] seed=1\.5 .*integer"),
    ({"scenario": {"plant_perturbation": {"mass": -2.0}}},
     r"^config: \[scenario\] plant_perturbation\.mass=-2\.0"),
    ({"vehicle": 3}, r"^config: \[vehicle\]=3 .*a table"),
    ({"scenario": {"seed": True}}, r"^config: \[scenario\] seed=True is invalid: expected an"),
    ({"scenario": {"dt": 0.3}}, r"^config: \[scenario\] duration=100\.0 .*whole number of "
                                r"steps of dt=0\.3 s: the nearest are 99\.9 s"),
    ({"scenario": {"eta0": [[[[[[[[[[[[[[[[[1.0]]]]]]]]]]]]]]]]]}},
     r"^config: nesting=.*nested at most 16 deep"),
])
def test_bad_documents_name_the_field(doc, message):
    with pytest.raises(ConfigError, match=message):
        config_from_dict(doc)


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match=r"--config=.*missing\.toml.*readable"):
        load_config(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match=r"--config=.*valid TOML.*line 1"):
        load_config(_write(tmp_path, "[vehicle\nmass = 1"))


def test_cli_reads_the_config(tmp_path, capsys):
    from auv_mujoco.run import main

    path = _write(tmp_path, "[scenario]\nduration = 0.2\nnoise_std = 0.0\n")
    out = tmp_path / "out"
    status = main(["--config", str(path), "--controller", "pd", "--engine", "analytic",
                   "--noise-run", "0", "--no-sat", "--fluid", "none", "--no-video",
                   "--no-figures", "--quiet", "--out", str(out)])
    assert status == 0
    assert Result.load(out / "analytic-pd").t.shape == (201,)
    bad = _write(tmp_path, "[scenario]\nduraton = 0.2\n")
    assert main(["--config", str(bad), "--no-video", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "did you mean 'duration'?" in err[0]
