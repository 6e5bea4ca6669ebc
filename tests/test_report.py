"""The report: definitions, tables equal to metrics.json, computed claims, self-contained HTML."""

import base64
import json
import math
import re

import numpy as np
import pytest

from auv_mujoco import Result, simulate
from auv_mujoco.metrics import hf_rms
from auv_mujoco.report import PAPER_FIG5, AuditThresholds, audit, write_report
from auv_mujoco.report.claims import CONDITIONAL, FAILS, HOLDS, NOT_MEASURED
from auv_mujoco.report.fig5 import cell, extremes
from auv_mujoco.report.quantities import overshoot_undershoot
from auv_mujoco.report.tables import METRIC_COLUMNS, fig5_table, fmt
from auv_mujoco.run.execute import run_specs
from auv_mujoco.run.plan import plan_study
from auv_mujoco.study import RunSpec, Study, save_run

DT = 1e-3


def synthetic(offset_xy=(0.0, 0.0), *, tau=None, sigma=0.1, t_end=20.0, boundary_layer=1.0,
              controller="hybrid", engine="analytic") -> Result:
    """A run whose error is known: the vehicle sits ``offset_xy`` behind the reference."""
    t = np.arange(0.0, t_end + DT / 2, DT)
    eta_d = np.column_stack([8 * np.sin(0.01 * t), 10 * np.sin(0.01 * t), 0 * t])
    eta = eta_d - np.array([*offset_xy, 0.0]) * np.minimum(t, 1.0)[:, None]
    tau = np.zeros_like(eta) if tau is None else tau
    meta = {"controller": controller, "engine": engine, "scenario": {"noise_std": sigma},
            "gains": {"boundary_layer": boundary_layer}, "wall_s": 0.0}
    return Result(t=t, eta=eta, nu=np.zeros_like(eta), eta_d=eta_d, tau=tau, metadata=meta)


def test_overshoot_undershoot_from_the_error_extrema():
    m = {"e_x_max": 0.1, "e_x_min": -0.2, "e_y_max": 3.0, "e_y_min": 0.5}
    out = overshoot_undershoot(m)
    assert out[("undershoot", "x")] == 0.1  # e > 0: behind the reference
    assert out[("overshoot", "x")] == 0.2   # e < 0: past it
    assert out[("overshoot", "y")] == 0.0   # never past it
    assert out[("undershoot", "y")] == 3.0
    assert PAPER_FIG5[("undershoot", "y")] == (3.46, 0.74)


def test_hf_rms_closed_forms():
    t = np.arange(0.0, 10.0, DT)
    tau = np.zeros((t.size, 3))
    tau[:, 0] = 40.0 * np.sin(2 * np.pi * 50.0 * t)  # above 5 Hz: RMS = A / sqrt(2)
    tau[:, 1] = 500.0 * np.sin(2 * np.pi * 1.0 * t) + 7.0  # below 5 Hz: filtered out
    assert hf_rms(t, tau) == pytest.approx(40.0 / math.sqrt(2), rel=1e-9)
    tau[:, 0] = np.where(np.arange(t.size) % 2, 1000.0, -1000.0)  # per-step switching
    assert hf_rms(t, tau) == pytest.approx(1000.0, rel=1e-3)


def _noise_study(d_paper: float, d_noise: float) -> Study:
    specs, results = [], []
    for c in ("fsmc", "hybrid"):
        for role, sigma, d in (("noise-free", 0.0, 0.0), ("paper", 0.1, d_paper),
                               ("noise", 10.0, d_noise)):
            specs.append(RunSpec(c, "analytic", sigma, role))
            results.append(synthetic((d, 0.0), sigma=sigma, controller=c))
    return Study(specs, results)


@pytest.mark.parametrize("d_paper, d_noise, verdict", [
    (0.001, 0.005, HOLDS), (0.001, 0.05, CONDITIONAL), (0.02, 0.05, FAILS)])
def test_robustness_verdicts_follow_the_deviation(d_paper, d_noise, verdict):
    verdicts = {v.claim: v for v in audit(_noise_study(d_paper, d_noise))}
    for claim in ("FSMC is robust to the external disturbance",
                  "The proposed (hybrid) law suppresses the noise"):
        assert verdicts[claim].verdict == verdict
        assert f"{d_noise:.3g} m at sigma = 10 N" in verdicts[claim].reason


def test_robustness_tolerance_is_a_named_threshold():
    loose = AuditThresholds(robust_deviation_m=0.1)
    assert {v.verdict for v in audit(_noise_study(0.02, 0.05), loose)[:1]} == {HOLDS}


def _chatter_study(hybrid_switches: bool, sat_switches: bool | None) -> Study:
    n = int(round(20.0 / DT)) + 1
    switching = np.zeros((n, 3))
    switching[:, :2] = np.where(np.arange(n) % 2, 1000.0, -1000.0)[:, None]
    smooth = np.zeros((n, 3))
    specs = [RunSpec("fsmc"), RunSpec("hybrid")]
    results = [synthetic(tau=switching, controller="fsmc"),
               synthetic(tau=switching if hybrid_switches else smooth)]
    if sat_switches is not None:
        specs.append(RunSpec("hybrid", role="boundary-layer", options=(("switching", "sat"),)))
        results.append(synthetic(tau=switching if sat_switches else smooth))
    return Study(specs, results)


@pytest.mark.parametrize("hybrid_switches, sat_switches, verdict", [
    (False, None, HOLDS), (True, False, CONDITIONAL), (True, True, FAILS), (True, None, FAILS)])
def test_chattering_verdict(hybrid_switches, sat_switches, verdict):
    v = audit(_chatter_study(hybrid_switches, sat_switches))[1]
    assert v.claim == "The hybrid law eliminates chattering"
    assert v.verdict == verdict


def test_missing_runs_are_not_measured():
    study = Study([RunSpec("pd")], [synthetic(controller="pd")])
    assert {v.verdict for v in audit(study)} == {NOT_MEASURED}


def test_overshoot_claim_counts_each_comparison():
    # hybrid lags 1 cm, FSMC 2 cm: lower undershoot; both never overshoot (0 = 0 counts)
    study = Study([RunSpec("fsmc"), RunSpec("hybrid")],
                  [synthetic((0.02, 0.02), controller="fsmc"), synthetic((0.01, 0.01))])
    v = audit(study)[2]
    assert (v.verdict, v.reason) == (HOLDS, "all 4 comparisons lower for the hybrid")
    worse = Study([RunSpec("fsmc"), RunSpec("hybrid")],
                  [synthetic((0.02, 0.0), controller="fsmc"), synthetic((0.01, 0.05))])
    v = audit(worse)[2]
    assert v.verdict == CONDITIONAL and v.reason.startswith("3 of 4 lower; not lower: y undersh")


def _configs(specs, **base):
    """Each spec's run on a base configuration, as the job builds them."""
    from auv_mujoco.runconfig import RunConfig

    return [s.config(RunConfig.from_options("hybrid", **base)) for s in specs]


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    """A small real study (analytic engine, 1 s runs) saved and reported like the CLI."""
    out = tmp_path_factory.mktemp("study")
    specs = plan_study(("fsmc", "hybrid", "pd"), ("analytic",), noise=0.1, noise_run=10.0)
    run_specs(specs, _configs(specs, duration=1.0), out, workers=1)
    study = Study.load(out, specs)
    fig = out / "fig.png"
    fig.write_bytes(b"\x89PNG\r\n\x1a\nfake")
    paths = write_report(study, out, figures={"baselines": [fig]})
    return out, specs, paths


def _md_table(md: str, title: str) -> tuple[list[str], list[list[str]]]:
    block = md.split(f"**{title}**", 1)[1].strip().split("\n\n", 1)[0].splitlines()
    cells = [[c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]] for line in block]
    return cells[0], cells[2:]


def test_report_metrics_table_holds_the_numbers_of_metrics_json(report_dir):
    out, specs, paths = report_dir
    header, rows = _md_table(paths["md"].read_text(),
                             "Tracking metrics of every run (metrics.json)")
    assert header == ["run", *METRIC_COLUMNS]
    assert [r[0] for r in rows] == [s.label for s in specs]
    for row in rows:
        metrics = json.loads((out / row[0] / "metrics.json").read_text())
        for col, text in zip(METRIC_COLUMNS, row[1:], strict=True):
            assert text == fmt(metrics[col])
            assert float(text) == pytest.approx(metrics[col], rel=5e-4, abs=1e-300)


def test_report_fig5_table_is_the_paper_beside_ours(report_dir):
    out, _, paths = report_dir
    header, rows = _md_table(paths["md"].read_text(),
                             "Fig. 5: overshoot and undershoot, paper against ours")
    assert header == ["quantity", "paper FSMC", "paper hybrid", "ours FSMC (analytic)",
                      "ours hybrid (analytic)"]
    ours = {c: overshoot_undershoot(json.loads((out / f"analytic-{c}" / "metrics.json")
                                               .read_text())) for c in ("fsmc", "hybrid")}
    for row, (key, paper) in zip(rows, PAPER_FIG5.items(), strict=True):
        assert row == [f"{key[1]} {key[0]} [m]", fmt(paper[0]), fmt(paper[1]),
                       fmt(ours["fsmc"][key]), fmt(ours["hybrid"][key])]


def test_claims_json_and_report_end_with_the_audit(report_dir):
    out, specs, paths = report_dir
    claims = json.loads(paths["claims"].read_text())
    study = Study.load(out, specs)
    assert claims["verdicts"] == [v.__dict__ for v in audit(study)]
    md = paths["md"].read_text()
    assert md.rstrip().endswith("not written by hand.*")
    for v in claims["verdicts"]:
        assert v["verdict"] in (HOLDS, CONDITIONAL, FAILS, NOT_MEASURED)
        assert v["claim"] in md


def test_html_is_self_contained(report_dir):
    out, _, paths = report_dir
    html = paths["html"].read_text()
    assert html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>")
    srcs = re.findall(r'src="([^"]+)"', html)
    assert srcs and all(s.startswith("data:image/png;base64,") for s in srcs)
    assert base64.b64decode(srcs[0].split(",", 1)[1]) == (out / "fig.png").read_bytes()
    assert 'class="holds"' in html or 'class="conditional"' in html or 'class="fails"' in html
    assert not list(out.glob(".*.tmp"))


def test_save_run_writes_steady_metrics_beside_metrics(tmp_path):
    spec, result = RunSpec("hybrid"), synthetic()
    d = save_run(tmp_path, spec, result)
    assert sorted(p.name for p in d.iterdir()) == ["metadata.json", "metrics.json", "spec.json",
                                                   "steady_metrics.json", "trajectory.parquet"]
    assert json.loads((d / "spec.json").read_text())["label"] == "analytic-hybrid"
    steady = json.loads((d / "steady_metrics.json").read_text())
    assert steady["t_from"] == 5.0 and steady["hf_rms_tau"] == 0.0


def _rows_of_every_table(md: str) -> list[list[str]]:
    rows = []
    for line in md.splitlines():
        if line.startswith("| ") and not line.startswith("|---"):
            rows.append([c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]])
    return rows


def test_fig5_note_states_the_measured_number_under_the_printed_eq13(report_dir):
    out, _, paths = report_dir
    md = paths["md"].read_text()
    assert "Why ours differ: the paper defines neither overshoot nor undershoot" in md
    # the printed Eq. 13 measured here, as the report re-runs it (same scenario and seed)
    printed = {c: extremes(simulate(c, "analytic", duration=1.0, equivalent="paper"))
               for c in ("fsmc", "hybrid")}
    fsmc_x = printed["fsmc"][("undershoot", "x")][0]
    assert 1e-3 < fsmc_x < 1e-2  # millimetres, against 0.69 m with the default law
    assert f"FSMC x undershoot {fsmc_x:.3g} vs 0.013 m" in md
    assert f"hybrid x undershoot {printed['hybrid'][('undershoot', 'x')][0]:.3g} vs 0.0025 m" in md
    header, rows = _md_table(md, "Fig. 5 under the readings of Eqs. 11-13 (docs/readings.md)")
    assert header[:5] == ["quantity", "paper FSMC", "paper hybrid", "FSMC, ours", "hybrid, ours"]
    assert "FSMC, equivalent=paper" in header and "hybrid, surface=caputo" in header
    col = header.index("FSMC, equivalent=paper")
    for row, key in zip(rows, PAPER_FIG5, strict=True):
        assert row[col] == cell(*printed["fsmc"][key])
    # the study's own reading: the values of the table above, with the time of each
    ours = overshoot_undershoot(json.loads((out / "analytic-fsmc" / "metrics.json").read_text()))
    for row, key in zip(rows, PAPER_FIG5, strict=True):
        assert row[3].split(" (")[0] == f"{ours[key]:.4g}"


def test_fig5_table_drops_the_columns_of_runs_the_study_lacks():
    specs = [RunSpec("fsmc"), RunSpec("hybrid"),
             RunSpec("hybrid", "mujoco", options=(("hydrodynamics", "fluid"),))]
    study = Study(specs, [synthetic((0.02, 0.0), controller="fsmc"), synthetic((0.01, 0.0)),
                          synthetic((0.03, 0.0), engine="mujoco")])
    t = fig5_table(study)
    assert t.header == ("quantity", "paper FSMC", "paper hybrid", "ours FSMC (analytic)",
                        "ours hybrid (analytic)", "ours hybrid (mujoco-fluid)")
    assert all("n/a" not in row for row in t.rows)
    assert "No column for FSMC on mujoco-fluid: the study has no such run" in t.note


def test_partial_study_describes_only_its_runs(tmp_path):
    specs = plan_study(("hybrid",), ("analytic",), noise=0.1, noise_run=10.0)
    run_specs(specs, _configs(specs, duration=1.0), tmp_path, workers=1)
    study = Study.load(tmp_path, specs)
    md = write_report(study, tmp_path, paper_readings=False)["md"].read_text()
    for row in _rows_of_every_table(md):
        if len(row) == 5 and row[3] == NOT_MEASURED:
            continue  # a claim about FSMC, saying it needs the missing runs
        assert "fsmc" not in " ".join(row).replace("u_FSMC", "").lower(), row
    header, _ = _md_table(md, "Fig. 5: overshoot and undershoot, paper against ours")
    assert header == ["quantity", "paper hybrid", "ours hybrid (analytic)"]
    intro = md.split("\n\n")[1]
    assert "FSMC" not in intro.replace("u_FSMC", "") and "MuJoCo" not in intro
    assert "noise run sigma [N] | 10 (hybrid, plus sigma = 0)" in md
    verdicts = {v.claim: v for v in audit(study)}
    fsmc = verdicts["FSMC is robust to the external disturbance"]
    assert fsmc.verdict == NOT_MEASURED
    assert fsmc.reason.startswith("needs FSMC runs at sigma = 0")
    assert fsmc.reason.endswith("(it ran: hybrid)")
    best = verdicts["The proposed law performs best (tracks better than FSMC)"]
    assert best.reason == ("needs FSMC runs at the paper's sigma, which this study does not "
                           "have (it ran: hybrid)")


def test_a_numerical_zero_excursion_prints_as_0():
    """A run that cannot leave the plane reaches depths and angles of round-off (~1e-30):
    shown as 0, anything above the floor as the number."""
    from auv_mujoco.report.tables import ROUND_OFF, fmt_excursion

    assert fmt_excursion("max_abs_z", 1.6e-30) == "0"
    assert fmt_excursion("max_abs_roll_deg", -3e-31) == "0"
    assert fmt_excursion("max_abs_pitch_deg", 2.5e-3) == "0.0025"
    assert fmt_excursion("max_abs_z", 2 * ROUND_OFF["max_abs_z"]) == "2e-12"
    assert fmt_excursion("rms_ratio", 1e-30) == "1e-30"  # not an excursion: as it is


def test_a_skipped_section_says_so_and_what_it_needs(tmp_path):
    from auv_mujoco import simulate
    from auv_mujoco.report import AuditThresholds, audit
    from auv_mujoco.report.build import SKIPPED, build_blocks
    from auv_mujoco.report.document import to_markdown
    from auv_mujoco.study import RunSpec, Study

    study = Study([RunSpec("pd")], [simulate("pd", duration=0.5)])
    md = to_markdown(build_blocks(study, {}, [], AuditThresholds(), audit(study), {}), tmp_path)
    for heading in ("Ours against the paper", "Engines", "Disturbance", "Figures", "Videos"):
        section = md.split(f"## {heading}\n", 1)[1].split("\n## ", 1)[0]
        assert section.strip() == f"Skipped in this study: {SKIPPED[heading]}.", heading
    six = md.split("## The plane released (6-DOF)\n", 1)[1].split("\n## ", 1)[0]
    assert six.strip().startswith("Skipped in this study: it runs the paper's laws")
