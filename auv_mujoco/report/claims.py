"""The claims audit: each claim of the paper, the measurement that tests it, a verdict.

Verdicts are computed here from the study's metrics and trajectories against the named
thresholds of :class:`AuditThresholds`; none is written by hand. A claim whose runs are
missing from the study gets the verdict "not measured".
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from auv_mujoco.metrics import deviation, rms_error_norm
from auv_mujoco.report.quantities import overshoot_undershoot
from auv_mujoco.study import Study

__all__ = ["CLAIMS", "AuditThresholds", "Verdict", "audit", "register_claim"]

HOLDS = "holds"
CONDITIONAL = "holds only under stated conditions"
FAILS = "does not hold"
NOT_MEASURED = "not measured"


@dataclasses.dataclass(frozen=True)
class AuditThresholds:
    """What "robust", "chattering-free" and "lower" mean in the audit.

    ``robust_deviation_m`` [m]: a law is robust to a disturbance when the (x, y) path
    under it stays within this distance of the same run without disturbance (sigma = 0).
    ``chatter_rms_max_N`` [N]: a control is chattering-free when, after the start-up
    transient, the RMS amplitude of its (X, Y) part above 5 Hz is at most this (the
    default is 1 % of the paper's switching gain K_s = 1000 N).
    """

    robust_deviation_m: float = 0.01
    chatter_rms_max_N: float = 10.0


@dataclasses.dataclass(frozen=True)
class Verdict:
    """One audited claim: its text and source, the measurement, the verdict and why."""

    claim: str
    source: str
    measurement: str
    verdict: str
    reason: str


ClaimCheck = Callable[[Study, AuditThresholds], Verdict]
CLAIMS: dict[str, ClaimCheck] = {}


def register_claim(name: str):
    def deco(fn: ClaimCheck) -> ClaimCheck:
        CLAIMS[name] = fn
        return fn

    return deco


def audit(study: Study, thresholds: AuditThresholds | None = None) -> list[Verdict]:
    """Every registered claim's verdict, in registration order."""
    thresholds = thresholds or AuditThresholds()
    return [check(study, thresholds) for check in CLAIMS.values()]


def _noise_deviations(study: Study, controller: str) -> dict[str, tuple[float, float]] | None:
    """``{"paper": (sigma, dev), "noise": (sigma, dev)}``: the planar deviation [m] from
    the sigma = 0 run at the paper's sigma and at the noise run's sigma."""
    engine = study.first_engine("noise-free")
    clean = study.get("noise-free", engine, controller)
    if clean is None:
        return None
    out = {}
    for role in ("paper", "noise"):
        run = study.get(role, engine, controller)
        if run is not None:
            out[role] = (run.metadata["scenario"]["noise_std"], deviation(run, clean)["xy"])
    return out if len(out) == 2 else None


_ROLE_TEXT = {"paper": "the paper's sigma", "noise-free": "sigma = 0",
              "noise": "the noise run's sigma", "boundary-layer": "a boundary layer"}


def _missing(study: Study, needed: str | tuple[str, ...], roles=("paper",)) -> str:
    """Why a claim is not measured: the runs it needs that this study lacks, and the
    laws it ran."""
    needed = (needed,) if isinstance(needed, str) else needed
    names = {"fsmc": "FSMC"}
    lacks = []
    for c in needed:
        missing = [_ROLE_TEXT[r] for r in roles if c not in study.controllers(r)]
        if missing:
            lacks.append(f"{names.get(c, c)} runs at " + ", ".join(missing))
    ran = ", ".join(dict.fromkeys(s.controller for s in study.specs)) or "none"
    if not lacks:  # every law ran, but not on one engine together
        return (f"needs {' and '.join(names.get(c, c) for c in needed)} runs on the same "
                f"engine; this study ran: {ran}")
    return f"needs {'; '.join(lacks)}, which this study does not have (it ran: {ran})"


def _robustness(study: Study, th: AuditThresholds, controller: str, claim: str,
                source: str) -> Verdict:
    devs = _noise_deviations(study, controller)
    measurement = (f"largest (x, y) distance between the {controller} run under E(t) and the "
                   f"same run with sigma = 0 (tolerance {th.robust_deviation_m:g} m)")
    if devs is None:
        return Verdict(claim, source, measurement, NOT_MEASURED,
                       _missing(study, controller, ("noise-free", "paper", "noise")))
    (s_p, d_p), (s_n, d_n) = devs["paper"], devs["noise"]
    text = f"{d_p:.3g} m at sigma = {s_p:g} N; {d_n:.3g} m at sigma = {s_n:g} N"
    tol = th.robust_deviation_m
    if d_p <= tol and d_n <= tol:
        return Verdict(claim, source, measurement, HOLDS, f"{text}: both within tolerance")
    if d_p <= tol:
        return Verdict(claim, source, measurement, CONDITIONAL,
                       f"{text}: within tolerance only for sigma <= {s_p:g} N")
    return Verdict(claim, source, measurement, FAILS, f"{text}: outside tolerance")


@register_claim("fsmc_robust")
def fsmc_robust(study: Study, th: AuditThresholds) -> Verdict:
    return _robustness(study, th, "fsmc", "FSMC is robust to the external disturbance",
                       "Abstract; Sections 1 and 3")


@register_claim("hybrid_no_chattering")
def hybrid_no_chattering(study: Study, th: AuditThresholds) -> Verdict:
    claim, source = "The hybrid law eliminates chattering", "Abstract; Section 6 (Fig. 3); §7"
    measurement = (f"RMS amplitude of the (X, Y) control above 5 Hz after the start-up "
                   f"transient (steady HF RMS tau), chattering-free when <= "
                   f"{th.chatter_rms_max_N:g} N")
    engine = study.first_engine()
    hyb, fsmc = (study.steady_of("paper", engine, c) for c in ("hybrid", "fsmc"))
    if hyb is None:
        return Verdict(claim, source, measurement, NOT_MEASURED, _missing(study, "hybrid"))
    g = study.get("paper", engine, "hybrid").metadata.get("gains", {})
    text = (f"hybrid ({g.get('switching', '?')}(s), K_s = {g.get('K_s', '?')} N, {engine}) "
            f"{hyb['hf_rms_tau']:.3g} N")
    if fsmc is not None:
        text += f" vs FSMC {fsmc['hf_rms_tau']:.3g} N"
    if hyb["hf_rms_tau"] <= th.chatter_rms_max_N:
        return Verdict(claim, source, measurement, HOLDS, text)
    sat_engine = study.first_engine("boundary-layer")
    sat = study.steady_of("boundary-layer", sat_engine, "hybrid")
    if sat is not None:
        sat_run = study.get("boundary-layer", sat_engine, "hybrid")
        phi = sat_run.metadata["gains"]["boundary_layer"]
        text += (f"; hybrid with sat(s/phi), phi = {phi:g} m/s ({sat_engine}): "
                 f"{sat['hf_rms_tau']:.3g} N")
        if sat["hf_rms_tau"] <= th.chatter_rms_max_N:
            return Verdict(claim, source, measurement, CONDITIONAL,
                           text + ": only with a boundary layer instead of sign(s)")
    return Verdict(claim, source, measurement, FAILS, text)


def _lower(hybrid: float, fsmc: float) -> bool:
    return hybrid < fsmc or hybrid == fsmc == 0.0


@register_claim("hybrid_lower_overshoot")
def hybrid_lower_overshoot(study: Study, th: AuditThresholds) -> Verdict:
    claim = "The hybrid law lowers the maximum overshoot and undershoot in x and y"
    source = "Section 6 (Fig. 5); §7"
    measurement = ("overshoot max(0, -min e) and undershoot max(0, max e), e = eta_d - eta, "
                   "hybrid against FSMC on every engine")
    checked, failed = 0, []
    for engine in study.engines():
        h, f = (study.metrics_of("paper", engine, c) for c in ("hybrid", "fsmc"))
        if h is None or f is None:
            continue
        oh, of = overshoot_undershoot(h), overshoot_undershoot(f)
        for key in oh:
            checked += 1
            if not _lower(oh[key], of[key]):
                failed.append(f"{key[1]} {key[0]} on {engine}: {oh[key]:.3g} vs {of[key]:.3g} m")
    if not checked:
        return Verdict(claim, source, measurement, NOT_MEASURED,
                       _missing(study, ("fsmc", "hybrid")))
    if not failed:
        return Verdict(claim, source, measurement, HOLDS,
                       f"all {checked} comparisons lower for the hybrid")
    verdict = FAILS if len(failed) == checked else CONDITIONAL
    return Verdict(claim, source, measurement, verdict,
                   f"{checked - len(failed)} of {checked} lower; not lower: " + "; ".join(failed))


@register_claim("hybrid_suppresses_noise")
def hybrid_suppresses_noise(study: Study, th: AuditThresholds) -> Verdict:
    return _robustness(study, th, "hybrid", "The proposed (hybrid) law suppresses the noise",
                       "Section 6.1 (Fig. 7)")


@register_claim("hybrid_best")
def hybrid_best(study: Study, th: AuditThresholds) -> Verdict:
    claim = "The proposed law performs best (tracks better than FSMC)"
    source = "Abstract; §7"
    measurement = "RMS of the planar tracking error |e|, hybrid against FSMC (and PD) per engine"
    parts, wins, total = [], 0, 0
    for engine in study.engines():
        m = {c: study.metrics_of("paper", engine, c) for c in ("hybrid", "fsmc", "pd")}
        if m["hybrid"] is None or m["fsmc"] is None:
            continue
        rms = {c: rms_error_norm(v) for c, v in m.items() if v is not None}
        total += 1
        wins += rms["hybrid"] < rms["fsmc"]
        parts.append(f"{engine}: " + ", ".join(f"{c} {v:.3g} m" for c, v in rms.items()))
    if not total:
        return Verdict(claim, source, measurement, NOT_MEASURED,
                       _missing(study, ("fsmc", "hybrid")))
    verdict = HOLDS if wins == total else CONDITIONAL if wins else FAILS
    return Verdict(claim, source, measurement, verdict, "; ".join(parts))
