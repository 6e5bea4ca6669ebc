"""The report's derived quantities, each a pure function of saved metrics or trajectories.

Overshoot and undershoot (the paper's Fig. 5 numbers) are read from ``metrics.json``:
with ``e = eta_d - eta`` on axis i,

- **undershoot** ``= max(0, max_t e_i) = max(0, e_i_max)``: how far the vehicle falls
  *short* of the reference (it lags behind; e > 0 while eta_d increases, as it does
  over the paper's first 157 s);
- **overshoot** ``= max(0, -min_t e_i) = max(0, -e_i_min)``: how far it goes *past*
  the reference (e < 0).

This reading matches the paper's pattern for the hybrid in y (overshoot 0, undershoot
0.74): a vehicle that starts at rest behind a moving reference can only lag at first.

Chattering is measured after the start-up transient (the RL-type surface gives a large
control spike at t -> 0, docs/readings.md) by :func:`steady_metrics`: the RMS amplitude of the
(X, Y) control above the metrics' 5 Hz cutoff [N], with the total variation per second.
The relative ``hf_power_fraction`` of ``metrics.json`` cannot tell a 1 kN switching from
a 0.1 N ripple on a near-constant control; the absolute amplitude can.
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.metrics import HF_CUTOFF_HZ, compute_metrics, fft_length
from auv_mujoco.result import Result

__all__ = [
    "PAPER_FIG5",
    "STEADY_FROM_S",
    "deviation",
    "hf_rms",
    "overshoot_undershoot",
    "rms_difference",
    "rms_error_norm",
    "steady_metrics",
]

STEADY_FROM_S = 5.0  # [s] start of the steady-state window (at most half the run)

# Fig. 5 as reported in Section 6: (quantity, axis) -> (FSMC, hybrid) [m].
PAPER_FIG5: dict[tuple[str, str], tuple[float, float]] = {
    ("overshoot", "x"): (0.027, 0.016),
    ("undershoot", "x"): (0.013, 0.0025),
    ("overshoot", "y"): (1.5, 0.0),
    ("undershoot", "y"): (3.46, 0.74),
}


def overshoot_undershoot(metrics: dict) -> dict[tuple[str, str], float]:
    """``(quantity, axis) -> value`` [m] from a run's ``metrics.json`` (module docstring)."""
    out = {}
    for axis in "xy":
        out[("overshoot", axis)] = max(0.0, -metrics[f"e_{axis}_min"])
        out[("undershoot", axis)] = max(0.0, metrics[f"e_{axis}_max"])
    return out


def rms_error_norm(metrics: dict) -> float:
    """RMS of the planar error norm, ``sqrt(rms_e_x^2 + rms_e_y^2)`` [m]."""
    return float(np.hypot(metrics["rms_e_x"], metrics["rms_e_y"]))


def _check_same_grid(a: Result, b: Result) -> None:
    if a.t.shape != b.t.shape or not np.allclose(a.t, b.t):
        raise ValueError("runs compared sample by sample must share one time grid")


def deviation(a: Result, b: Result) -> dict[str, float]:
    """Largest difference between two runs on one time grid: ``max_t |x_a - x_b|``,
    the same for y and psi, and the planar ``max_t |(x, y)_a - (x, y)_b|`` [m, rad]."""
    _check_same_grid(a, b)
    d = a.eta - b.eta
    return {"x": float(np.abs(d[:, 0]).max()), "y": float(np.abs(d[:, 1]).max()),
            "psi": float(np.abs(d[:, 2]).max()), "xy": float(np.hypot(d[:, 0], d[:, 1]).max())}


def rms_difference(a: Result, b: Result) -> dict[str, float]:
    """RMS over time of the control difference ``tau_a - tau_b`` on (X, Y) [N], and the
    same relative to the RMS of ``tau_b`` (0 = same control effort)."""
    _check_same_grid(a, b)
    diff = np.sqrt(np.mean((a.tau[:, :2] - b.tau[:, :2]) ** 2))
    base = np.sqrt(np.mean(b.tau[:, :2] ** 2))
    return {"tau": float(diff), "relative": float(diff / base) if base > 0 else float("nan")}


def hf_rms(t: np.ndarray, tau: np.ndarray, cutoff_hz: float = HF_CUTOFF_HZ) -> float:
    """RMS amplitude [N] of the part of the (X, Y) control above ``cutoff_hz``,
    ``sqrt(mean_t |tau_hf(t)|^2)`` with ``tau_hf`` the FFT high-pass of ``tau``, over
    the same samples as ``hf_power_fraction`` (the last ``fft_length(len(tau))``)."""
    x = np.asarray(tau, float)[:, :2]
    n = fft_length(x.shape[0])
    x = x[x.shape[0] - n :]
    if n < 2:
        return 0.0
    spectrum = np.fft.rfft(x - x.mean(axis=0), axis=0)
    spectrum[np.fft.rfftfreq(n, float(t[1] - t[0])) <= cutoff_hz] = 0.0
    high = np.fft.irfft(spectrum, n=n, axis=0)
    return float(np.sqrt(np.mean(np.sum(high ** 2, axis=1))))


def steady_metrics(result: Result) -> dict[str, float]:
    """Chattering metrics over ``t >= min(STEADY_FROM_S, duration / 2)``: ``hf_rms_tau``
    [N], ``tv_tau_X``, ``tv_tau_Y`` [N/s] and ``hf_power_fraction`` [-]."""
    t_from = min(STEADY_FROM_S, 0.5 * float(result.t[-1]))
    m = compute_metrics(result.t, result.eta, result.eta_d, result.tau, t_from=t_from)
    keep = result.t >= t_from
    out = {k: m[k] for k in ("t_from", "tv_tau_X", "tv_tau_Y", "hf_power_fraction")}
    out["hf_rms_tau"] = hf_rms(result.t[keep], result.tau[keep])
    return out
