"""The scenario and the readings of the paper a study used, read from its runs' metadata."""

from __future__ import annotations

from auv_mujoco.report.tables import Table, fmt
from auv_mujoco.study import Study

__all__ = ["readings_table", "scenario_table"]


def _first_metadata(study: Study, role: str = "paper") -> dict:
    for spec, result in study:
        if spec.role == role:
            return result.metadata
    return study.results[0].metadata if study.results else {}


def scenario_table(study: Study) -> Table:
    meta = _first_metadata(study)
    sc = meta.get("scenario", {})
    rows = [
        ("reference", f"{sc.get('reference')}: x_d = 8 sin(0.01 t), y_d = 10 sin(0.01 t) "
                      "(period 628 s)" if sc.get("reference") == "paper"
         else str(sc.get("reference"))),
        ("duration [s]", fmt(sc.get("duration"))),
        ("step dt [s]", fmt(sc.get("dt")) + " (control = physics step, zero-order hold)"),
        ("disturbance sigma [N, N, N m]", fmt(sc.get("noise_std"))),
        ("seed", str(sc.get("seed"))),
        ("initial state", f"eta0 = {sc.get('eta0')}, nu0 = {sc.get('nu0')}"),
        ("plant perturbation", str(sc.get("plant_perturbation") or "none")),
        ("engines", ", ".join(study.engines()) or "none"),
        ("controllers", ", ".join(study.controllers()) or "none"),
    ]
    noise = [s.noise_std for s in study.specs if s.role == "noise"]
    if noise:
        laws = " and ".join({"fsmc": "FSMC"}.get(c, c) for c in study.controllers("noise"))
        rows.append(("noise run sigma [N]", fmt(noise[0]) + f" ({laws}, plus sigma = 0)"))
    versions = meta.get("versions", {})
    rows.append(("versions", ", ".join(f"{k} {v}" for k, v in sorted(versions.items()))))
    return Table("Scenario (the paper's Section 6)", ("setting", "value"), tuple(rows))


def readings_table(study: Study) -> Table:
    g = _first_metadata(study).get("gains", {})
    rows = (
        ("E(t), Eq. 33", "body-frame forces/moment, i.i.d. N(0, sigma^2), drawn once per step "
                         "from a seeded generator and held; same sequence on every engine"),
        ("C(nu), D(nu), Eqs. 3-4", "C is the added-mass Coriolis matrix (no work); D is "
                                   "damping (the paper's 'restoring force' / R label typos)"),
        ("GL operator, Eqs. 30-31", "w_j = (-1)^j binom(mu, j) by recursion, lower terminal 0, "
                                    "memory window " + str(g.get("memory_window") or "full")),
        ("sliding surface, Eq. 11", f"s = e_dot + alpha D^mu e, alpha = {fmt(g.get('alpha'))}, "
                                    f"mu = {fmt(g.get('mu'))}, type {g.get('surface')}"),
        ("equivalent control, Eq. 13", f"{g.get('equivalent')} ('discrete' makes "
                                       "s_(n+1) = s_n; 'paper' is Eq. 13 as printed)"),
        ("switching term", f"{g.get('switching')}(s), K_s = {g.get('K_s')} N, earth frame "
                           f"(boundary layer {fmt(g.get('boundary_layer'))} m/s when sat)"),
        ("hybrid term, Eqs. 22-23", f"u = u_FSMC {g.get('hybrid_sign')} u_h, u_h = K1 e + K2 "
                                    f"e_dot + K3 sign(e)|e|^(1/2), K1 = {g.get('K1')}, "
                                    f"K2 = {g.get('K2')}, K3 = {g.get('K3')}"),
        ("yaw", f"{g.get('yaw')} (psi is not tracked by the 2x2 laws)"),
        ("saturation", str(g.get("saturation") or "none")),
        ("overshoot / undershoot", "overshoot = max(0, -min_t e_i), undershoot = "
                                   "max(0, max_t e_i), e = eta_d - eta"),
    )
    return Table("Readings of the paper used (docs/readings.md)", ("item", "reading"), rows)
