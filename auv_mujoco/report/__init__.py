"""The study report: derived quantities, the claims audit, and the self-contained
HTML + Markdown writer (:func:`write_report`). The runs themselves are
:class:`auv_mujoco.study.Study`."""

from auv_mujoco.report.build import write_report
from auv_mujoco.report.claims import CLAIMS, AuditThresholds, Verdict, audit
from auv_mujoco.report.quantities import PAPER_FIG5, overshoot_undershoot

__all__ = [
    "CLAIMS",
    "PAPER_FIG5",
    "AuditThresholds",
    "Verdict",
    "audit",
    "overshoot_undershoot",
    "write_report",
]
