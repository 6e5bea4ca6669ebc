"""The sweep checks every input before the first run: one line naming the option or field
and what it accepts, exit status 2; failures while running exit 1; a corrupt run file is
recomputed, never an error."""

from __future__ import annotations

import errno
import json
import subprocess
import sys
from pathlib import Path

import pytest

from auv_mujoco.errors import ClusterError, ConfigError
from auv_mujoco.sweep import RunStore, SweepSpec
from auv_mujoco.sweep import cli as sweep_cli
from auv_mujoco.sweep.cli import build_parser, main, spec_from_args
from auv_mujoco.sweep.parse import parse_option
from auv_mujoco.sweep.spec_file import sweep_from_dict

SCENE = Path(__file__).resolve().parents[1] / "models" / "scene.xml"
QUICK = ["--controllers", "pd", "--duration", "0.2", "--dt", "0.01", "--workers", "0",
         "--no-progress", "--no-figures"]


def _run(capsys, argv) -> tuple[int, list[str]]:
    rc = main(argv)
    return rc, capsys.readouterr().err.strip().splitlines()


def _refused(capsys, argv, line: str) -> None:
    rc, err = _run(capsys, argv)
    assert (rc, err) == (2, [line])


# --- engine options: a path stays a string -----------------------------------------------

def test_a_path_engine_option_stays_a_string():
    key, value = parse_option("--engine-option mujoco", "model_path=/a/b,c/scene.xml")
    assert (key, value) == ("model_path", "/a/b,c/scene.xml")
    assert parse_option("--engine-option mujoco", "hydrodynamics=fluid") == (
        "hydrodynamics", "fluid")
    assert parse_option("--engine-option x", "n=1/2") == ("n", "1/2")  # never a vector
    args = build_parser().parse_args(["--engines", "mujoco", "--engine-option",
                                      f"mujoco:model_path={SCENE}"])
    spec, _ = spec_from_args(args)
    assert spec.engine_options == (("mujoco", (("model_path", str(SCENE)),)),)


def test_a_missing_model_path_is_one_line_naming_it(capsys, tmp_path):
    rc, err = _run(capsys, ["--engines", "mujoco", "--engine-option",
                            "mujoco:model_path=/no/such/dir/scene.xml", "--dry-run",
                            "--out", str(tmp_path)])
    assert rc == 2 and len(err) == 1
    assert err[0].startswith("error: sweep.engine_options.mujoco.model_path="
                             "'/no/such/dir/scene.xml' is invalid: expected ")


# --- the [sweep] table: wrong types and deep nesting -------------------------------------

TOML_CASES = [
    ("perturb = 5", "sweep.perturb=5 is invalid: expected a table {name = value, ...}"),
    ("gains = [1, 2]", "sweep.gains=[1, 2] is invalid: expected a table {name = value, ...}"),
    ("out = 5", "{f}[sweep].out=5 is invalid: expected a file path (a string)"),
    ("workers = 'a'", "{f}[sweep].workers='a' is invalid: expected an integer"),
    ("workers = -1", "{f}[sweep].workers=-1 is invalid: expected an integer from 0 to 256"),
    ("dask = 5", "{f}[sweep].dask=5 is invalid: expected a scheduler address, e.g. "
                 "'tcp://127.0.0.1:8786'"),
    ("random = 5", "sweep.random=5 is invalid: expected a table {draws, seed, noise, "
                   "perturb} or a RandomDraws"),
    ("random = {seed = 3}", "sweep.random.draws=None is invalid: expected a number of "
                            "draws >= 1"),
    ("random = {draws = 3, perturb = 5}", "sweep.random.perturb=5 is invalid: expected a "
                                          "table {field = r, ...}"),
    ("noise = {a = 1}", "sweep.noise={'a': 1} is invalid: expected a value or a list of "
                        "values"),
    ("engines = ['mujoco']\nengine_options = {mujoco = 5}",
     "sweep.engine_options.mujoco=5 is invalid: expected a table {name = value, ...}"),
    ("engines = ['mujoco']\nengine_options = {mujoco = {model_path = 5}}",
     "sweep.engine_options.mujoco.model_path=5 is invalid: expected a file path (a string)"),
    ("engine_options = 5", "sweep.engine_options=5 is invalid: expected a table "
                           "{name = value, ...}"),
    ("t_from = [1]", "sweep.t_from=[1] is invalid: expected a real number"),
    ("random = " + "[" * 300 + "]" * 300,
     "{f}[sweep].random='<list nested deeper than 16>' is invalid: expected tables and "
     "arrays nested at most 16 deep"),
    # deeper than tomllib can recurse: the one TOML reader's message, the same for the
    # run's, the sweep's and the tuner's files (tests/test_vehicle_identity.py)
    ("random = " + "[" * 3000 + "]" * 3000,
     "{f}: nesting='<TOML nested deeper than 16>' is invalid: expected tables and arrays "
     "nested at most 16 deep"),
    ("gains = " + "{a = " * 2000 + "1" + "}" * 2000,
     "{f}: nesting='<TOML nested deeper than 16>' is invalid: expected tables and arrays "
     "nested at most 16 deep"),
]


@pytest.mark.parametrize("body, message", TOML_CASES)
def test_wrong_types_and_deep_nesting_in_the_sweep_file_are_one_line(
        body, message, tmp_path, capsys):
    config = tmp_path / "study.toml"
    config.write_text(f"[sweep]\n{body}\n")
    out = tmp_path / "out"
    _refused(capsys, ["--config", str(config), "--out", str(out), *QUICK],
             "error: " + message.replace("{f}", str(config)))
    assert not out.exists()


def test_deep_values_in_a_sweep_mapping_are_refused_without_recursion():
    deep: list = [1.0]
    for _ in range(5000):
        deep = [deep]
    with pytest.raises(ConfigError) as info:
        sweep_from_dict({"sweep": {"noise": deep}}, "study")
    assert info.value.field == "study[sweep].noise"


def test_a_deeply_nested_run_file_is_recomputed_on_resume(tmp_path, capsys):
    spec = SweepSpec(controllers=("pd",), seeds=(0, 1, 2), duration=0.2, dt=0.01)
    runs = spec.runs()
    store = RunStore(tmp_path)
    store.runs.mkdir(parents=True)
    bodies = ["[" * 5000 + "]" * 5000,  # deeper than json recurses
              '{"schema": 1, "key": "k", "config": ' + "[" * 200 + "]" * 200
              + ', "outcome": 0, "metrics": 0, "versions": 0, "checksum": 0}',
              '{"a": ' * 3000 + "1" + "}" * 3000]
    for config, body in zip(runs, bodies, strict=True):
        store.path(config.key()).write_text(body)
        assert store.load(config.key()) is None
    rc, err = _run(capsys, ["--controllers", "pd", "--seeds", "0:3", "--duration", "0.2",
                            "--dt", "0.01", "--workers", "0", "--no-progress",
                            "--no-figures", "--out", str(tmp_path)])
    assert (rc, err) == (0, [])
    assert all(store.load(c.key()) is not None for c in runs)
    assert json.loads(store.path(runs[0].key()).read_text())["key"] == runs[0].key()


# --- options that contradict each other ---------------------------------------------------

RANDOM_REPLACES = ("(its draws replace the --seeds x --noise x --perturb grid: set them "
                   "with --random-seed, --random-noise, --random-perturb)")
ONCE = "list several values in one option, e.g."


@pytest.mark.parametrize("argv, line", [
    (["--random", "4", "--seeds", "0:3"],
     f"error: --seeds='0:3' is invalid: expected no --seeds with --random {RANDOM_REPLACES}"),
    (["--random", "4", "--noise", "1"],
     f"error: --noise='1' is invalid: expected no --noise with --random {RANDOM_REPLACES}"),
    (["--random", "4", "--perturb", "mass=0.1"],
     "error: --perturb=['mass=0.1'] is invalid: expected no --perturb with --random "
     f"{RANDOM_REPLACES}"),
    (["--perturb", "mass=0.1", "--perturb", "mass=0.2"],
     "error: --perturb='mass=0.2' is invalid: expected each field once: mass is already "
     f"given by --perturb mass=0.1; {ONCE} --perturb mass=V1,V2"),
    (["--gain", "K_s=500", "--gain", "K_s=800"],
     "error: --gain='K_s=800' is invalid: expected each field once: K_s is already given "
     f"by --gain K_s=500; {ONCE} --gain K_s=V1,V2"),
    (["--random", "3", "--random-perturb", "mass=0.1", "--random-perturb", "mass=0.3"],
     "error: --random-perturb='mass=0.3' is invalid: expected each field once: mass is "
     f"already given by --random-perturb mass=0.1; {ONCE} --random-perturb mass=V1,V2"),
    (["--engines", "mujoco", "--engine-option", "mujoco:integrator=Euler",
      "--engine-option", "mujoco:integrator=RK4"],
     "error: --engine-option='mujoco:integrator=RK4' is invalid: expected each field once: "
     "mujoco:integrator is already given by --engine-option mujoco:integrator=Euler; "
     f"{ONCE} --engine-option mujoco:integrator=V1,V2"),
    (["--dask", "tcp://127.0.0.1:1", "--workers", "2"],
     "error: --workers=2 is invalid: expected no --workers with --dask (the Dask cluster's "
     "workers run the sweep; --workers sizes a local pool)"),
    (["--random-seed", "3"],
     "error: --random-seed=3 is invalid: expected --random N as well (the number of draws)"),
])
def test_conflicting_options_are_refused_naming_both(argv, line, tmp_path, capsys):
    _refused(capsys, [*argv, "--dry-run", "--out", str(tmp_path / "o")], line)


@pytest.mark.parametrize("body, line", [
    ("[sweep]\nseeds = [1, 2]\n[sweep.random]\ndraws = 3\n",
     "error: {f}[sweep].seeds=[1, 2] is invalid: expected no seeds with {f}[sweep.random] "
     "(the random draws replace the seeds, noise and perturb axes: set [sweep.random] seed, "
     "noise and perturb instead)"),
    ("[sweep.random]\ndraws = 3\n[scenario]\nnoise_std = 4.0\n",
     "error: {f}[scenario].noise_std=4.0 is invalid: expected no noise_std with "
     "{f}[sweep.random] (the random draws replace the seeds, noise and perturb axes: set "
     "[sweep.random] seed, noise and perturb instead)"),
    ("[sweep]\nworkers = 2\ndask = 'tcp://127.0.0.1:1'\n",
     "error: {f}[sweep].workers=2 is invalid: expected no workers with {f}[sweep].dask (the "
     "Dask cluster's workers run the sweep; workers sizes a local pool)"),
])
def test_conflicting_keys_in_the_sweep_file_are_refused(body, line, tmp_path, capsys):
    config = tmp_path / "study.toml"
    config.write_text(body)
    _refused(capsys, ["--config", str(config), "--dry-run", "--out", str(tmp_path / "o")],
             line.replace("{f}", str(config)))


def test_a_flag_that_contradicts_the_file_is_refused(tmp_path, capsys):
    config = tmp_path / "study.toml"
    config.write_text("[sweep]\nseeds = [1, 2]\n")
    _refused(capsys, ["--config", str(config), "--random", "3", "--dry-run"],
             "error: sweep.seeds=(1, 2) is invalid: expected no sweep.seeds with sweep.random "
             "(the random draws replace the seeds, noise and perturb axes: set sweep.random's "
             "seed, noise and perturb instead)")


def test_help_documents_the_conflicts_and_exit_statuses(capsys):
    assert main(["--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--random (its draws replace the seeds x noise x perturb grid) with --seeds" in text
    assert "each field once" in text and "exit status: 0" in text


# --- one-line usage errors; exit 2 for input, 1 at run time -------------------------------

@pytest.mark.parametrize("argv, line", [
    (["--workers", "x"], "error: argument --workers: expected an integer >= 0, got 'x'"),
    (["--workers", "-1"], "error: argument --workers: expected an integer >= 0, got '-1'"),
    (["--random", "0"], "error: argument --random: expected an integer >= 1, got '0'"),
    (["--duration", "inf"], "error: argument --duration: expected a finite number > 0, "
                            "got 'inf'"),
    (["--tolerance", "nan"], "error: argument --tolerance: expected a finite number > 0, "
                             "got 'nan'"),
    (["--out", ""], "error: argument --out: expected a path, got an empty string"),
    (["--bogus"], "error: unrecognized arguments: --bogus"),
])
def test_usage_errors_are_one_line(argv, line, capsys):
    _refused(capsys, argv, line)


def test_the_module_prints_one_line_for_a_usage_error():
    proc = subprocess.run([sys.executable, "-m", "auv_mujoco.sweep", "--workers", "x"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        "error: argument --workers: expected an integer >= 0, got 'x'"]


def test_an_out_that_cannot_be_written_is_input_checked_before_any_run(tmp_path, capsys,
                                                                       monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("")
    started = []
    monkeypatch.setattr(sweep_cli, "run_sweep", lambda *a, **k: started.append(a))
    out = blocker / "sweep"
    _refused(capsys, [*QUICK, "--out", str(out)],
             f"error: --out='{out}' is invalid: expected a directory this user can write "
             "(Not a directory)")
    assert started == []


def test_a_write_failure_while_running_exits_1(tmp_path, capsys, monkeypatch):
    def full(self, record):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(RunStore, "write", full)
    rc, err = _run(capsys, [*QUICK, "--out", str(tmp_path)])
    assert (rc, err) == (1, ["error: [Errno 28] No space left on device"])


def test_a_lost_cluster_exits_1(tmp_path, capsys, monkeypatch):
    def lost(*args, **kwargs):
        raise ClusterError("the Dask scheduler at tcp://10.0.0.1:8786 went away\n"
                           "after 3 of 8 runs")

    monkeypatch.setattr(sweep_cli, "run_sweep", lost)
    rc, err = _run(capsys, [*QUICK, "--out", str(tmp_path)])
    assert (rc, err) == (1, ["error: the Dask scheduler at tcp://10.0.0.1:8786 went away "
                             "after 3 of 8 runs"])


def test_an_interrupt_exits_130(tmp_path, capsys, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep_cli, "run_sweep", interrupted)
    rc, err = _run(capsys, [*QUICK, "--out", str(tmp_path)])
    assert rc == 130
    assert err == ["interrupted: finished runs are kept; rerun the same command to resume"]


def test_one_seed_range_rule_stated_in_every_help_and_kept_by_the_parser():
    """0:4 is four seeds (as Python's range), said the same way by both command lines."""
    from auv_mujoco.sweep.cli import build_parser as sweep_parser
    from auv_mujoco.sweep.parse import SEEDS_RULE, parse_seeds
    from auv_mujoco.tune.cli import build_parser as tune_parser

    assert parse_seeds("--seeds", "0:4") == (0, 1, 2, 3)
    assert "0:4 is the 4 seeds 0, 1, 2, 3" in SEEDS_RULE
    for parser in (sweep_parser(), tune_parser()):
        (action,) = [a for a in parser._actions if "--seeds" in a.option_strings]
        assert SEEDS_RULE in action.help


def test_the_sweeps_default_output_is_under_runs_which_git_ignores():
    from auv_mujoco.sweep.cli import DEFAULT_OUT, build_parser

    assert DEFAULT_OUT.parts[0] == "runs"
    ignored = (Path(__file__).resolve().parent.parent / ".gitignore").read_text().split()
    assert "runs/" in ignored
    (action,) = [a for a in build_parser()._actions if "--out" in a.option_strings]
    assert str(DEFAULT_OUT) in action.help
