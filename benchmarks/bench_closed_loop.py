"""The reference's whole period in closed loop, compiled vs straightforward.

Targets, all measured in this one run (the machine may be shared: the load average is
printed, and the targets are ratios or walls of this run):

- the paper scenario over 628 s at 1 ms with full-memory exact GL (FastGL), through
  ``simulate()`` and therefore the compiled loop: <= 2 s wall per controller;
- >= 100x the straightforward per-step Python implementation: the pure loop
  (``simulate._run_loop``) with the direct O(n)-per-step sum (``GLStream``), timed on two
  shorter runs and extrapolated to 628,000 steps with its measured growth, two ways:
  (fit) ``T(n) = a n + b n^2 / 2`` through the two timings; (timed sums) the longer
  run's time plus, for the remaining steps, its per-step cost without the GL sums plus
  the direct sums' cost timed at histories up to 628,000 samples (two sums per step for
  the discrete law). The table's ratio uses the timed sums (the growth measured where
  it happens); the fit, noisier on a shared machine, is printed below. BLAS runs on one
  thread here
  (``OPENBLAS_NUM_THREADS=1`` unless set): the compiled loop uses one core, and BLAS
  threads on a shared 2-core machine make the direct sums erratic;
- the kernels' compile time: import and first ``simulate()`` in a fresh process with an
  empty numba cache, then with the cache it wrote (``cache=True``); and each kernel the
  main job needs compiled in turn in one fresh process with ``NUMBA_CACHE_DIR`` a fresh
  temporary directory (``--compile-only`` prints just that);
- cost per step of the compiled loop flat within 2x from n = 1e4 to 1e6 history samples:
  the marginal CPU cost per step over steps [n, 2n) from runs of n and 2n steps.

The current pure path (FastGL, flat cost per step) is timed at the longer short length
and extrapolated linearly, for reference. On that length the compiled trajectory is
compared with the pure one ("agree": same operator, bit-level differences only from
numpy's BLAS matmul in ``earth_acceleration_split``) and with the straightforward one
("vs direct": FFT vs direct sums, amplified by the closed loop); ``--agree-s 628``
compares compiled and pure ``simulate()`` over the whole period (minutes).

    python benchmarks/bench_closed_loop.py [--short 5,20] [--flat 1e4,1e5,1e6] [--agree-s S]
        [--compile-only]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads BLAS

import numpy as np  # noqa: E402

from auv_mujoco import simulate  # noqa: E402
from auv_mujoco.controllers import CONTROLLERS, ControllerGains  # noqa: E402
from auv_mujoco.engines import make_engine  # noqa: E402
from auv_mujoco.fractional import GLStream  # noqa: E402
from auv_mujoco.noise import disturbance_sequence  # noqa: E402
from auv_mujoco.params import AUVParams  # noqa: E402
from auv_mujoco.reference import make_reference  # noqa: E402
from auv_mujoco.scenario import Scenario  # noqa: E402
from auv_mujoco.simulate import _run_loop  # noqa: E402

DT = 1e-3
PERIOD_S = 628.0
CONTROLLER_NAMES = ("pd", "fsmc", "hybrid")


def straightforward(name: str):
    """The registered law with the direct O(n)-per-step GL sum."""
    cls = CONTROLLERS[name]
    if not hasattr(cls, "gl_operator"):
        return cls
    return type("Direct" + cls.__name__, (cls,), {"gl_operator": GLStream})


def time_pure(name: str, duration: float, direct: bool) -> tuple[float, tuple]:
    """Wall [s] of the pure loop alone (``_run_loop``) on the paper scenario, and its
    (eta, nu, tau)."""
    scenario = Scenario(duration=duration, dt=DT)
    cls = straightforward(name) if direct else CONTROLLERS[name]
    params = AUVParams()
    ctrl = cls(params, ControllerGains(), make_reference(scenario.reference), DT,
               capacity=scenario.n_steps + 2)
    engine = make_engine("analytic", params, DT)
    E = disturbance_sequence(scenario.n_steps, scenario.noise_std, scenario.seed)
    start = time.perf_counter()
    _, eta, nu, tau = _run_loop(ctrl, engine, scenario, E)
    return time.perf_counter() - start, (eta, nu, tau)


def difference(a: tuple, b: tuple) -> float:
    """Largest relative difference between (eta, nu, tau) triples, scaled by max |b|."""
    return max(np.max(np.abs(x - y)) / np.max(np.abs(y)) for x, y in zip(a, b, strict=True))


def compiled_arrays(name: str, duration: float) -> tuple:
    result = simulate(name, duration=duration, dt=DT, compiled=True)
    return result.eta, result.nu, result.tau


def extrapolate(n1: int, t1: float, n2: int, t2: float, n: int) -> tuple[float, float, float]:
    """Fit ``T = a n + b n^2 / 2`` through two timings; return (T(n), a, b), b >= 0."""
    b = max(0.0, 2.0 * (t2 / n2 - t1 / n1) / (n2 - n1))
    a = t2 / n2 - 0.5 * b * n2
    return a * n + 0.5 * b * n * n, a, b


def direct_sum_cost(history: int, repeat: int = 5) -> float:
    """Wall [s] of one GLStream.pending_sum at ``history`` samples (dim 2)."""
    w = np.random.default_rng(0).random(history + 1)
    buf = np.random.default_rng(1).random((history, 2))
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        w[1:] @ buf
        best = min(best, time.perf_counter() - start)
    return best


def direct_sums(n_from: int, n_to: int, sums_per_step: int) -> float:
    """Wall [s] of the direct sums of steps n_from .. n_to, from timings at histories."""
    histories = np.unique(np.linspace(max(n_from, 1), n_to, 9).astype(int))
    costs = np.array([sums_per_step * direct_sum_cost(int(k)) for k in histories])
    return float(np.sum(0.5 * (costs[1:] + costs[:-1]) * np.diff(histories)))  # trapezoid


def timed_sums_estimate(name: str, n2: int, t2: float, n: int) -> float:
    """The n2-step run's time, then its per-step cost without GL sums plus timed sums."""
    sums = 2 if hasattr(CONTROLLERS[name], "gl_operator") else 0
    if not sums:
        return t2 * n / n2
    base = (t2 - direct_sums(0, n2, sums)) / n2
    return t2 + base * (n - n2) + direct_sums(n2, n, sums)


def compiled_period(name: str) -> tuple[float, float, float]:
    """(simulate() wall, loop wall, simulate() CPU time) of the 628 s compiled run."""
    start, cpu = time.perf_counter(), time.process_time()
    result = simulate(name, duration=PERIOD_S, dt=DT)
    assert result.metadata["compiled"]
    return (time.perf_counter() - start, result.metadata["wall_s"],
            time.process_time() - cpu)


def agreement(name: str, duration: float) -> float:
    """Largest relative difference of eta, nu, tau between compiled and pure simulate()."""
    pure = simulate(name, duration=duration, dt=DT, compiled=False)
    return difference(compiled_arrays(name, duration), (pure.eta, pure.nu, pure.tau))


def marginal_cost(name: str, n: int) -> float:
    """Compiled simulate() CPU cost per step [s] over steps [n, 2n): (T(2n) - T(n)) / n.

    CPU time, not wall, so that other processes on a shared machine do not count.
    """
    costs = []
    for steps in (n, 2 * n):
        best = np.inf
        for _ in range(3 if n < 10**6 else 1):
            start = time.process_time()
            simulate(name, duration=steps * DT, dt=DT)
            best = min(best, time.process_time() - start)
        costs.append(best)
    return (costs[1] - costs[0]) / n


FIRST_CALL = ("import time; start = time.perf_counter(); from auv_mujoco import simulate;"
              " simulate('hybrid', duration=0.01); print(time.perf_counter() - start)")


# Each kernel the main job needs, compiled in turn in one fresh process with an empty
# numba cache: the passive callback, then each engine's kernel of each dynamics family
# (a tiny simulate() each; the first also imports the package and numba).
COLD_KERNELS = (
    ("import auv_mujoco + numba", "import numba; from auv_mujoco import simulate"),
    ("MuJoCo passive callback", "from auv_mujoco.mujoco import capi; capi._compiled()"),
    ("analytic planar kernel", "simulate('hybrid', duration=0.01)"),
    ("analytic free kernel", "simulate('hybrid', duration=0.01, dof=6)"),
    ("mujoco planar kernel", "simulate('hybrid', 'mujoco', duration=0.01)"),
    ("mujoco free kernel", "simulate('hybrid', 'mujoco', duration=0.01, dof=6)"),
)
COLD_SCRIPT = ("import time\nfor label, code in {cases!r}:\n    start = time.perf_counter()\n"
               "    exec(code)\n    print(f'{{time.perf_counter() - start:.3f}} {{label}}')")


def kernel_compile_seconds() -> list[tuple[str, float]]:
    """(label, seconds) of each of :data:`COLD_KERNELS` in one fresh process with
    ``NUMBA_CACHE_DIR`` a fresh temporary directory (a fresh machine's first run)."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        out = subprocess.run([sys.executable, "-c", COLD_SCRIPT.format(cases=COLD_KERNELS)],
                             env=env, check=True, capture_output=True, text=True).stdout
    return [(label, float(seconds)) for seconds, label in
            (line.split(" ", 1) for line in out.splitlines())]


def first_call_seconds() -> tuple[float, float]:
    """Import + first simulate() in a fresh process: (empty numba cache, warm cache)."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        runs = [float(subprocess.run([sys.executable, "-c", FIRST_CALL], env=env, check=True,
                                     capture_output=True, text=True).stdout)
                for _ in range(2)]
    return runs[0], runs[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--short", default="5,20", help="short pure runs [s], two values")
    parser.add_argument("--flat", default="1e4,1e5,1e6", help="history lengths for flatness")
    parser.add_argument("--agree-s", type=float, default=0.0,
                        help="also compare compiled and pure simulate() over this many s")
    parser.add_argument("--compile-only", action="store_true",
                        help="print only the cold compile time of each kernel")
    args = parser.parse_args()
    if args.compile_only:
        for label, seconds in kernel_compile_seconds():
            print(f"{label:28s} {seconds:6.1f} s")
        return
    s1, s2 = (float(v) for v in args.short.split(","))
    n1, n2, n_period = round(s1 / DT), round(s2 / DT), round(PERIOD_S / DT)
    print(f"load average at start: {os.getloadavg()}")
    cold, warm = first_call_seconds()
    print(f"import + first simulate() in a fresh process: {cold:.1f} s with an empty numba"
          f" cache (compiles the kernels), {warm:.2f} s with the cache")
    cells = kernel_compile_seconds()
    print("cold numba cache, each kernel compiled in turn in one fresh process: "
          + ", ".join(f"{label} {seconds:.1f} s" for label, seconds in cells)
          + f"; total {sum(seconds for _, seconds in cells):.1f} s")
    simulate("hybrid", duration=0.01)  # compile / load the kernels outside the timings
    print(f"{'controller':10s} {'compiled s':>10s} {'(loop s)':>9s} {'(CPU s)':>8s}"
          f" {'direct s':>9s} {'ratio':>6s} {'FastGL-pure s':>13s} {'ratio':>6s}"
          f" {'agree':>8s} {'vs direct':>9s}")
    for name in CONTROLLER_NAMES:
        total, loop, cpu = compiled_period(name)
        (t1, _), (t2, direct_run) = time_pure(name, s1, True), time_pure(name, s2, True)
        fit, a, b = extrapolate(n1, t1, n2, t2, n_period)
        slow = timed_sums_estimate(name, n2, t2, n_period)
        t_fast_pure, pure_run = time_pure(name, s2, False)
        pure_fast = t_fast_pure * n_period / n2
        compiled_run = compiled_arrays(name, s2)
        print(f"{name:10s} {total:10.2f} {loop:9.2f} {cpu:8.2f} {slow:9.0f} {slow / total:6.0f}"
              f" {pure_fast:13.0f} {pure_fast / total:6.0f}"
              f" {difference(compiled_run, pure_run):8.1e}"
              f" {difference(compiled_run, direct_run):9.1e}")
        print(f"{'':10s} direct, two-run fit: a = {a * 1e6:.0f} us/step + b = {b * 1e9:.3f}"
              f" ns/step per history sample -> {fit:.0f} s, ratio {fit / total:.0f}")
    flats = [round(float(v)) for v in args.flat.split(",")]
    costs = [marginal_cost("hybrid", n) for n in flats]
    cells = ", ".join(f"n={n:.0e}: {c * 1e6:.2f} us" for n, c in zip(flats, costs, strict=True))
    print(f"compiled hybrid CPU cost per step over [n, 2n): {cells};"
          f" max/min = {max(costs) / min(costs):.2f}")
    if args.agree_s:
        cells = ", ".join(f"{name} {agreement(name, args.agree_s):.1e}"
                          for name in CONTROLLER_NAMES)
        print(f"compiled vs pure simulate() over {args.agree_s:g} s, largest relative"
              f" difference of eta, nu, tau: {cells}")
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
