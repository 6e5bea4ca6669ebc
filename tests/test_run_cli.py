"""``python -m auv_mujoco.run``: the job writes only where told, fails early, never half-writes."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from auv_mujoco import RenderError, Result
from auv_mujoco.render import select_backend
from auv_mujoco.run import execute as execute_module
from auv_mujoco.run import main

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["--duration", "1", "--workers", "1", "--quiet"]
VIDEO = ["--width", "64", "--height", "64", "--fps", "4", "--speed", "1",
         "--render-workers", "1"]  # with --no-video they would have no effect: refused


def _has_gl() -> bool:
    try:
        select_backend()
        return True
    except RenderError:
        return False


def _files(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()}


@pytest.fixture(scope="module")
def job(tmp_path_factory):
    """One small job of every phase, run from an empty working directory."""
    base = tmp_path_factory.mktemp("job")
    cwd, out = base / "cwd", base / "out"
    cwd.mkdir()
    video = VIDEO if _has_gl() else ["--no-video"]
    old = os.getcwd()
    os.chdir(cwd)
    try:
        status = main([*SMALL, *video, "--out", str(out)])
    finally:
        os.chdir(old)
    return status, base, cwd, out


def test_main_returns_0_and_writes_only_under_out(job):
    status, base, cwd, out = job
    assert status == 0
    assert _files(cwd) == set()  # nothing in the working directory (no videos/, no logs)
    assert {p.name for p in base.iterdir()} == {"cwd", "out"}
    files = _files(out)
    for name in ("report.html", "report.md", "claims.json", "study.json",
                 "figures/fig3_xy_tracking.png", "figures/fig5_errors.png",
                 "mujoco-hybrid/trajectory.parquet", "analytic-fsmc-sigma10/metrics.json",
                 "mujoco-fluid-hybrid/steady_metrics.json", "analytic-hybrid-sat/spec.json"):
        assert name in files
    if _has_gl():
        assert "videos/out_fsmc_vs_hybrid_mujoco.mp4" in files
    assert not [f for f in files if f.endswith(".tmp")]
    assert not [f for f in files if f.endswith(".svg")]  # PNG only unless --figure-format


def test_study_json_lists_every_run_with_its_saved_metrics(job):
    _, _, _, out = job
    study = json.loads((out / "study.json").read_text())
    labels = [r["label"] for r in study["runs"]]
    assert labels == ["analytic-fsmc", "analytic-hybrid", "analytic-pd", "mujoco-fsmc",
                      "mujoco-hybrid", "mujoco-pd", "mujoco-fluid-hybrid",
                      "analytic-fsmc-sigma0", "analytic-fsmc-sigma10",
                      "analytic-hybrid-sigma0", "analytic-hybrid-sigma10", "analytic-hybrid-sat",
                      "mujoco-hybrid-planar-current", "mujoco-hybrid-6dof",
                      "mujoco-hybrid-6dof-offset", "mujoco-hybrid-6dof-current"]
    for label in labels:
        if "-6dof" in label or "-planar-current" in label:  # the 6-DOF study keeps
            metrics = json.loads((out / label / "metrics.json").read_text())  # metrics only
            assert not list((out / label).glob("trajectory.*"))
            assert ("max_abs_z" in metrics) == ("-6dof" in label)
            continue
        r = Result.load(out / label)
        assert r.t[-1] == pytest.approx(1.0)
    assert set(study["timings_s"]) >= {"simulate", "figures", "report", "total"}
    assert len(study["claims"]) == 5


def test_summary_table_and_report_path_are_printed(tmp_path, capsys):
    assert main([*SMALL, "--no-video", "--no-figures", "--engine", "analytic",
                 "--controller", "hybrid", "--noise-run", "0", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "analytic-hybrid " in out and "analytic-hybrid-sat" in out
    assert f"report:  {tmp_path / 'report.html'}" in out
    assert "wall time:" in out and "claims audit" in out


@pytest.mark.parametrize("argv, option", [
    (["--duration", "-1"], "--duration"),
    (["--dt", "0"], "--dt"),
    (["--dt", "2", "--duration", "1"], "--dt"),
    (["--seed", "-3"], "--seed"),
    (["--noise", "nan"], "--noise"),
    (["--controller", "fsmc,nope"], "--controller"),
    (["--engine", "bullet"], "--engine"),
    (["--width", "63"], "--width"),
    (["--speed", "0"], "--speed"),
    (["--camera", "drone"], "--camera"),
    (["--config", "/nonexistent/study.toml"], "--config"),
])
def test_bad_values_exit_2_with_one_line_naming_the_option(argv, option, tmp_path, capsys,
                                                           monkeypatch):
    monkeypatch.setattr(execute_module, "simulate", _must_not_simulate)
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: ") and option in err
    assert "Traceback" not in err


def _must_not_simulate(*args, **kwargs):
    raise AssertionError("simulated before the options were checked")


@pytest.mark.parametrize("option", ["--out", "--videos"])
def test_unwritable_output_fails_before_any_simulation(option, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(execute_module, "simulate", _must_not_simulate)
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    argv = ["--out", str(tmp_path / "ok"), option, str(blocker / "sub")]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith(f"error: {option}=") and "a directory this user can write" in err


def test_bad_value_from_the_shell_has_no_traceback():
    proc = subprocess.run([sys.executable, "-m", "auv_mujoco.run", "--duration", "-1"],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "error: argument --duration: expected a finite number > 0, got '-1'"]


def _default_sigint():
    """A shell's background job may have SIGINT ignored, and children inherit that."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_interrupted_run_leaves_no_half_written_file(tmp_path):
    """Ctrl-C (SIGINT to the process group: the job and its simulation processes) in
    the middle of a job of 100 s runs, whose CSV files take about a second each."""
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "auv_mujoco.run", "--engine", "analytic", "--no-video",
         "--workers", "2", "--quiet", "--out", str(out)],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True, preexec_fn=_default_sigint)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not list(out.glob("*/trajectory.parquet")):
        time.sleep(0.05)
    time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    files = [p for p in out.rglob("*") if p.is_file()]
    assert not [p for p in files if p.name.endswith(".tmp")]
    for p in files:
        if p.suffix == ".json":
            json.loads(p.read_text())
        elif p.name == "trajectory.parquet":
            assert Result.load(p.parent).table().shape == (100_001, 13)
    assert err.strip().splitlines()[-1].startswith("interrupted")
    assert "Traceback" not in err
