"""The command lines refuse what they used to coerce or accept silently: numbers that are
not plain ASCII, comma lists with empty or repeated items, configuration files that are
not small regular files, tuning scenarios no run acts on, a bad storage before --out is
created; and ControllerPolicy refuses keywords and model fields that would do nothing."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auv_mujoco import suite
from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.run import execute as execute_module
from auv_mujoco.run import main as run_main
from auv_mujoco.suite.policy import ControllerPolicy
from auv_mujoco.sweep import cli as sweep_cli
from auv_mujoco.sweep.draws import RandomDraws
from auv_mujoco.tune import cli as tune_cli

TUNE = ["--duration", "0.05", "--dt", "0.01", "--t-from", "0.02", "--trials", "2",
        "--workers", "0", "--no-confirm", "--no-progress"]


def _must_not_run(*args, **kwargs):
    raise AssertionError("ran before the options were checked")


@pytest.fixture
def no_runs(monkeypatch):
    """Nothing may be simulated, swept or tuned: every case is refused up front."""
    monkeypatch.setattr(execute_module, "simulate", _must_not_run)
    monkeypatch.setattr(sweep_cli, "run_sweep", _must_not_run)
    from auv_mujoco.tune import driver
    monkeypatch.setattr(driver, "run_study", _must_not_run)


def _one_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: "), err
    return err.strip()


# --- numbers: plain ASCII only -------------------------------------------------------

@pytest.mark.parametrize("argv, shown", [
    (["--seed", "1_0"], "--seed: expected an integer >= 0, got '1_0'"),
    (["--seed", " 3"], "--seed: expected an integer >= 0, got ' 3'"),
    (["--seed", "\uff13"], "--seed: expected an integer >= 0, got '\uff13'"),
    (["--noise", "1_0"], "--noise: expected a finite number >= 0, got '1_0'"),
    (["--duration", "\uff10.05"], "--duration: expected a finite number > 0, got '\uff10.05'"),
    (["--controller", "pd,"], "--controller: 'pd,': expected a comma list of"),
    (["--controller", "pd,pd"], "--controller: 'pd,pd': expected a comma list of"),
    (["--engine", "analytic,,mujoco"], "--engine: 'analytic,,mujoco': expected"),
])
def test_run_refuses_coerced_numbers_and_bad_lists(argv, shown, tmp_path, capsys, no_runs):
    assert run_main([*argv, "--out", str(tmp_path / "out")]) == 2
    assert f"error: argument {shown}" in _one_line(capsys)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("argv, shown", [
    (["--seeds", "1_0"], "--seeds='1_0' is invalid"),
    (["--noise", "\uff11"], "--noise='\uff11' is invalid"),
    (["--duration", "1_0"], "argument --duration: expected a finite number > 0, got '1_0'"),
    (["--controllers", "pd,pd"], "--controllers='pd,pd' is invalid: expected a comma list "
                                 "without empty or repeated items"),
    (["--engines", "analytic,"], "--engines='analytic,' is invalid: expected a comma list "
                                 "without empty or repeated items"),
])
def test_sweep_refuses_coerced_numbers_and_bad_lists(argv, shown, tmp_path, capsys, no_runs):
    assert sweep_cli.main([*argv, "--out", str(tmp_path / "out")]) == 2
    assert shown in _one_line(capsys)


@pytest.mark.parametrize("argv, shown", [
    (["--seed", "1_0"], "argument --seed: expected an integer >= 0, got '1_0'"),
    (["--range", "K_s=1_0:100"], "--range K_s='1_0:100' is invalid"),
    (["--seeds", "0,0"], "--seeds='0,0' is invalid"),
])
def test_tune_refuses_coerced_numbers(argv, shown, tmp_path, capsys, no_runs):
    assert tune_cli.main([*TUNE, *argv, "--out", str(tmp_path / "out")]) == 2
    assert shown in _one_line(capsys)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=8))
def test_numbers_are_plain_ascii(text):
    """What parse_int/parse_float accept is exactly what a plain ASCII number is; the
    value is Python's own reading of it."""
    from auv_mujoco.clitools import parse_float, parse_int

    ascii_digits = set("0123456789")
    body = text[1:] if text[:1] in "+-" else text
    plain_int = bool(body) and set(body) <= ascii_digits
    try:
        assert parse_int(text) == int(text) and plain_int
    except ValueError:
        assert not plain_int
    try:
        value = parse_float(text)
    except ValueError:
        return
    assert set(text) <= set("0123456789+-.eEinfatyINFATY")
    assert value == float(text) or value != value


# --- configuration files --------------------------------------------------------------

@pytest.mark.parametrize("main, extra", [(run_main, []), (sweep_cli.main, []),
                                          (tune_cli.main, TUNE)])
def test_config_must_be_a_small_regular_file(main, extra, tmp_path, capsys, no_runs):
    assert main([*extra, "--config", "/dev/zero", "--out", str(tmp_path / "o")]) == 2
    assert _one_line(capsys).startswith(
        "error: --config='/dev/zero' is invalid: expected a regular UTF-8 TOML file of at "
        "most 1024 KiB (this is not a regular file)")
    limit = 1 << 20  # the documented 1 MiB
    big = tmp_path / "big.toml"
    big.write_text("#" * (limit + 1))
    assert main([*extra, "--config", str(big), "--out", str(tmp_path / "o")]) == 2
    assert f"(it has {limit + 1} bytes)" in _one_line(capsys)


# --- the tuner's scenarios ------------------------------------------------------------

def test_tune_refuses_options_no_trial_acts_on(tmp_path, capsys, no_runs):
    out = tmp_path / "out"
    assert tune_cli.main([*TUNE, "--perturb", "Z_w=0.1", "--out", str(out)]) == 2
    assert _one_line(capsys).startswith(
        "error: perturb.Z_w=0.1 is invalid: expected an option that acts on this run: the "
        "'planar' vehicle's plant does not read Z_w")
    assert tune_cli.main([*TUNE, "--seeds", "0:3", "--noise", "0", "--out", str(out)]) == 2
    assert _one_line(capsys).startswith(
        "error: seeds=(0, 1, 2) is invalid: expected an option that acts on this run: the "
        "seed draws the disturbance")
    config = tmp_path / "t.toml"
    config.write_text("[tune.perturb]\nZ_w = 0.1\n")
    assert tune_cli.main([*TUNE, "--config", str(config), "--out", str(out)]) == 2
    assert _one_line(capsys).startswith("error: perturb.Z_w=0.1 is invalid")
    assert not out.exists()


@pytest.mark.parametrize("storage", ["sqlite:///{garbage}", "journal:{garbage}",
                                     "ftp://host/db", "journal:"])
def test_tune_bad_storage_creates_no_out(storage, tmp_path, capsys, no_runs):
    garbage = tmp_path / "garbage.db"
    garbage.write_text("not a storage\n")
    out = tmp_path / "new"
    argv = [*TUNE, "--storage", storage.format(garbage=garbage), "--out", str(out)]
    assert tune_cli.main(argv) == 2
    assert _one_line(capsys).startswith("error: --storage=")
    assert not out.exists()


# --- the sweep's random noise ---------------------------------------------------------

def test_random_noise_range_is_checked_at_both_ends(tmp_path, capsys, no_runs):
    with pytest.raises(ConfigError, match=r"^sweep\.random\.noise\[1\]=1e\+16 is invalid: "
                       r"expected a disturbance sigma in \[0, 1e\+15\] N$"):
        RandomDraws(3, noise=(0.1, 1e16))
    argv = ["--random", "3", "--random-noise", "0.1,1e16", "--out", str(tmp_path / "o")]
    assert sweep_cli.main(argv) == 2
    assert "noise[1]=1e+16 is invalid" in _one_line(capsys)


# --- ControllerPolicy -----------------------------------------------------------------

@pytest.fixture(scope="module")
def env():
    return suite.load("track_circle", {"random": 0, "time_limit": 0.1})


def test_policy_unknown_keyword_is_a_config_error(env):
    with pytest.raises(ConfigError, match=r"^K1=\(1\.0, 1\.0\) is invalid: expected a "
                       r"keyword of ControllerPolicy: controller, params, gains \(K1 is a "
                       r"gain: gains=ControllerGains\(K1=\.\.\.\)\)$"):
        ControllerPolicy(env, "hybrid", K1=(1., 1.))
    with pytest.raises(ConfigError, match=r"^gain=None is invalid: .*\(did you mean "
                       r"'gains'\?\)$"):
        ControllerPolicy(env, "hybrid", gain=None)


def test_policy_refuses_model_fields_no_model_reads(env):
    with pytest.raises(ConfigError, match=r"^params\.mass=100\.0 is invalid: expected the "
                       r"default: the pd reads no nominal model, so it would have no "
                       r"effect$"):
        ControllerPolicy(env, "pd", params=AUVParams(mass=100.))
    with pytest.raises(ConfigError, match=r"^params\.Z_w=-1\.0 is invalid: expected the "
                       r"default: the hybrid's model reads only Table 1 \("):
        ControllerPolicy(env, "hybrid", params=AUVParams(Z_w=-1.))
    policy = ControllerPolicy(env, "hybrid", params=AUVParams(mass=200.))  # Table 1: read
    assert policy.controller.params.mass == 200.


@pytest.mark.parametrize("module", ["auv_mujoco.run.cli", "auv_mujoco.sweep.cli",
                                    "auv_mujoco.tune.cli"])
def test_help_reads_as_text_not_docstring_markup(module):
    """No reST markup in a help text, and no prose line broken before the width (a sentence
    broken mid-line)."""
    import importlib

    from auv_mujoco.clitools import HELP_WIDTH

    text = importlib.import_module(module).build_parser().format_help()
    assert "``" not in text and "::" not in text
    description = text.split("\n\n", 1)[1].split("\noptions:", 1)[0]
    for paragraph in description.split("\n\n"):
        lines = [line for line in paragraph.split("\n") if line]
        if any(line.startswith(" ") for line in lines):
            continue  # an example block, kept as written
        for line, following in zip(lines, lines[1:], strict=False):
            assert len(line) + 1 + len(following.split()[0]) > HELP_WIDTH, (line, following)
