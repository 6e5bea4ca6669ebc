"""Grünwald–Letnikov operators: batch vs differint, streaming cost vs history.

Measured in this one run (the load average is printed):

1. Batch ``grunwald_letnikov`` on 1e6 samples against ``differint.GL`` (if installed:
   ``pip install differint``; it is not a dependency), best of ``--repeat``; both checked
   against the correctly rounded direct sum (``math.fsum``) at sampled indices, the error
   scaled by ``sum_j |w_j x_{n-j}|``. differint convolves circularly (no zero padding),
   so its interior samples are wrong. Target: ours no slower, and exact at every sample.
2. Streaming cost per step against the history length n: FastGL driven as the compiled
   loop drives it (the laws ``gl_pending`` / ``gl_push`` for each sample, block updates at
   every multiple of B through ``commit``), amortised over steps [n, 2n) for n = 1e4,
   1e5, 1e6, beside the direct O(n) sum of GLStream at history n. Target: FastGL flat
   within 2x. (Needs numba; the pure ``FastGL.push`` adds ~20 us of Python per step.)
   BLAS runs on one thread (``OPENBLAS_NUM_THREADS=1`` unless set), as FastGL does.
3. The same over the paper run's 628,000 steps for head lengths B and partitions K:
   why B = 256, K = 7 are the defaults.

    python benchmarks/bench_gl.py [--n 1000000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as bench_closed_loop: one core each

import numpy as np  # noqa: E402

from auv_mujoco.fractional import FastGL, gl_weights, grunwald_letnikov  # noqa: E402
from auv_mujoco.laws.gl import gl_pending, gl_push  # noqa: E402
from auv_mujoco.laws.jit import kernel  # noqa: E402
from auv_mujoco.laws.records import GLArrays  # noqa: E402

MU = 1.5
DT = 1e-3


def best_time(fn, repeat: int) -> tuple[float, np.ndarray]:
    best, out = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


def worst_scaled_error(values: np.ndarray, x: np.ndarray, h: float, indices) -> float:
    """max over indices of |value - exact| / sum_j |w_j x_{k-j}| h^-mu."""
    w = gl_weights(MU, x.shape[0])
    worst = 0.0
    for k in indices:
        terms = w[: k + 1] * x[k::-1] * h**-MU
        worst = max(worst, abs(values[k] - math.fsum(terms)) / np.abs(terms).sum())
    return worst


def batch_section(n: int, repeat: int) -> None:
    x = np.random.default_rng(0).normal(size=n)
    h = 1.0 / (n - 1)
    ours_s, ours = best_time(lambda: grunwald_letnikov(x, MU, h), repeat)
    rng = np.random.default_rng(1)
    indices = sorted({0, 1, 2, n // 4, n // 2, n - 1, *rng.integers(0, n, 12).tolist()})
    print(f"batch GL, {n} samples: ours {ours_s:.3f} s, worst scaled error"
          f" {worst_scaled_error(ours, x, h, indices):.1e} at {len(indices)} indices")
    if importlib.util.find_spec("differint") is None:
        print("  differint not installed (pip install differint): comparison skipped")
        return
    from differint.differint import GL

    theirs_s, theirs = best_time(lambda: GL(MU, x, 0.0, 1.0, n), repeat)
    print(f"  differint.GL {theirs_s:.3f} s, worst scaled error"
          f" {worst_scaled_error(theirs, x, h, indices):.1e}; ours/differint time ="
          f" {ours_s / theirs_s:.2f}")


@kernel()
def _push_block(xs, acc, w, head, scale, n0, n1, data, out):
    op = GLArrays(xs, acc, w, head, scale)
    for n in range(n0, n1):
        px, py = gl_pending(op, n)
        out[0, n], out[1, n] = gl_push(op, n, data[0, n], data[1, n], px, py)


def stream(op: FastGL, x: np.ndarray, stops: list[int]) -> list[float]:
    """Push ``x`` (shape (2, n)) as the compiled loop does; CPU time at each stop (CPU,
    not wall, so that other processes on a shared machine do not count)."""
    B, marks, out = op.block, [], np.empty_like(x)
    stop_set = set(stops)
    _push_block(op.samples, op.accumulator, op.head_weights, op.head, op.scale, 0, 0, x, out)
    start = time.process_time()
    for n in range(0, x.shape[1], B):
        m = min(n + B, x.shape[1])
        _push_block(op.samples, op.accumulator, op.head_weights, op.head, op.scale, n, m,
                    x, out)
        op.commit(m)
        if m in stop_set:
            marks.append(time.process_time() - start)
    return marks


def flatness_section() -> None:
    ns = [10**4, 10**5, 10**6]
    stops = sorted({s for n in ns for s in (n, 2 * n)})
    stops = [s - s % 256 for s in stops]
    total = stops[-1]
    x = np.random.default_rng(2).normal(size=(2, total))
    op = FastGL(MU, DT, dim=2, capacity=total)
    marks = dict(zip(stops, stream(op, x, stops), strict=True))
    print(f"streaming FastGL (B={op.block}, K={op.partitions}, dim 2), cost per step over"
          " [n, 2n):")
    costs = []
    for n in ns:
        lo, hi = n - n % 256, 2 * n - (2 * n) % 256
        costs.append((marks[hi] - marks[lo]) / (hi - lo))
        w, buf = np.random.default_rng(3).random(n), np.random.default_rng(4).random((n, 2))
        direct, _ = best_time(lambda w=w, buf=buf: w @ buf, 5)
        print(f"  n={n:.0e}: FastGL {costs[-1] * 1e6:7.3f} us/step;"
              f" GLStream direct sum {direct * 1e6:9.1f} us/step")
    print(f"  FastGL max/min = {max(costs) / min(costs):.2f} (target <= 2)")


def tuning_section(steps: int) -> None:
    x = np.random.default_rng(5).normal(size=(2, steps))
    print(f"streaming FastGL over {steps} steps (us/step), head B x partitions K:")
    for B in (128, 256, 512):
        cells = []
        for K in (1, 3, 7):
            op = FastGL(MU, DT, dim=2, capacity=steps, block=B, partitions=K)
            wall = stream(op, x, [steps - steps % B])[0]
            cells.append(f"K={K}: {wall / steps * 1e6:.2f}")
        print(f"  B={B:3d}: " + ", ".join(cells))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10**6, help="batch length")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()}")
    batch_section(args.n, args.repeat)
    flatness_section()
    tuning_section(628_000 - 628_000 % 256)
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
