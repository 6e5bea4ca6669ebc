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

:func:`measure` computes only what the three objectives need, bit for bit the values of
:func:`reference_measure` (the package's ``compute_metrics``, ``rms_error_norm`` and
``hf_rms``), which computes every metric and a second FFT the objectives do not use.
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.metrics import (
    HF_CUTOFF_HZ,
    STEADY_FROM_S,
    compute_metrics,
    fft_length,
    hf_rms,
    rms_error_norm,
)

__all__ = ["AGGREGATES", "FLOOR", "OBJECTIVES", "UNITS", "aggregate", "default_t_from",
           "measure", "reference_measure", "to_study_values"]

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


def reference_measure(result, t_from: float) -> dict[str, float]:
    """Every objective of one run, from the package's metrics as defined (the reference
    :func:`measure` equals bit for bit)."""
    keep = int(np.searchsorted(result.t, t_from, side="left"))
    keep = min(keep, result.t.shape[0] - 2)
    t, tau = result.t[keep:], result.tau[keep:]
    metrics = compute_metrics(result.t, result.eta, result.eta_d, result.tau, t_from=t_from)
    xy = tau[:, :2]
    return {"tracking": rms_error_norm(metrics),
            "chattering": hf_rms(t, tau),
            "effort": float(np.sqrt(np.mean(np.sum(xy * xy, axis=1))))}


def measure(result, t_from: float) -> dict[str, float]:
    """Every objective of one run (a :class:`~auv_mujoco.result.Result`): the values of
    :func:`reference_measure`, computing only what they need (about 3x faster)."""
    t, tau = result.t, result.tau
    n = t.shape[0]
    keep = min(int(np.searchsorted(t, t_from, side="left")), n - 2)
    return {"tracking": _tracking(t, result.eta, result.eta_d, t_from),
            "chattering": _hf_rms(t[keep:], tau[keep:]),
            "effort": _rms_xy(tau[keep:, 0], tau[keep:, 1])}


def _rms_xy(x: np.ndarray, y: np.ndarray) -> float:
    """``sqrt(mean_t (x^2 + y^2))``: ``np.sum(xy * xy, axis=1)`` over two columns adds
    the same two squares per row, here without the per-row reduction."""
    s = np.multiply(x, x)
    s += np.multiply(y, y)
    return float(np.sqrt(np.mean(s)))


def _tracking(t: np.ndarray, eta: np.ndarray, eta_d: np.ndarray, t_from: float) -> float:
    """``rms_error_norm(compute_metrics(...))``: its window and its per-axis RMS, the
    same operations on the same samples, without the other metrics."""
    start = int(np.searchsorted(t, t_from, side="left"))
    if start >= t.shape[0]:
        start = 0
    rms = []
    for i in range(2):
        e = np.subtract(eta_d[start:, i], eta[start:, i])
        rms.append(float(np.sqrt(np.mean(np.square(e, out=e)))))
    return float(np.hypot(rms[0], rms[1]))


_LOW_BINS: dict[tuple[int, float, float], int] = {}


def _hf_rms(t: np.ndarray, tau: np.ndarray, cutoff_hz: float = HF_CUTOFF_HZ) -> float:
    """``hf_rms(t, tau)``: the same transforms of the same samples, laid out as two
    contiguous rows instead of the strided two-column view (each column is transformed
    alone either way; elementwise work on a strided pair is about 10x slower)."""
    x = np.asarray(tau, float)[:, :2]
    n = fft_length(x.shape[0])
    x = x[x.shape[0] - n:]
    if n < 2:
        return 0.0
    dt = float(t[1] - t[0])
    key = (n, dt, float(cutoff_hz))
    low = _LOW_BINS.get(key)
    if low is None:  # the bins hf_rms zeroes (frequency <= cutoff), a prefix
        low = _LOW_BINS[key] = int(np.count_nonzero(np.fft.rfftfreq(n, dt) <= cutoff_hz))
    rows = np.empty((2, n))
    for i in range(2):
        # x.mean(axis=0) sums each column in order, as add.accumulate does
        mean = np.add.accumulate(x[:, i], out=rows[i])[-1] / n
        np.subtract(x[:, i], mean, out=rows[i])
    spectrum = np.fft.rfft(rows, axis=1)
    spectrum[:, :low] = 0.0
    high = np.fft.irfft(spectrum, n=n, axis=1)
    return _rms_xy(high[0], high[1])


def aggregate(per_scenario: list[dict[str, float]], how: str) -> dict[str, float]:
    """The mean or the worst (largest) value of each objective over scenarios."""
    pick = max if how == "worst" else (lambda xs: math.fsum(xs) / len(xs))
    return {k: float(pick([m[k] for m in per_scenario])) for k in per_scenario[0]}


def to_study_values(values: dict[str, float], names) -> list[float]:
    """What the study minimises: ``log10(max(value, FLOOR))`` per named objective."""
    return [math.log10(max(values[n], FLOOR)) for n in names]
