"""Streaming Grünwald–Letnikov operator: one new sample in, D^mu out (paper Eqs. 30-31)."""

from __future__ import annotations

import numpy as np

from auv_mujoco.fractional.weights import gl_weights
from auv_mujoco.validation import check_finite, check_int, check_positive

__all__ = ["GLStream"]


class GLStream:
    """Online ``D^mu`` over the whole history (full memory) or a short window.

    After samples ``x_0 .. x_{n-1}`` have been pushed, ``push(x_n)`` returns
    ``h^-mu (w_0 x_n + sum_{j=1..n} w_j x_{n-j})``, exactly the batch
    :func:`~auv_mujoco.fractional.grunwald_letnikov` at sample n. ``pending_sum()``
    is the part of that sum already known before ``x_n`` arrives, which a one-step
    predictive controller needs.

    ``window=L`` keeps only the ``L`` most recent past samples (short memory,
    ``j <= L``); its error against full memory is bounded by
    ``h^-mu sum_{j>L} |w_j| max|x| ~ h^-mu L^-mu max|x|`` (exactly:
    :func:`~auv_mujoco.fractional.window_error_bound`) and is an option, not the default.

    Samples may be scalars or vectors of length ``dim``. Storage is preallocated
    (``capacity`` samples, doubled when exceeded); each step costs O(n) (O(L) windowed).
    """

    def __init__(self, mu: float, h: float, *, dim: int = 1, capacity: int = 1024,
                 window: int | None = None):
        self.mu = check_finite("mu", mu)
        self.h = check_positive("h", h)
        self.dim = check_int("dim", dim, minimum=1)
        self.window = None if window is None else check_int("window", window, minimum=1)
        cap = check_int("capacity", capacity, minimum=1)
        self._scale = self.h ** (-self.mu)
        # Newest sample first: buf[start : start + k] = x_{n-1}, x_{n-2}, ... so that the
        # history sum is one contiguous dot product with w[1 : k + 1].
        if self.window is None:
            self._buf = np.zeros((cap, self.dim))
            self._w = gl_weights(self.mu, cap + 1)
        else:
            self._buf = np.zeros((2 * self.window, self.dim))
            self._w = gl_weights(self.mu, self.window + 1)
        self.reset()

    def reset(self) -> None:
        """Forget the history."""
        self._n = 0
        self._start = self._buf.shape[0]

    @property
    def n(self) -> int:
        """Number of samples pushed since the last reset."""
        return self._n

    def _k(self) -> int:
        return self._n if self.window is None else min(self._n, self.window)

    def pending_sum(self) -> np.ndarray:
        """``sum_{j>=1} w_j x_{n-j}`` for the next sample n (shape ``(dim,)``)."""
        k = self._k()
        return self._w[1 : k + 1] @ self._buf[self._start : self._start + k]

    def push(self, x) -> np.ndarray:
        """Append sample ``x`` and return D^mu at it (shape ``(dim,)``)."""
        x = np.asarray(x, dtype=float).reshape(self.dim)
        value = (x + self.pending_sum()) * self._scale
        if self._start == 0:
            self._make_room()
        self._start -= 1
        self._buf[self._start] = x
        self._n += 1
        return value

    def _make_room(self) -> None:
        size = self._buf.shape[0]
        if self.window is None:  # double the capacity, keep every sample
            buf = np.zeros((2 * size, self.dim))
            buf[size:] = self._buf
            self._buf = buf
            self._w = gl_weights(self.mu, 2 * size + 1)
            self._start = size
        else:  # keep the window's samples, move them to the end (O(1) amortised)
            L = self.window
            self._buf[size - L :] = self._buf[:L].copy()
            self._start = size - L
