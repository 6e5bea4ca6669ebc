"""The tuner's objectives, all minimised, each defined once from the package's metrics.

Every objective is measured after the start-up transient, over ``t >= t_from`` (by
default ``min(5 s, duration / 2)``, the report's steady-state window):

- ``tracking`` [m]: RMS of the planar error norm |e| = |eta_d - eta| on (x, y)
  (:func:`auv_mujoco.metrics.rms_error_norm` of the run's metrics);
- ``chattering`` [N]: RMS amplitude of the (X, Y) control above 5 Hz
  (:func:`auv_mujoco.metrics.hf_rms`, the report's "HF RMS tau");
- ``effort`` [N]: RMS of the (X, Y) control, ``sqrt(mean_t |tau_xy|^2)``.

The robust form of an objective is its mean (or worst value) over several scenarios
(disturbance seeds and noise levels). The study stores ``log10`` of each objective
(floored at :data:`FLOOR`): Pareto dominance is unchanged by a monotone map, and
NSGA-II's crowding distance and the hypervolume then weigh decades alike (chattering
spans 0.1 N to 1 kN across the family).
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.metrics import STEADY_FROM_S, compute_metrics, hf_rms, rms_error_norm

__all__ = ["AGGREGATES", "FLOOR", "OBJECTIVES", "UNITS", "aggregate", "default_t_from",
           "measure", "to_study_values"]

OBJECTIVES = ("tracking", "chattering", "effort")
UNITS = {"tracking": "m", "chattering": "N", "effort": "N"}
LABELS = {"tracking": "tracking: RMS |e| after the transient [m]",
          "chattering": "chattering: RMS tau above 5 Hz [N]",
          "effort": "effort: RMS tau [N]"}
AGGREGATES = ("mean", "worst")
FLOOR = 1e-12  # below any physical value; keeps log10 finite for an exact zero


def default_t_from(duration: float) -> float:
    """Start of the objectives' window [s]: the report's, at most half the run."""
    return min(STEADY_FROM_S, 0.5 * float(duration))


def measure(result, t_from: float) -> dict[str, float]:
    """Every objective of one run (a :class:`~auv_mujoco.result.Result`)."""
    keep = int(np.searchsorted(result.t, t_from, side="left"))
    keep = min(keep, result.t.shape[0] - 2)
    t, tau = result.t[keep:], result.tau[keep:]
    metrics = compute_metrics(result.t, result.eta, result.eta_d, result.tau, t_from=t_from)
    xy = tau[:, :2]
    return {"tracking": rms_error_norm(metrics),
            "chattering": hf_rms(t, tau),
            "effort": float(np.sqrt(np.mean(np.sum(xy * xy, axis=1))))}


def aggregate(per_scenario: list[dict[str, float]], how: str) -> dict[str, float]:
    """The mean or the worst (largest) value of each objective over scenarios."""
    pick = max if how == "worst" else (lambda xs: math.fsum(xs) / len(xs))
    return {k: float(pick([m[k] for m in per_scenario])) for k in per_scenario[0]}


def to_study_values(values: dict[str, float], names) -> list[float]:
    """What the study minimises: ``log10(max(value, FLOOR))`` per named objective."""
    return [math.log10(max(values[n], FLOOR)) for n in names]
