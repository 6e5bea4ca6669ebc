"""The report's 6-DOF section: the measured numbers, the computed verdict on the planar
model, and the out-of-plane parameters with their rules."""

from __future__ import annotations

from auv_mujoco.params import OUT_OF_PLANE, AUVParams
from auv_mujoco.report.tables import Table, fmt, fmt_excursion
from auv_mujoco.studies.six_dof import (
    AdequacyThresholds,
    adequacy,
    six_dof_rows,
    tracking_change,
)
from auv_mujoco.study import Study

__all__ = ["HEADING", "SIX_DOF_COLUMNS", "out_of_plane_table", "six_dof_blocks",
           "six_dof_table"]

HEADING = "The plane released (6-DOF)"
# (key of studies.six_dof.measure, column title)
SIX_DOF_COLUMNS = (
    ("max_abs_z", "max |z| [m]"),
    ("max_abs_roll_deg", "max |roll| [deg]"),
    ("max_abs_pitch_deg", "max |pitch| [deg]"),
    ("rms_planar", "RMS |e| planar [m]"),
    ("rms_6dof", "RMS |e| 6-DOF [m]"),
    ("rms_ratio", "RMS ratio 6-DOF / planar"),
    ("max_error_planar", "max |e_x|, |e_y| planar [m]"),
    ("max_error_6dof", "max |e_x|, |e_y| 6-DOF [m]"),
    ("max_error_diff", "max error difference [m]"),
)


def six_dof_table(study: Study) -> Table:
    rows = tuple((spec.label, case.description,
                  *(fmt_excursion(k, m[k]) for k, _ in SIX_DOF_COLUMNS))
                 for case, spec, m in six_dof_rows(study))
    return Table("Each 6-DOF run against the planar run of the same controller and engine "
                 "in the same water (metrics.json of both)",
                 ("run", "case", *(t for _, t in SIX_DOF_COLUMNS)),
                 rows, "e = eta_d - eta on (x, y) [m]; z, roll and pitch over the whole run "
                 "(0: below round-off, the run stayed in the plane).")


def out_of_plane_table(params: AUVParams | None = None) -> Table:
    params = params or AUVParams()
    rows = tuple((name, fmt(float(getattr(params, name))), unit, rule)
                 for name, (unit, rule) in OUT_OF_PLANE.items())
    return Table("Out-of-plane parameters of the 6-DOF vehicle (not in the paper)",
                 ("field", "value", "unit", "rule"), rows)


def current_effect(study: Study) -> list:
    """A sentence on what the current does to the planar laws themselves (the planar
    run in the current against the planar run in still water), when both ran."""
    from auv_mujoco.report.document import Text

    out = []
    for spec, m in zip(study.specs, study.metrics, strict=True):
        if spec.role != "planar-current":
            continue
        still = study.metrics_of("paper", spec.engine_label, spec.controller)
        if still is None:
            continue
        d = tracking_change(still, m)
        out.append(Text(
            f"The current itself, on the planar vehicle ({spec.controller}, "
            f"{spec.engine_label}): RMS |e| {fmt(d['rms_planar'])} m in still water, "
            f"{fmt(d['rms_6dof'])} m in the current; max |e_x|, |e_y| "
            f"{fmt(d['max_error_planar'])} m and {fmt(d['max_error_6dof'])} m (the planar "
            "laws have no model of the current)."))
    return out


def six_dof_blocks(study: Study, thresholds: AdequacyThresholds | None = None) -> list:
    """The section's blocks; without a 6-DOF run, its heading and a line saying it is
    skipped and what it needs."""
    from auv_mujoco.report.document import Heading, Text

    rows = six_dof_rows(study)
    if not rows:
        return [Heading(HEADING),
                Text("Skipped in this study: it runs the paper's laws on the vehicle free "
                     "in six degrees of freedom against their planar runs; run with "
                     "MuJoCo in --engine (or --dof 6).")]
    th = thresholds or AdequacyThresholds()
    verdict = adequacy([(spec.label, m) for _, spec, m in rows], th)
    controllers = ", ".join(dict.fromkeys(spec.controller for _, spec, _ in rows))
    why = ("every case is within every threshold" if verdict.adequate
           else "; ".join(verdict.failures))
    return [
        Heading(HEADING),
        Text(f"The paper's laws ({controllers}) act in the plane; here the vehicle is free in "
             "six degrees of freedom, with depth, roll and pitch held by the attitude PD "
             "(or by restoring alone, as the run's gains say). Each case is compared with "
             "the planar run of the same controller on the same engine in the same water "
             "(for the current, the planar vehicle in that current)."),
        *current_effect(study),
        six_dof_table(study),
        Text(f"Verdict on \"the planar model is adequate for these controllers\": "
             f"{verdict.verdict.upper()} (computed: adequate when {th.text()}; here {why})."),
        Text("The out-of-plane coefficients are not from the paper: each follows the rule "
             "stated below (Table 1 for the in-plane terms)."),
        out_of_plane_table(),
    ]
