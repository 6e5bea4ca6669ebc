"""The tuner never damages, misreads or loses a study: storage files identified before
any write, a damaged or full storage is one line with the finished trials kept, an
interrupted trial ends failed and re-queued, and a search space that would run trials
out of a gain's domain or with no effect is refused before any trial.

Trials here run a stand-in objective (the storage, the driver and Optuna are what is
tested, not the simulation), so the file stays fast."""

from __future__ import annotations

import dataclasses
import errno
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import optuna
import pytest

from auv_mujoco.controllers import ControllerGains
from auv_mujoco.errors import ConfigError
from auv_mujoco.tune import TuneSpec, tune
from auv_mujoco.tune import journal as journal_module
from auv_mujoco.tune import storage as storage_module
from auv_mujoco.tune import trial as trial_module
from auv_mujoco.tune.cli import main
from auv_mujoco.tune.journal import LocalJournal
from auv_mujoco.tune.storage import finished, open_storage

ROOT = Path(__file__).resolve().parent.parent
CLI = ["--duration", "0.1", "--population", "4", "--workers", "0", "--family", "pd",
       "--no-progress", "--no-confirm"]

# the stand-in objective, also run by the subprocesses below (and their workers)
STAND_IN = '''
import os, time
from pathlib import Path

def stand_in(spec, values):
    """Objectives from the gains (no simulation); trial marker files if asked."""
    marks = os.environ.get("TUNE_TEST_MARKS")
    if marks:
        n = len(list(Path(marks).glob("start-*")))
        Path(marks, f"start-{n}").touch()
        if n == int(os.environ.get("TUNE_TEST_HANG_AT", "-1")):
            time.sleep(60)
    return {"tracking": 1.0 / values["K1"], "chattering": values["K2"],
            "effort": values["K3"]}, 0.0
'''
_names: dict = {}
exec(STAND_IN, _names)
stand_in = _names["stand_in"]


@pytest.fixture
def fake(monkeypatch):
    monkeypatch.setattr(trial_module, "evaluate", stand_in)


def _spec(out: Path, storage: str | None, trials: int, **kw) -> TuneSpec:
    return TuneSpec(family="pd", duration=0.1, population=4, workers=0, trials=trials,
                    out=out, storage=storage, confirm=False, **kw)


def _trials(spec: TuneSpec):
    study = optuna.load_study(study_name=spec.study_name,
                              storage=open_storage(spec.storage_url))
    return study.get_trials()


def _done(trials) -> dict:
    return {t.number: (t.params, t.values) for t in trials
            if t.state.name == "COMPLETE" or "failure" in t.user_attrs}


def _one_line(err: str) -> str:
    assert err.count("\n") == 1 and err.startswith("error: "), err
    return err


# -- 1. a storage file is identified before anything writes it ---------------------------

def _sqlite_study(path: Path) -> None:
    optuna.create_study(storage=f"sqlite:///{path}", study_name="other")


def _journal_study(path: Path) -> None:
    optuna.create_study(storage=open_storage(f"journal:{path}"), study_name="other")


def _foreign_sqlite(path: Path) -> None:
    with sqlite3.connect(path) as c:
        c.execute("CREATE TABLE notes (body TEXT)")
        c.execute("INSERT INTO notes VALUES ('keep me')")


@pytest.mark.parametrize(("make", "scheme", "said"), [
    (_sqlite_study, "journal:", "is a SQLite database: use sqlite:///"),
    (_journal_study, "sqlite:///", "is an Optuna journal file: use journal:"),
    (lambda p: p.write_text("notes\nmore notes"), "journal:",
     "is neither a SQLite database nor an Optuna journal file"),
    (lambda p: p.write_text("notes\n"), "sqlite:///",
     "is neither a SQLite database nor an Optuna journal file"),
    (_foreign_sqlite, "sqlite:///", "is another program's SQLite database, with tables notes"),
])
def test_a_storage_file_of_another_kind_is_refused_untouched(tmp_path, capsys, make, scheme,
                                                             said):
    path = tmp_path / "study.file"
    make(path)
    before = path.read_bytes()
    capsys.readouterr()
    assert main(["--storage", scheme + str(path), "--out", str(tmp_path / "o"),
                 "--trials", "2", *CLI]) == 2
    err = _one_line(capsys.readouterr().err)
    assert err.startswith("error: --storage=") and f"{path} {said}" in err, err
    assert path.read_bytes() == before


# -- 2. damaged contents, a full disk ----------------------------------------------------

def test_damaged_storage_contents_are_one_line_and_left_as_they_are(tmp_path, capsys, fake):
    db = tmp_path / "cut.db"
    study = optuna.create_study(storage=f"sqlite:///{db}", study_name="pd")
    study.optimize(lambda t: t.suggest_float("K1", 10.0, 1e4), n_trials=3)
    db.write_bytes(db.read_bytes()[: db.stat().st_size // 2])  # cut short
    journal = tmp_path / "bad.journal"
    tune(_spec(tmp_path / "b", f"journal:{journal}", 2), write=False)
    lines = journal.read_bytes().splitlines(keepends=True)
    journal.write_bytes(lines[0] + b"#&garbage\n" + b"".join(lines[1:]))  # a damaged line
    for url, said in ((f"sqlite:///{db}", f"expected an intact SQLite database ({db}"),
                      (f"journal:{journal}", f"expected an intact Optuna journal file "
                                             f"({journal} line 2 is not a journal record")):
        path = db if url.startswith("sqlite") else journal
        before = path.read_bytes()
        capsys.readouterr()
        assert main(["--storage", url, "--out", str(tmp_path / "o"), "--trials", "3",
                     *CLI]) == 2
        err = _one_line(capsys.readouterr().err)
        assert err.startswith("error: --storage=") and said in err, err
        assert path.read_bytes() == before


def test_a_failed_journal_write_is_undone_and_a_torn_last_line_loses_nothing(tmp_path,
                                                                              monkeypatch,
                                                                              fake):
    path = tmp_path / "s.journal"
    spec = _spec(tmp_path / "o", f"journal:{path}", 3)
    tune(spec, write=False)
    kept = _done(_trials(spec))
    whole = path.read_bytes()

    class FillingDisk:  # the journal's os, whose disk fills up in the middle of a record
        def __getattr__(self, name):
            return getattr(os, name)

        @staticmethod
        def write(fd, data):
            if len(data) > 8:
                os.write(fd, bytes(data[: len(data) // 2]))
            raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(journal_module, "os", FillingDisk())
    with pytest.raises(OSError):
        LocalJournal(path).append_logs([{"op_code": 4, "worker_id": "w", "trial_id": 0,
                                         "user_attr": {"x": "y" * 40}}])
    monkeypatch.undo()
    monkeypatch.setattr(trial_module, "evaluate", stand_in)
    assert path.read_bytes() == whole  # no torn line left for the next write to follow
    with open(path, "ab") as f:  # a power cut in the middle of a record
        f.write(b'{"op_code":6,"worker_id":"w","trial_id":2,"sta')
    tune(dataclasses.replace(spec, trials=5), write=False)
    trials = _trials(spec)
    assert len(_done(trials)) == 5 and not [t for t in trials if t.state.name == "RUNNING"]
    assert all(_done(trials)[n] == v for n, v in kept.items())


FULL_DISK = STAND_IN + '''
import contextlib, io, json, resource, signal, sys
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG
import optuna.storages._rdb.storage as rdb
import auv_mujoco.tune.trial
auv_mujoco.tune.trial.evaluate = stand_in
rdb.random = type("NoPause", (), {"random": staticmethod(lambda: 0.0)})  # Optuna retries
from auv_mujoco.tune.cli import main  # a failed trial creation 5 times, up to 2 s apart
out = {}
for url, path, room, args in json.loads(sys.argv[1]):
    err = io.StringIO()
    limit = os.path.getsize(path) + room
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))
    with contextlib.redirect_stderr(err):
        rc = main(["--storage", url, *args])
    resource.setrlimit(resource.RLIMIT_FSIZE, (resource.RLIM_INFINITY,) * 2)
    out[url] = [rc, err.getvalue()]
print(json.dumps(out))
'''


def test_a_full_disk_is_one_line_naming_the_storage_and_keeps_the_finished_trials(
        tmp_path, monkeypatch, fake):
    db, journal = tmp_path / "study.db", tmp_path / "study.journal"
    specs = {f"sqlite:///{db}": (db, 40_000), f"journal:{journal}": (journal, 3_000)}
    kept, cases = {}, []
    for url, (path, room) in specs.items():
        spec = _spec(tmp_path / "o", url, 3)
        tune(spec, write=False)
        kept[url] = _done(_trials(spec))
        cases.append([url, str(path), room,
                      ["--out", str(tmp_path / "o"), "--trials", "200", *CLI]])
    script = tmp_path / "full_disk.py"
    script.write_text(FULL_DISK)
    done = subprocess.run([sys.executable, str(script), json.dumps(cases)], cwd=ROOT,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    results = json.loads(done.stdout)
    monkeypatch.setattr(storage_module, "GRACE_S", 1)  # the rerun finds the dead trial soon
    for url, (path, _) in specs.items():
        rc, err = results[url]
        assert rc == 1, err
        assert _one_line(err).startswith(f"error: the storage {url} failed: ")
        assert "the finished trials are kept" in err
        assert "File too large" in err or "disk I/O error" in err or "full" in err, err
        spec = _spec(tmp_path / "o", url, 3)
        trials = _trials(spec)
        assert len(_done(trials)) >= 3  # some ran before the disk was full
        assert all(_done(trials)[n] == v for n, v in kept[url].items())
        if path == journal:
            assert path.read_bytes().endswith(b"\n")
        else:
            with sqlite3.connect(path) as c:
                assert c.execute("PRAGMA integrity_check").fetchone() == ("ok",)
        total = len(_done(trials)) + 2
        tune(dataclasses.replace(spec, trials=total), write=False)
        trials = _trials(spec)
        assert len(_done(trials)) == total
        assert not [t for t in trials if t.state.name == "RUNNING"]


# -- 3. an interrupted trial ends failed, and is run again -------------------------------

SIGTERM_RUN = STAND_IN + '''
import sys
import auv_mujoco.tune.trial
auv_mujoco.tune.trial.evaluate = stand_in  # here and in the worker (it imports this file)
if __name__ == "__main__":
    from auv_mujoco.tune.cli import main
    sys.exit(main(sys.argv[1:]))
'''


def _waiting_copy(trials, lost):
    return [t for t in trials if t.state.name == "WAITING"
            and t.system_attrs.get("failed_trial") == lost.number]


def test_sigterm_in_a_worker_process_fails_the_trial_and_requeues_it(tmp_path, fake):
    out, marks = tmp_path / "o", tmp_path / "marks"
    marks.mkdir()
    script = tmp_path / "tune_run.py"
    script.write_text(SIGTERM_RUN)
    env = dict(os.environ, TUNE_TEST_MARKS=str(marks), TUNE_TEST_HANG_AT="2",
               PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, str(script), "--out", str(out), "--trials",
                             "4", *CLI, "--workers", "1"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (marks / "start-2").exists() and time.monotonic() < deadline:
        assert proc.poll() is None, proc.stderr.read()
        time.sleep(0.02)
    proc.send_signal(signal.SIGTERM)  # the third trial is inside its objective
    assert proc.wait(timeout=30) == 128 + signal.SIGTERM
    assert proc.stderr.read().startswith("interrupted: finished trials are kept")
    spec = _spec(out, None, 4)
    trials = _trials(spec)
    assert not [t for t in trials if t.state.name == "RUNNING"]
    (lost,) = [t for t in trials if t.state.name == "FAIL"]
    assert "failure" not in lost.user_attrs  # not a measured failure: it does not count
    assert len(_done(trials)) == 2 and _waiting_copy(trials, lost)[0].params == lost.params
    tune(spec, write=False)
    trials = _trials(spec)
    assert len(_done(trials)) == 4 and not [t for t in trials if t.state.name == "RUNNING"]
    rerun = [t for t in trials if t.system_attrs.get("failed_trial") == lost.number]
    assert rerun[0].state.name == "COMPLETE" and rerun[0].params == lost.params


def test_ctrl_c_while_optuna_tells_a_trial_is_an_interruption_not_an_error(
        tmp_path, capsys, monkeypatch, fake):
    url = f"journal:{tmp_path / 's.journal'}"
    real = optuna.storages.JournalStorage.set_trial_state_values
    sent = []

    def tell(self, trial_id, state, values=None):
        if state.name == "COMPLETE" and not sent:
            sent.append(trial_id)
            signal.raise_signal(signal.SIGINT)  # Ctrl-C just as the trial is told
        return real(self, trial_id, state, values)

    monkeypatch.setattr(optuna.storages.JournalStorage, "set_trial_state_values", tell)
    assert main(["--storage", url, "--out", str(tmp_path / "o"), "--trials", "3",
                 *CLI]) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("interrupted: finished trials are kept")
    spec = _spec(tmp_path / "o", url, 3)
    trials = _trials(spec)
    assert [t.state.name for t in trials] == ["COMPLETE"]  # told whole, nothing left running
    tune(spec, write=False)
    assert len(_done(_trials(spec))) == 3


def test_ctrl_c_inside_a_trial_requeues_it_with_the_same_parameters(tmp_path, monkeypatch):
    calls = []

    def interrupted(spec, values):
        calls.append(values)
        if len(calls) == 2:
            signal.raise_signal(signal.SIGINT)
        return stand_in(spec, values)

    monkeypatch.setattr(trial_module, "evaluate", interrupted)
    out = tmp_path / "o"
    assert main(["--out", str(out), "--trials", "3", *CLI]) == 130
    spec = _spec(out, None, 3)
    trials = _trials(spec)
    assert [t.state.name for t in trials] == ["COMPLETE", "FAIL", "WAITING"]
    assert trials[2].params == trials[1].params == calls[1]
    tune(spec, write=False)
    trials = _trials(spec)
    assert len(_done(trials)) == 3 and trials[2].state.name == "COMPLETE"
    assert calls[2] == calls[1]  # the interrupted gains, run again


# -- 4. the search space: each gain's own domain, and only options with an effect --------

@pytest.mark.parametrize(("args", "named", "said"), [
    (["--range", "mu=0:1.9"], "range mu", "LOW and HIGH in the domain of mu: a value in "
                                          "(0, 2) (got LOW = 0)"),
    (["--range", "mu=0.5:2"], "range mu", "a value in (0, 2) (got HIGH = 2)"),
    (["--range", "alpha=0:5:linear"], "range alpha", "the domain of alpha: > 0"),
    (["--range", "boundary_layer=0:1:linear"], "range boundary_layer",
     "the domain of boundary_layer: > 0"),
    (["--range", "K_s=-1:5:linear"], "range K_s", "the domain of K_s: >= 0 (got LOW = -1)"),
    (["--family", "fsmc", "--fix", "K1=5"], "fix K1",
     "K1 has none on the fsmc controller (it acts on hybrid, pd)"),
    (["--family", "pd", "--fix", "mu=1.2"], "fix mu", "mu has none on the pd controller"),
    (["--family", "pd", "--fix", "memory_window=100"], "fix memory_window",
     "memory_window has none on the pd controller"),
    (["--fix", "switching=sign", "--range", "boundary_layer=0.1:1"], "range boundary_layer",
     "boundary_layer has none on the hybrid controller unless switching='sat' is fixed"),
    (["--fix", "yaw_kd=5"], "fix yaw_kd", "unless yaw='hold' is fixed too"),
    (["--fix", "depth_kp=5"], "fix depth_kp", "acts on the 6-DOF vehicle only"),
    (["--fix", "roll_kp=5"], "fix roll_kp", "acts on the 6-DOF vehicle only"),
    (["--fix", "attitude=restoring"], "fix attitude", "acts on the 6-DOF vehicle only"),
    (["--workers", str(4 * (os.cpu_count() or 1) + 1)], "workers",
     f"at most {4 * (os.cpu_count() or 1)} (4 per CPU of this machine)"),
])
def test_a_search_space_out_of_domain_or_without_effect_is_refused(tmp_path, capsys, args,
                                                                    named, said):
    out = tmp_path / "o"
    assert main([*args, "--out", str(out), "--trials", "2", "--duration", "0.1",
                 "--no-progress", "--no-confirm"]) == 2
    err = _one_line(capsys.readouterr().err)
    assert f"error: {named}=" in err and said in err, err
    assert not (out / "study.db").exists()  # refused before any trial


def test_effective_gains_are_exactly_the_options_a_run_reads():
    from auv_mujoco.tune.space import effective_gains

    planar = {c: effective_gains(c, "planar", {}) for c in ("fsmc", "hybrid", "pd")}
    assert planar["pd"] == {"yaw", "saturation", "K1", "K2", "K3"}
    assert planar["hybrid"] == planar["fsmc"] | {"K1", "K2", "K3", "hybrid_sign"}
    assert "boundary_layer" in effective_gains("fsmc", "planar", {"switching": "sat"})
    assert {"yaw_kp", "yaw_kd"} <= effective_gains("pd", "planar", {"yaw": "hold"})
    six = effective_gains("pd", "free", {})
    assert six - planar["pd"] == {"attitude", "depth_kp", "depth_kd", "roll_kp", "roll_kd",
                                  "pitch_kp", "pitch_kd"}
    assert effective_gains("pd", "free", {"attitude": "restoring"}) - planar["pd"] == {"attitude"}
    # each field said to have no effect is refused by simulate() too (that the table's
    # verdicts are the physics' is tests/test_option_table.py's)
    from auv_mujoco.simulate import simulate

    other = {"mu": 0.7, "surface": "caputo", "equivalent": "paper", "hybrid_sign": "paper",
             "yaw": "hold", "switching": "sat", "saturation": (50.0, 50.0, 5.0),
             "memory_window": 3, "attitude": "restoring", "observer": "disturbance"}
    base = ControllerGains()
    for controller in ("fsmc", "hybrid", "pd"):
        for name in ControllerGains.field_names():
            if name in planar[controller]:
                continue
            value = other.get(name)
            if value is None:
                old = getattr(base, name)
                value = tuple(2 * v for v in old) if isinstance(old, tuple) else 2 * old
            with pytest.raises(ConfigError, match=rf"^{name}=.*so it would have no effect$"):
                simulate(controller, gains=base.replace(**{name: value}), duration=0.02,
                         seed=1, compiled=False)


# -- 5. other ways to be silently wrong --------------------------------------------------

def test_a_non_finite_objective_is_a_measured_failure(tmp_path, monkeypatch):
    calls = []

    def nan_once(spec, values):
        calls.append(1)
        objectives, sim_s = stand_in(spec, values)
        return (dict(objectives, tracking=float("nan")) if len(calls) == 1 else objectives,
                sim_s)

    monkeypatch.setattr(trial_module, "evaluate", nan_once)
    spec = _spec(tmp_path / "o", None, 3)
    tune(spec, write=False)
    trials = _trials(spec)
    assert len(trials) == 3 == finished(trials)  # the NaN trial counts, as a failure
    assert trials[0].user_attrs["failure"] == "ArithmeticError: non-finite objective " \
                                              "tracking=nan"


def test_report_only_never_creates_a_storage_or_a_study(tmp_path, capsys, fake):
    out = tmp_path / "o"
    report = [a for a in CLI if a not in ("--population", "4", "--workers", "0")]
    assert main(["--report-only", "--out", str(out), *report]) == 2
    assert "--report-only reads one" in _one_line(capsys.readouterr().err)
    assert not (out / "study.journal").exists() and not (out / "study.db").exists()
    tune(_spec(out, None, 2, study="kept"), write=False)
    assert main(["--report-only", "--out", str(out), "--study", "other", *report]) == 2
    assert "it holds 'kept'" in _one_line(capsys.readouterr().err)
    assert [s.study_name for s in optuna.get_all_study_summaries(
        open_storage(f"journal:{out / 'study.journal'}"))] == ["kept"]
