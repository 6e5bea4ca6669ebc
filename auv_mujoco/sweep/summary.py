"""The summary table of a sweep: one row per run, written as CSV and Parquet.

Columns: ``key``, ``controller``, ``engine``, ``seed``, ``noise_std`` [N], ``duration``,
``dt``, ``t_from`` [s], ``perturb_size`` (largest relative parameter error
``max_i |delta_i|``), one ``perturb_<field>`` per perturbed Table 1 field (0 where
nominal), one ``gain_<field>`` per gain the sweep changes (its value in every row, JSON text for
a vector),
``outcome`` (``"ok"``, ``"diverged"``, or ``"failed"``: the run could not be computed,
``failure`` says why), ``success``, every metric of the steady-state
window (``max_abs_e`` [m], ``rms_e_x``..., ``tv_tau_X`` [N/s], ``hf_power_fraction``...),
every other numeric metric some run has (a run with thrusters: ``unmet_share``,
``rms_unmet_X``..., ``max_abs_thrust``; NaN in the rows of the runs without it),
``wall_s`` and, for a diverged run, ``divergence_t`` [s] and ``divergence_variable``;
``noise_level`` and ``perturb_level`` group ``noise_std`` and ``perturb_size`` for the
success-rate tables and figures: the values themselves when there are at most
``MAX_LEVELS`` distinct ones (a grid), else the median of the run's quantile bin
(random draws).

A run is a **success** when it did not diverge and ``max(|e_x|, |e_y|) <= tolerance``
over ``t >= t_from``. Success is computed here, from the stored metrics, so changing the
tolerance needs no rerun.
"""

from __future__ import annotations

import json
import math
import statistics
from collections import defaultdict
from pathlib import Path

import numpy as np

from auv_mujoco.controllers import ControllerGains
from auv_mujoco.io import atomic_path
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.sweep.figures import write_figures
from auv_mujoco.sweep.worker import METRIC_NAMES

__all__ = ["MAX_LEVELS", "NOTES_FILE", "aggregate", "levels", "notes", "summary_rows",
           "variant", "write_summary", "write_table"]

ROW_METRICS = ("max_abs_e", *METRIC_NAMES, "wall_s")
MAX_LEVELS = 12
LEVELS = {"noise_std": "noise_level", "perturb_size": "perturb_level"}
NOTES_FILE = "notes.md"


def levels(values, max_levels: int = MAX_LEVELS) -> list[float]:
    """Each value's group: itself if there are at most ``max_levels`` distinct values,
    else the median of its quantile bin (scale-free, so it suits log-uniform sigma)."""
    x = np.asarray(values, dtype=float)
    if np.unique(x).size <= max_levels:
        return [float(v) for v in x]
    edges = np.quantile(x, np.linspace(0.0, 1.0, max_levels + 1))
    bins = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, max_levels - 1)
    medians = {b: float(np.median(x[bins == b])) for b in np.unique(bins)}
    return [medians[b] for b in bins]


def _num(value) -> float:
    return math.nan if value is None else float(value)


def _gain_text(value) -> object:
    return json.dumps(list(value)) if isinstance(value, tuple) else value


def summary_rows(records: list[dict], tolerance: float) -> list[dict]:
    """One flat row per record (see the module docstring); all rows share one schema."""
    perturbed = sorted({k for r in records for k in r["config"]["perturbation"]})
    gained = sorted({k for r in records for k in r["config"]["gains"]})
    extra = _extra_metrics(records)
    rows = []
    for record in records:
        cfg, m = record["config"], record["metrics"]
        run = RunConfig.from_dict(cfg)
        gains = ControllerGains(**dict(run.gains))
        row = {"key": record["key"], "controller": cfg["controller"], "engine": cfg["engine"],
               "seed": cfg["seed"], "noise_std": cfg["noise_std"], "duration": cfg["duration"],
               "dt": cfg["dt"], "t_from": cfg["t_from"], "perturb_size": run.perturbation_size}
        row.update({f"perturb_{k}": float(cfg["perturbation"].get(k, 0.0)) for k in perturbed})
        row.update({f"gain_{k}": _gain_text(getattr(gains, k)) for k in gained})
        err = _num(m.get("max_abs_e"))
        row["outcome"] = record["outcome"]
        row["success"] = bool(record["outcome"] == "ok" and err <= tolerance)
        row.update({name: _num(m.get(name)) for name in ROW_METRICS})
        row.update({name: _num(m.get(name)) for name in extra})
        div = record.get("divergence") or {}
        row["divergence_t"] = _num(div.get("t"))
        row["divergence_variable"] = div.get("variable") or ""
        row["failure"] = record.get("failure") or ""
        rows.append(row)
    for column, level in LEVELS.items():
        for row, value in zip(rows, levels([r[column] for r in rows]), strict=True):
            row[level] = value
    return rows


def _extra_metrics(records: list[dict]) -> list[str]:
    """The numeric metrics some run has beyond :data:`ROW_METRICS` (a run with thrusters:
    ``unmet_share``, ``rms_unmet_X``..., ``max_abs_thrust``), sorted: a column each,
    NaN in the rows of the runs without it."""
    names: dict[str, bool] = {}
    for record in records:
        for name, value in (record.get("metrics") or {}).items():
            if name in ROW_METRICS or name == "t_from":
                continue
            number = value is None or (isinstance(value, (int, float))
                                       and not isinstance(value, bool))
            names[name] = names.get(name, True) and number
    return sorted(name for name, number in names.items() if number)


def aggregate(rows: list[dict], by: tuple[str, ...]) -> list[dict]:
    """Success rate and error quantiles per group of ``by`` columns, sorted by group."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for row in rows:
        groups[tuple(row[k] for k in by)].append(row)
    out = []
    for group in sorted(groups):
        members = groups[group]
        errors = [r["max_abs_e"] for r in members if r["outcome"] == "ok"]
        entry = dict(zip(by, group, strict=True))
        entry.update(n=len(members), successes=sum(r["success"] for r in members),
                     diverged=sum(r["outcome"] == "diverged" for r in members),
                     failed=sum(r["outcome"] == "failed" for r in members))
        entry["success_rate"] = entry["successes"] / entry["n"]
        entry["median_max_abs_e"] = statistics.median(errors) if errors else math.nan
        out.append(entry)
    return out


def write_table(rows: list[dict], stem) -> list:
    """Write ``rows`` to ``<stem>.csv`` and ``<stem>.parquet`` (each whole or not at all)."""
    import pyarrow as pa
    import pyarrow.csv as pa_csv
    import pyarrow.parquet as pq

    table = pa.Table.from_pylist(rows)
    stem, paths = Path(stem), []
    for suffix, write in ((".csv", pa_csv.write_csv), (".parquet", pq.write_table)):
        path = stem.with_suffix(suffix)
        with atomic_path(path) as tmp:
            write(table, str(tmp))
        paths.append(path)
    return paths


def variant(row: dict) -> str:
    """The controller and the gains the sweep varies, e.g. ``fsmc switching=sat``."""
    gains = sorted(k for k in row if k.startswith("gain_"))
    return " ".join([row["controller"], *(f"{k[5:]}={row[k]}" for k in gains)])


def _by_level(rows: list[dict]) -> dict[float, list[dict]]:
    out: dict[float, list[dict]] = defaultdict(list)
    for r in rows:
        out[r["noise_level"]].append(r)
    return dict(sorted(out.items()))


def _median_error(rows: list[dict]) -> float:
    errors = [r["max_abs_e"] for r in rows if r["outcome"] == "ok"]
    return statistics.median(errors) if errors else math.nan


def _level_text(level: float, rows: list[dict]) -> str:
    return (f"{sum(r['success'] for r in rows)}/{len(rows)} at {level:g} N "
            f"({_median_error(rows):.3g} m)")


def _growing(rows: list[dict]) -> int:
    """Runs whose largest error in the window is the final one (still growing)."""
    n = 0
    for r in rows:
        final = max(abs(r["final_e_x"]), abs(r["final_e_y"]))
        n += r["outcome"] == "ok" and math.isclose(final, r["max_abs_e"], rel_tol=1e-9)
    return n


def _dither(name: str, mine: list[dict], groups: dict[str, list[dict]]) -> list[str]:
    levels_ = _by_level(mine)
    low, high = next(iter(levels_)), next(reversed(levels_))
    low_rows = levels_[low]
    errors = [r["max_abs_e"] for r in low_rows if r["outcome"] == "ok"]
    lines = [f"Success rises with sigma for {name}: "
             f"{_level_text(low, low_rows)} against {_level_text(high, levels_[high])}."]
    if not name.startswith("fsmc") or "switching=sat" in name or not errors:
        lines.append("A larger disturbance does not make a law better: look at its error at "
                     "small sigma (drift, or a limit cycle that the disturbance breaks up).")
        return lines
    lines.append(
        f"At {low:g} N the error is not the disturbance's: it is "
        f"{min(errors):.3g}-{max(errors):.3g} m for every seed, and in "
        f"{_growing(low_rows)} of {len(low_rows)} runs the largest error of the window is "
        "the last one (still growing). FSMC's surface e_dot + alpha D^1.5 e has no "
        "restoring term at low frequency, so the small steady bias of the per-step sign(s) "
        "switching drifts the error out of the tolerance; a large disturbance randomises "
        "the switching (dither), the bias averages out and the error stays at the level "
        "of the same law without switching.")
    sat = groups.get(name.replace("switching=sign", "switching=sat"))
    if sat and sat is not mine:
        lines.append("The same law with a boundary layer (switching=sat) in this sweep: "
                     + ", ".join(_level_text(lv, rs) for lv, rs in _by_level(sat).items())
                     + ".")
    else:
        lines.append("To check: rerun with --gain switching=sign,sat (a boundary layer "
                     "removes the switching, and with it the drift at small sigma).")
    return lines


def notes(rows: list[dict], tolerance: float) -> list[str]:
    """What the success rates say, as Markdown lines (``notes.md``): the success rule and
    window, success per disturbance level for each controller and varied gain, and why
    success rises with sigma where it does."""
    if not rows:
        return []
    t_from = ", ".join(f"{t:g}" for t in sorted({r["t_from"] for r in rows}))
    duration = ", ".join(f"{d:g}" for d in sorted({r["duration"] for r in rows}))
    lines = ["# Sweep notes", "",
             f"A run succeeds when it does not diverge and max(|e_x|, |e_y|) <= {tolerance:g} m "
             f"over the metric window t >= {t_from} s of a {duration} s run.", "",
             "Success by disturbance sigma (successes/runs at sigma, median "
             "max(|e_x|, |e_y|) in the window of the runs that did not diverge):", ""]
    groups: dict[str, list[dict]] = defaultdict(list)
    for r in rows:
        groups[variant(r)].append(r)
    groups = dict(sorted(groups.items()))
    for name, mine in groups.items():
        lines.append(f"- {name}: " + ", ".join(_level_text(lv, rs)
                                               for lv, rs in _by_level(mine).items()))
    for name, mine in groups.items():
        rates = [sum(r["success"] for r in rs) / len(rs) for rs in _by_level(mine).values()]
        if len(rates) > 1 and rates[-1] > rates[0]:
            lines += ["", *_dither(name, mine, groups)]
    return lines


def write_summary(records: list[dict], out, tolerance: float, *,
                  figures: bool = True) -> list[Path]:
    """Write ``summary``, ``success_by_noise`` and ``success_by_param_error`` tables
    (CSV and Parquet) and ``notes.md`` (:func:`notes`) into ``out`` and, if
    ``figures``, the PNGs into ``out/figures``."""
    out = Path(out)
    rows = summary_rows(records, tolerance)
    paths = write_table(rows, out / "summary")
    note_path = out / NOTES_FILE
    with atomic_path(note_path) as tmp:
        Path(tmp).write_text("\n".join(notes(rows, tolerance)) + "\n", encoding="utf-8")
    paths.append(note_path)
    paths += write_table(aggregate(rows, ("controller", "noise_level")),
                         out / "success_by_noise")
    paths += write_table(aggregate(rows, ("controller", "perturb_level")),
                         out / "success_by_param_error")
    if figures:
        paths += write_figures(rows, out / "figures", tolerance)
    return paths

