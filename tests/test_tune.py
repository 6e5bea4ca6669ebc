"""Tuning on Optuna: small studies end to end, exact totals and resume (SQLite and journal
storage), failures, seeds, bad input. Studies here are tiny (1-2 s simulated per trial) to
stay fast."""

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

from auv_mujoco.errors import ConfigError
from auv_mujoco.tune import FAMILIES, PARAMETERS, TuneSpec, tune
from auv_mujoco.tune.cli import main
from auv_mujoco.tune.journal import LocalJournal, WorkerMark, reap_orphans
from auv_mujoco.tune.storage import fail_and_requeue, finished, open_storage

ROOT = Path(__file__).resolve().parent.parent
SMALL = {"duration": 1.0, "population": 4, "workers": 0}


def _study(spec: TuneSpec):
    return optuna.load_study(study_name=spec.study_name, storage=open_storage(spec.storage_url))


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
    def trials(name, seed, storage=None):
        spec = TuneSpec(trials=6, seed=seed, out=tmp_path / name, family="pd",
                        storage=storage, **SMALL)
        study = tune(spec, write=False).study
        return [(t.params, t.values) for t in _finished(study)]

    first = trials("a", 3)
    assert trials("b", 3) == first
    assert trials("c", 4) != first
    assert trials("d", 3, f"sqlite:///{tmp_path / 'd.db'}") == first  # either storage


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


def test_default_storage_is_a_journal_file_in_out(tmp_path):
    assert TuneSpec(out=tmp_path / "new").storage_url == \
        f"journal:{tmp_path / 'new' / 'study.journal'}"
    assert TuneSpec(out=tmp_path, storage="journal:x.journal").storage_url == \
        "journal:x.journal"


def test_resume_after_sigkill_is_exact(tmp_path, capsys):
    # on SQLite: a killed trial is found by Optuna's heartbeat (the journal's marks are
    # tested below)
    out = tmp_path / "k"
    out.mkdir()
    url = f"sqlite:///{out / 'study.db'}"
    spec = TuneSpec(trials=30, out=out, family="pd", duration=1.0, population=4,
                    storage=url)
    proc = subprocess.Popen([*_cli(out, 30), "--storage", url], cwd=ROOT,
                            stdout=subprocess.DEVNULL,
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
                          timeout=120)  # no --storage: the SQLite study already there
    # (an --out holding a study.db and no journal goes on with it)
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
    (["--storage", "journal:/nonexistent-dir/study.journal"], "--storage"),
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

    spec, out_given = spec_from_args(build_parser().parse_args(["--config", str(good)]))
    assert spec.seeds == (0, 1) and dict(spec.fixed) == {"mu": 1.5} and not out_given
    assert spec.space.names == ("K_s", "alpha", "switching", "boundary_layer")
    bad = tmp_path / "bad.toml"
    bad.write_text("[tune]\ntrails = 10\n")
    assert main(["--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "[tune] trails" in capsys.readouterr().err


def _journal_study(spec: TuneSpec):
    return optuna.load_study(study_name=spec.study_name, storage=open_storage(spec.storage_url))


def _journal_count(spec: TuneSpec) -> int:
    try:
        return len(_finished(_journal_study(spec)))
    except (KeyError, OSError):  # the job is still creating the study
        return 0


def test_journal_storage_resumes_exactly_after_sigkill_with_workers(tmp_path):
    out = tmp_path / "k"
    url = f"journal:{out / 'study.journal'}"
    total = 40
    spec = TuneSpec(trials=total, out=out, family="pd", duration=1.0, population=4,
                    storage=url)
    cli = [*_cli(out, total), "--storage", url]
    proc = subprocess.Popen(cli, cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=dict(os.environ))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
        if (out / "study.journal").is_file() and _journal_count(spec) >= 5:
            break
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = _finished(_journal_study(spec))
    assert 5 <= len(before) < total
    tune(spec, workers=2, write=False)  # the rerun: two processes share the journal
    trials = _journal_study(spec).get_trials()
    after = _finished(_journal_study(spec))
    assert len(after) == total == len({t.number for t in after})
    assert not [t for t in trials if t.state.name == "RUNNING"]
    assert not list(out.glob("study.journal.worker-*"))  # the workers' marks are gone
    kept = {t.number: (t.params, t.values) for t in after}
    assert all(kept[t.number] == (t.params, t.values) for t in before)
    for lost in (t for t in trials if t.state.name == "FAIL" and "failure" not in t.user_attrs):
        copy = [t for t in after if t.system_attrs.get("failed_trial") == lost.number]
        assert copy  # re-run, with the same parameters where any had been drawn (a trial
        # killed before its first parameter has none to keep)
        assert not lost.params or copy[0].params == lost.params


def test_local_journal_drops_a_line_cut_short(tmp_path):
    path = tmp_path / "s.journal"
    path.write_bytes(b'{"op_code":0}\n{"op_co')
    journal = LocalJournal(path)
    assert path.read_bytes() == b'{"op_code":0}\n'
    assert list(journal.read_logs(0)) == [{"op_code": 0}]
    journal.append_logs([{"op_code": 4}])
    assert list(journal.read_logs(1)) == [{"op_code": 4}]
    assert list(LocalJournal(path).read_logs(0)) == [{"op_code": 0}, {"op_code": 4}]


def test_journal_running_trial_of_a_dead_worker_is_requeued(tmp_path):
    url = f"journal:{tmp_path / 's.journal'}"
    study = optuna.create_study(storage=open_storage(url), study_name="s")
    live, dead = study.ask(), study.ask()
    for trial in (live, dead):
        trial.suggest_float("K1", 10.0, 1e4, log=True)
    mark = WorkerMark(tmp_path / "s.journal")
    mark.add(live.number)  # a live worker's trial stays; nobody lists the other one
    assert reap_orphans(study, url, fail_and_requeue) == 1
    states = {t.number: t.state.name for t in study.get_trials()}
    assert states == {live.number: "RUNNING", dead.number: "FAIL", 2: "WAITING"}
    assert study.trials[2].params == study.trials[dead.number].params
    mark.close()  # the worker is gone: its trial is re-queued too
    assert reap_orphans(study, url, fail_and_requeue) == 1 and study.trials[3].params == live.params


def _run(family="hybrid", duration=20.0, **gains):
    from auv_mujoco.runconfig import RunConfig
    from auv_mujoco.simulate import simulate
    from auv_mujoco.tune.space import SearchSpace, gains_from

    values = dict(SearchSpace.build(family).paper_values(), **gains)
    return simulate(RunConfig.from_options(family, "analytic", gains=gains_from(values),
                                           duration=duration))


def test_objectives_are_bit_for_bit_those_of_the_reference_metrics():
    # measure() computes only what the objectives need; its values must be exactly
    # those of compute_metrics + rms_error_norm, hf_rms and the effort formula
    from types import SimpleNamespace

    import numpy as np

    from auv_mujoco.tune.objectives import measure, reference_measure

    runs = [_run(), _run(switching="sat", boundary_layer=0.5), _run("pd"),
            _run("fsmc", duration=1.0), _run(duration=7.3)]
    rng = np.random.default_rng(5)
    for n in (2, 3, 17, 4096, 4097, 10007, 20001):  # FFT trim and exact paths
        t = np.arange(n) * 1e-3
        runs.append(SimpleNamespace(t=t, eta=rng.standard_normal((n, 3)),
                                    eta_d=rng.standard_normal((n, 3)),
                                    tau=rng.standard_normal((n, 3)) * 100.0))
    checked = 0
    for result in runs:
        end = float(result.t[-1])
        for t_from in (0.0, min(5.0, 0.5 * end), 0.5 * end, 0.9 * end):
            fast, reference = measure(result, t_from), reference_measure(result, t_from)
            assert fast == reference, (result.t.shape, t_from)  # ==: bit for bit
            checked += 1
        for t_from in (end, end + 1.0):  # a window outside the run is refused
            with pytest.raises(ConfigError, match=r"^t_from="):
                reference_measure(result, t_from)
    assert checked == 4 * len(runs)


def test_journal_flushes_finished_trials_in_the_background(tmp_path, monkeypatch):
    import threading

    from auv_mujoco.tune import journal as journal_module

    calls = []
    real = os.fsync
    path = tmp_path / "s.journal"

    def fsync(fd):  # this journal's flushes only (an earlier test's flusher may still run)
        if os.path.samefile(f"/proc/self/fd/{fd}", path):
            calls.append(threading.current_thread().name)
        real(fd)

    monkeypatch.setattr(journal_module.os, "fsync", fsync)
    monkeypatch.setattr(journal_module, "SYNC_S", 0.05)
    journal = LocalJournal(tmp_path / "s.journal")
    journal.append_logs([{"op_code": 0, "study_name": "s"}])  # the study: flushed at once
    assert calls == ["MainThread"]
    journal.append_logs([{"op_code": 5, "trial_id": 0, "param_name": "K1"}])
    journal.append_logs([{"op_code": 6, "trial_id": 0, "state": 1, "values": [0.0]}])
    assert calls == ["MainThread"]  # a finished trial: not while the worker waits
    deadline = time.monotonic() + 5
    while len(calls) < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    assert calls == ["MainThread", "journal-sync"]
    journal.sync()  # nothing pending: nothing to do
    assert len(calls) == 2
    monkeypatch.setattr(journal_module, "SYNC_S", 60.0)
    time.sleep(0.1)  # the flusher is back waiting
    journal.append_logs([{"op_code": 6, "trial_id": 1, "state": 2}])
    journal.sync()  # a worker ending: flushed now, not in 60 s
    assert calls[-1] == "MainThread" and len(calls) == 3
    assert len(list(LocalJournal(tmp_path / "s.journal").read_logs(0))) == 4


def test_the_default_out_is_a_new_directory_each_time_like_the_main_jobs(tmp_path, monkeypatch,
                                                                          capsys):
    """Two studies without --out never replace each other's report; --report-only without
    --out or --storage is refused before anything is made."""
    monkeypatch.chdir(tmp_path)
    args = ["--trials", "1", "--duration", "0.2", "--no-confirm", "--no-progress",
            "--workers", "0"]
    assert main([*args, "--family", "pd"]) == 0
    assert main([*args, "--family", "fsmc"]) == 0
    made = sorted((tmp_path / "runs").iterdir())
    assert len(made) == 2 and all(d.name.startswith("tune-") for d in made)
    assert all((d / "report.html").is_file() and (d / "study.journal").is_file() for d in made)
    out = capsys.readouterr().out
    assert f"report: {Path('runs') / made[0].name / 'report.html'}" in out
    capsys.readouterr()
    assert main(["--report-only"]) == 2
    assert capsys.readouterr().err == (
        "error: --report-only=True is invalid: expected --out DIR (or --storage URL) naming "
        "the study to report: without them the job makes a new, empty directory\n")
    assert len(list((tmp_path / "runs").iterdir())) == 2
