"""Tracking and chattering metrics of a run (written as ``metrics.json``), and the
measures built on them: the steady-state chattering after the start-up transient
(:func:`steady_metrics`: the RMS amplitude of the (X, Y) control above the 5 Hz cutoff
[N], with the total variation per second; the relative ``hf_power_fraction`` cannot tell
a 1 kN switching from a 0.1 N ripple on a near-constant control, the absolute amplitude
can), the planar error norm, and the difference between two runs on one time grid.

Long runs have hundreds of thousands of samples, and a sweep computes these metrics
for every run: the window is taken as views (no copies of the trajectory) and each
metric reuses one scratch column, so a run's metrics touch little fresh memory
(fresh pages cost page faults and memory bandwidth shared by concurrent workers).
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.errors import ConfigError

__all__ = ["HF_CUTOFF_HZ", "STEADY_FROM_S", "compute_metrics", "deviation", "fft_length",
           "hf_power_fraction", "hf_rms", "max_abs_error", "out_of_plane_excursions",
           "rms_difference", "rms_error_norm", "steady_metrics", "total_variation_rate",
           "tracking_errors"]

OUT_OF_PLANE = (2, 3, 4)  # z, phi, theta: the slots of Fossen's eta off the plane
HF_CUTOFF_HZ = 5.0
STEADY_FROM_S = 5.0  # [s] start of the steady-state window (at most half the run)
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
    """Index of the first sample with ``t >= t_from`` (``t`` ascending). ``t_from``
    must be a finite time in ``[t[0], t[-1])``: a window outside the run is refused
    (a ConfigError naming ``t_from``), never silently replaced by the whole run."""
    from auv_mujoco.validation import check_finite

    t_from = check_finite("t_from", t_from)
    t0 = float(t[0]) if t.shape[0] else 0.0
    t_end = float(t[-1]) if t.shape[0] else 0.0
    if t.shape[0] < 2 or not t0 <= t_from < t_end:
        raise ConfigError("t_from", t_from, f"a start of the metrics window in "
                          f"[{t0:g}, {t_end:g}) s (inside the run)")
    return int(np.searchsorted(t, t_from, side="left"))


def compute_metrics(t: np.ndarray, eta: np.ndarray, eta_d: np.ndarray, tau: np.ndarray,
                    *, t_from: float = 0.0) -> dict[str, float]:
    """Error extrema and RMS, control total variation per second and HF power share.

    ``e = eta_d - eta`` on (x, y) [m]. ``t_from`` [s] restricts every metric to the
    steady-state window ``t >= t_from`` (``t`` ascending; ``t_from`` in
    ``[t[0], t[-1])``, else a ConfigError).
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


def out_of_plane_excursions(t: np.ndarray, eta: np.ndarray, *, vehicle=None,
                            t_from: float = 0.0) -> dict[str, float]:
    """A run's largest departure from the plane over the window ``t >= t_from`` (the
    whole run if no sample is that late, as :func:`compute_metrics`): ``max_abs_NAME``
    of each out-of-plane coordinate ``vehicle`` moves (z [m], phi, theta [rad]: the
    free vehicle's ``eta = (x, y, z, phi, theta, psi)``, shape (N, 6)); empty for a
    vehicle that moves none (the planar one). ``vehicle`` None: the vehicle as wide
    as ``eta``."""
    from auv_mujoco.vehicles import vehicle_of_dof

    vehicle = vehicle_of_dof(np.shape(eta)[1]) if vehicle is None else vehicle
    window = eta[_window_start(t, t_from):]
    return {f"max_abs_{name}": float(np.abs(window[:, i]).max())
            for i, (slot, name) in enumerate(zip(vehicle.slots, vehicle.eta_names,
                                                 strict=True)) if slot in OUT_OF_PLANE}


def _planar(result, name: str) -> np.ndarray:
    """``result``'s planar (x, y, psi) / (X, Y, N) view of ``eta`` or ``tau`` (the arrays
    themselves for a 3-DOF run; any object with ``eta``/``tau`` of width 3 too)."""
    view = getattr(result, f"planar_{name}", None)
    return view() if view is not None else getattr(result, name)


def rms_error_norm(metrics: dict) -> float:
    """RMS of the planar error norm, ``sqrt(rms_e_x^2 + rms_e_y^2)`` [m]."""
    return float(np.hypot(metrics["rms_e_x"], metrics["rms_e_y"]))


def _check_same_grid(a, b) -> None:
    if a.t.shape != b.t.shape or not np.allclose(a.t, b.t):
        raise ValueError("runs compared sample by sample must share one time grid")


def deviation(a, b) -> dict[str, float]:
    """Largest difference between two runs on one time grid: ``max_t |x_a - x_b|``,
    the same for y and psi, and the planar ``max_t |(x, y)_a - (x, y)_b|`` [m, rad]."""
    _check_same_grid(a, b)
    d = _planar(a, "eta") - _planar(b, "eta")
    return {"x": float(np.abs(d[:, 0]).max()), "y": float(np.abs(d[:, 1]).max()),
            "psi": float(np.abs(d[:, 2]).max()), "xy": float(np.hypot(d[:, 0], d[:, 1]).max())}


def rms_difference(a, b) -> dict[str, float]:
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


def steady_metrics(result) -> dict[str, float]:
    """Chattering metrics over ``t >= min(STEADY_FROM_S, duration / 2)``: ``hf_rms_tau``
    [N], ``tv_tau_X``, ``tv_tau_Y`` [N/s] and ``hf_power_fraction`` [-]."""
    t_from = min(STEADY_FROM_S, 0.5 * float(result.t[-1]))
    eta, tau = _planar(result, "eta"), _planar(result, "tau")
    m = compute_metrics(result.t, eta, result.eta_d, tau, t_from=t_from)
    keep = result.t >= t_from
    out = {k: m[k] for k in ("t_from", "tv_tau_X", "tv_tau_Y", "hf_power_fraction")}
    out["hf_rms_tau"] = hf_rms(result.t[keep], tau[keep])
    return out


def max_abs_error(metrics: dict) -> float:
    """``max(|e_x|, |e_y|)`` over the metrics window [m] (NaN if unknown)."""
    values = [metrics.get(k) for k in ("e_x_max", "e_x_min", "e_y_max", "e_y_min")]
    if any(v is None or not math.isfinite(v) for v in values):
        return math.nan
    return max(abs(v) for v in values)


def tracking_errors(result) -> dict[str, float]:
    """Max |e| and RMS e on x and y [m], and max |psi| [rad] (yaw is free by default),
    of one closed-loop Result."""
    e = result.error
    return {"max_abs_e_x": float(np.abs(e[:, 0]).max()),
            "max_abs_e_y": float(np.abs(e[:, 1]).max()),
            "rms_e_x": float(np.sqrt(np.mean(e[:, 0] ** 2))),
            "rms_e_y": float(np.sqrt(np.mean(e[:, 1] ** 2))),
            "max_abs_psi": float(np.abs(_planar(result, "eta")[:, 2]).max())}
