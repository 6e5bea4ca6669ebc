"""The Grünwald–Letnikov pending sum and push (paper Eqs. 30-31) on fractional.FastGL's
layout: samples ``x_i`` in column i, the levels' part of each output's sum in the
accumulator column, head weights ``w_0 .. w_head``."""

from __future__ import annotations

from auv_mujoco.laws.jit import law

__all__ = ["gl_pending", "gl_push", "pending_pair", "pending_row"]


@law
def pending_row(xs, acc, w, head, n, d):
    """Row ``d`` of ``sum_{j>=1} w_j x_{n-j}``: accumulator column n plus the head lags
    ``j = 1 .. min(n, head)`` summed in four chains, lag j in chain (j-1) mod 4 with j
    ascending, then ``(c0 + c1) + (c2 + c3)``."""
    k = min(n, head)
    a0 = a1 = a2 = a3 = 0.0
    j = 1
    while j + 3 <= k:
        a0 += w[j] * xs[d, n - j]
        a1 += w[j + 1] * xs[d, n - j - 1]
        a2 += w[j + 2] * xs[d, n - j - 2]
        a3 += w[j + 3] * xs[d, n - j - 3]
        j += 4
    if j <= k:
        a0 += w[j] * xs[d, n - j]
    if j + 1 <= k:
        a1 += w[j + 1] * xs[d, n - j - 1]
    if j + 2 <= k:
        a2 += w[j + 2] * xs[d, n - j - 2]
    return acc[d, n] + ((a0 + a1) + (a2 + a3))


@law
def pending_pair(xs, acc, w, head, n):
    """Rows 0 and 1 of :func:`pending_row` in one pass: the same four chains per row,
    each in the same order, so both values are bit for bit ``pending_row``'s; the eight
    independent chains overlap (the head sum is bound by the latency of its additions,
    not by their count)."""
    k = min(n, head)
    a0 = a1 = a2 = a3 = 0.0
    b0 = b1 = b2 = b3 = 0.0
    j = 1
    while j + 3 <= k:
        w0, w1, w2, w3 = w[j], w[j + 1], w[j + 2], w[j + 3]
        a0 += w0 * xs[0, n - j]
        a1 += w1 * xs[0, n - j - 1]
        a2 += w2 * xs[0, n - j - 2]
        a3 += w3 * xs[0, n - j - 3]
        b0 += w0 * xs[1, n - j]
        b1 += w1 * xs[1, n - j - 1]
        b2 += w2 * xs[1, n - j - 2]
        b3 += w3 * xs[1, n - j - 3]
        j += 4
    if j <= k:
        a0 += w[j] * xs[0, n - j]
        b0 += w[j] * xs[1, n - j]
    if j + 1 <= k:
        a1 += w[j + 1] * xs[0, n - j - 1]
        b1 += w[j + 1] * xs[1, n - j - 1]
    if j + 2 <= k:
        a2 += w[j + 2] * xs[0, n - j - 2]
        b2 += w[j + 2] * xs[1, n - j - 2]
    return acc[0, n] + ((a0 + a1) + (a2 + a3)), acc[1, n] + ((b0 + b1) + (b2 + b3))


@law
def gl_pending(op, n):
    """(x, y) pending sum for sample n of a two-row operator (:class:`GLArrays`)."""
    return pending_pair(op.samples, op.accumulator, op.weights, op.head, n)


@law
def gl_push(op, n, gx, gy, px, py):
    """Store sample n = (gx, gy) and return D^mu there, ``h^-mu (g_n + pending)``, given
    its pending sum (px, py)."""
    op.samples[0, n] = gx
    op.samples[1, n] = gy
    return (gx + px) * op.scale, (gy + py) * op.scale
