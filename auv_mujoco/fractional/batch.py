"""Batch (whole-signal) Grünwald–Letnikov derivative with full memory."""

from __future__ import annotations

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.fractional.weights import gl_weights
from auv_mujoco.validation import check_positive

__all__ = ["grunwald_letnikov"]

# Below this length the direct O(n^2) sum beats FFT set-up and is exact to rounding.
_DIRECT_MAX = 256


def _linear_convolution(w: np.ndarray, f: np.ndarray) -> np.ndarray:
    """First len(f) samples of the *linear* convolution w * f along axis 0.

    Zero-padded to at least 2n so that no sample wraps around (a circular FFT
    convolution without padding corrupts every interior sample).
    """
    n = f.shape[0]
    if n <= _DIRECT_MAX:
        out = np.empty_like(f)
        for k in range(n):
            out[k] = w[k::-1] @ f[: k + 1]
        return out
    size = 1 << int(2 * n - 1).bit_length()
    W = np.fft.rfft(w, size)
    F = np.fft.rfft(f, size, axis=0)
    shape = (-1,) + (1,) * (f.ndim - 1)
    return np.fft.irfft(W.reshape(shape) * F, size, axis=0)[:n]


def grunwald_letnikov(samples, mu: float, h: float) -> np.ndarray:
    """D^mu of uniformly sampled ``samples`` at every sample (full memory, paper Eqs. 30-31).

    ``D^mu f(t_n) ~= h^-mu sum_{j=0..n} w_j f(t_{n-j})`` with lower terminal at the
    first sample and f = 0 before it. ``samples`` has time along axis 0 (1-D or 2-D);
    ``h`` is the sample spacing [s]. The error against the exact derivative is O(h).
    Long inputs use a zero-padded FFT convolution (exact linear convolution).
    """
    f = np.asarray(samples, dtype=float)
    if f.ndim == 0 or f.shape[0] == 0:
        raise ConfigError("samples", f.shape, "a non-empty array with time along axis 0")
    if not np.all(np.isfinite(f)):
        raise ConfigError("samples", "non-finite", "finite values")
    if isinstance(mu, bool) or not isinstance(mu, (int, float)) or not np.isfinite(mu):
        raise ConfigError("mu", mu, "a finite real order")
    h = check_positive("h", h)
    w = gl_weights(float(mu), f.shape[0])
    return _linear_convolution(w, f) * h ** (-float(mu))
