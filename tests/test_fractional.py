"""Grünwald–Letnikov operator against closed forms and its own identities (Eqs. 30-31)."""

from math import gamma

import numpy as np
import pytest

from auv_mujoco.errors import ConfigError
from auv_mujoco.fractional import FastGL, GLStream, gl_weights, grunwald_letnikov


def _error_at_one(mu, k, h):
    t = np.arange(0.0, 1.0 + h / 2, h)
    exact = gamma(k + 1) / gamma(k + 1 - mu)  # D^mu t^k at t = 1
    return abs(grunwald_letnikov(t**k, mu, h)[-1] - exact)


@pytest.mark.parametrize("mu", [0.5, 1.5])
@pytest.mark.parametrize("k", [1, 2, 3])
def test_first_order_convergence_to_closed_form(mu, k):
    errors = [_error_at_one(mu, k, h) for h in (1e-2, 1e-3, 1e-4)]
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(9.0 < r < 11.0 for r in ratios), (errors, ratios)
    assert errors[-1] < 1e-3


def test_weights_are_generalized_binomials():
    from math import comb
    # integer order: the weights are (-1)^j C(2, j), zero beyond j = 2
    np.testing.assert_allclose(gl_weights(2.0, 5), [(-1) ** j * comb(2, j) if j <= 2 else 0
                                                    for j in range(5)], atol=1e-15)
    w = gl_weights(0.5, 4)
    np.testing.assert_allclose(w, [1.0, -0.5, -0.125, -0.0625])


@pytest.mark.parametrize("mu", [0.3, 1.5])
def test_streaming_equals_batch(mu):
    x = np.random.default_rng(1).normal(size=(3000, 2))
    batch = grunwald_letnikov(x, mu, 0.01)
    stream = GLStream(mu, 0.01, dim=2, capacity=5)  # forces several regrowths
    out = np.array([stream.push(v) for v in x])
    assert np.max(np.abs(out - batch)) <= 1e-10 * np.max(np.abs(batch))


def test_pending_sum_is_next_output_minus_current_term():
    x = np.random.default_rng(2).normal(size=50)
    stream = GLStream(1.5, 0.1)
    for v in x[:-1]:
        stream.push(v)
    expected = grunwald_letnikov(x, 1.5, 0.1)[-1]
    assert stream.pending_sum()[0] == pytest.approx(expected * 0.1**1.5 - x[-1], rel=1e-12)


@pytest.mark.parametrize("mu", [0.5, 1.5])
def test_backward_difference_raises_order_by_one(mu):
    h = 1e-3
    x = np.random.default_rng(3).normal(size=4000)
    d_mu = grunwald_letnikov(x, mu, h)
    d_next = grunwald_letnikov(x, mu + 1.0, h)
    backward = np.diff(d_mu, prepend=0.0) / h
    assert np.max(np.abs(backward - d_next)) <= 1e-10 * np.max(np.abs(d_next))


def test_window_matches_truncated_sum_and_bounds_its_error():
    h, L = 0.01, 100
    x = np.sin(np.arange(2000) * h)
    windowed = GLStream(1.5, h, window=L)
    out = np.array([windowed.push(v)[0] for v in x])
    w = gl_weights(1.5, L + 1)
    for n in (0, 50, L, 1999):
        j = np.arange(min(n, L) + 1)
        assert out[n] == pytest.approx((w[j] @ x[n - j]) * h**-1.5, rel=1e-12, abs=1e-12)
    full = grunwald_letnikov(x, 1.5, h)
    # tail of the weights beyond L times max|x| bounds the truncation error
    tail = np.abs(gl_weights(1.5, len(x))[L + 1:]).sum() * h**-1.5
    assert np.max(np.abs(out - full)) <= tail


def test_fft_path_equals_direct_sum():
    x = np.random.default_rng(4).normal(size=3001)
    fast = grunwald_letnikov(x, 1.5, 0.01)
    w = gl_weights(1.5, len(x))
    for n in (0, 1, 1500, 2999, 3000):
        direct = w[: n + 1] @ x[n::-1] * 0.01**-1.5
        assert fast[n] == pytest.approx(direct, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("bad, field", [
    (dict(samples=[], mu=0.5, h=0.1), "samples"),
    (dict(samples=[1.0, np.nan], mu=0.5, h=0.1), "samples"),
    (dict(samples=[1.0, 2.0], mu=0.5, h=0.0), "h"),
    (dict(samples=[1.0, 2.0], mu=float("inf"), h=0.1), "mu"),
])
def test_batch_rejects_bad_input(bad, field):
    with pytest.raises(ConfigError, match=field):
        grunwald_letnikov(**bad)


# --- hand values and closed forms on every implementation -----------------------------------
def _recursion(mu, n):
    """w_0 = 1, w_j = w_(j-1) (1 - (mu + 1) / j), one multiplication at a time."""
    w = [1.0]
    for j in range(1, n):
        w.append(w[-1] * (1.0 - (mu + 1.0) / j))
    return np.array(w)


def test_weights_hand_values_for_the_paper_order():
    # mu = 1.5: 1, -1.5, -1.5 (1 - 2.5/2) = 0.375, 0.375 (1 - 2.5/3) = 0.0625, 0.0625 * 0.375
    np.testing.assert_allclose(gl_weights(1.5, 5), [1.0, -1.5, 0.375, 0.0625, 0.0234375],
                               rtol=1e-15)
    np.testing.assert_array_equal(gl_weights(1.5, 1), [1.0])
    np.testing.assert_allclose(gl_weights(1.0, 4), [1.0, -1.0, 0.0, 0.0], atol=1e-16)


@pytest.mark.parametrize("mu", [-0.5, 0.3, 0.5, 1.0, 1.5, 1.9, 2.5])
def test_weights_follow_the_recursion_and_binomials(mu):
    w = gl_weights(mu, 60)
    np.testing.assert_allclose(w, _recursion(mu, 60), rtol=1e-13, atol=1e-300)
    # (-1)^j binom(mu, j) = (-1)^j Gamma(mu + 1) / (Gamma(j + 1) Gamma(mu - j + 1))
    for j in (1, 2, 3, 7):
        binom = 1.0
        for i in range(j):
            binom *= (mu - i) / (i + 1)
        assert w[j] == pytest.approx((-1) ** j * binom, rel=1e-13)
    # partial sums of order-mu weights are the order-(mu - 1) weights
    np.testing.assert_allclose(np.cumsum(w), gl_weights(mu - 1.0, 60), rtol=1e-11, atol=1e-15)


def _closed_form_cases():
    # D^mu t^k = Gamma(k + 1) / Gamma(k + 1 - mu) t^(k - mu), lower terminal 0
    return [(mu, k) for mu in (0.5, 1.5) for k in (0, 1, 2)]


def _power_derivative(mu, k, t):
    return gamma(k + 1) / gamma(k + 1 - mu) * t ** (k - mu)


def _operators(mu, h):
    """The three implementations, each as ``samples -> D^mu at every sample``."""
    fast = FastGL(mu, h, capacity=16)
    stream = GLStream(mu, h, capacity=16)
    return {
        "batch": lambda x: grunwald_letnikov(x, mu, h),
        "stream": lambda x: np.array([stream.push(v)[0] for v in x]),
        "fast": lambda x: np.array([fast.push(v)[0] for v in x]),
    }


@pytest.mark.parametrize("kind", ["batch", "stream", "fast"])
@pytest.mark.parametrize("mu, k", _closed_form_cases())
def test_power_law_closed_form(kind, mu, k):
    h = 1e-3
    t = np.arange(0.0, 1.0 + h / 2, h)
    d = _operators(mu, h)[kind](t**k)
    # first order in h: at t = 0.5 and 1 the error is below 2 h (relative to the value)
    for n in (500, 1000):
        exact = _power_derivative(mu, k, t[n])
        assert d[n] == pytest.approx(exact, rel=2e-3 if k else 5e-3), (n, d[n], exact)


@pytest.mark.parametrize("kind", ["batch", "stream", "fast"])
def test_integer_orders_are_backward_differences(kind):
    h = 0.1
    x = np.array([0.0, 1.0, 4.0, 9.0, 16.0, 25.0])  # the squares n^2
    d1 = _operators(1.0, h)[kind](x)
    np.testing.assert_allclose(d1, np.diff(x, prepend=0.0) / h, rtol=1e-13, atol=1e-12)
    d2 = _operators(2.0, h)[kind](x)
    second = (x - 2 * np.concatenate([[0.0], x[:-1]]) + np.concatenate([[0.0, 0.0], x[:-2]]))
    np.testing.assert_allclose(d2, second / h**2, rtol=1e-13, atol=1e-10)


def test_hand_sum_for_three_samples():
    # mu = 1.5, h = 0.25: h^-mu = 8. D at n = 2 of (1, 2, 4): 8 (4 - 1.5 * 2 + 0.375 * 1)
    x = np.array([1.0, 2.0, 4.0])
    expected = [8.0, 8.0 * (2.0 - 1.5), 8.0 * (4.0 - 3.0 + 0.375)]
    np.testing.assert_allclose(grunwald_letnikov(x, 1.5, 0.25), expected, rtol=1e-15)
    for op in (GLStream(1.5, 0.25), FastGL(1.5, 0.25)):
        np.testing.assert_allclose([op.push(v)[0] for v in x], expected, rtol=1e-15)
        assert op.n == 3
        # pending sum for a 4th sample: -1.5 * 4 + 0.375 * 2 + 0.0625 * 1
        assert op.pending_sum()[0] == pytest.approx(-6.0 + 0.75 + 0.0625, rel=1e-15)
        op.reset()
        assert op.n == 0 and op.push(3.0)[0] == pytest.approx(24.0, rel=1e-15)


def test_window_error_bound_hand_value():
    from auv_mujoco.fractional import window_error_bound

    # W = 2, mu = 1.5: |w^(0.5)_2| = 0.125 (weights of order 0.5: 1, -0.5, -0.125)
    assert window_error_bound(1.5, 1.0, 2) == pytest.approx(0.125, rel=1e-15)
    assert window_error_bound(1.5, 0.25, 2) == pytest.approx(0.125 * 8.0, rel=1e-15)
    # W = 3: |w^(0.5)_3| = 0.125 (1 - 1.5 / 3) = 0.0625
    assert window_error_bound(1.5, 1.0, 3) == pytest.approx(0.0625, rel=1e-15)
    with pytest.raises(ConfigError, match="mu"):
        window_error_bound(0.0, 1.0, 5)


@pytest.mark.parametrize("op", [GLStream, FastGL])
def test_window_keeps_exactly_the_last_lags(op):
    # window W = 2: D_n = h^-mu (x_n + w_1 x_(n-1) + w_2 x_(n-2)), older samples forgotten
    gl = op(1.5, 1.0, window=2)
    x = [5.0, -1.0, 2.0, 7.0, 3.0]
    out = [gl.push(v)[0] for v in x]
    expected = [5.0, -1.0 - 7.5, 2.0 + 1.5 + 1.875, 7.0 - 3.0 - 0.375, 3.0 - 10.5 + 0.75]
    np.testing.assert_allclose(out, expected, rtol=1e-15)


# --- the compiled Grünwald–Letnikov kernels -------------------------------------------------
def _kernels():
    pytest.importorskip("numba", reason="the compiled kernels need numba")
    import kernel_api

    return kernel_api


@pytest.mark.parametrize("head", [1, 2, 3, 4, 5, 8])
def test_kernel_pending_sum_is_the_direct_sum(head):
    K = _kernels()
    rng = np.random.default_rng(head)
    n_max = 13
    xs = rng.normal(size=(2, n_max + 1))
    acc = rng.normal(size=(2, 3 * (n_max + 1)))
    w = gl_weights(1.5, head + 1)
    for n in range(n_max + 1):
        k = min(n, head)
        expected = acc[:, n] + np.array([sum(w[j] * xs[d, n - j] for j in range(1, k + 1))
                                         for d in range(2)])
        np.testing.assert_allclose(K.gl_pending(xs, acc, w, head, n), expected,
                                   rtol=1e-14, atol=1e-14)


def test_kernel_push_stores_the_sample_and_scales():
    K = _kernels()
    xs, acc = np.zeros((2, 4)), np.zeros((2, 12))
    w = gl_weights(1.5, 4)
    mem = np.zeros(K.MEMORY_SIZE)
    mem[K.MEM_PEND_N] = -1.0
    out = [K.gl_push(xs, acc, w, 3, 8.0, n, gx, gy, mem)
           for n, (gx, gy) in enumerate([(1.0, -1.0), (2.0, 0.0), (4.0, 3.0)])]
    np.testing.assert_allclose(out, [(8.0, -8.0), (4.0, 12.0), (8.0 * 1.375, 8.0 * 2.625)],
                               rtol=1e-15)
    np.testing.assert_array_equal(xs[:, :3], [[1.0, 2.0, 4.0], [-1.0, 0.0, 3.0]])
    # a pending sum cached for sample n in mem is used instead of the history
    mem[K.MEM_PEND_N], mem[K.MEM_PEND_X], mem[K.MEM_PEND_Y] = 3.0, 0.5, -0.25
    assert K.gl_push(xs, acc, w, 3, 8.0, 3, 1.0, 1.0, mem) == (12.0, 6.0)
    # without a cache (an empty mem) the history is summed
    px, py = K.gl_pending(xs, acc, w, 3, 3)
    assert K.gl_push(xs, acc, w, 3, 8.0, 3, 1.0, 1.0, mem[:0]) == (8.0 * (1 + px),
                                                                  8.0 * (1 + py))


@pytest.mark.parametrize("mu, k", [(1.5, 2), (0.5, 1)])
def test_kernel_push_with_block_updates_meets_the_closed_form(mu, k):
    # the compiled loop's scheme: kernel pushes, FastGL.commit at every block boundary
    K = _kernels()
    h = 1e-3
    t = np.arange(0.0, 1.0 + h / 2, h)
    gl = FastGL(mu, h, dim=2, capacity=t.shape[0])
    mem = np.zeros(K.MEMORY_SIZE)
    mem[K.MEM_PEND_N] = -1.0
    out = np.empty((t.shape[0], 2))
    for n, tn in enumerate(t):
        out[n] = K.gl_push(gl.samples, gl.accumulator, gl.head_weights, gl.head, gl.scale, n,
                           tn**k, -2.0 * tn**k, mem)
        if (n + 1) % gl.block == 0:
            gl.commit(n + 1)
    exact = _power_derivative(mu, k, t[[500, 1000]])
    np.testing.assert_allclose(out[[500, 1000], 0], exact, rtol=2e-3)
    np.testing.assert_allclose(out[[500, 1000], 1], -2.0 * exact, rtol=2e-3)
    direct = grunwald_letnikov(np.stack([t**k, -2.0 * t**k], axis=1), mu, h)
    np.testing.assert_allclose(out, direct, rtol=1e-10, atol=1e-10 * np.max(np.abs(direct)))


def test_order_range_is_open_zero_to_two():
    from auv_mujoco.fractional import check_order

    for mu in (1e-9, 0.5, 1.0, 1.5, 1.999):
        assert check_order(mu) == mu
    for mu in (0.0, -0.5, 2.0, 2.5):
        with pytest.raises(ConfigError, match=r"\(0, 2\)"):
            check_order(mu)
