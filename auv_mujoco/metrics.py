"""Tracking and chattering metrics of a run (SPEC §6 ``metrics.json``)."""

from __future__ import annotations

import numpy as np

__all__ = ["HF_CUTOFF_HZ", "compute_metrics", "hf_power_fraction", "total_variation_rate"]

HF_CUTOFF_HZ = 5.0


def total_variation_rate(signal: np.ndarray, duration: float) -> float:
    """Total variation per second, ``sum |x_{k+1} - x_k| / duration`` [unit/s]."""
    if signal.shape[0] < 2 or duration <= 0:
        return 0.0
    return float(np.abs(np.diff(signal)).sum() / duration)


def hf_power_fraction(signals: np.ndarray, dt: float, cutoff_hz: float = HF_CUTOFF_HZ) -> float:
    """Share of control power above ``cutoff_hz`` (mean removed), pooled over columns.

    0 for a smooth control, near 1 for one dominated by switching chatter. The power is
    ``|X_k|^2`` of the real DFT of each column (bins ``k / (n dt)``, ``k = 0 .. n//2``).
    """
    x = np.atleast_2d(np.asarray(signals, float).T)  # one contiguous row per signal
    x = x - x.mean(axis=1, keepdims=True)
    spectrum = np.fft.rfft(x, axis=1)
    power = spectrum.real ** 2 + spectrum.imag ** 2
    first = int(np.searchsorted(np.fft.rfftfreq(x.shape[1], dt), cutoff_hz, side="right"))
    total = power.sum()
    if total == 0.0:
        return 0.0
    return float(power[:, first:].sum() / total)


def compute_metrics(t: np.ndarray, eta: np.ndarray, eta_d: np.ndarray, tau: np.ndarray,
                    *, t_from: float = 0.0) -> dict[str, float]:
    """Error extrema and RMS, control total variation per second and HF power share.

    ``e = eta_d - eta`` on (x, y) [m]. ``t_from`` [s] restricts every metric to the
    steady-state window ``t >= t_from``.
    """
    keep = t >= t_from
    if not keep.any():
        keep = np.ones_like(t, dtype=bool)
    t, e, tau = t[keep], (eta_d - eta)[keep], tau[keep]
    dt = float(t[1] - t[0]) if t.shape[0] > 1 else 1.0
    span = float(t[-1] - t[0]) if t.shape[0] > 1 else 0.0
    out = {"t_from": float(t_from)}
    for i, axis in enumerate("xy"):
        out[f"e_{axis}_max"] = float(e[:, i].max())
        out[f"e_{axis}_min"] = float(e[:, i].min())
        out[f"rms_e_{axis}"] = float(np.sqrt(np.mean(e[:, i] ** 2)))
        out[f"final_e_{axis}"] = float(e[-1, i])
    for i, name in enumerate(("X", "Y", "N")):
        out[f"tv_tau_{name}"] = total_variation_rate(tau[:, i], span)
    out["hf_power_fraction"] = hf_power_fraction(tau[:, :2], dt)
    return out
