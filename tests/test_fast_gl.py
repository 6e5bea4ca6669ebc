"""FastGL (exact streaming GL by blocked FFT) against the direct full-memory sum (Eqs. 30-31)."""

import importlib.util
import math

import numpy as np
import pytest

from auv_mujoco.errors import ConfigError
from auv_mujoco.fractional import (
    FastGL,
    GLStream,
    gl_weights,
    grunwald_letnikov,
    window_error_bound,
)

ORDERS = [0.3, 0.5, 1.5, 1.9]
TOL = 1e-12


def _direct(x, mu):
    """Correctly rounded ``sum_j w_j x_{n-j}`` (math.fsum) and ``sum_j |w_j x_{n-j}|``."""
    n = x.shape[0]
    w = gl_weights(mu, n)
    cols = x.reshape(n, -1)
    exact = np.array([[math.fsum(w[: k + 1] * cols[k::-1, d]) for d in range(cols.shape[1])]
                      for k in range(n)])
    scale = np.array([np.abs(w[: k + 1]) @ np.abs(cols[k::-1]) for k in range(n)])
    return exact, scale


def _stream(op, x):
    return np.array([op.push(v) for v in x]) / op.scale


@pytest.mark.parametrize("mu", ORDERS)
@pytest.mark.parametrize("block, partitions", [(1, 1), (4, 3), (16, 7)])
def test_equals_direct_sum_on_random_signals(mu, block, partitions):
    # Lengths straddle level boundaries: blocks of 4, 16, 64, 256 (K = 3) or 16, 128, 1024.
    x = np.random.default_rng(int(10 * mu) + block).normal(size=(1100, 2))
    exact, scale = _direct(x, mu)
    fast = _stream(FastGL(mu, 1.0, dim=2, block=block, partitions=partitions, capacity=3), x)
    assert np.all(np.abs(fast - exact) <= TOL * scale)
    assert np.max(np.abs(fast - exact)) <= TOL * np.max(np.abs(exact))


@pytest.mark.parametrize("n", [1, 2, 255, 256, 257, 2047, 2048, 2049, 2305])
def test_default_levels_straddling_block_boundaries(n):
    x = np.random.default_rng(n).normal(size=n)
    exact, scale = _direct(x, 1.5)
    fast = _stream(FastGL(1.5, 1e-3, capacity=8), x)[:, 0]
    assert np.all(np.abs(fast - exact[:, 0]) <= TOL * scale[:, 0])


def test_scalar_history_across_three_levels_matches_batch():
    # Blocks of 256, 2048, 16384: the third level first closes at n = 16384.
    x = np.random.default_rng(7).normal(size=17000)
    h = 1e-3
    fast = np.array([v[0] for v in map(FastGL(1.5, h, capacity=100).push, x)])
    batch = grunwald_letnikov(x, 1.5, h)
    assert np.max(np.abs(fast - batch)) <= TOL * np.max(np.abs(batch))


def test_pending_sum_is_the_next_sum_without_its_own_term():
    x = np.random.default_rng(3).normal(size=(700, 2))
    op = FastGL(0.5, 0.01, dim=2, block=8, partitions=3)
    w = gl_weights(0.5, 701)
    for n, v in enumerate(x):
        pending = op.pending_sum()
        expected = w[1 : n + 1] @ x[n - 1 :: -1] if n else np.zeros(2)
        np.testing.assert_allclose(pending, expected, rtol=0, atol=1e-13)
        assert np.array_equal(op.push(v), (v + pending) * op.scale)


def test_commit_protocol_reproduces_push_bit_for_bit():
    """A kernel writing samples and summing the head in order gives push()'s values."""
    x = np.random.default_rng(5).normal(size=(600, 2))
    ref = FastGL(1.5, 1e-3, dim=2, block=16, capacity=600)
    expected = np.array([ref.push(v) for v in x])
    op = FastGL(1.5, 1e-3, dim=2, block=16, capacity=600)
    got = []
    for n, v in enumerate(x):
        chains = [np.zeros(2)] * 4  # the kernels' order: lag j in chain (j-1) mod 4
        for j in range(1, min(n, op.head) + 1):
            r = (j - 1) % 4
            chains[r] = chains[r] + op.head_weights[j] * op.samples[:, n - j]
        head = (chains[0] + chains[1]) + (chains[2] + chains[3])
        got.append((v + (op.accumulator[:, n] + head)) * op.scale)
        op.samples[:, n] = v
        if (n + 1) % op.block == 0 or n + 1 == len(x):
            op.commit(n + 1)
    assert np.array_equal(np.array(got), expected)


def test_commit_refuses_to_skip_a_block_update():
    op = FastGL(1.5, 1e-3, block=16, capacity=100)
    with pytest.raises(ConfigError, match=r"^n=17 is invalid: expected an integer in \[0, 16\]"):
        op.commit(17)
    op.commit(16)
    assert op.n == 16


@pytest.mark.parametrize("window", [1, 5, 128, 300, 1000])
def test_window_equals_the_direct_windowed_sum(window):
    x = np.random.default_rng(window).normal(size=(2500, 2))
    fast = np.array([v for v in map(FastGL(1.5, 0.01, dim=2, window=window, block=64).push, x)])
    direct = np.array([v for v in map(GLStream(1.5, 0.01, dim=2, window=window).push, x)])
    assert np.max(np.abs(fast - direct)) <= TOL * np.max(np.abs(direct))


@pytest.mark.parametrize("mu", ORDERS)
def test_window_error_is_bounded_and_the_bound_is_attained(mu):
    h, W = 1e-3, 200
    ones = np.ones(20_000)  # a constant signal attains the bound as n -> infinity
    windowed = np.array([v[0] for v in map(FastGL(mu, h, window=W).push, ones)])
    error = np.abs(windowed - grunwald_letnikov(ones, mu, h))
    bound = window_error_bound(mu, h, W)
    assert error.max() <= bound * (1 + 1e-9)
    tail = abs(gl_weights(mu - 1.0, len(ones))[-1]) * h**-mu  # what the window cannot see
    assert error[-1] == pytest.approx(bound - tail, rel=1e-9)
    x = np.random.default_rng(1).uniform(-1, 1, 20_000)
    err_x = np.abs(np.array([v[0] for v in map(FastGL(mu, h, window=W).push, x)])
                   - grunwald_letnikov(x, mu, h))
    assert err_x.max() <= bound * np.abs(x).max()


def test_window_bound_is_the_tail_sum_of_the_weights():
    # ~ W^-mu / |Gamma(1 - mu)| h^-mu: at mu = 1.5, h = 1 ms, W = 1000 it is 0.28 max|x|.
    h, W = 1e-3, 1000
    assert window_error_bound(1.5, h, W) == pytest.approx(
        W**-1.5 / abs(math.gamma(-0.5)) * h**-1.5, rel=1e-3)
    assert 0.28 < window_error_bound(1.5, h, W) < 0.29
    tail = gl_weights(1.5, 10**6)[W + 1 :].sum()  # the bound is the (one-signed) tail sum
    assert window_error_bound(1.5, h, W) == pytest.approx(abs(tail) * h**-1.5, rel=1e-3)


def test_reset_and_regrowth():
    x = np.random.default_rng(9).normal(size=3000)
    op = FastGL(1.9, 1e-2, capacity=1)
    first = np.array([op.push(v) for v in x])
    op.reset()
    again = np.array([op.push(v) for v in x])
    assert np.array_equal(first, again)


@pytest.mark.parametrize("kwargs, field", [
    (dict(mu=float("nan"), h=1e-3), "mu"), (dict(mu=1.5, h=0.0), "h"),
    (dict(mu=1.5, h=1e-3, block=0), "block"), (dict(mu=1.5, h=1e-3, window=0), "window"),
    (dict(mu=1.5, h=1e-3, partitions=0), "partitions"), (dict(mu=1.5, h=1e-3, dim=0), "dim"),
])
def test_bad_arguments_name_the_field(kwargs, field):
    with pytest.raises(ConfigError) as info:
        FastGL(**kwargs)
    assert info.value.field == field


def test_window_error_bound_needs_a_positive_order():
    with pytest.raises(ConfigError, match=r"^mu=-0.5 is invalid"):
        window_error_bound(-0.5, 1e-3, 10)


def test_batch_is_exact_at_every_sampled_index_of_a_long_signal():
    n = (1 << 18) + 3  # just past a power of two: the zero-padded FFT doubles twice
    x = np.random.default_rng(11).normal(size=n)
    h = 1.0 / n
    batch = grunwald_letnikov(x, 1.5, h) * h**1.5
    w = gl_weights(1.5, n)
    for k in [0, 1, 2, 255, 256, 257, n // 2, n - 2, n - 1, *range(1000, n, 37_119)]:
        terms = w[: k + 1] * x[k::-1]
        assert abs(batch[k] - math.fsum(terms)) <= TOL * np.abs(terms).sum()


@pytest.mark.skipif(importlib.util.find_spec("differint") is None,
                    reason="differint not installed (benchmark-only: pip install differint)")
def test_differint_convolves_circularly_ours_does_not():
    from differint.differint import GL

    n, mu = 4096, 1.5
    t = np.linspace(0.0, 1.0, n)
    f = 1.0 + t  # smooth: the wrapped-around tail of the weights is not negligible
    h = 1.0 / (n - 1)
    ours = grunwald_letnikov(f, mu, h)
    theirs = GL(mu, f, 0.0, 1.0, n)
    w = gl_weights(mu, n)
    k = n // 4
    terms = w[: k + 1] * f[k::-1] * h**-mu
    exact = math.fsum(terms)
    assert abs(ours[k] - exact) <= TOL * np.abs(terms).sum()  # rounding of the terms only
    assert abs(theirs[k] - exact) > 1.0 * abs(exact)  # circular wrap corrupts the interior
    assert theirs[-1] == pytest.approx(ours[-1], rel=1e-9)  # the last sample does not wrap


def test_reserve_grows_only_when_needed():
    gl = FastGL(1.5, 1e-3, dim=2, capacity=8)
    samples = gl.samples
    gl.reserve(8)  # already room: the very same buffers (kernels may hold them)
    assert gl.samples is samples and gl.samples.shape == (2, 8)
    gl.reserve(3)
    assert gl.samples is samples
    gl.reserve(20)
    assert gl.samples.shape[1] >= 20 and gl.accumulator.shape[1] == 3 * gl.samples.shape[1]
    x = np.random.default_rng(5).normal(size=(20, 2))
    out = np.array([gl.push(v) for v in x])
    np.testing.assert_allclose(out, grunwald_letnikov(x, 1.5, 1e-3), rtol=1e-12, atol=1e-9)
