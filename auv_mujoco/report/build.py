"""Assemble and write a study's report: ``report.md``, ``report.html``, ``claims.json``."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from auv_mujoco.io import write_json, write_text
from auv_mujoco.report.claims import AuditThresholds, Verdict, audit
from auv_mujoco.report.document import Block, Figure, Heading, Text, Video, to_markdown
from auv_mujoco.report.html import to_html
from auv_mujoco.report.readings import readings_table, scenario_table
from auv_mujoco.report.tables import (
    chattering_table,
    claims_table,
    cross_validation_table,
    fig5_table,
    fluid_table,
    metrics_table,
    noise_table,
)
from auv_mujoco.study import Study

__all__ = ["FIGURE_CAPTIONS", "build_blocks", "write_report"]

FIGURE_CAPTIONS = {
    "fig3_xy_tracking": "Fig. 3 analogue: x and y against the reference, FSMC and hybrid.",
    "fig4_psi": "Fig. 4 analogue: heading psi (not tracked; yaw is free).",
    "fig5_errors": "Fig. 5 analogue: tracking errors e = eta_d - eta, linear and log |e|.",
    "fig6_velocities": "Fig. 6 analogue: body-frame velocities u, v, r.",
    "fig7_noise": "Fig. 7 analogue: tracking under the noise run, and the deviation it "
                  "causes from the sigma = 0 run.",
    "control_signals": "Control signals tau_X, tau_Y: the whole run and a short window where "
                       "the per-step switching (chattering) is visible.",
    "engines_overlay": "Analytic model against MuJoCo (Table 1 and fluid): x, y and the "
                       "distance between engines.",
    "baselines": "FSMC vs hybrid vs PD baseline (and the boundary-layer hybrid): tracking "
                 "error against chattering, and |e| over time.",
}


def _nonempty(*tables):
    return [t for t in tables if t.rows]


def build_blocks(study: Study, figures: dict[str, list[Path]], videos: list[tuple[Path, str]],
                 thresholds: AuditThresholds, verdicts: list[Verdict],
                 timings: dict[str, float]) -> list[Block]:
    """The report's blocks in reading order, ending with the claims audit."""
    blocks: list[Block] = [
        Heading("auv_mujoco study report", 1),
        Text("Planar AUV tracking with fractional sliding-mode control (FSMC) and the "
             "hybrid FSMC + u_h law, on the analytic Table 1 model and in MuJoCo."),
        Heading("Scenario and readings"), scenario_table(study), readings_table(study),
        Heading("Ours against the paper"), fig5_table(study),
        Heading("Runs"), metrics_table(study), chattering_table(study),
        Heading("Engines"), *_nonempty(cross_validation_table(study), fluid_table(study)),
        Heading("Disturbance"), *_nonempty(noise_table(study)),
    ]
    if figures:
        blocks.append(Heading("Figures"))
        blocks += [Figure(paths[0], FIGURE_CAPTIONS.get(name, name))
                   for name, paths in figures.items()]
    if videos:
        blocks.append(Heading("Videos"))
        blocks += [Video(path, caption) for path, caption in videos]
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
                 timings: dict[str, float] | None = None) -> dict[str, Path]:
    """Write ``report.md``, ``report.html`` and ``claims.json`` under ``directory``,
    each whole or not at all; returns their paths by kind."""
    d = Path(directory)
    thresholds = thresholds or AuditThresholds()
    verdicts = audit(study, thresholds)
    blocks = build_blocks(study, figures or {}, videos or [], thresholds, verdicts,
                          timings or {})
    paths = {"md": d / "report.md", "html": d / "report.html", "claims": d / "claims.json"}
    write_text(paths["md"], to_markdown(blocks, d))
    write_text(paths["html"], to_html(blocks, d, "auv_mujoco study report"))
    write_json(paths["claims"], {"thresholds": dataclasses.asdict(thresholds),
                                 "verdicts": [dataclasses.asdict(v) for v in verdicts]})
    return paths
