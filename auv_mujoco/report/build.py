"""Assemble and write a study's report: ``report.md``, ``report.html``, ``claims.json``."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from auv_mujoco.io import write_json, write_text
from auv_mujoco.report.claims import AuditThresholds, Verdict, audit
from auv_mujoco.report.document import Block, Figure, Heading, Text, Video, to_markdown
from auv_mujoco.report.fig5 import Fig5Reading, explanation, fig5_readings
from auv_mujoco.report.html import to_html
from auv_mujoco.report.readings import readings_table, scenario_table
from auv_mujoco.report.six_dof import six_dof_blocks
from auv_mujoco.report.tables import (
    Table,
    chattering_table,
    claims_table,
    cross_validation_table,
    fig5_readings_table,
    fig5_table,
    fluid_table,
    metrics_table,
    noise_table,
)
from auv_mujoco.study import Study

__all__ = ["FIGURE_CAPTIONS", "build_blocks", "figure_caption", "introduction",
           "write_report"]

FIGURE_CAPTIONS = {
    "fig3_xy_tracking": "Fig. 3 analogue: x and y against the reference, {pair}.",
    "fig4_psi": "Fig. 4 analogue: heading psi (not tracked; yaw is free), {pair}.",
    "fig5_errors": "Fig. 5 analogue: tracking errors e = eta_d - eta, linear and log |e| "
                   "(values below 1e-12 m drawn at 1e-12 m), {pair}.",
    "fig6_velocities": "Fig. 6 analogue: body-frame velocities u, v, r, {pair}.",
    "fig7_noise": "Fig. 7 analogue: tracking under the noise run, and the deviation it "
                  "causes from the sigma = 0 run, {noise_pair}.",
    "control_signals": "Control signals tau_X, tau_Y of {controls}: the whole run and a short "
                       "window where the per-step switching (chattering) is visible.",
    "engines_overlay": "Analytic model against {others}: x and y (colour: axis; line style: "
                       "engine) and the distance between engines (log axis, floored at "
                       "1e-12 m), per controller.",
    "baselines": "{controls}: tracking error against chattering, and |e| over time.",
    "six_dof_attitude": "The plane released: depth z, roll and pitch of each 6-DOF case.",
    "six_dof_errors": "Planar tracking error |e|, e_x and e_y: the planar run against each "
                      "6-DOF case.",
}
ENGINE_NAMES = {"analytic": "the analytic Table 1 model",
                "mujoco": "MuJoCo (Table 1 hydrodynamics)",
                "mujoco-fluid": "MuJoCo's own fluid model"}
CONTROLLER_NAMES = {"fsmc": "fractional sliding-mode control (FSMC, Eqs. 11-21)",
                    "hybrid": "the hybrid law u = u_FSMC + u_h (Eqs. 22-23)",
                    "pd": "the PD baseline (the hybrid's u_h alone)"}
_SHORT = {"fsmc": "FSMC", "hybrid": "hybrid", "pd": "PD", "hybrid-sat": "the boundary-layer "
          "hybrid"}


def _join(items: list[str]) -> str:
    items = list(items)
    if len(items) <= 1:
        return "".join(items) or "none"
    return ", ".join(items[:-1]) + " and " + items[-1]


def _laws(study: Study, role: str = "paper", pair_only: bool = False) -> str:
    names = [c for c in study.controllers(role) if not pair_only or c in ("fsmc", "hybrid")]
    return _join([_SHORT.get(c, c) for c in names])


def figure_caption(name: str, study: Study) -> str:
    """The caption of figure ``name``, naming only the runs this study has."""
    controls = [_SHORT.get(c, c) for c in study.controllers()]
    if study.get("boundary-layer", study.first_engine("boundary-layer") or "", "hybrid"):
        controls.append(_SHORT["hybrid-sat"])
    others = [ENGINE_NAMES.get(e, e) for e in study.engines() if e != "analytic"]
    text = FIGURE_CAPTIONS.get(name, name)
    return text.format(pair=_laws(study, pair_only=True),
                       noise_pair=_laws(study, "noise", pair_only=True),
                       controls=_join(controls), others=_join(others))


def introduction(study: Study) -> str:
    """One sentence naming the laws and the engines this study ran."""
    laws = [CONTROLLER_NAMES.get(c, c) for c in
            dict.fromkeys(c for s in study.specs for c in [s.controller])]
    engines = [ENGINE_NAMES.get(e, e) for e in
               dict.fromkeys(s.engine_label for s in study.specs)]
    return f"Planar AUV tracking with {_join(laws)}, on {_join(engines)}."


def _nonempty(*tables):
    return [t for t in tables if t.rows]


# A section's heading and what it needs, said in its place when the study lacks it.
SKIPPED = {
    "Ours against the paper": "it compares the FSMC and hybrid runs of the paper's "
                              "scenario with Fig. 5; run both controllers",
    "Engines": "it compares one controller on the analytic and the MuJoCo engine (and "
               "MuJoCo's fluid model); run both engines (--engine analytic,mujoco)",
    "Disturbance": "it compares the noise run with the sigma = 0 run; run FSMC or hybrid "
                   "with --noise-run SIGMA above 0",
    "Figures": "none were drawn (--no-figures)",
    "Videos": "none were rendered (--no-video)",
}


def _section(heading: str, *blocks) -> list:
    """``heading`` and its non-empty blocks, or the heading and a line saying the
    section is skipped and what it needs (:data:`SKIPPED`)."""
    tables = [b for b in blocks if isinstance(b, Table)]
    kept = [b for b in blocks if not isinstance(b, Table) or b.rows]
    has_content = any(t.rows for t in tables) if tables else bool(kept)
    if has_content:
        return [Heading(heading), *kept]
    return [Heading(heading), Text(f"Skipped in this study: {SKIPPED[heading]}.")]


def build_blocks(study: Study, figures: dict[str, list[Path]], videos: list[tuple[Path, str]],
                 thresholds: AuditThresholds, verdicts: list[Verdict],
                 timings: dict[str, float],
                 readings: list[Fig5Reading] | None = None) -> list[Block]:
    """The report's blocks in reading order, ending with the claims audit. ``readings``:
    Fig. 5 under the paper's readings (:func:`auv_mujoco.report.fig5.fig5_readings`);
    None computes the study's own reading only (no re-runs)."""
    if readings is None:
        readings = fig5_readings(study, alternatives=False)
    why = explanation(readings)
    blocks: list[Block] = [
        Heading("auv_mujoco study report", 1),
        Text(introduction(study)),
        Heading("Scenario and readings"), scenario_table(study), readings_table(study),
        *_section("Ours against the paper", fig5_table(study),
                  *(Text(paragraph) for paragraph in why), fig5_readings_table(readings)),
        Heading("Runs"), metrics_table(study), chattering_table(study),
        *_section("Engines", cross_validation_table(study), fluid_table(study)),
        *_section("Disturbance", noise_table(study)),
        *six_dof_blocks(study),
        *_section("Figures", *(Figure(paths[0], figure_caption(name, study))
                               for name, paths in figures.items())),
        *_section("Videos", *(Video(path, caption) for path, caption in videos)),
    ]
    if timings:
        blocks.append(Text("Wall time: " + ", ".join(f"{k} {v:.1f} s"
                                                      for k, v in timings.items()) + "."))
    blocks += [Heading("Claims audit"),
               Text(f"Thresholds: robust = the (x, y) path stays within "
                    f"{thresholds.robust_deviation_m:g} m of the sigma = 0 run; "
                    f"chattering-free = at most {thresholds.chatter_rms_max_N:g} N RMS of "
                    "(X, Y) control above 5 Hz after the start-up transient."),
               claims_table(verdicts)]
    return blocks


def write_report(study: Study, directory, *, figures: dict[str, list[Path]] | None = None,
                 videos: list[tuple[Path, str]] | None = None,
                 thresholds: AuditThresholds | None = None,
                 timings: dict[str, float] | None = None,
                 paper_readings: bool = True) -> dict[str, Path]:
    """Write ``report.md``, ``report.html`` and ``claims.json`` under ``directory``,
    each whole or not at all; returns their paths by kind. ``paper_readings``: re-run
    the study's FSMC and hybrid under the paper's other readings of Eqs. 11-13 for the
    Fig. 5 comparison (analytic engine, about a second per 100 s run)."""
    d = Path(directory)
    thresholds = thresholds or AuditThresholds()
    verdicts = audit(study, thresholds)
    readings = fig5_readings(study, alternatives=paper_readings)
    blocks = build_blocks(study, figures or {}, videos or [], thresholds, verdicts,
                          timings or {}, readings)
    paths = {"md": d / "report.md", "html": d / "report.html", "claims": d / "claims.json"}
    write_text(paths["md"], to_markdown(blocks, d))
    write_text(paths["html"], to_html(blocks, d, "auv_mujoco study report"))
    write_json(paths["claims"], {"thresholds": dataclasses.asdict(thresholds),
                                 "verdicts": [dataclasses.asdict(v) for v in verdicts]})
    return paths
