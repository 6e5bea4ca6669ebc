"""The summary printed at the end of a job: one line per run, the verdicts, the paths."""

from __future__ import annotations

import os
from pathlib import Path

from auv_mujoco.metrics import rms_error_norm
from auv_mujoco.report import audit
from auv_mujoco.report.tables import fmt_excursion
from auv_mujoco.studies.six_dof import adequacy, six_dof_rows
from auv_mujoco.study import Study

__all__ = ["six_dof_lines", "summary_lines"]

_HEADER = (f"{'run':28s} {'RMS|e| [m]':>11s} {'max|e_x| [m]':>13s} {'max|e_y| [m]':>13s} "
           f"{'HF RMS tau [N]':>15s} {'sim [s]':>8s}")


def _run_line(label: str, m: dict, q: dict) -> str:
    ex = max(abs(m["e_x_max"]), abs(m["e_x_min"]))
    ey = max(abs(m["e_y_max"]), abs(m["e_y_min"]))
    return (f"{label:28s} {rms_error_norm(m):11.4g} {ex:13.4g} {ey:13.4g} "
            f"{q['hf_rms_tau']:15.4g} {m['wall_s']:8.2f}")


def summary_lines(study: Study, job, paths: dict[str, Path], videos) -> list[str]:
    """The lines to print: the runs table, the claims audit, where things are, timings."""
    lines = ["", _HEADER, "-" * len(_HEADER)]
    lines += [_run_line(s.label, m, q)
              for s, m, q in zip(study.specs, study.metrics, study.steady, strict=True)]
    lines += ["", "claims audit (computed from the metrics):"]
    lines += [f"  {v.verdict:35s} {v.claim}" for v in audit(study)]
    lines += six_dof_lines(study)
    lines += ["", f"report:  {paths['html']}  (and {paths['md'].name})"]
    lines += [f"video:   {p}" for p, _ in videos]
    t = job.timings
    phases = ", ".join(f"{k} {v:.1f} s" for k, v in t.items() if k != "total")
    lines.append(f"wall time: {t.get('total', float('nan')):.1f} s ({phases}) on "
                 f"{os.cpu_count()} cores")
    return lines


def six_dof_lines(study: Study, thresholds=None) -> list[str]:
    """The 6-DOF block of the summary: each 6-DOF run against its planar run, the
    verdict, and one line per threshold a case broke, by how much (none without a
    6-DOF run)."""
    rows = six_dof_rows(study)
    if not rows:
        return []
    lines = ["", "the plane released (6-DOF, against the planar run):",
             f"  {'run':28s} {'max|z| [m]':>11s} {'max|roll| [deg]':>16s} "
             f"{'max|pitch| [deg]':>17s} {'RMS ratio':>10s} {'max err diff [m]':>17s}"]
    lines += [f"  {s.label:28s} {fmt_excursion('max_abs_z', m['max_abs_z']):>11s} "
              f"{fmt_excursion('max_abs_roll_deg', m['max_abs_roll_deg']):>16s} "
              f"{fmt_excursion('max_abs_pitch_deg', m['max_abs_pitch_deg']):>17s} "
              f"{m['rms_ratio']:10.4g} {m['max_error_diff']:17.4g}" for _, s, m in rows]
    verdict = adequacy([(s.label, m) for _, s, m in rows], thresholds)
    lines.append(f"  the planar model is {verdict.verdict} for these controllers "
                 f"({verdict.thresholds.text()})")
    lines += [f"    failed: {failure}" for failure in verdict.failures]
    return lines
