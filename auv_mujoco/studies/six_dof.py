"""The plane released: the paper's planar laws on the 6-DOF vehicle, against the planar run.

The paper models the AUV in the horizontal plane (x, y, psi). Here the same controller
drives the vehicle free in six degrees of freedom (depth, roll and pitch held by the
attitude PD or by restoring alone, as the run's gains say) in three cases
(:data:`CASES`): the plane released with the thrust on the centre of gravity, a thrust
line 0.1 m below it, and a current. Each case is measured against the planar run of
the same controller and engine in the same water (:func:`measure`; for the current,
the planar vehicle in the same current, so what is measured is the 6-DOF vehicle's
difference, not the current's effect on the planar laws, which the report shows
beside it), and :func:`adequacy` turns the
measurements into a verdict on "the planar model is adequate for these controllers"
by the thresholds of :class:`AdequacyThresholds`. Everything here is computed from the
runs' ``metrics.json`` contents, so the numbers can be recomputed from the saved files.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence

from auv_mujoco.vehicles import FREE

__all__ = ["Adequacy", "AdequacyThresholds", "CASES", "Case", "REFERENCES", "SIX_DOF_CONTROLLERS",
           "adequacy", "case_of_role", "in_six_dof_study", "measure", "six_dof_rows",
           "tracking_change"]

SIX_DOF_CONTROLLERS = ("hybrid",)  # the default job's 6-DOF runs (FSMC on request)


@dataclasses.dataclass(frozen=True)
class Case:
    """One 6-DOF case: its study role, a short name, what it is, its simulate() options,
    and the role of the planar run it is measured against (``reference``, with the
    ``reference_options`` of that planar run: the same water)."""

    role: str
    name: str
    description: str
    options: tuple[tuple[str, object], ...] = ()
    reference: str = "paper"
    reference_options: tuple[tuple[str, object], ...] = ()

    def spec_options(self) -> tuple[tuple[str, object], ...]:
        """The RunSpec options of this case (the free vehicle, ``dof=6``, plus the case's
        own)."""
        return (("dof", FREE.dof), *self.options)


CURRENT_CASE = (("speed", 0.2), ("direction", math.pi / 4), ("std", 0.05),
                ("time_constant", 30.0))
CASES = (
    Case("6dof", "released", "plane released, thrust on the centre of gravity"),
    Case("6dof-offset", "thrust offset", "thrust line 0.1 m below the centre of gravity",
         (("thrust_offset", (0.0, 0.0, -0.1)),)),
    Case("6dof-current", "current", "current of 0.2 m/s toward 45 deg, Gauss-Markov "
         "speed std 0.05 m/s, time constant 30 s", (("current", CURRENT_CASE),),
         reference="planar-current", reference_options=(("current", CURRENT_CASE),)),
)
REFERENCES = tuple(dict.fromkeys(c.reference for c in CASES if c.reference != "paper"))
ROLES = tuple(c.role for c in CASES)


def case_of_role(role: str) -> Case | None:
    return next((c for c in CASES if c.role == role), None)


def in_six_dof_study(role: str) -> bool:
    """Whether a run of this role belongs to the 6-DOF study alone (a case, or a planar
    reference no other part of the job has)."""
    return case_of_role(role) is not None or role in REFERENCES


@dataclasses.dataclass(frozen=True)
class AdequacyThresholds:
    """When the planar model is adequate: in every 6-DOF case the largest depth change
    stays below ``max_z_m`` [m], the largest roll and pitch below ``max_tilt_deg``
    [deg], and the RMS planar position error stays within ``max_rms_change`` (a
    fraction: 0.1 = 10 %) or within ``rms_floor_m`` [m] of the planar run's.

    Why these: 5 cm of depth is a tenth of the hull's diameter; below 5 deg of tilt the
    planar laws' projection of body forces on the plane is off by under 0.4 %
    (1 - cos 5 deg); the floor keeps a change of a fraction of a millimetre on an
    error that small (the hybrid's) from counting as a change of the tracking."""

    max_z_m: float = 0.05
    max_tilt_deg: float = 5.0
    max_rms_change: float = 0.10
    rms_floor_m: float = 0.001

    def text(self) -> str:
        return (f"max |z| < {self.max_z_m:g} m, max |roll| and |pitch| < "
                f"{self.max_tilt_deg:g} deg, and the RMS position error within "
                f"{100 * self.max_rms_change:g} % or {1000 * self.rms_floor_m:g} mm of the "
                "planar run's, in every case")


def _max_abs_error(m: Mapping) -> float:
    """The largest |e_x| or |e_y| of a run [m] (from its metrics)."""
    return max(abs(m[k]) for k in ("e_x_max", "e_x_min", "e_y_max", "e_y_min"))


def _rms(m: Mapping) -> float:
    return math.hypot(m["rms_e_x"], m["rms_e_y"])


def tracking_change(planar: Mapping, other: Mapping) -> dict[str, float]:
    """How run ``other`` tracks against run ``planar``, from both runs' metrics:
    ``rms_planar`` and ``rms_6dof`` (RMS of |e| on (x, y) [m]; ``other`` is the 6-DOF
    run in the study), ``rms_ratio`` (other / planar), ``max_error_planar``,
    ``max_error_6dof`` (largest |e_x| or |e_y| [m]) and ``max_error_diff`` (other minus
    planar [m])."""
    rp, r6 = _rms(planar), _rms(other)
    mp, m6 = _max_abs_error(planar), _max_abs_error(other)
    return {"rms_planar": rp, "rms_6dof": r6, "rms_ratio": r6 / rp if rp > 0 else math.nan,
            "max_error_planar": mp, "max_error_6dof": m6, "max_error_diff": m6 - mp}


def measure(planar: Mapping, six: Mapping) -> dict[str, float]:
    """The 6-DOF run's measurements against its planar run, from both runs' metrics:
    ``max_abs_z`` [m], ``max_abs_roll_deg``, ``max_abs_pitch_deg`` [deg] and the
    :func:`tracking_change` keys."""
    return {"max_abs_z": float(six["max_abs_z"]),
            "max_abs_roll_deg": math.degrees(six["max_abs_phi"]),
            "max_abs_pitch_deg": math.degrees(six["max_abs_theta"]),
            **tracking_change(planar, six)}


@dataclasses.dataclass(frozen=True)
class Adequacy:
    """The verdict: ``adequate`` and, when not, which case broke which threshold."""

    adequate: bool
    failures: tuple[str, ...]
    thresholds: AdequacyThresholds

    @property
    def verdict(self) -> str:
        return "adequate" if self.adequate else "not adequate"


def adequacy(rows: Sequence[tuple[str, Mapping]],
             thresholds: AdequacyThresholds | None = None) -> Adequacy:
    """The verdict on "the planar model is adequate for these controllers" from
    ``rows`` = ``[(name, measure(...)), ...]``: adequate when every row is within
    every threshold (a NaN, e.g. a planar run without error, is not within). No rows:
    not adequate (nothing measured)."""
    th = thresholds or AdequacyThresholds()
    failures = []
    for name, m in rows:
        tilt = max(m["max_abs_roll_deg"], m["max_abs_pitch_deg"])
        change = abs(m["rms_ratio"] - 1.0)
        moved = abs(m["rms_6dof"] - m["rms_planar"])
        if not m["max_abs_z"] < th.max_z_m:
            failures.append(f"{name}: max |z| {m['max_abs_z']:.3g} m >= {th.max_z_m:g} m")
        if not tilt < th.max_tilt_deg:
            failures.append(f"{name}: max tilt {tilt:.3g} deg >= {th.max_tilt_deg:g} deg")
        if not (change < th.max_rms_change or moved < th.rms_floor_m):
            failures.append(f"{name}: RMS error changes by {100 * change:.3g} % and "
                            f"{1000 * moved:.3g} mm (>= {100 * th.max_rms_change:g} % and "
                            f"{1000 * th.rms_floor_m:g} mm)")
    if not rows:
        failures.append("no 6-DOF run measured")
    return Adequacy(not failures, tuple(failures), th)


def six_dof_rows(study) -> list[tuple[object, object, dict]]:
    """``[(case, spec, measure(...))]`` for each 6-DOF run of ``study`` (an
    :class:`auv_mujoco.study.Study`) whose planar run (role ``case.reference``, same
    engine and controller) is in the study too; in plan order."""
    rows = []
    for spec, m in zip(study.specs, study.metrics, strict=True):
        case = case_of_role(spec.role)
        if case is None:
            continue
        planar = study.metrics_of(case.reference, spec.engine_label, spec.controller)
        if planar is not None:
            rows.append((case, spec, measure(planar, m)))
    return rows
