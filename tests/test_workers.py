"""Failures in workers, signals and shared output directories, provoked for real: a
failure is one line and the other runs finish; SIGTERM is Ctrl-C; no worker outlives
its job and nothing is left half-written; two jobs never mix."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from auv_mujoco.errors import ClusterError
from auv_mujoco.outputs import claim_directory, new_default_directory
from auv_mujoco.sweep import SweepSpec, run_one, run_sweep, summary_rows

ROOT = Path(__file__).resolve().parents[1]
QUICK = ["--engine", "analytic", "--noise-run", "0", "--no-sat", "--fluid", "none",
         "--quiet", "--no-figures", "--no-video"]


def _cli(args, *, cwd=ROOT, env=None, module="auv_mujoco.run", timeout=240):
    return subprocess.run([sys.executable, "-m", module, *args], cwd=cwd,
                          env={**os.environ, **(env or {})}, capture_output=True, text=True,
                          timeout=timeout)


def _start(args, cwd=ROOT):
    return subprocess.Popen([sys.executable, "-m", "auv_mujoco.run", *args], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def _children(pid: int) -> list[int]:
    """Processes whose parent is ``pid`` (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _wait_for(predicate, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return predicate()


def _leftovers(directory: Path) -> list[Path]:
    return [p for p in directory.rglob("*.tmp")]


# --- a failure inside a worker is a result ----------------------------------------------

def test_a_diverging_run_is_one_line_with_any_worker_count(tmp_path):
    config = tmp_path / "c.toml"
    config.write_text('[controller]\nequivalent = "continuous"\n')
    lines = {}
    for workers in ("1", "2"):
        out = tmp_path / f"out{workers}"
        proc = _cli([*QUICK, "--controller", "fsmc,hybrid,pd", "--duration", "2",
                     "--config", str(config), "--workers", workers, "--out", str(out)])
        assert proc.returncode == 1, proc.stderr
        assert "Traceback" not in proc.stderr
        lines[workers] = proc.stderr.strip().splitlines()
        assert len(lines[workers]) == 1, proc.stderr
        assert (out / "analytic-pd" / "trajectory.parquet").is_file()  # the others finished
        assert not _leftovers(out)
    assert lines["1"] == lines["2"]
    assert lines["1"][0] == ("error: run analytic-fsmc: simulation diverged at t=0.003 s "
                             "(step 3): u=-5438.473367609092 (|u| > limit 1000) "
                             "(1 more of 3 runs failed)")


def test_a_sweep_records_a_worker_config_error_and_completes(tmp_path):
    env = {"AUV_MUJOCO_MODELS": str(tmp_path / "no-such-models")}
    proc = _cli(["--controllers", "hybrid,pd", "--engines", "analytic,mujoco", "--seeds",
                 "0:2", "--duration", "0.2", "--workers", "2", "--no-progress",
                 "--no-figures", "--out", str(tmp_path / "sweep")],
                env=env, module="auv_mujoco.sweep")
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert "8 runs: 0 already done, 4 computed, 4 failed" in proc.stdout
    import pyarrow.csv as pa_csv

    rows = pa_csv.read_csv(tmp_path / "sweep" / "summary.csv").to_pylist()
    failed = [r for r in rows if r["outcome"] == "failed"]
    assert len(rows) == 8 and len(failed) == 4
    assert {r["engine"] for r in failed} == {"mujoco"}
    assert {r["failure"] for r in failed} == {
        f"ConfigError: AUV_MUJOCO_MODELS={env['AUV_MUJOCO_MODELS']!r} is invalid: expected a "
        "folder holding the MJCF models (scene.xml is missing)"}


def dying_worker(config):
    """A worker process that dies on seed 1 (as one killed by the OOM killer would)."""
    if config.seed == 1:
        os._exit(9)
    return run_one(config)


def test_a_dead_local_worker_fails_only_its_runs(tmp_path):
    spec = SweepSpec(controllers=("pd",), seeds=(0, 1, 2, 3), noise=(1.0,), duration=0.2,
                     dt=1e-2)
    report = run_sweep(spec, tmp_path, workers=2, worker=dying_worker, max_in_flight=1)
    dead = {c.key() for c in spec.runs() if c.seed == 1}
    assert {k for k, _ in report.failed} == dead
    assert report.computed == 3
    assert all("worker process ended abruptly" in m for _, m in report.failed)
    rows = summary_rows(report.summary_records, spec.tolerance)
    assert [r["outcome"] for r in rows] == ["ok", "failed", "ok", "ok"]


def slow_worker(config):
    time.sleep(60)
    return run_one(config)


def test_a_lost_dask_cluster_is_a_clear_error_in_bounded_time(tmp_path):
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                       dashboard_address=None)
    spec = SweepSpec(controllers=("pd",), seeds=(0,), noise=(1.0,), duration=0.2, dt=1e-2)
    threading.Timer(1.0, cluster.close).start()
    start = time.monotonic()
    with pytest.raises(ClusterError, match="the Dask cluster is lost"):
        run_sweep(spec, tmp_path, dask=cluster.scheduler_address, worker=slow_worker,
                  lost_after=2.0)
    assert time.monotonic() - start < 30


# --- signals ---------------------------------------------------------------------------

def _long_job(out: Path) -> subprocess.Popen:
    return _start([*QUICK, "--controller", "fsmc,hybrid,pd", "--duration", "3000",
                   "--workers", "2", "--out", str(out)])


def _workers_started(proc) -> list[int]:
    assert _wait_for(lambda: len(_children(proc.pid)) >= 2, 60), "no workers started"
    time.sleep(1.0)  # into their runs
    return _children(proc.pid)


def test_sigterm_is_like_ctrl_c_and_ends_the_workers(tmp_path):
    out = tmp_path / "out"
    proc = _long_job(out)
    workers = _workers_started(proc)
    proc.send_signal(signal.SIGTERM)  # the parent only, as a scheduler or `timeout` does
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.strip().splitlines()[-1].startswith("interrupted"), err
    assert "Traceback" not in err
    assert _wait_for(lambda: not any(_alive(p) for p in workers), 5)
    assert not _leftovers(out)


def test_workers_end_soon_after_their_parent_is_killed(tmp_path):
    out = tmp_path / "out"
    proc = _long_job(out)
    workers = _workers_started(proc)
    proc.kill()
    proc.communicate(timeout=30)
    assert _wait_for(lambda: not any(_alive(p) for p in workers), 5), "orphaned workers"
    assert not _leftovers(out)
    assert not list(out.rglob("trajectory.parquet"))  # 3000 s runs: none could finish


def test_killed_during_a_render_leaves_no_partial_video(tmp_path):
    out = tmp_path / "out"
    proc = _start(["--controller", "fsmc,hybrid", "--engine", "analytic", "--noise-run",
                   "0", "--no-sat", "--fluid", "none", "--quiet", "--no-figures",
                   "--duration", "60", "--speed", "1", "--width", "160", "--height", "120",
                   "--render-workers", "2", "--out", str(out)])
    videos = out / "videos"
    assert _wait_for(lambda: videos.exists() and _leftovers(videos), 180), "no render"
    renderers = _children(proc.pid)
    time.sleep(0.5)
    proc.kill()
    proc.communicate(timeout=30)
    assert _wait_for(lambda: not any(_alive(p) for p in renderers), 10)
    assert _wait_for(lambda: not _leftovers(out), 10), _leftovers(out)
    assert not list(videos.glob("*.mp4"))


# --- two jobs never mix ---------------------------------------------------------------

def test_default_directories_of_the_same_second_are_distinct(tmp_path):
    first = new_default_directory(tmp_path, stamp="20261215-120000")
    second = new_default_directory(tmp_path, stamp="20261215-120000")
    assert (first.name, second.name) == ("20261215-120000", "20261215-120000-2")


def test_two_jobs_started_together_get_their_own_default_directory(tmp_path):
    procs = [_start([*QUICK, "--controller", "pd", "--duration", "1"], cwd=tmp_path)
             for _ in range(3)]
    for proc in procs:
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
    runs = sorted((tmp_path / "runs").iterdir())
    assert len(runs) == 3
    assert all((r / "study.json").is_file() and (r / "analytic-pd").is_dir() for r in runs)


def test_an_out_in_use_is_refused(tmp_path):
    out = tmp_path / "out"
    with claim_directory(out, "--out"):
        proc = _cli([*QUICK, "--controller", "pd", "--duration", "1", "--out", str(out)])
    assert proc.returncode == 2
    assert proc.stderr.strip() == (
        f"error: --out={str(out)!r} is invalid: expected a directory no other job is using "
        "(another auv_mujoco job is writing there now: wait for it or choose another "
        "directory)")
    assert not (out / "analytic-pd").exists()


def test_an_out_holding_a_study_is_refused_unless_overwrite(tmp_path):
    out = tmp_path / "out"
    first = _cli([*QUICK, "--controller", "pd", "--duration", "1", "--out", str(out)])
    assert first.returncode == 0, first.stderr
    again = _cli([*QUICK, "--controller", "hybrid", "--duration", "1", "--out", str(out)])
    assert again.returncode == 2
    assert again.stderr.strip().endswith(
        "expected a new or empty directory: it holds earlier results (analytic-pd, "
        "claims.json, report.html, report.md, ...); pass --overwrite to replace them")
    assert not (out / "analytic-hybrid").exists()
    over = _cli([*QUICK, "--controller", "hybrid", "--duration", "1", "--out", str(out),
                 "--overwrite"])
    assert over.returncode == 0, over.stderr
    assert (out / "analytic-hybrid").is_dir() and not (out / "analytic-pd").exists()


def test_two_sweeps_never_share_an_out(tmp_path):
    out = tmp_path / "sweep"
    with claim_directory(out, "--out", reuse=True):
        proc = _cli(["--controllers", "pd", "--duration", "0.2", "--no-progress",
                     "--out", str(out)], module="auv_mujoco.sweep")
    assert proc.returncode == 2
    assert "another auv_mujoco job is writing there now" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_a_pools_manager_thread_prints_no_traceback_any_other_thread_does(monkeypatch):
    """Ctrl-C reaches the workers too: the pool's manager thread may then fail on a pipe
    closed under it, and that reaches the job through the futures (one line); its own
    traceback is not printed. Another thread's still goes to the hook before ours."""
    import collections
    import threading

    from auv_mujoco import processes
    from auv_mujoco.processes import process_pool

    pool = process_pool(1)
    try:
        assert pool.submit(int, "7").result() == 7
        manager = pool._executor_manager_thread
    finally:
        pool.stop()
    assert manager in processes.QUIET_THREADS
    forwarded = []
    monkeypatch.setattr(processes, "_previous_excepthook", lambda a: forwarded.append(a.thread))
    args = collections.namedtuple("ExceptHookArgs", "exc_type exc_value exc_traceback thread")
    other = threading.Thread(name="another")
    processes._excepthook(args(OSError, OSError("handle is closed"), None, manager))
    processes._excepthook(args(OSError, OSError("elsewhere"), None, other))
    assert forwarded == [other]
