"""Exact streaming Grünwald–Letnikov at near-constant cost per step (paper Eqs. 30-31).

``y_n = sum_{j=0..n} w_j x_{n-j}`` (full memory) by an online, non-uniformly
partitioned convolution. With head length ``B`` and ``K`` partitions per level the lags
split into

* the *head* ``j = 1..B``, summed directly at every step, and
* levels ``k = 0, 1, ...`` with block length ``L = B (K+1)^k``, each covering lags
  ``L+1 .. (K+1) L`` in K partitions of L lags. Whenever the sample count c reaches a
  multiple of L, the finished block ``x_{c-L} .. x_{c-1}`` is transformed once by a
  zero-padded FFT (size 2L); its spectrum and those of the level's K-1 previous blocks,
  times the partitions' weight spectra, give by one inverse FFT the part of outputs
  ``c+1 .. c+2L-1`` due to those blocks (a frequency-domain delay line).

Every pair (sample i, lag j > B) is counted exactly once: j falls in one partition q of
one level, and the product of i's block with partition q lands on outputs
``c+1 .. c+2L-1`` of the update at count c, which runs before output ``m = i + j >= c+1``
needs it. Partitions start at lag L+1, not L, so an update is never due between a push
and the next ``pending_sum()``: a compiled kernel can run B steps at a time and leave
the FFTs to numpy. Amortised cost per step ``O(B + K log^2 n / log K)``; the step that
closes a block of length L costs ``O(L log L)`` once.

The FFTs are exact linear convolutions, so the result equals the direct sum up to
rounding: each level's error is ``~ eps log(L)`` times the norms of its own small
(``|w_j| ~ j^-(mu+1)``) weights and blocks; measured <= 2e-15 of the output scale
``sum_j |w_j x_{n-j}|`` (tests/test_fast_gl.py). Every step is deterministic numpy, so a
kernel that sums the head in the same order reproduces :meth:`FastGL.push` bit for bit:
four chains, lag j in chain ``(j-1) mod 4``, each summed with j ascending, then
``(c0 + c1) + (c2 + c3)`` (four chains let a compiled loop overlap the additions).

Short memory (``window=W``, an option): only lags ``j <= W`` are kept, i.e. the same
scheme with ``w_j = 0`` for ``j > W``. For ``mu > 0`` the weights beyond lag 1 (0 < mu
< 1) or lag 2 (1 < mu < 2) all have one sign and ``sum_{j>=0} w_j = 0``, so for
``W >= 2`` the truncation error is at most ``h^-mu |sum_{j>W} w_j| max|x|``, and that
tail sum is ``|w^(mu-1)_W|`` (order mu-1 weight) ``~ W^-mu / |Gamma(1-mu)|``:
:func:`window_error_bound`. At h = 1 ms, mu = 1.5 and W = 1000 the factor is ~0.28, which
is why full memory is the default.
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.fractional.weights import gl_weights
from auv_mujoco.laws.gl import pending_row
from auv_mujoco.validation import check_finite, check_int, check_positive

__all__ = ["FastGL", "window_error_bound"]

DEFAULT_BLOCK = 256  # head length B = first block length (benchmarks/bench_gl.py)
DEFAULT_PARTITIONS = 7  # K partitions per level: block lengths grow by K + 1 per level
HEAD_CHAINS = 4  # the head is summed in 4 interleaved sequential chains (see pending_sum)


def window_error_bound(mu: float, h: float, window: int) -> float:
    """``h^-mu |sum_{j>W} w_j|``: short-memory error per unit of ``max|x|`` (mu > 0).

    The windowed and full sums differ by ``h^-mu sum_{j>W} w_j x_{n-j}``; with one-signed
    tail weights (``W >= 2``) this is at most the returned factor times ``max|x|``, and a
    constant signal attains it as n -> infinity.
    """
    mu = check_finite("mu", mu)
    h = check_positive("h", h)
    window = check_int("window", window, minimum=2)
    if mu <= 0.0:
        raise ConfigError("mu", mu, "> 0 (the tail sum converges only for mu > 0)")
    tail = gl_weights(mu - 1.0, window + 1)[window]  # = sum_{j<=W} w_j = -sum_{j>W} w_j
    return abs(float(tail)) * h ** (-mu)


class FastGL:
    """Online ``D^mu`` with exact full memory at near-constant cost per step.

    Same contract as :class:`~auv_mujoco.fractional.GLStream`: after ``x_0 .. x_{n-1}``,
    ``push(x_n)`` returns ``h^-mu (x_n + sum_{j>=1} w_j x_{n-j})`` and ``pending_sum()``
    returns the sum for the next sample before it arrives. ``window=W`` keeps only lags
    ``j <= W`` (short memory, error bound :func:`window_error_bound`). Samples are
    scalars or vectors of length ``dim``; storage (``capacity`` samples) doubles when
    full. ``block`` is the head length B, ``partitions`` the K of the module docstring.

    Compiled kernels may push samples themselves: write ``samples[:, n]``, use
    ``accumulator[:, n] + sum_{j=1..min(n, head)} head_weights[j] samples[:, n-j]``
    (summed in the module docstring's order), and call :meth:`commit` at every multiple
    of ``block``.
    """

    def __init__(self, mu: float, h: float, *, dim: int = 1, capacity: int = 1024,
                 window: int | None = None, block: int = DEFAULT_BLOCK,
                 partitions: int = DEFAULT_PARTITIONS):
        self.mu = check_finite("mu", mu)
        self.h = check_positive("h", h)
        self.dim = check_int("dim", dim, minimum=1)
        self.window = None if window is None else check_int("window", window, minimum=1)
        self.block = check_int("block", block, minimum=1)
        self.partitions = check_int("partitions", partitions, minimum=1)
        cap = check_int("capacity", capacity, minimum=1)
        self.scale = self.h ** (-self.mu)
        self.head = self.block if self.window is None else min(self.block, self.window)
        self._w = np.zeros(0)
        self.head_weights = self._weights(self.head + 1).copy()
        self._x = np.zeros((self.dim, cap))
        self._acc = np.zeros((self.dim, 3 * cap))
        self._levels: list[_Level] = []
        self._n = 0

    # --- state -------------------------------------------------------------------
    def reset(self) -> None:
        """Forget the history."""
        self._acc[:, : 3 * self._n] = 0.0  # block updates write below column 3n
        self._n = 0
        self._levels = []

    @property
    def n(self) -> int:
        """Number of samples pushed since the last reset."""
        return self._n

    @property
    def samples(self) -> np.ndarray:
        """History, ``x_i`` in column i: shape ``(dim, capacity)`` (for compiled kernels)."""
        return self._x

    @property
    def accumulator(self) -> np.ndarray:
        """Column m: the levels' part of output m's sum so far, ``(dim, 3 capacity)``."""
        return self._acc

    def reserve(self, total: int) -> None:
        """Make room for ``total`` samples without regrowth (before a compiled run)."""
        while self._x.shape[1] < total:
            self._grow()

    # --- the operator ----------------------------------------------------------------
    def pending_sum(self) -> np.ndarray:
        """``sum_{j>=1} w_j x_{n-j}`` for the next sample n (shape ``(dim,)``)."""
        n = self._n
        return np.array([pending_row(self._x, self._acc, self.head_weights, self.head, n, d)
                         for d in range(self.dim)])

    def push(self, x) -> np.ndarray:
        """Append sample ``x`` and return D^mu at it (shape ``(dim,)``)."""
        x = np.asarray(x, dtype=float).reshape(self.dim)
        value = (x + self.pending_sum()) * self.scale
        if self._n == self._x.shape[1]:
            self._grow()
        self._x[:, self._n] = x
        self._n += 1
        if self._n % self.block == 0:
            self._update()
        return value

    def commit(self, n: int) -> None:
        """Account for samples a kernel wrote into :attr:`samples` up to count ``n``.

        ``n`` may not pass the next multiple of ``block`` (the block update due there
        must run before the kernel goes on); reaching it runs that update.
        """
        limit = min((self._n // self.block + 1) * self.block, self._x.shape[1])
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not (
                self._n <= n <= limit):
            raise ConfigError("n", n, f"an integer in [{self._n}, {limit}]")
        advanced, self._n = n > self._n, int(n)
        if advanced and self._n % self.block == 0:
            self._update()

    # --- block updates -------------------------------------------------------------
    def _weights(self, count: int) -> np.ndarray:
        """Effective weights ``w_0 .. w_{count-1}`` (zero beyond the window)."""
        if self._w.shape[0] < count:
            self._w = gl_weights(self.mu, max(count, 2 * self._w.shape[0]))
            if self.window is not None:
                self._w[self.window + 1 :] = 0.0
        return self._w[:count]

    def _update(self) -> None:
        """Every level whose block length divides the count c adds its blocks' part."""
        c, k, L = self._n, 0, self.block
        while L <= c and c % L == 0 and (self.window is None or L < self.window):
            if k == len(self._levels):
                self._levels.append(_Level(L, self.partitions, self.dim))
            y = self._levels[k].update(self._x[:, c - L : c], self._partition)
            self._acc[:, c + 1 : c + 2 * L] += y[:, : 2 * L - 1]
            k, L = k + 1, L * (self.partitions + 1)

    def _partition(self, L: int, q: int) -> np.ndarray:
        """Spectrum of the weights of lags ``L(1+q)+1 .. L(2+q)`` (zero past the window)."""
        first = L * (1 + q) + 1
        if self.window is not None and first > self.window:
            return np.zeros(L + 1, dtype=complex)
        return np.fft.rfft(self._weights(first + L)[first:], 2 * L)

    def _grow(self) -> None:
        dim, cap = self._x.shape
        x = np.zeros((dim, 2 * cap))
        x[:, :cap] = self._x
        acc = np.zeros((dim, 6 * cap))
        acc[:, : 3 * cap] = self._acc
        self._x, self._acc = x, acc


SMALL_LEVEL = 2048  # levels up to this block length update in one product and one sum


class _Level:
    """Blocks of length L against K uniform partitions of lags L+1 .. (K+1) L.

    The last K block spectra live in a ring (block i in row ``K - 1 - i mod K``, so that
    newest first is ascending rows). An update sums ``X_0 S_0 + X_1 S_1 + ...`` newest
    first, in that order. A small level
    (``L <= SMALL_LEVEL``, where numpy's per-call cost dominates) doubles its ring (each
    spectrum also in row i + K), so that the K spectra are one contiguous slice: one
    product by the partitions' spectra and one sum over partitions (``add.reduce``, the
    same sequential sum) into preallocated arrays. A large level takes one partition at
    a time into temporary arrays, keeping no more than its K spectra between updates.
    """

    def __init__(self, L: int, partitions: int, dim: int):
        self.L = L
        self.partitions = partitions
        self.known = 0  # partitions whose weight spectrum is in ``spectra``, as needed
        self.spectra = np.empty((partitions, 1, L + 1), dtype=complex)
        self.count = 0  # blocks seen
        self.small = L <= SMALL_LEVEL
        self.ring = np.empty((2 * partitions if self.small else partitions, dim, L + 1),
                             dtype=complex)
        if self.small:
            self.products = np.empty((partitions, dim, L + 1), dtype=complex)
            self.total = np.empty((dim, L + 1), dtype=complex)
            self.out = np.empty((dim, 2 * L))

    def update(self, block: np.ndarray, partition) -> np.ndarray:
        """A block finished: the part of outputs c+1 .. c+2L-1 due to the last K blocks
        (on a small level, a buffer reused by the next update)."""
        L, K, ring = self.L, self.partitions, self.ring
        newest = K - 1 - self.count % K
        self.count += 1
        np.fft.rfft(block, 2 * L, out=ring[newest])
        used = min(self.count, K)
        while self.known < used:
            self.spectra[self.known, 0] = partition(L, self.known)
            self.known += 1
        if not self.small:
            total = ring[newest] * self.spectra[0]
            for q in range(1, used):
                total += ring[(newest + q) % K] * self.spectra[q]
            return np.fft.irfft(total, 2 * L)
        ring[newest + K] = ring[newest]
        products = self.products[:used]
        np.multiply(ring[newest : newest + used], self.spectra[:used], out=products)
        np.add.reduce(products, axis=0, out=self.total)
        return np.fft.irfft(self.total, 2 * L, out=self.out)
