"""Figures of the 6-DOF study: depth, roll and pitch of each case; planar vs 6-DOF error."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from auv_mujoco.figures.catalog import register_figure
from auv_mujoco.figures.paper import LOG_FLOOR
from auv_mujoco.figures.style import envelope, new_figure
from auv_mujoco.studies.six_dof import CASES, case_of_role
from auv_mujoco.study import Study

__all__ = ["CASE_COLORS", "six_dof_runs"]

CASE_COLORS = {"6dof": "#1f77b4", "6dof-offset": "#d62728", "6dof-current": "#2ca02c",
               "paper": "black", "planar-current": "#2ca02c"}


def six_dof_runs(study: Study) -> list[tuple[str, object, list[tuple[object, object]]]]:
    """``[(controller, planar Result, [(case, 6-DOF Result), ...])]`` for each controller
    of the study's 6-DOF runs whose planar run is in the study (the planar Result of
    the still water; :func:`planar_references` has the others)."""
    out = []
    for spec, _ in study:
        if case_of_role(spec.role) is None:
            continue
        if any(c == spec.controller for c, *_ in out):
            continue
        planar = study.get("paper", spec.engine_label, spec.controller)
        cases = [(case, study.get(case.role, spec.engine_label, spec.controller))
                 for case in CASES]
        cases = [(case, r) for case, r in cases if r is not None]
        if planar is not None and cases:
            out.append((spec.controller, planar, cases))
    return out


def _engine_of(study: Study, case, controller: str) -> str | None:
    """The engine label of ``controller``'s run of ``case`` in ``study``."""
    return next((spec.engine_label for spec, _ in study
                 if spec.role == case.role and spec.controller == controller), None)


@register_figure("six_dof_attitude")
def six_dof_attitude(study: Study) -> Figure | None:
    """z [m], roll and pitch [deg] against time, one line per 6-DOF case; a column per
    controller."""
    runs = six_dof_runs(study)
    if not runs:
        return None
    fig, axes = new_figure(3, len(runs), width=5.0 * len(runs) + 1.0, sharex=True)
    rows = (("z [m]", 2, 1.0), ("roll phi [deg]", 3, 180 / np.pi),
            ("pitch theta [deg]", 4, 180 / np.pi))  # (label, slot of Fossen's eta, scale)
    for j, (controller, _, cases) in enumerate(runs):
        for i, (name, slot, scale) in enumerate(rows):
            ax = axes[i, j]
            for case, r in cases:
                col = r.vehicle.slots.index(slot)
                ax.plot(*envelope(r.t, scale * r.eta[:, col]), color=CASE_COLORS[case.role],
                        lw=1.0, label=case.name)
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
        axes[0, j].set_title(controller)
        axes[-1, j].set_xlabel("t [s]")
        axes[0, j].legend(loc="best", fontsize=7)
    fig.suptitle("The plane released: depth, roll and pitch of the 6-DOF vehicle")
    return fig


@register_figure("six_dof_errors")
def six_dof_errors(study: Study) -> Figure | None:
    """The planar tracking error |e| on (x, y) [m] (log axis, floored at
    :data:`LOG_FLOOR`) of the planar run and of each 6-DOF case; and e_x, e_y."""
    runs = six_dof_runs(study)
    if not runs:
        return None
    fig, axes = new_figure(3, len(runs), width=5.0 * len(runs) + 1.0, sharex=True)
    for j, (controller, planar, cases) in enumerate(runs):
        refs = [(f"planar, {c.name}", c.reference,
                 study.get(c.reference, _engine_of(study, c, controller), controller))
                for c, _ in cases if c.reference != "paper"]
        series = ([("planar", "paper", planar)] + [r for r in refs if r[2] is not None]
                  + [(c.name, c.role, r) for c, r in cases])
        for name, role, r in series:
            e = r.eta_d[:, :2] - r.planar_eta()[:, :2]
            color, ls = CASE_COLORS[role], ("-" if role.startswith("6dof") else "--")
            axes[0, j].semilogy(*envelope(r.t, np.maximum(np.hypot(*e.T), LOG_FLOOR)),
                                color=color, ls=ls, lw=1.0, label=name)
            for i in (0, 1):
                axes[i + 1, j].plot(*envelope(r.t, e[:, i]), color=color, ls=ls, lw=1.0,
                                    label=name)
        axes[0, j].set_title(controller)
        axes[0, j].set_ylabel(f"|e| [m] (floor {LOG_FLOOR:g} m)")
        axes[1, j].set_ylabel("e_x [m]")
        axes[2, j].set_ylabel("e_y [m]")
        axes[-1, j].set_xlabel("t [s]")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3, which="both")
        axes[0, j].legend(loc="best", fontsize=7)
    fig.suptitle("Planar tracking error: the planar run against the 6-DOF cases")
    return fig
