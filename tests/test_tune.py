"""Tuning on Optuna: small studies end to end, exact totals and resume, failures, seeds,
bad input. Studies here are tiny (1-2 s simulated per trial) to stay fast."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import optuna
import pytest

from auv_mujoco.tune import FAMILIES, PARAMETERS, TuneSpec, tune
from auv_mujoco.tune.cli import main
from auv_mujoco.tune.storage import finished

ROOT = Path(__file__).resolve().parent.parent
SMALL = {"duration": 1.0, "population": 4, "workers": 0}


def _study(spec: TuneSpec):
    return optuna.load_study(study_name=spec.study_name, storage=spec.storage_url)


def _finished(study):
    return sorted((t for t in study.get_trials() if t.state.name == "COMPLETE"
                   or "failure" in t.user_attrs), key=lambda t: t.number)


def test_default_ranges_hold_the_papers_values():
    for name, p in PARAMETERS.items():
        if p.paper is None:
            continue
        if p.is_choice:
            assert p.paper in p.choices, name
        else:
            assert p.low < p.paper < p.high, name
    assert set(FAMILIES["hybrid"]) == set(PARAMETERS)


def test_small_study_end_to_end(tmp_path):
    spec = TuneSpec(trials=6, out=tmp_path / "t", **SMALL)
    result = tune(spec)
    study, summary = result.study, result.summary
    assert finished(study.get_trials()) == 6 == len(study.trials)
    for name in ("pareto.csv", "pareto.parquet", "trials.csv", "trials.parquet",
                 "report.md", "report.html", "summary.json", "figures/front.png",
                 "figures/hypervolume.png"):
        assert (spec.out / name).is_file(), name
    rows = (spec.out / "pareto.csv").read_text().splitlines()
    assert len(rows) - 1 == summary["front_size"] == len(study.best_trials)
    assert summary["verdict"]["dominated"] in (True, False)
    assert set(summary["baselines"]) == {"FSMC", "hybrid (paper's sign)",
                                         "hybrid, boundary layer", "PD"}
    report = (spec.out / "report.md").read_text()
    assert "## Which gains?" in report and summary["verdict_text"] in report
    confirm = summary["mujoco_confirmation"]
    if summary["chattering_free"] is not None:  # a 1 s run: same objectives on MuJoCo
        for name in spec.objectives:
            assert confirm["mujoco"][name] == pytest.approx(confirm["analytic"][name],
                                                            rel=1e-3, abs=1e-9)
    again = tune(spec)  # the total is reached: nothing more runs
    assert again.run.run == 0 and len(again.study.trials) == 6


def test_same_sampler_seed_gives_the_same_trials(tmp_path):
    def trials(name, seed):
        spec = TuneSpec(trials=6, seed=seed, out=tmp_path / name, family="pd", **SMALL)
        tune(spec, write=False)
        return [(t.params, t.values) for t in _finished(_study(spec))]

    first = trials("a", 3)
    assert trials("b", 3) == first
    assert trials("c", 4) != first


def test_failing_trials_are_recorded_with_their_reason(tmp_path):
    # the textbook s_dot = 0 equivalent control diverges within 3 steps at h = 1 ms for
    # mu >= 1.5 (not for every mu): failed trials beside complete ones
    spec = TuneSpec(trials=8, family="fsmc", fixed={"equivalent": "continuous"},
                    ranges={"mu": (0.5, 1.95)}, out=tmp_path / "f", **SMALL)
    result = tune(spec)
    trials = result.study.get_trials()
    failed = [t for t in trials if t.state.name == "FAIL"]
    assert len(trials) == 8 == finished(trials) and failed
    assert all(t.user_attrs["failure"].startswith("diverged: simulation diverged at t=")
               for t in failed)
    assert result.summary["failed"] == len(failed)
    assert "diverged" in (spec.out / "trials.csv").read_text()
    everything = TuneSpec(trials=3, family="fsmc", fixed={"equivalent": "continuous"},
                          ranges={"mu": (1.6, 1.95)}, out=tmp_path / "g", **SMALL)
    summary = tune(everything).summary  # no complete trial: still a report, no verdict
    assert summary["front_size"] == 0 and summary["failed"] == 3
    assert summary["verdict"]["dominated"] is None


def test_worker_processes_share_the_storage_and_stop_at_the_total(tmp_path):
    spec = TuneSpec(trials=7, out=tmp_path / "w", family="pd",
                    **dict(SMALL, workers=2))
    result = tune(spec, write=False)
    trials = result.study.get_trials()
    assert len(trials) == 7 == finished(trials)
    assert len({t.number for t in trials}) == 7
    assert len({tuple(sorted(t.params.items())) for t in trials}) == 7


def _cli(out: Path, trials: int) -> list[str]:
    return [sys.executable, "-m", "auv_mujoco.tune", "--out", str(out), "--trials",
            str(trials), "--duration", "1", "--population", "4", "--workers", "0",
            "--family", "pd", "--no-progress", "--no-confirm"]


def _complete_count(db: Path) -> int:
    """Complete trials, read without touching the schema (the job is creating it)."""
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5) as c:
            return c.execute("SELECT count(*) FROM trials WHERE state = 'COMPLETE'").fetchone()[0]
    except sqlite3.Error:
        return 0


def test_resume_after_sigkill_is_exact(tmp_path, capsys):
    out = tmp_path / "k"
    spec = TuneSpec(trials=30, out=out, family="pd", duration=1.0, population=4)
    proc = subprocess.Popen(_cli(out, 30), cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=dict(os.environ))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.2)
        if _complete_count(out / "study.db") >= 5:
            break
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = _finished(_study(spec))
    assert 5 <= len(before) < 30
    done = subprocess.run(_cli(out, 30), cwd=ROOT, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    after = _finished(_study(spec))
    assert len(after) == 30
    kept = {t.number: (t.params, t.values) for t in after}
    assert all(kept[t.number] == (t.params, t.values) for t in before)  # none lost or redone
    assert "30 finished trials" in done.stdout
    # the same storage and study measured another way is refused, naming the option
    assert main([*_cli(out, 30)[3:], "--duration", "2"]) == 2
    assert "--duration" in capsys.readouterr().err


@pytest.mark.parametrize(("args", "named"), [
    (["--range", "Kx=1:2"], "range Kx"),
    (["--range", "K_s=5:5"], "range K_s"),
    (["--range", "K_s=5:1"], "range K_s"),
    (["--fix", "bogus=1"], "fix bogus"),
    (["--storage", "sqlite:////nonexistent-dir/study.db"], "--storage"),
    (["--storage", "postgresql://tuner@127.0.0.1:1/none"], "--storage"),
    (["--objectives", "tracking,speed"], "objectives"),
])
def test_bad_input_is_one_line_naming_it(tmp_path, capsys, args, named):
    assert main([*args, "--out", str(tmp_path / "bad"), "--trials", "2"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: ") and named in err


def test_config_file_ranges_and_unknown_keys(tmp_path, capsys):
    good = tmp_path / "good.toml"
    good.write_text('[tune]\nfamily = "fsmc"\nseeds = "0:2"\n[tune.ranges]\n'
                    'K_s = [100.0, 3000.0]\n[tune.fixed]\nmu = 1.5\n')
    from auv_mujoco.tune.cli import build_parser, spec_from_args

    spec = spec_from_args(build_parser().parse_args(["--config", str(good)]))
    assert spec.seeds == (0, 1) and dict(spec.fixed) == {"mu": 1.5}
    assert spec.space.names == ("K_s", "alpha", "switching", "boundary_layer")
    bad = tmp_path / "bad.toml"
    bad.write_text("[tune]\ntrails = 10\n")
    assert main(["--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "[tune] trails" in capsys.readouterr().err
