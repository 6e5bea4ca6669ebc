"""The Grünwald–Letnikov pending sum and push (paper Eqs. 30-31) on fractional.FastGL's
layout: samples ``x_i`` in column i, the levels' part of each output's sum in the
accumulator column, head weights ``w_0 .. w_head``."""

from __future__ import annotations

from auv_mujoco.laws.jit import law

__all__ = ["gl_pending", "gl_push", "pending_row"]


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
def gl_pending(op, n):
    """(x, y) pending sum for sample n of a two-row operator (:class:`GLArrays`)."""
    return (pending_row(op.samples, op.accumulator, op.weights, op.head, n, 0),
            pending_row(op.samples, op.accumulator, op.weights, op.head, n, 1))


@law
def gl_push(op, n, gx, gy, px, py):
    """Store sample n = (gx, gy) and return D^mu there, ``h^-mu (g_n + pending)``, given
    its pending sum (px, py)."""
    op.samples[0, n] = gx
    op.samples[1, n] = gy
    return (gx + px) * op.scale, (gy + py) * op.scale
