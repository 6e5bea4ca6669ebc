"""Tracking and chattering metrics of a run (written as ``metrics.json``).

Long runs have hundreds of thousands of samples, and a sweep computes these metrics
for every run: the window is taken as views (no copies of the trajectory) and each
metric reuses one scratch column, so a run's metrics touch little fresh memory
(fresh pages cost page faults and memory bandwidth shared by concurrent workers).
"""

from __future__ import annotations

import numpy as np

__all__ = ["HF_CUTOFF_HZ", "compute_metrics", "fft_length", "hf_power_fraction",
           "total_variation_rate"]

HF_CUTOFF_HZ = 5.0
FFT_RADICES = (2, 3, 5, 7, 11)  # pocketfft's own radix passes
FFT_EXACT_UP_TO = 4096  # shorter windows are transformed whole (cheap at any length)
FFT_MAX_TRIM = 0.02  # never drop more than this share of a window


def _smooth(m: int) -> bool:
    for p in FFT_RADICES:
        while m % p == 0:
            m //= p
    return m == 1


def fft_length(n: int) -> int:
    """The number of samples :func:`hf_power_fraction` transforms out of ``n``.

    ``n`` itself up to ``FFT_EXACT_UP_TO``; beyond, the largest length ``m <= n`` whose
    prime factors are all <= 11, if that drops at most ``FFT_MAX_TRIM`` of the window
    (else ``n``). A window length with a large prime factor is common (100 s at 1 ms
    is 100001 = 11 x 9091 samples) and costs numpy's FFT up to 7x the time and ~200 MB
    of fresh memory per call (628001 = 11 x 37 x 1543: 0.29 s vs 0.04 s for 627264).
    """
    if n <= FFT_EXACT_UP_TO:
        return n
    for m in range(n, n - int(FFT_MAX_TRIM * n) - 1, -1):
        if _smooth(m):
            return m
    return n


def total_variation_rate(signal: np.ndarray, duration: float, *,
                         scratch: np.ndarray | None = None) -> float:
    """Total variation per second, ``sum |x_{k+1} - x_k| / duration`` [unit/s].

    ``scratch``: an optional float array of at least ``len(signal) - 1`` elements to
    hold the differences (saves an allocation when called in a loop).
    """
    signal = np.asarray(signal, float)
    if signal.shape[0] < 2 or duration <= 0:
        return 0.0
    step = np.empty(signal.shape[0] - 1) if scratch is None else scratch[: signal.shape[0] - 1]
    np.subtract(signal[1:], signal[:-1], out=step)
    return float(np.abs(step, out=step).sum() / duration)


def hf_power_fraction(signals: np.ndarray, dt: float, cutoff_hz: float = HF_CUTOFF_HZ) -> float:
    """Share of control power above ``cutoff_hz`` (mean removed), pooled over columns.

    0 for a smooth control, near 1 for one dominated by switching chatter. The power is
    ``|X_k|^2`` of the real DFT of each column (bins ``k / (n dt)``, ``k = 0 .. n//2``)
    over the last ``n = fft_length(len(signals))`` samples (all of them, or all but at
    most 2 % at the start of a long window: see :func:`fft_length`).
    """
    signals = np.asarray(signals, float)
    n = fft_length(signals.shape[0])
    x = np.array(np.atleast_2d(signals[signals.shape[0] - n :].T), order="C")  # rows, a copy
    x -= x.mean(axis=1, keepdims=True)
    spectrum = np.fft.rfft(x, axis=1)
    del x
    power = np.square(spectrum.real)
    power += np.square(spectrum.imag)
    del spectrum
    first = int(np.searchsorted(np.fft.rfftfreq(n, dt), cutoff_hz, side="right"))
    total = power.sum()
    if total == 0.0:
        return 0.0
    return float(power[:, first:].sum() / total)


def _window_start(t: np.ndarray, t_from: float) -> int:
    """Index of the first sample with ``t >= t_from`` (``t`` ascending); 0 if none."""
    start = int(np.searchsorted(t, t_from, side="left"))
    return 0 if start >= t.shape[0] else start


def compute_metrics(t: np.ndarray, eta: np.ndarray, eta_d: np.ndarray, tau: np.ndarray,
                    *, t_from: float = 0.0) -> dict[str, float]:
    """Error extrema and RMS, control total variation per second and HF power share.

    ``e = eta_d - eta`` on (x, y) [m]. ``t_from`` [s] restricts every metric to the
    steady-state window ``t >= t_from`` (``t`` ascending; the whole run if no sample is
    that late).
    """
    start = _window_start(t, t_from)
    t, tau = t[start:], tau[start:]
    dt = float(t[1] - t[0]) if t.shape[0] > 1 else 1.0
    span = float(t[-1] - t[0]) if t.shape[0] > 1 else 0.0
    out = {"t_from": float(t_from)}
    scratch = np.empty(t.shape[0])
    for i, axis in enumerate("xy"):
        e = np.subtract(eta_d[start:, i], eta[start:, i], out=scratch)
        out[f"e_{axis}_max"] = float(e.max())
        out[f"e_{axis}_min"] = float(e.min())
        final = float(e[-1])
        out[f"rms_e_{axis}"] = float(np.sqrt(np.mean(np.square(e, out=e))))
        out[f"final_e_{axis}"] = final
    for i, name in enumerate(("X", "Y", "N")):
        out[f"tv_tau_{name}"] = total_variation_rate(tau[:, i], span, scratch=scratch)
    del scratch
    out["hf_power_fraction"] = hf_power_fraction(tau[:, :2], dt)
    return out
