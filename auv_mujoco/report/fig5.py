"""Why our Fig. 5 numbers differ from the paper's, measured.

The paper (Section 6) reports overshoot and undershoot of the x and y errors under FSMC
and the hybrid, but defines neither word, nor the run length, the step or the time at
which they occur. This module puts numbers on what decides the comparison:

- where each extremum of ``e = eta_d - eta`` happens (a transient near t = 0, or the
  end of the run, which makes it drift that grows with the run length);
- the same runs under the other readings of the paper that docs/readings.md keeps as
  options: Eq. 13 as printed (``equivalent="paper"``) and a Caputo-type surface
  (``surface="caputo"``). These are re-run here on the analytic engine with the study's
  scenario, gains and seed, changing only that one option;
- the first control step, where the default equivalent control meets the reference's
  initial velocity with the vehicle at rest.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.report.quantities import PAPER_FIG5
from auv_mujoco.study import Study

__all__ = ["ALTERNATIVE_READINGS", "NAMES", "ORDER_OF_MAGNITUDE", "Fig5Reading", "cell",
           "explanation", "extremes", "fig5_readings", "rerun", "same_order"]

PAPER_CONTROLLERS = ("fsmc", "hybrid")
# label -> the one gains option it changes (docs/readings.md, Eqs. 11-13)
ALTERNATIVE_READINGS: dict[str, tuple[str, str]] = {
    "Eq. 13 as printed": ("equivalent", "paper"),
    "Caputo-type surface": ("surface", "caputo"),
}
Key = tuple[str, str]


@dataclasses.dataclass(frozen=True)
class Fig5Reading:
    """One reading's overshoot/undershoot per controller, with the time of each.

    ``values[controller][(quantity, axis)] = (value [m], t [s] or None)``; ``tau0``:
    the first (X, Y) control [N] per controller; ``t_end`` [s] the run length;
    ``missing``: controller -> why no number (e.g. the run diverged).
    """

    label: str
    option: tuple[str, str] | None
    values: dict[str, dict[Key, tuple[float, float | None]]]
    tau0: dict[str, tuple[float, float]]
    t_end: float
    missing: dict[str, str] = dataclasses.field(default_factory=dict)


def extremes(result) -> dict[Key, tuple[float, float | None]]:
    """``(quantity, axis) -> (value, t)``: overshoot ``max(0, -min e)`` and undershoot
    ``max(0, max e)`` over the whole run (as :func:`overshoot_undershoot` reads
    metrics.json), and the time of the extremum (None where the value is 0)."""
    out = {}
    e = result.error
    for i, axis in enumerate("xy"):
        lo, hi = int(np.argmin(e[:, i])), int(np.argmax(e[:, i]))
        over, under = max(0.0, -float(e[lo, i])), max(0.0, float(e[hi, i]))
        out[("overshoot", axis)] = (over, float(result.t[lo]) if over > 0 else None)
        out[("undershoot", axis)] = (under, float(result.t[hi]) if under > 0 else None)
    return out


def _tuples(value):
    if isinstance(value, list):
        return tuple(_tuples(v) for v in value)
    return value


def rerun(result, **changes):
    """The run of ``result`` again on the analytic engine, from its metadata (scenario,
    nominal parameters, gains, seed), with the gains ``changes`` applied."""
    from auv_mujoco.controllers import ControllerGains
    from auv_mujoco.params import AUVParams
    from auv_mujoco.scenario import Scenario
    from auv_mujoco.simulate import simulate

    meta = result.metadata
    scenario = {k: _tuples(v) for k, v in meta["scenario"].items()
                if k in Scenario.field_names()}
    gains = ControllerGains(**{k: _tuples(v) for k, v in meta["gains"].items()})
    return simulate(meta["controller"], "analytic", params=AUVParams(**meta["params"]),
                    gains=gains.replace(**changes), **scenario)


def _base_runs(study: Study) -> dict[str, object]:
    """The paper-role FSMC / hybrid run per controller, analytic if run, else MuJoCo with
    Table 1 hydrodynamics (the same plant to 1e-7 m)."""
    out = {}
    for c in PAPER_CONTROLLERS:
        for engine in ("analytic", "mujoco"):
            r = study.get("paper", engine, c)
            if r is not None:
                out[c] = r
                break
    return out


def _reading(label, option, runs: dict, missing: dict | None = None) -> Fig5Reading:
    t_end = max((float(r.t[-1]) for r in runs.values()), default=math.nan)
    return Fig5Reading(label, option, {c: extremes(r) for c, r in runs.items()},
                       {c: (float(r.tau[0, 0]), float(r.tau[0, 1])) for c, r in runs.items()},
                       t_end, dict(missing or {}))


def fig5_readings(study: Study, *, alternatives: bool = True) -> list[Fig5Reading]:
    """The study's own reading first, then (``alternatives``) each reading of
    :data:`ALTERNATIVE_READINGS` the study does not already use, re-run per controller.
    A controller whose re-run fails (diverges, metadata incomplete) is in ``missing``."""
    base = _base_runs(study)
    if not base:
        return []
    gains = next(iter(base.values())).metadata.get("gains", {})
    own = f"this study (equivalent {gains.get('equivalent')!r}, surface {gains.get('surface')!r})"
    readings = [_reading(own, None, base)]
    if not alternatives:
        return readings
    for label, (field, value) in ALTERNATIVE_READINGS.items():
        if gains.get(field) == value:
            continue
        runs, missing = {}, {}
        for c, r in base.items():
            try:
                runs[c] = rerun(r, **{field: value})
            except Exception as exc:  # a diverging reading is a finding, not a crash
                missing[c] = f"{type(exc).__name__}: {str(exc)[:120]}"
        readings.append(_reading(f"{label} ({field}={value!r})", (field, value), runs,
                                 missing))
    return readings


# --- text -----------------------------------------------------------------------------
NAMES = {"fsmc": "FSMC", "hybrid": "hybrid"}
ORDER_OF_MAGNITUDE = 10.0  # "the paper's order": within this factor of its number


def _m(v: float) -> str:
    return f"{v:.3g} m"


def cell(value: float, t: float | None) -> str:
    """A table cell: the value [m] (4 significant digits) and when it happens."""
    return f"{value:.4g}" + ("" if t is None else f" (t = {t:.4g} s)")


def _is_end(t: float | None, t_end: float) -> bool:
    return t is not None and t >= t_end - 1e-9 * max(1.0, t_end)


def same_order(ours: float, paper: float) -> bool:
    """Both nonzero and within :data:`ORDER_OF_MAGNITUDE` of each other."""
    return ours > 0 and paper > 0 and 1 / ORDER_OF_MAGNITUDE <= ours / paper <= ORDER_OF_MAGNITUDE


def _comparison(r: Fig5Reading) -> str:
    close, far = [], []
    for c, v in r.values.items():
        col = PAPER_CONTROLLERS.index(c)
        for k in PAPER_FIG5:
            paper, ours = PAPER_FIG5[k][col], v[k][0]
            text = f"{NAMES[c]} {k[1]} {k[0]} {ours:.3g} vs {paper:.3g} m"
            (close if same_order(ours, paper) or ours == paper == 0 else far).append(text)
    parts = [f"within a factor of {ORDER_OF_MAGNITUDE:g} of the paper: "
             + ("; ".join(close) if close else "none")]
    if far:
        parts.append("not within it: " + "; ".join(far))
    parts += [f"{NAMES[c]} gives no result ({why})" for c, why in r.missing.items()]
    return ". ".join(parts)


def explanation(readings: list[Fig5Reading]) -> list[str]:
    """Paragraphs, each number computed from ``readings``, saying why ours differ from
    the paper: the definitions and the FSMC's drift first, then one per other reading."""
    if not readings:
        return []
    own = readings[0]
    first = ["Why ours differ: the paper defines neither overshoot nor undershoot and "
             "states no run length, step or time for them; we take the extrema of "
             f"e = eta_d - eta over the whole run ({own.t_end:g} s here): e > 0 is a lag "
             "behind the reference (undershoot), e < 0 a pass beyond it (overshoot)."]
    if "fsmc" in own.values:
        v = own.values["fsmc"]
        key = max(v, key=lambda k: v[k][0])
        value, t = v[key]
        text = f"Our FSMC's largest number is its {key[1]} {key[0]}, {_m(value)}"
        if t is not None:
            text += f" at t = {t:.4g} s"
        if _is_end(t, own.t_end):
            text += (", the last sample: the error is still growing, so the number grows "
                     "with the run length. It is drift, not a transient overshoot: the "
                     "surface e_dot + alpha D^mu e has no restoring term at low frequency")
        first.append(text + ".")
    for c, (X, Y) in own.tau0.items():
        first.append(f"The {NAMES[c]}'s first control is ({X:.4g}, {Y:.4g}) N: the "
                     "equivalent control meets the reference's initial velocity with the "
                     "vehicle at rest (the start-up spike of the control-signal figure).")
        break
    out = [" ".join(first)]
    for r in readings[1:]:
        tau = ", ".join(f"{NAMES[c]} ({X:.4g}, {Y:.4g}) N" for c, (X, Y) in r.tau0.items())
        out.append(f"Under {r.label}, re-run on the analytic engine with the same scenario, "
                   f"gains and seed (table below): {_comparison(r)}."
                   + (f" First control: {tau}." if tau else ""))
    return out
