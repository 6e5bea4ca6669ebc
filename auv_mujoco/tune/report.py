"""The study's outputs in its directory, each file written whole or not at all.

``pareto.csv`` / ``pareto.parquet`` (the Pareto set: trial, gains, objectives),
``trials.csv`` / ``trials.parquet`` (every finished trial, a failed one with its
reason), ``figures/front.png`` and ``figures/hypervolume.png``, ``report.md`` and a
self-contained ``report.html`` whose section "Which gains?" carries the computed
verdict on the paper's gains and the best chattering-free hybrid re-run on MuJoCo, and
``summary.json`` (the same figures as data).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

from auv_mujoco.io import atomic_path, write_json, write_text
from auv_mujoco.report.document import Figure, Heading, Text, to_markdown
from auv_mujoco.report.html import to_html
from auv_mujoco.report.tables import Table, fmt
from auv_mujoco.tune.objectives import UNITS
from auv_mujoco.tune.results import (
    CHATTER_FREE_N,
    PAPER_BASELINE,
    baselines,
    best_chattering_free,
    front,
    gains_of,
    trial_rows,
    verdict,
    verdict_text,
)
from auv_mujoco.tune.space import FAMILIES
from auv_mujoco.tune.spec import TuneSpec
from auv_mujoco.tune.trial import evaluate, failure_reason

__all__ = ["write_outputs", "write_table"]


def write_table(rows: list[dict], columns: list[str], stem: Path) -> None:
    """``stem.csv`` and ``stem.parquet`` with ``columns`` (one schema, even if empty)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    with atomic_path(stem.with_suffix(".csv")) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(rows)
    arrays = {}
    for c in columns:
        values = [r.get(c) for r in rows]
        text = any(isinstance(v, str) for v in values) or c in ("state", "failure")
        arrays[c] = pa.array([("" if v is None else str(v)) if text else v for v in values],
                             type=pa.string() if text else None)
    with atomic_path(stem.with_suffix(".parquet")) as tmp:
        pq.write_table(pa.table(arrays) if rows else pa.table(
            {c: pa.array([], pa.string()) for c in columns}), tmp)


def _confirm(spec: TuneSpec, row: dict | None) -> dict | None:
    """The best chattering-free hybrid re-run on MuJoCo (objectives on both engines)."""
    if row is None or not spec.confirm or spec.engine == "mujoco":
        return None
    try:
        mujoco = evaluate(spec, gains_of(row, spec), engine="mujoco")[0]
    except Exception as exc:
        return {"trial": row["trial"], "failure": failure_reason(exc)}
    return {"trial": row["trial"], spec.engine: {n: row[n] for n in spec.objectives},
            "mujoco": {n: mujoco[n] for n in spec.objectives}}


def _objective_table(title: str, entries: list[tuple[str, dict]], names) -> Table:
    header = ("", *(f"{n} [{UNITS[n]}]" for n in names))
    rows = tuple((label, *(("failed" if "failure" in v else fmt(v[n])) for n in names))
                 for label, v in entries)
    return Table(title, header, rows)


def _blocks(spec, summary, rows, base, chosen, confirm, figures):
    names = spec.objectives
    params = list(FAMILIES[spec.family])
    blocks = [Heading(f"Tuning study {spec.study_name!r} ({spec.family})", 1),
              Text(f"{summary['finished']} finished trials ({summary['failed']} failed), "
                   f"{len(rows)} in the Pareto set; sampler {spec.sampler} seed {spec.seed}; "
                   f"{len(spec.scenarios())} scenario(s) per trial ({spec.aggregate}), "
                   f"{spec.duration:g} s at dt {spec.dt:g} s on {spec.engine}, objectives "
                   f"after t = {spec.window_from:g} s. Search space: "
                   + "; ".join(spec.space.describe()) + "."),
              Heading("Which gains?", 2),
              Text(f"Paper's gains ({PAPER_BASELINE[spec.family]}): {summary['verdict_text']}."),
              _objective_table("Baselines at the paper's gains", list(base.items()), names)]
    if chosen is not None:
        gains = ", ".join(f"{k}={fmt(v) if isinstance(v, float) else v}"
                          for k, v in gains_of(chosen, spec).items())
        blocks.append(Text(f"Best chattering-free hybrid (chattering <= {CHATTER_FREE_N:g} N, "
                           f"lowest tracking): trial {chosen['trial']}: {gains}."))
        if confirm is not None and "failure" not in confirm:
            blocks.append(_objective_table(
                f"Trial {chosen['trial']} on both engines",
                [(spec.engine, confirm[spec.engine]), ("mujoco", confirm["mujoco"])], names))
        elif confirm is not None:
            blocks.append(Text(f"Its MuJoCo re-run failed: {confirm['failure']}."))
    header = ("trial", *params, *(f"{n} [{UNITS[n]}]" for n in names))
    table_rows = tuple((str(r["trial"]), *(fmt(r[p]) if isinstance(r[p], float) else str(r[p])
                                           for p in params), *(fmt(r[n]) for n in names))
                       for r in rows[:40])
    blocks.append(Table("Pareto set (first 40 by the first objective; all in pareto.csv)",
                        header, table_rows))
    blocks += [Figure(p, c) for p, c in figures]
    return blocks


def write_outputs(study, spec: TuneSpec, out: Path | None = None) -> dict:
    """Write every output of the study into ``out`` (default ``spec.out``); returns the
    summary (also ``summary.json``)."""
    from auv_mujoco.tune.figures import write_figures

    out = Path(out or spec.out)
    out.mkdir(parents=True, exist_ok=True)
    trials, rows = trial_rows(study, spec), front(study, spec)
    params = list(FAMILIES[spec.family])
    names = list(spec.objectives)
    write_table(rows, ["trial", *params, *names], out / "pareto")
    write_table(trials, ["trial", "state", "failure", *params, *names, "sim_s"], out / "trials")
    base = baselines(spec)
    paper = base[PAPER_BASELINE[spec.family]]
    v = verdict(paper, rows, names)
    chosen = best_chattering_free(rows, spec)
    confirm = _confirm(spec, chosen)
    paths = write_figures(study, trials, rows, base, names, PAPER_BASELINE[spec.family],
                          out / "figures")
    captions = {"front.png": "Pareto front, paper's gains (star) and the baselines",
                "hypervolume.png": "Hypervolume of the front over trials"}
    figures = [(p, captions[p.name]) for p in paths]
    summary = {"study": spec.study_name, "storage": spec.storage_shown, "family": spec.family,
               "finished": len(trials), "failed": sum(r["state"] == "fail" for r in trials),
               "front_size": len(rows), "objectives": names, "baselines": base,
               "paper": PAPER_BASELINE[spec.family], "verdict": v,
               "verdict_text": verdict_text(v, names, UNITS),
               "chattering_free": chosen, "mujoco_confirmation": confirm,
               "spec": spec.to_dict()}
    blocks = _blocks(spec, summary, rows, base, chosen, confirm, figures)
    write_text(out / "report.md", to_markdown(blocks, out))
    write_text(out / "report.html", to_html(blocks, out, f"Tuning study {spec.study_name}"))
    write_json(out / "summary.json", _json_ready(summary))
    return summary


def _json_ready(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    return value
