"""What a study found: its Pareto set, the baselines, and the verdict on the paper's gains.

- :func:`front` is Optuna's ``study.best_trials`` (its non-dominated complete trials),
  as rows of gains and objectives, sorted by tracking error;
- :func:`baselines` measures the four baselines of the study (FSMC, the hybrid with the
  paper's ``sign``, the hybrid with a boundary layer ``sat(s / 1 m/s)``, PD), all at the
  paper's gains, on the study's scenarios and objectives;
- :func:`verdict` decides whether the paper's point (the family's baseline) is
  dominated by a trial and by how much: ``factor = max_trial min_i paper_i / trial_i``,
  the largest factor by which one trial beats the paper's gains on *every* objective at
  once (> 1: dominated; < 1: not, the paper's point is within 1 / factor of the front);
- :func:`best_chattering_free` is the front's hybrid with the lowest tracking error
  among those whose chattering is at most ``chatter_rms_max_N`` (10 N: the report's
  chattering-free bound).
"""

from __future__ import annotations

import math

from auv_mujoco.report.claims import AuditThresholds
from auv_mujoco.tune.space import FAMILIES, PARAMETERS
from auv_mujoco.tune.spec import TuneSpec
from auv_mujoco.tune.storage import FAILURE_ATTR
from auv_mujoco.tune.trial import evaluate, failure_reason

__all__ = ["BASELINES", "PAPER_BASELINE", "baselines", "best_chattering_free", "front",
           "trial_rows", "verdict"]

BASELINES = {  # label -> (controller, options beside the paper's gains)
    "FSMC": ("fsmc", {}),
    "hybrid (paper's sign)": ("hybrid", {}),
    "hybrid, boundary layer": ("hybrid", {"switching": "sat", "boundary_layer": 1.0}),
    "PD": ("pd", {}),
}
PAPER_BASELINE = {"fsmc": "FSMC", "hybrid": "hybrid (paper's sign)", "pd": "PD"}
CHATTER_FREE_N = AuditThresholds().chatter_rms_max_N


def _row(trial, spec: TuneSpec) -> dict:
    result = trial.user_attrs.get("result") or {}
    gains = result.get("gains", trial.params)
    row = {"trial": trial.number, "state": trial.state.name.lower(),
           "failure": trial.user_attrs.get(FAILURE_ATTR, "")}
    for name in FAMILIES[spec.family]:
        value = gains.get(name, math.nan if not PARAMETERS[name].is_choice else "")
        row[name] = value
    for name in spec.objectives:
        row[name] = float(result.get("objectives", {}).get(name, math.nan))
    row["sim_s"] = float(result.get("sim_s", math.nan))
    return row


def trial_rows(study, spec: TuneSpec) -> list[dict]:
    """Every finished trial (complete, or failed with its reason), by number."""
    keep = [t for t in study.get_trials(deepcopy=False)
            if t.state.name == "COMPLETE" or FAILURE_ATTR in t.user_attrs]
    return [_row(t, spec) for t in sorted(keep, key=lambda t: t.number)]


def front(study, spec: TuneSpec) -> list[dict]:
    """The Pareto set (Optuna's ``best_trials``) as rows, by tracking error."""
    if not any(t.state.name == "COMPLETE" for t in study.get_trials(deepcopy=False)):
        return []
    rows = [_row(t, spec) for t in study.best_trials]
    first = spec.objectives[0]
    return sorted(rows, key=lambda r: (r[first], r["trial"]))


def baselines(spec: TuneSpec) -> dict[str, dict]:
    """Label -> objectives (or ``{"failure": reason}``) of the four baselines."""
    options = {k: v for k, v in spec.fixed if k not in PARAMETERS}
    out = {}
    for label, (controller, extra) in BASELINES.items():
        values = {n: PARAMETERS[n].paper for n in FAMILIES[controller]
                  if PARAMETERS[n].paper is not None}
        values.update(options, **extra)
        try:
            # the tuned family's fixed options, where they act on this baseline's law
            out[label] = evaluate(spec, values, controller=controller, drop_inactive=True)[0]
        except Exception as exc:  # a baseline that fails is reported, not fatal
            out[label] = {"failure": failure_reason(exc)}
    return out


def verdict(paper: dict, rows: list[dict], names) -> dict:
    """Is ``paper`` (objectives) dominated by a row of ``rows``, and by how much."""
    if "failure" in paper or not rows:
        return {"dominated": None, "factor": math.nan, "trial": None, "ratios": {}}
    best, best_factor = None, -math.inf
    for row in rows:
        ratios = [paper[n] / max(row[n], 1e-300) for n in names]
        factor = min(ratios)
        if factor > best_factor:
            best, best_factor = row, factor
    dominated = all(best[n] <= paper[n] for n in names) and any(best[n] < paper[n]
                                                                for n in names)
    return {"dominated": dominated, "factor": best_factor, "trial": best["trial"],
            "ratios": {n: paper[n] / max(best[n], 1e-300) for n in names}}


def verdict_text(v: dict, names, units) -> str:
    if v["dominated"] is None:
        return "no verdict: the study has no complete trial (or the paper's run failed)"
    ratios = ", ".join(f"{n} {_times(v['ratios'][n])}" for n in names)
    if v["dominated"]:
        return (f"dominated: trial {v['trial']} is better on every objective, by at least "
                f"x{v['factor']:.3g} ({ratios} lower than the paper's gains)")
    return (f"not dominated: no trial is at least as good on every objective; the closest "
            f"(trial {v['trial']}) is worse by x{1 / v['factor']:.3g} on its weakest "
            f"objective ({ratios})")


def _times(ratio: float) -> str:
    return f"x{ratio:.3g}" if ratio >= 1 else f"x{ratio:.3g} (worse)"


def best_chattering_free(rows: list[dict], spec: TuneSpec,
                         limit: float = CHATTER_FREE_N) -> dict | None:
    """The front's hybrid with the lowest tracking among chattering <= ``limit`` [N]."""
    if spec.family != "hybrid" or "chattering" not in spec.objectives:
        return None
    free = [r for r in rows if r["chattering"] <= limit]
    key = "tracking" if "tracking" in spec.objectives else spec.objectives[0]
    return min(free, key=lambda r: (r[key], r["trial"])) if free else None


def gains_of(row: dict, spec: TuneSpec) -> dict:
    """The gains a row ran (searched and fixed), for re-running it."""
    values = {n: row[n] for n in FAMILIES[spec.family]
              if not (isinstance(row[n], float) and math.isnan(row[n])) and row[n] != ""}
    values.update(dict(spec.fixed))
    return values
