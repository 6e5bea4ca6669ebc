"""The report's tables as plain data (header + rows of strings), rendered by md and html.

Every number comes from a run's ``metrics.json`` (as saved) or from a function of
:mod:`auv_mujoco.report.quantities`; :func:`fmt` is the one number format (4 significant
digits), so the tables can be checked against the files.
"""

from __future__ import annotations

import dataclasses
import math

from auv_mujoco.metrics import deviation, rms_difference, rms_error_norm
from auv_mujoco.report.claims import Verdict
from auv_mujoco.report.fig5 import NAMES, Fig5Reading, cell
from auv_mujoco.report.fig5 import PAPER_CONTROLLERS as FIG5_CONTROLLERS
from auv_mujoco.report.quantities import PAPER_FIG5, overshoot_undershoot
from auv_mujoco.study import Study

__all__ = [
    "CHATTER_COLUMNS",
    "METRIC_COLUMNS",
    "STEADY_COLUMNS",
    "Table",
    "chattering_table",
    "claims_table",
    "cross_validation_table",
    "fig5_columns",
    "fig5_readings_table",
    "fig5_table",
    "fluid_table",
    "fmt",
    "metrics_table",
    "noise_table",
]

METRIC_COLUMNS = ("e_x_max", "e_x_min", "e_y_max", "e_y_min", "rms_e_x", "rms_e_y", "wall_s")
CHATTER_COLUMNS = ("tv_tau_X", "tv_tau_Y", "hf_power_fraction")
STEADY_COLUMNS = ("t_from", "hf_rms_tau", "tv_tau_X", "tv_tau_Y")


@dataclasses.dataclass(frozen=True)
class Table:
    title: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    note: str = ""


def fmt(x) -> str:
    """The report's number format: 4 significant digits, ``n/a`` for missing values."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.4g}"


# Below these an out-of-plane excursion is round-off of a motion that stays in the plane
# (depth [m], roll and pitch [deg]; the 6-DOF runs that cannot leave it reach ~1e-30).
ROUND_OFF = {"max_abs_z": 1e-12, "max_abs_roll_deg": 1e-10, "max_abs_pitch_deg": 1e-10}


def fmt_excursion(key: str, x) -> str:
    """:func:`fmt`, with an excursion below its :data:`ROUND_OFF` floor shown as 0."""
    floor = ROUND_OFF.get(key)
    if floor is not None and isinstance(x, (int, float)) and abs(x) < floor:
        return "0"
    return fmt(x)


def metrics_table(study: Study) -> Table:
    rows = tuple((s.label, *(fmt(m[k]) for k in METRIC_COLUMNS))
                 for s, m in zip(study.specs, study.metrics, strict=True))
    return Table("Tracking metrics of every run (metrics.json)", ("run", *METRIC_COLUMNS), rows,
                 "e = eta_d - eta [m]; wall_s is the simulation's wall time [s].")


def chattering_table(study: Study) -> Table:
    rows = tuple((s.label, *(fmt(m[k]) for k in CHATTER_COLUMNS),
                  *(fmt(q[k]) for k in STEADY_COLUMNS))
                 for s, m, q in zip(study.specs, study.metrics, study.steady, strict=True))
    header = ("run", *CHATTER_COLUMNS, "steady t_from [s]", "steady HF RMS tau [N]",
              "steady tv_tau_X", "steady tv_tau_Y")
    return Table("Chattering metrics (metrics.json, and steady_metrics.json after the "
                 "start-up transient)", header, rows,
                 "tv_tau_*: total variation of the control per second [N/s]; "
                 "hf_power_fraction: share of the (X, Y) control power above 5 Hz; "
                 "HF RMS tau: RMS amplitude of the (X, Y) control above 5 Hz [N].")


def fig5_columns(study: Study) -> tuple[list[str], list[tuple[str, str]], list[tuple[str, str]]]:
    """``(controllers, columns, absent)`` of the Fig. 5 table: the paper's laws the study
    ran, the ``(engine, controller)`` pairs with a paper-role run, and the pairs absent
    on an engine that ran the other law (so a column would be all ``n/a``)."""
    engines = study.engines()
    controllers = [c for c in FIG5_CONTROLLERS
                   if any(study.metrics_of("paper", e, c) for e in engines)]
    columns, absent = [], []
    for e in engines:
        ran = [c for c in controllers if study.metrics_of("paper", e, c)]
        columns += [(e, c) for c in ran]
        if ran:
            absent += [(e, c) for c in controllers if c not in ran]
    return controllers, columns, absent


def fig5_table(study: Study) -> Table:
    controllers, columns, absent = fig5_columns(study)
    header = ["quantity", *(f"paper {NAMES[c]}" for c in controllers),
              *(f"ours {NAMES[c]} ({e})" for e, c in columns)]
    rows = []
    for key, paper in PAPER_FIG5.items():
        ours = [overshoot_undershoot(study.metrics_of("paper", e, c))[key] for e, c in columns]
        rows.append((f"{key[1]} {key[0]} [m]",
                     *(fmt(paper[FIG5_CONTROLLERS.index(c)]) for c in controllers),
                     *map(fmt, ours)))
    note = ("overshoot = max(0, -min_t e), undershoot = max(0, max_t e), e = eta_d - eta, "
            "from e_*_min / e_*_max of metrics.json.")
    if absent:
        note += " No column for " + ", ".join(f"{NAMES[c]} on {e}" for e, c in absent) + (
            ": the study has no such run (MuJoCo's fluid model is run for the hybrid only "
            "unless asked for more).")
    return Table("Fig. 5: overshoot and undershoot, paper against ours", tuple(header),
                 tuple(rows) if columns else (), note)


def fig5_readings_table(readings: list[Fig5Reading]) -> Table:
    """Fig. 5's numbers under each reading (:mod:`auv_mujoco.report.fig5`), with the time
    of each extremum."""
    controllers = [c for c in FIG5_CONTROLLERS if any(c in r.values or c in r.missing
                                                      for r in readings)]
    header = ["quantity", *(f"paper {NAMES[c]}" for c in controllers)]
    for r in readings:
        short = "ours" if r.option is None else f"{r.option[0]}={r.option[1]}"
        header += [f"{NAMES[c]}, {short}" for c in controllers]
    rows = []
    for key, paper in PAPER_FIG5.items():
        row = [f"{key[1]} {key[0]} [m]",
               *(fmt(paper[FIG5_CONTROLLERS.index(c)]) for c in controllers)]
        for r in readings:
            row += [cell(*r.values[c][key]) if c in r.values else "no result"
                    for c in controllers]
        rows.append(tuple(row))
    return Table("Fig. 5 under the readings of Eqs. 11-13 (docs/readings.md)", tuple(header),
                 tuple(rows) if readings else (),
                 "Same definitions as above, from the trajectories; t is when the extremum "
                 "happens. The other readings are re-runs of the study's "
                 + " and ".join(NAMES[c] for c in controllers) + " on the analytic engine "
                 "(scenario, gains and seed of the study) changing only that option.")


def _pair_rows(study: Study, engine: str, base: str, role: str = "paper"):
    for c in study.controllers(role):
        a, b = study.get(role, engine, c), study.get(role, base, c)
        if a is not None and b is not None:
            yield c, a, b, study.metrics_of(role, engine, c), study.metrics_of(role, base, c)


def cross_validation_table(study: Study) -> Table:
    rows = []
    for c, mj, an, m_mj, m_an in _pair_rows(study, "mujoco", "analytic"):
        d, u = deviation(mj, an), rms_difference(mj, an)
        rows.append((c, fmt(d["x"]), fmt(d["y"]), fmt(d["psi"]), fmt(u["tau"]),
                     fmt(rms_error_norm(m_an)), fmt(rms_error_norm(m_mj))))
    return Table("Cross-validation: MuJoCo (Table 1 hydrodynamics) against the analytic model",
                 ("controller", "max|dx| [m]", "max|dy| [m]", "max|dpsi| [rad]",
                  "RMS dtau [N]", "RMS|e| analytic [m]", "RMS|e| MuJoCo [m]"), tuple(rows),
                 "Same controller, seed and disturbance on both engines; differences are "
                 "sample by sample over the whole run.")


def fluid_table(study: Study) -> Table:
    rows = []
    for c, fl, tb, m_fl, m_tb in _pair_rows(study, "mujoco-fluid", "mujoco"):
        d, u = deviation(fl, tb), rms_difference(fl, tb)
        rows.append((c, fmt(d["xy"]), fmt(u["tau"]), fmt(u["relative"]),
                     fmt(rms_error_norm(m_tb)), fmt(rms_error_norm(m_fl))))
    return Table("MuJoCo's fluid model against Table 1 hydrodynamics",
                 ("controller", "max|d(x,y)| [m]", "RMS dtau [N]", "RMS dtau / RMS tau",
                  "RMS|e| table1 [m]", "RMS|e| fluid [m]"), tuple(rows),
                 "The closed loop compensates the different plant, so the discrepancy shows "
                 "mostly in the control effort.")


def noise_table(study: Study) -> Table:
    engine = study.first_engine("noise-free")
    rows = []
    for c in study.controllers("noise-free"):
        clean = study.get("noise-free", engine, c)
        for role in ("paper", "noise"):
            run, m = study.get(role, engine, c), study.metrics_of(role, engine, c)
            if run is not None and clean is not None:
                rows.append((c, fmt(run.metadata["scenario"]["noise_std"]),
                             fmt(deviation(run, clean)["xy"]), fmt(rms_error_norm(m))))
    return Table(f"Disturbance: deviation from the sigma = 0 run ({engine} engine)",
                 ("controller", "sigma [N]", "max|d(x,y)| [m]", "RMS|e| [m]"), tuple(rows))


def claims_table(verdicts: list[Verdict]) -> Table:
    rows = tuple((v.claim, v.source, v.measurement, v.verdict, v.reason) for v in verdicts)
    return Table("Claims audit", ("claim", "source", "measurement", "verdict", "evidence"),
                 rows, "Verdicts are computed by auv_mujoco.report.claims from the metrics "
                 "above, not written by hand.")
