"""One fault-injection matrix for the three command lines (run, sweep, tune).

Faults: stdout or stderr full (``/dev/full``), a pipe whose reader has gone, a closed
descriptor; a disk full for the outputs (``RLIMIT_FSIZE``: writes fail with EFBIG);
SIGTERM and SIGKILL during the simulation, while a result file is being written, and
during the final summary. Afterwards: the documented exit status, one line on stderr,
no process of the job's group left, no partial or temporary file (a SIGKILLed job's
temporaries are removed by the next job on the same directory), and what finished is
kept. Every invocation is as small as its command allows.

The default run holds one case per fault kind (in-process where the command's
``main(argv)`` can take patched streams); the whole matrix is marked slow.
"""

from __future__ import annotations

import errno
import io
import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from auv_mujoco.outputs import claim_directory, leftover_temporaries
from auv_mujoco.streams import STREAM_FAILED

ROOT = Path(__file__).resolve().parents[1]

RUN = ["--controller", "hybrid", "--engine", "analytic", "--noise-run", "0", "--no-sat",
       "--fluid", "none", "--no-figures", "--no-video", "--duration", "0.05",
       "--workers", "1"]
SWEEP = ["--controllers", "pd", "--duration", "0.05", "--workers", "0", "--no-figures"]
TUNE = ["--trials", "1", "--workers", "0", "--duration", "0.05", "--population", "2",
        "--no-confirm"]
QUIET = {"run": ["--quiet"], "sweep": ["--no-progress"], "tune": ["--no-progress"]}
ARGS = {"run": RUN, "sweep": SWEEP, "tune": TUNE}
MODULE = {"run": "auv_mujoco.run", "sweep": "auv_mujoco.sweep.cli",
          "tune": "auv_mujoco.tune.cli"}
# A file each command writes late, and the hook of its final summary.
LATE_FILE = {"run": "report.html", "sweep": "summary.csv", "tune": "report.html"}
SUMMARY = {"run": "auv_mujoco.run.job.summary_lines", "sweep": "auv_mujoco.sweep.cli._report_line",
           "tune": "auv_mujoco.tune.cli._print_summary"}
LOCK = ".auv_mujoco.lock"
INTERRUPTED = {"run": "interrupted: files written so far are complete",
               "sweep": "interrupted: finished runs are kept",
               "tune": "interrupted: finished trials are kept"}

# Runs a command's main() in a fresh interpreter; at a point of the job it first sends
# a signal to itself: "simulate" (each simulation), "write:NAME" (just before a whole
# temporary is renamed onto NAME) or "call:MODULE.FUNCTION".
DRIVER = r"""
import importlib, os, signal, sys
module, point, signame, *argv = sys.argv[1:]
def fire():
    if signame != "none":
        os.kill(os.getpid(), getattr(signal, signame))
def hooked(original):
    def call(*args, **kwargs):
        fire()
        return original(*args, **kwargs)
    return call
if point == "simulate":
    sim = importlib.import_module("auv_mujoco.simulate")
    sim.simulate = hooked(sim.simulate)
    importlib.import_module("auv_mujoco.run.execute").simulate = sim.simulate
elif point.startswith("write:"):
    name, replace = point[6:], os.replace
    def renamed(src, dst, *args, **kwargs):
        if os.path.basename(dst) == name:
            fire()
        return replace(src, dst, *args, **kwargs)
    os.replace = renamed
elif point.startswith("call:"):
    where, function = point[5:].rsplit(".", 1)
    target = importlib.import_module(where)
    setattr(target, function, hooked(getattr(target, function)))
sys.exit(importlib.import_module(module).main(argv))
"""


# --- helpers -------------------------------------------------------------------------

def _argv(cli: str, out: Path, *, quiet: bool = True, extra=()) -> list[str]:
    return [*ARGS[cli], *(QUIET[cli] if quiet else []), *extra, "--out", str(out)]


def _group(pgid: int) -> list[int]:
    """Live processes of process group ``pgid`` (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            found.append(int(entry.name))
    return found


def _drive(cli: str, argv: list[str], *, point: str = "none", signame: str = "none",
           stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec=None,
           timeout: float = 120):
    """Run ``cli`` through DRIVER in its own session; returns (status, stdout, stderr)
    once the process and its whole group are gone."""
    proc = subprocess.Popen([sys.executable, "-c", DRIVER, MODULE[cli], point, signame,
                             *argv], cwd=ROOT, stdout=stdout, stderr=stderr,
                            start_new_session=True, preexec_fn=preexec)
    out, err = proc.communicate(timeout=timeout)
    deadline = time.monotonic() + 10
    while _group(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _group(proc.pid), "processes of the job outlived it"
    return proc.returncode, _decode(out), _decode(err)


def _decode(data: bytes | None) -> str:
    return data.decode() if data is not None else ""


def _one_line(err: str) -> str:
    assert "Traceback" not in err and "Exception ignored" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def _temporaries(out: Path) -> list[Path]:
    return [p for p in out.rglob("*") if ".tmp" in p.name or p.name.startswith(".write-")]


def _complete(out: Path) -> None:
    """Every result file present is whole."""
    for p in out.rglob("*"):
        if p.suffix == ".json":
            json.loads(p.read_text())
        elif p.name == "trajectory.parquet":
            import pyarrow.parquet as pq

            assert pq.read_table(p).num_rows == 51


def _finished(cli: str, out: Path) -> None:
    """What a completed job of ``cli`` leaves in ``out``."""
    names = {"run": ["study.json", "report.html", "analytic-hybrid/trajectory.parquet"],
             "sweep": ["summary.csv", "summary.parquet", "sweep.json"],
             "tune": ["report.html", "summary.json", "trials.csv"]}[cli]
    for name in names:
        assert (out / name).is_file(), name
    assert not _temporaries(out)
    _complete(out)


class Failing(io.TextIOBase):
    """A text stream whose every write fails with ``code`` (ENOSPC, EPIPE...)."""

    def __init__(self, code: int):
        super().__init__()
        self.code = code

    def write(self, text):
        raise OSError(self.code, os.strerror(self.code))


def _in_process(cli: str, argv, monkeypatch, *, stdout=None, stderr=None) -> tuple[int, str, str]:
    import importlib

    main = importlib.import_module(MODULE[cli]).main
    out, err = io.StringIO(), io.StringIO()
    monkeypatch.setattr(sys, "stdout", out if stdout is None else stdout)
    monkeypatch.setattr(sys, "stderr", err if stderr is None else stderr)
    status = main(argv)
    monkeypatch.undo()
    return status, out.getvalue(), err.getvalue()


def _stream_line(name: str, reason: str) -> str:
    return (f"error: could not write to {name} ({reason}); output to it stopped there, "
            "the job itself went on to its end")


# --- the default run: one case per fault kind ---------------------------------------

def test_run_with_stdout_full_completes_and_exits_3(tmp_path, monkeypatch):
    status, _, err = _in_process("run", _argv("run", tmp_path / "o"), monkeypatch,
                                 stdout=Failing(errno.ENOSPC))
    assert status == STREAM_FAILED == 3
    assert _one_line(err) == _stream_line("stdout", "No space left on device")
    _finished("run", tmp_path / "o")


def test_sweep_with_stderr_a_broken_pipe_completes_and_exits_3(tmp_path, monkeypatch):
    status, out, _ = _in_process("sweep", _argv("sweep", tmp_path / "o", quiet=False),
                                 monkeypatch, stderr=Failing(errno.EPIPE))
    assert status == 3  # its progress bar failed: the line cannot be shown there either
    assert "1 runs: 0 already done, 1 computed, 0 failed" in out
    _finished("sweep", tmp_path / "o")


def test_sweep_into_a_pipe_with_no_reader_exits_3_and_exits_quietly(tmp_path, monkeypatch):
    read, write = os.pipe()
    os.close(read)
    stdout = io.TextIOWrapper(io.FileIO(write, "w"))  # block-buffered, as in a pipeline
    monkeypatch.setattr(sys, "__stdout__", stdout)  # the process's own stdout
    status, _, err = _in_process("sweep", _argv("sweep", tmp_path / "o"), monkeypatch,
                                 stdout=stdout)
    assert status == 3
    assert _one_line(err) == _stream_line("stdout", "Broken pipe")
    # its descriptor is the null device now: the interpreter's last flush cannot fail
    assert os.path.samestat(os.fstat(write), os.stat(os.devnull))
    stdout.write("more")
    stdout.close()
    _finished("sweep", tmp_path / "o")


def _file_limit(size: int):
    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)

    return limit


def test_sweep_on_a_full_disk_names_the_file_and_leaves_no_partial_file(tmp_path):
    out = tmp_path / "o"
    status, _, err = _drive("sweep", _argv("sweep", out), preexec=_file_limit(500))
    assert status == 1
    line = _one_line(err)
    head = "error: [Errno 27] File too large: '"
    assert line.startswith(f"{head}{out / 'runs'}/") and line.endswith(".json'"), line
    assert not Path(line[len(head):-1]).exists()  # the run's record: whole or absent
    assert not _temporaries(out) and json.loads((out / "sweep.json").read_text())


def test_sweep_sigkilled_while_writing_its_summary_keeps_its_runs(tmp_path):
    out = tmp_path / "o"
    status, _, _ = _drive("sweep", _argv("sweep", out), point="write:summary.csv",
                          signame="SIGKILL")
    assert status == -signal.SIGKILL
    assert len(list((out / "runs").glob("*.json"))) == 1  # the finished run is kept
    left = leftover_temporaries(out)
    assert [p.name for p in left if p.name.startswith(".summary.csv.")], left
    assert not (out / "summary.csv").exists()
    with claim_directory(out, "--out", reuse=True):  # the next job on it
        assert leftover_temporaries(out) == [] and not _temporaries(out)
    _complete(out)


def test_tune_sigterm_during_a_simulation_is_143_and_one_line(tmp_path, monkeypatch):
    simulate_module = sys.modules["auv_mujoco.simulate"]
    simulate = simulate_module.simulate

    def interrupted(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGTERM)
        return simulate(*args, **kwargs)

    monkeypatch.setattr(simulate_module, "simulate", interrupted)
    status, out, err = _in_process("tune", _argv("tune", tmp_path / "o"), monkeypatch)
    assert status == 143 and out == ""
    assert _one_line(err).startswith(INTERRUPTED["tune"])
    assert not (tmp_path / "o" / "trials.csv").exists() and not _temporaries(tmp_path / "o")


# --- the whole matrix -----------------------------------------------------------------

CLIS = ("run", "sweep", "tune")


def _devfull():
    return os.open("/dev/full", os.O_WRONLY)


def _dead_pipe():
    read, write = os.pipe()
    os.close(read)
    return write


@pytest.mark.slow
@pytest.mark.parametrize("cli", CLIS)
@pytest.mark.parametrize("stream", ["stdout", "stderr"])
@pytest.mark.parametrize("fault", ["full", "pipe", "closed"])
def test_matrix_stream_faults(cli, stream, fault, tmp_path):
    out = tmp_path / "o"
    fd, preexec = None, None
    if fault == "closed":
        number = 1 if stream == "stdout" else 2
        preexec = lambda: os.close(number)  # noqa: E731
    else:
        fd = _devfull() if fault == "full" else _dead_pipe()
    redirect = {stream: fd if fd is not None else subprocess.PIPE}
    try:  # progress bars on when stderr is the faulty stream: they are what fails
        status, _, err = _drive(cli, _argv(cli, out, quiet=stream == "stdout"),
                                preexec=preexec, **redirect)
    finally:
        if fd is not None:
            os.close(fd)
    assert status == STREAM_FAILED
    if stream == "stdout":
        reason = {"full": "No space left on device", "pipe": "Broken pipe",
                  "closed": "it is closed"}[fault]
        assert _one_line(err) == _stream_line("stdout", reason)
    assert (out / LOCK).stat().st_size == 0
    _finished(cli, out)


DISK = {"run": (3000, "analytic-hybrid/trajectory.parquet", "run analytic-hybrid: "),
        "sweep": (500, "runs/*.json", ""), "tune": (30000, "figures/front.png", "")}


@pytest.mark.slow
@pytest.mark.parametrize("cli", CLIS)
def test_matrix_disk_full(cli, tmp_path):
    out = tmp_path / "o"
    size, pattern, prefix = DISK[cli]
    extra = ["--storage", f"journal:{out / 'journal.log'}"] if cli == "tune" else []
    status, _, err = _drive(cli, _argv(cli, out, extra=extra), preexec=_file_limit(size))
    assert status == 1
    line = _one_line(err)
    assert line.startswith(f"error: {prefix}[Errno 27] File too large: '{out}/"), line
    named = Path(line.split(": '", 1)[1].rstrip("'"))
    assert named.match(pattern) and not named.exists()
    assert not _temporaries(out)
    _complete(out)


PHASES = ("simulate", "write", "summary")


def _point(cli: str, phase: str) -> str:
    return {"simulate": "simulate", "write": f"write:{LATE_FILE[cli]}",
            "summary": f"call:{SUMMARY[cli]}"}[phase]


@pytest.mark.slow
@pytest.mark.parametrize("cli", CLIS)
@pytest.mark.parametrize("phase", PHASES)
@pytest.mark.parametrize("signame", ["SIGTERM", "SIGKILL"])
def test_matrix_signals(cli, phase, signame, tmp_path):
    out = tmp_path / "o"
    status, stdout, err = _drive(cli, _argv(cli, out), point=_point(cli, phase),
                                 signame=signame)
    if signame == "SIGTERM":
        assert status == 143
        assert _one_line(err).startswith(INTERRUPTED[cli])
        assert stdout == "" or phase == "summary"
        assert not _temporaries(out)
    else:
        assert status == -signal.SIGKILL and err == ""
        if phase == "write":  # killed with a whole temporary not yet renamed
            assert leftover_temporaries(out)
        with claim_directory(out, "--out", reuse=True):  # the next job removes them
            assert not _temporaries(out)
    late = out / LATE_FILE[cli]
    assert late.exists() == (phase == "summary")  # a file is there whole or not at all
    _complete(out)
    kept = {"run": "analytic-hybrid/metrics.json", "sweep": "runs/*.json",
            "tune": "trials.csv"}[cli]
    assert bool(list(out.glob(kept))) == (phase != "simulate")  # what finished is kept


# --- bounds and leftovers, checked before anything runs ---------------------------------

@pytest.mark.parametrize("cli, argv, line", [
    ("run", ["--workers", "257"],
     "error: argument --workers: expected an integer from 1 to 256, got '257'"),
    ("sweep", ["--workers", "257"],
     "error: --workers=257 is invalid: expected an integer from 0 to 256"),
    ("sweep", ["--seeds", "0:2000000"],
     "error: --seeds='0:2000000' is invalid: expected at most 1000000 seeds in all"),
    ("sweep", ["--random", "600000", "--controllers", "pd,fsmc"],
     "error: sweep='1200000 runs' is invalid: expected at most 1000000 runs in one sweep "
     "(fewer seeds, draws or grid values; or split it into sweeps)"),
])
def test_unbounded_resources_are_refused_before_any_run(cli, argv, line, tmp_path,
                                                         monkeypatch):
    status, out, err = _in_process(cli, [*argv, "--out", str(tmp_path / "o")], monkeypatch)
    assert status == 2 and out == ""
    assert _one_line(err) == line
    assert not (tmp_path / "o").exists()


def test_a_new_job_removes_only_the_packages_leftover_temporaries(tmp_path):
    out = tmp_path / "o"
    ours = [".study.json.ab12_x9z.tmp", "analytic-pd/.trajectory.parquet.0a1b2c3d.tmp",
            ".write-check.k2j4h5g6", "runs/.0123456789abcdef.json.zz99yy88.tmp"]
    theirs = ["notes.tmp", ".notes.tmp", "a.b.12345678.tmp", "keep/.x.ab12cd34.tmp.bak",
              "deep/er/.x.json.ab12cd34.tmp"]
    for name in ours + theirs:
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_text("x")
    (out / ".analytic-pd.k3j_9x2q.tmp").mkdir()  # a whole-folder save cut short
    (out / ".analytic-pd.k3j_9x2q.tmp" / "metadata.json").write_text("{")
    with claim_directory(out, "--out"):  # temporaries are not results: not refused
        left = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    assert left == sorted([*theirs, ".auv_mujoco.lock"])
    assert not (out / ".analytic-pd.k3j_9x2q.tmp").exists()
