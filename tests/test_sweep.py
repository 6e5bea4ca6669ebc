"""Robustness sweeps — grid validation, hashing, resume, local pool vs Dask."""

from __future__ import annotations

import json
import math

import pyarrow.csv as pa_csv
import pyarrow.parquet as pq
import pytest

from auv_mujoco.errors import ConfigError
from auv_mujoco.sweep import (
    InlineExecutor,
    RandomDraws,
    RunConfig,
    RunStore,
    SweepSpec,
    run_one,
    run_sweep,
    summary_rows,
    write_summary,
)
from auv_mujoco.sweep.cli import main
from auv_mujoco.sweep.figures import FIGURES, rising_with_noise
from auv_mujoco.sweep.summary import NOTES_FILE, notes

# 1 s at dt = 10 ms: ~50 ms a run, enough for the metrics to be real numbers.
FAST = {"duration": 1.0, "dt": 1e-2}
COMPUTED: list[str] = []


def counting_worker(config: RunConfig) -> dict:
    """run_one, recording which runs were computed (in-process executors only)."""
    COMPUTED.append(config.key())
    return run_one(config)


def failing_worker(config: RunConfig) -> dict:
    """Fails every run with seed 1, as a crashed or killed worker would."""
    if config.seed == 1:
        raise RuntimeError("worker lost")
    return counting_worker(config)


def _spec(**kw) -> SweepSpec:
    base = {"controllers": ("hybrid", "pd"), "seeds": (0, 1), "noise": (1.0, 50.0),
            "perturb": {"mass": (0.0, 0.3)}, **FAST}
    base.update(kw)
    return SweepSpec(**base)


def _metrics(records) -> dict[str, dict]:
    """key -> metrics without the wall-clock time (the only non-deterministic field)."""
    return {r["key"]: {k: v for k, v in r["metrics"].items() if k != "wall_s"}
            for r in records}


@pytest.fixture(autouse=True)
def _reset_counter():
    COMPUTED.clear()


# --- configuration, hashing, expansion -------------------------------------------------

def test_key_is_a_function_of_the_full_configuration():
    cfg = RunConfig("hybrid", seed=3, noise_std=10, perturbation={"mass": 0.2},
                    gains={"K_s": (500, 500)}, **FAST)
    assert RunConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))).key() == cfg.key()
    assert RunConfig("hybrid", seed=3, noise_std=10.0, perturbation={"mass": 0.2},
                     gains={"K_s": (500, 500)}, **FAST).key() == cfg.key()
    changed = [RunConfig("pd", seed=3, noise_std=10, perturbation={"mass": 0.2}, **FAST),
               RunConfig("hybrid", seed=4, noise_std=10, perturbation={"mass": 0.2}, **FAST),
               RunConfig("hybrid", seed=3, noise_std=10, perturbation={"mass": 0.21}, **FAST),
               RunConfig("hybrid", seed=3, noise_std=10, perturbation={"mass": 0.2},
                         t_from=0.5, **FAST)]
    assert len({c.key() for c in changed} | {cfg.key()}) == 5
    # A zero change is the nominal plant; explicit default gains are the defaults.
    assert RunConfig("pd", perturbation={"mass": 0.0}).key() == RunConfig("pd").key()
    spec = SweepSpec(controllers=("pd",), gains={"K_s": (1000,)}, **FAST)
    assert spec.runs()[0].key() == SweepSpec(controllers=("pd",), **FAST).runs()[0].key()


def test_grid_expands_to_the_product_without_duplicates():
    spec = _spec(seeds=(0, 1, 1), gains={"K_s": (250, 1000), "switching": ("sign", "sat")})
    runs = spec.runs()
    # hybrid: gains x perturb x noise x seeds; pd reads neither K_s nor switching, so its
    # four gain points are one run (they would be identical runs tabulated apart)
    assert len(runs) == 4 * 2 * 2 * 2 + 1 * 2 * 2 * 2
    assert all(r.gains == () for r in runs if r.controller == "pd")
    assert len({r.key() for r in runs}) == len(runs)
    assert runs == spec.runs()  # fixed order
    assert {r.noise_std for r in runs} == {1.0, 50.0}
    assert {r.perturbation for r in runs} == {(), (("mass", 0.3),)}
    assert {dict(r.gains).get("K_s") for r in runs} == {(250.0, 250.0), None}
    assert all(r.t_from == 0.5 for r in runs)  # half the duration by default


def test_random_draws_are_seeded_and_within_their_ranges():
    draws = RandomDraws(draws=200, seed=7, noise=(0.1, 100.0), perturb={"mass": 0.3, "X_u": 0.5})
    a, b = draws.sample(), draws.sample()
    assert a == b
    assert a != RandomDraws(draws=200, seed=8, noise=(0.1, 100.0)).sample()
    assert all(0.1 <= d.noise_std <= 100.0 for d in a)
    pert = [dict(d.perturbation) for d in a]
    assert all(abs(p["mass"]) <= 0.3 and abs(p["X_u"]) <= 0.5 for p in pert)
    # Log-uniform: about half the draws below the geometric mean sqrt(0.1 * 100).
    below = sum(d.noise_std < math.sqrt(10.0) for d in a) / len(a)
    assert 0.35 < below < 0.65
    spec = SweepSpec(controllers=("hybrid", "pd"), random={"draws": 5, "seed": 1}, **FAST)
    runs = spec.runs()
    assert len(runs) == 10
    assert [r.seed for r in runs[:5]] == [r.seed for r in runs[5:]]  # same draws per law


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"noise": (0.1, -1.0)}, "sweep.noise[1]"),
    ({"seeds": (0, -2)}, "sweep.seeds[1]"),
    ({"controllers": ("hybrid", "fsmcc")}, "sweep.controllers[1]"),
    ({"engines": ("warp",)}, "sweep.engines[0]"),
    ({"perturb": {"masss": (0.1,)}}, "sweep.perturb.masss"),
    ({"perturb": {"mass": (0.1, -1.5)}}, "sweep.perturb.mass[1]"),
    ({"gains": {"K_s": (100, -5)}}, "sweep.gains.K_s[0]"),
    ({"gains": {"alpah": (1.0,)}}, "sweep.gains.alpah"),
    ({"base_gains": {"switching": "tanh"}}, "controller.switching"),
    ({"vehicle": {"mass": -1.0}}, "vehicle.mass"),
    ({"scenario": {"reference": "spiral"}}, "scenario.reference"),
    ({"duration": 1.0, "t_from": 1.0}, "sweep.t_from"),
    ({"dt": 0.0}, "sweep.dt"),
    ({"random": {"draws": 0}}, "sweep.random.draws"),
    ({"random": {"draws": 3, "perturb": {"mass": 1.0}}}, "sweep.random.perturb.mass"),
    ({"engine_options": {"analytic": {"hydrodynamics": "fluid"}}},
     "sweep.engine_options.analytic.hydrodynamics"),
])
def test_invalid_grid_names_the_field(kwargs, field):
    with pytest.raises(ConfigError) as info:
        SweepSpec(**{**FAST, **kwargs})
    assert info.value.field == field


def test_invalid_grid_fails_before_any_run_starts(tmp_path, capsys):
    out = tmp_path / "sweep"
    rc = main(["--controllers", "hybrid", "--noise", "0.1,-3", "--duration", "1",
               "--workers", "0", "--no-progress", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2
    assert err == ["error: sweep.noise[1]=-3.0 is invalid: expected >= 0"]
    assert not out.exists()


# --- execution, determinism --------------------------------------------------------------

def test_local_pool_and_dask_cluster_give_identical_results(tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = _spec()
    local = run_sweep(spec, tmp_path / "local", workers=2)
    inline = run_sweep(spec, tmp_path / "inline", workers=0)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        dask = run_sweep(spec, tmp_path / "dask", dask=cluster.scheduler_address)
    assert local.computed == dask.computed == inline.computed == len(spec.runs()) == 16
    assert not (local.failed or dask.failed or inline.failed)
    assert _metrics(local.records) == _metrics(dask.records) == _metrics(inline.records)
    assert [r["key"] for r in local.records] == [c.key() for c in spec.runs()]


def test_resume_after_partial_run_recomputes_only_missing(tmp_path):
    full = _spec(seeds=(0, 1, 2))
    part = run_sweep(_spec(seeds=(0,)), tmp_path, executor=InlineExecutor(),
                     worker=counting_worker)
    assert part.computed == len(COMPUTED) == 8
    COMPUTED.clear()
    rest = run_sweep(full, tmp_path, executor=InlineExecutor(), worker=counting_worker)
    assert (rest.total, rest.skipped, rest.computed) == (24, 8, 16)
    assert set(COMPUTED) == {c.key() for c in full.runs() if c.seed != 0}
    COMPUTED.clear()
    again = run_sweep(full, tmp_path, executor=InlineExecutor(), worker=counting_worker)
    assert (again.skipped, again.computed, COMPUTED) == (24, 0, [])
    assert again.complete


def test_failed_workers_leave_runs_missing_and_a_rerun_computes_them(tmp_path):
    spec = _spec()
    first = run_sweep(spec, tmp_path, executor=InlineExecutor(), worker=failing_worker)
    lost = {c.key() for c in spec.runs() if c.seed == 1}
    assert {k for k, _ in first.failed} == lost
    assert all(m == "RuntimeError: worker lost" for _, m in first.failed)
    assert first.computed == 8 and not first.complete
    COMPUTED.clear()
    second = run_sweep(spec, tmp_path, executor=InlineExecutor(), worker=counting_worker)
    assert set(COMPUTED) == lost and second.computed == 8 and second.complete


def test_truncated_or_corrupt_files_are_recomputed(tmp_path):
    spec = _spec(controllers=("pd",), noise=(1.0,))
    run_sweep(spec, tmp_path, executor=InlineExecutor())
    store = RunStore(tmp_path)
    runs = spec.runs()
    truncated, edited, renamed = (store.path(c.key()) for c in runs[:3])
    truncated.write_bytes(truncated.read_bytes()[: truncated.stat().st_size // 2])
    record = json.loads(edited.read_text())
    record["metrics"]["rms_e_x"] = 0.0  # checksum no longer matches
    edited.write_text(json.dumps(record))
    renamed.write_text(store.path(runs[3].key()).read_text())  # another run's record
    assert store.missing(runs) == runs[:3]
    again = run_sweep(spec, tmp_path, executor=InlineExecutor(), worker=counting_worker)
    assert again.computed == 3 and set(COMPUTED) == {c.key() for c in runs[:3]}
    assert store.missing(runs) == []


def stale_worker(config: RunConfig) -> dict:
    """A worker whose installed auv_mujoco is another version (a stale cluster)."""
    record = run_one(config)
    record["versions"] = {**record["versions"], "auv_mujoco": "0.0.0.stale"}
    return record


def test_records_of_another_package_version_are_stale_and_recomputed(tmp_path):
    spec = _spec(controllers=("pd",), noise=(1.0,), seeds=(0,))
    runs = spec.runs()
    run_sweep(spec, tmp_path, executor=InlineExecutor())
    old = RunStore(tmp_path, version="0.0.0.stale")
    assert old.missing(runs) == runs  # this version's files are stale to another one
    record = RunStore(tmp_path).load(runs[0].key())
    record["versions"]["auv_mujoco"] = "0.0.0.stale"
    old.write({k: v for k, v in record.items() if k != "checksum"})  # valid checksum
    assert RunStore(tmp_path).missing(runs) == runs[:1]
    again = run_sweep(spec, tmp_path, executor=InlineExecutor(), worker=counting_worker)
    assert again.computed == 1 and COMPUTED == [runs[0].key()] and again.complete


def test_a_worker_on_another_package_version_is_refused(tmp_path):
    spec = _spec(controllers=("pd",), noise=(1.0,), seeds=(0,))
    report = run_sweep(spec, tmp_path, executor=InlineExecutor(), worker=stale_worker)
    assert report.computed == 0 and len(report.failed) == len(spec.runs())
    assert all("worker runs auv_mujoco 0.0.0.stale" in m for _, m in report.failed)
    assert RunStore(tmp_path).missing(spec.runs()) == spec.runs()


def test_divergence_is_a_recorded_outcome_not_a_crash(tmp_path):
    spec = SweepSpec(controllers=("hybrid",), gains={"equivalent": ("continuous", "discrete")},
                     duration=0.5, dt=1e-3)
    report = run_sweep(spec, tmp_path, workers=0)
    outcome = {dict(r["config"]["gains"]).get("equivalent"): r for r in report.records}
    assert outcome["continuous"]["outcome"] == "diverged"
    assert outcome["continuous"]["divergence"]["variable"] in ("x", "y", "u", "v", "r")
    assert outcome["continuous"]["metrics"]["rms_e_x"] is None
    assert outcome[None]["outcome"] == "ok"
    rows = {r["gain_equivalent"]: r for r in summary_rows(report.records, spec.tolerance)}
    assert not rows["continuous"]["success"] and rows["discrete"]["success"]
    assert math.isnan(rows["continuous"]["max_abs_e"])


# --- summary, CLI ------------------------------------------------------------------------

def test_summary_tables_and_figures(tmp_path):
    spec = _spec()
    report = run_sweep(spec, tmp_path, workers=0)
    tolerance = 0.01
    paths = write_summary(report.records, tmp_path, tolerance)
    csv = pa_csv.read_csv(tmp_path / "summary.csv").to_pylist()
    parquet = pq.read_table(tmp_path / "summary.parquet").to_pylist()
    assert len(csv) == len(parquet) == 16
    for a, b in zip(csv, parquet, strict=True):
        assert a["key"] == b["key"] and a["max_abs_e"] == b["max_abs_e"]
        assert b["success"] == (b["outcome"] == "ok" and b["max_abs_e"] <= tolerance)
        assert b["perturb_size"] == abs(b["perturb_mass"])
    by_noise = pq.read_table(tmp_path / "success_by_noise.parquet").to_pylist()
    assert sum(g["n"] for g in by_noise) == 16
    assert sum(g["successes"] for g in by_noise) == sum(r["success"] for r in parquet)
    pngs = [p for p in paths if p.suffix == ".png"]
    assert len(pngs) == 4
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    text = (tmp_path / NOTES_FILE).read_text()
    assert tmp_path / NOTES_FILE in paths and text.startswith("# Sweep notes")
    assert f"<= {tolerance:g} m over the metric window t >= " in text


def _row(controller, sigma, err, *, switching=None, growing=True, seed=0):
    row = {"controller": controller, "noise_level": sigma, "noise_std": sigma, "seed": seed,
           "outcome": "ok", "max_abs_e": err, "success": err <= 0.1, "t_from": 10.0,
           "duration": 20.0, "final_e_x": err if growing else err / 2, "final_e_y": 0.0}
    if switching is not None:
        row["gain_switching"] = switching
    return row


def test_notes_explain_success_rising_with_noise():
    rows = [_row("fsmc", 0.1, e, seed=i) for i, e in enumerate((0.175, 0.178))]
    rows += [_row("fsmc", 100.0, e, growing=False, seed=i) for i, e in enumerate((0.01, 0.02))]
    rows += [_row("hybrid", s, 0.001) for s in (0.1, 100.0)]
    text = "\n".join(notes(rows, 0.1))
    assert "- fsmc: 0/2 at 0.1 N (0.176 m), 2/2 at 100 N (0.015 m)" in text
    assert "- hybrid: 1/1 at 0.1 N (0.001 m), 1/1 at 100 N (0.001 m)" in text
    assert "Success rises with sigma for fsmc: 0/2 at 0.1 N" in text
    assert "0.175-0.178 m for every seed, and in 2 of 2 runs the largest error" in text
    assert "(dither)" in text and "--gain switching=sign,sat" in text
    assert "for hybrid" not in text
    # with the boundary-layer variant in the sweep, its numbers are quoted instead
    both = [_row("fsmc", s, e, switching="sign") for s, e in ((0.1, 0.17), (100.0, 0.02))]
    both += [_row("fsmc", s, 0.017, switching="sat") for s in (0.1, 100.0)]
    text = "\n".join(notes(both, 0.1))
    assert "Success rises with sigma for fsmc switching=sign" in text
    assert ("The same law with a boundary layer (switching=sat) in this sweep: "
            "1/1 at 0.1 N (0.017 m), 1/1 at 100 N (0.017 m).") in text
    assert rising_with_noise(rows) == ["fsmc"]
    fig = FIGURES["success_vs_noise"](rows, 0.1)
    assert "Success rises with sigma for fsmc" in fig.axes[0].get_xlabel()
    assert "t >= 10 s" in fig.axes[0].get_title()


def test_cli_runs_resumes_and_reads_toml(tmp_path, capsys):
    config = tmp_path / "sweep.toml"
    config.write_text('[sweep]\ncontrollers = ["pd"]\nseeds = "0:3"\nnoise = [1.0]\n'
                      'duration = 1.0\ndt = 0.01\nworkers = 0\n[sweep.perturb]\n'
                      'mass = [0.0, 0.2]\n[vehicle]\nmass = 190.0\n')
    out = tmp_path / "out"
    args = ["--config", str(config), "--no-progress", "--no-figures", "--out", str(out)]
    assert main(args) == 0
    assert capsys.readouterr().out.startswith("6 runs: 0 already done, 6 computed, 0 failed")
    assert main(args + ["--seeds", "0:4"]) == 0  # flags override the file
    assert capsys.readouterr().out.startswith("8 runs: 6 already done, 2 computed, 0 failed")
    rows = pa_csv.read_csv(out / "summary.csv").to_pylist()
    assert sorted({r["seed"] for r in rows}) == [0, 1, 2, 3]
    record = json.loads(next((out / "runs").glob("*.json")).read_text())
    assert record["config"]["vehicle"] == {"mass": 190.0}
    config.write_text('[sweep]\nnoise = [1.0]\nwokers = 2\n')
    assert main(["--config", str(config), "--out", str(out)]) == 2
    assert "[sweep].wokers" in capsys.readouterr().err


def test_unreachable_dask_scheduler_is_one_line_error(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    import socket

    from auv_mujoco.sweep import executors

    monkeypatch.setattr(executors, "CONNECT_TIMEOUT", "1s")
    with socket.socket() as s:  # a local port with nobody listening
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    rc = main(["--controllers", "pd", "--duration", "1", "--dt", "0.01", "--no-progress",
               "--dask", f"tcp://127.0.0.1:{port}", "--out", str(tmp_path)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1
    assert err[0].startswith(f"error: dask='tcp://127.0.0.1:{port}' is invalid: expected a "
                             "reachable Dask scheduler")


def test_killed_cli_sweep_resumes_without_redoing_work(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "killed"
    args = ["--controllers", "hybrid,pd", "--seeds", "0:50", "--noise", "5", "--duration",
            "2", "--dt", "0.01", "--workers", "0", "--no-progress", "--no-figures",
            "--out", str(out)]
    proc = subprocess.Popen([sys.executable, "-m", "auv_mujoco.sweep", *args],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60.0
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if (out / "runs").is_dir() and any((out / "runs").glob("*.json")):
                break
            time.sleep(0.005)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    spec = SweepSpec(controllers=("hybrid", "pd"), seeds=tuple(range(50)), noise=(5.0,),
                     duration=2.0, dt=0.01)
    runs = spec.runs()
    done = len(runs) - len(RunStore(out).missing(runs))
    assert 0 < done < len(runs)
    report = run_sweep(spec, out, executor=InlineExecutor(), worker=counting_worker)
    assert (report.skipped, report.computed, len(COMPUTED)) == (done, len(runs) - done,
                                                                 len(runs) - done)
    assert report.complete


def test_progress_bar_shows_counts_and_eta(tmp_path, capsys):
    spec = _spec(controllers=("pd",), noise=(1.0,))  # 4 runs
    run_sweep(spec, tmp_path, executor=InlineExecutor(), progress=True)
    err = capsys.readouterr().err
    assert "4/4" in err and "skipped=0" in err and "failed=0" in err
    assert "<" in err  # elapsed<remaining, tqdm's ETA


def test_cli_values_parse_to_the_spec(tmp_path):
    from auv_mujoco.sweep.cli import build_parser, spec_from_args

    args = build_parser().parse_args([
        "--controllers", "fsmc,hybrid", "--seeds", "0:3,7", "--noise", "0.1,100",
        "--perturb", "mass=-0.2,0.2", "--perturb", "X_u=0.5", "--gain", "K_s=500/800,250",
        "--gain", "switching=sign,sat", "--duration", "2", "--workers", "0"])
    spec, execution = spec_from_args(args)
    assert spec.seeds == (0, 1, 2, 7) and spec.noise == (0.1, 100.0)
    assert dict(spec.perturb) == {"mass": (-0.2, 0.2), "X_u": (0.5,)}
    assert dict(spec.gains) == {"K_s": ((500, 800), (250, 250)), "switching": ("sign", "sat")}
    assert execution == {"workers": 0}
    assert len(spec.runs()) == 2 * 4 * 4 * 2 * 2
    bad = build_parser().parse_args(["--random-noise", "1", "--random", "4"])
    with pytest.raises(ConfigError) as info:
        spec_from_args(bad)
    assert info.value.field == "sweep.random.noise"
