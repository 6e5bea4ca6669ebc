"""Sweeps and the tuner refuse, before anything runs or is written, what a run would
refuse (a controller that cannot drive the scenario, a reference in depth on the planar
vehicle), and write what their runs measure: a sweep's summary carries every metric its
runs have, a study whose trials all failed still gets its report and figures, and
``--report-only`` neither creates nor writes anything it does not report."""

from __future__ import annotations

import csv

import pyarrow.parquet as pq
import pytest

from auv_mujoco.errors import ConfigError
from auv_mujoco.sweep.cli import main as sweep_main
from auv_mujoco.sweep.grid import SweepSpec
from auv_mujoco.sweep.runner import run_sweep
from auv_mujoco.sweep.summary import write_summary
from auv_mujoco.tune import TuneSpec, tune
from auv_mujoco.tune import results as results_module
from auv_mujoco.tune import trial as trial_module
from auv_mujoco.tune.cli import main as tune_main


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# -- sweeps: every run checked before the first ------------------------------------------

def test_a_controller_that_cannot_run_the_sweep_is_refused_before_anything(tmp_path, capsys):
    for extra in (["--dry-run"], ["--no-figures", "--no-progress", "--workers", "0"]):
        out = tmp_path / "s"
        assert sweep_main(["--controllers", "pid", "--duration", "0.1", "--out", str(out),
                           *extra]) == 2
        line = _one_line(capsys.readouterr().err)
        assert line.startswith("error: sweep.controllers='pid' is invalid") and "free" in line
        assert not out.exists()


def test_the_default_controllers_are_those_that_can_run_the_scenario(tmp_path, capsys):
    assert "pid" not in SweepSpec().controllers
    assert set(SweepSpec().controllers) == {"fsmc", "hybrid", "pd"}
    free = SweepSpec(scenario={"reference": "helix", "vehicle": "free"})
    assert "pid" in free.controllers
    assert sweep_main(["--duration", "0.1", "--dry-run", "--out", str(tmp_path / "d")]) == 0
    assert capsys.readouterr().out.startswith("3 runs")


def test_a_reference_in_depth_on_the_planar_vehicle_is_refused_before_the_sweep(tmp_path,
                                                                                capsys):
    config = tmp_path / "helix.toml"
    config.write_text('[scenario]\nreference = "helix"\n', encoding="utf-8")
    out = tmp_path / "h"
    assert sweep_main(["--config", str(config), "--controllers", "hybrid", "--duration",
                       "0.1", "--no-figures", "--workers", "0", "--out", str(out)]) == 2
    assert _one_line(capsys.readouterr().err).startswith(
        f"error: {config}: [scenario] reference='helix' is invalid")
    assert not out.exists()
    with pytest.raises(ConfigError, match="scenario.reference"):
        SweepSpec(controllers=("hybrid",), scenario={"reference": "helix"}).runs()


def test_the_summary_carries_every_metric_of_the_runs(tmp_path):
    spec = SweepSpec(controllers=("pd",), duration=0.1, scenario={"actuators": "thrusters"})
    out = tmp_path / "t"
    report = run_sweep(spec, out, workers=0)
    write_summary(report.summary_records, out, spec.tolerance, figures=False)
    metrics = report.records[0]["metrics"]
    thruster = {"unmet_share", "rms_unmet_X", "rms_unmet_Y", "rms_unmet_N", "max_abs_thrust"}
    assert thruster <= set(metrics)
    with open(out / "summary.csv", newline="", encoding="utf-8") as f:
        row = next(csv.DictReader(f))
    assert thruster <= set(row)
    assert float(row["max_abs_thrust"]) == pytest.approx(metrics["max_abs_thrust"])
    assert thruster <= set(pq.read_table(out / "summary.parquet").column_names)


# -- the tuner ------------------------------------------------------------------------

TUNE = ["--duration", "0.2", "--workers", "0", "--trials", "2", "--no-confirm",
        "--no-progress"]


def test_the_tuner_refuses_a_scenario_its_runs_cannot_run(tmp_path, capsys):
    out = tmp_path / "x"
    assert tune_main([*TUNE, "--reference", "helix", "--out", str(out)]) == 2
    assert _one_line(capsys.readouterr().err).startswith(
        "error: Scenario.reference='helix' is invalid")
    assert not out.exists()
    with pytest.raises(ConfigError, match="reference"):
        TuneSpec(reference="lawnmower", duration=0.2)


def _refused(*args, **kwargs):
    raise ConfigError("reference", "helix", "a reference the vehicle can follow")


def test_a_study_whose_trials_and_baselines_all_failed_still_writes_its_report(
        tmp_path, monkeypatch):
    monkeypatch.setattr(trial_module, "evaluate", _refused)
    monkeypatch.setattr(results_module, "evaluate", _refused)
    spec = TuneSpec(family="pd", duration=0.1, population=4, workers=0, trials=2,
                    out=tmp_path / "f", confirm=False)
    summary = tune(spec).summary
    assert summary["failed"] == 2 and summary["front_size"] == 0
    for name in ("report.md", "report.html", "summary.json", "figures/front.png"):
        assert (spec.out / name).is_file(), name


def test_non_positive_objectives_draw_an_annotated_front(tmp_path):
    from auv_mujoco.tune.figures import front_figure

    fig = front_figure([{"trial": 0, "tracking": 0.0, "chattering": 0.0, "effort": 0.0}],
                       [], {"PD": {"failure": "refused"}},
                       ["tracking", "chattering", "effort"], "PD")
    fig.savefig(tmp_path / "front.png")  # no "cannot be log-scaled"
    assert (tmp_path / "front.png").stat().st_size > 0


@pytest.fixture
def stand_in(monkeypatch):
    def evaluate(spec, values, **_):
        return {"tracking": 1.0 / values["K1"], "chattering": values["K2"],
                "effort": values["K3"]}, 0.0

    monkeypatch.setattr(trial_module, "evaluate", evaluate)


REPORT = ["--family", "pd", "--duration", "0.1", "--no-confirm", "--no-progress"]


def test_report_only_creates_nothing_for_a_missing_or_empty_out(tmp_path, capsys):
    missing, empty = tmp_path / "missing", tmp_path / "empty"
    empty.mkdir()
    for out in (missing, empty):
        assert tune_main(["--report-only", "--out", str(out)]) == 2
        assert "--report-only reads one" in _one_line(capsys.readouterr().err)
    assert not missing.exists() and list(empty.iterdir()) == []


def test_report_only_refuses_run_options_and_leaves_the_storage_as_it_is(tmp_path, capsys,
                                                                        stand_in):
    out = tmp_path / "r"
    assert tune_main([*REPORT, "--population", "4", "--workers", "0", "--trials", "3",
                      "--out", str(out)]) == 0
    journal = out / "study.journal"
    before = journal.read_bytes()
    capsys.readouterr()
    for flag, value in (("--trials", "20"), ("--workers", "0"), ("--seed", "1"),
                        ("--sampler", "tpe"), ("--population", "4")):
        assert tune_main([*REPORT, "--report-only", flag, value, "--out", str(out)]) == 2
        line = _one_line(capsys.readouterr().err)
        assert line.startswith("error: --report-only=True is invalid") and flag in line
    assert tune_main([*REPORT, "--report-only", "--out", str(out)]) == 0
    assert journal.read_bytes() == before  # loaded, not created: no record appended
