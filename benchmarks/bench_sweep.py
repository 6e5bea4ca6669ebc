"""Sweep throughput: one local worker vs two vs a two-worker Dask cluster.

Target: two local workers >= 1.8x one worker on a 16-run sweep. Each mode computes the
same 16 runs (fsmc and hybrid x 8 seeds, noise 10 N, the paper's full 628 s path at
1 ms by default) from scratch into a fresh directory.

- ``cold``: ``run_sweep(workers=N)`` end to end, including starting the pool (each
  worker imports numpy, numba and auv_mujoco and loads the compiled kernels from
  numba's cache: a fixed start-up ``S`` that N workers pay at once, so a cold pool's
  speedup is at most ``(S + 16 r) / (S + 8 r)`` for runs of ``r`` seconds).
- ``warm``: the executor is started and every worker has run one tiny simulation before
  timing: the throughput of the pool itself. The Dask cluster (a ``LocalCluster`` of 2
  worker processes, 1 thread each) is warmed the same way, as an existing cluster
  would be; it is started for its own measurement only (idle, it takes ~12 % of a core).

Each round also says where a shortfall comes from, measured in that round:

- ``run slowdown``: the mean wall time of one run while two run at once over its mean
  alone (from the records' ``wall_s``): contention for the host's cores and memory;
- ``compute probe`` / ``memory probe``: the same ratio for a pure-Python arithmetic
  loop (no memory traffic) and for numpy copies of 64 MB arrays (memory bandwidth),
  each run alone then in two processes at once: what the host itself costs two
  concurrent processes (1 on two free cores; above 1 on a VM whose vCPUs share
  physical cores or memory bandwidth with other guests);
- ``scheduling``: the runs' summed wall time over (workers x the sweep's wall time):
  the share of the sweep the workers spent inside runs (start-up, idle tails, IPC and
  the parent's file writes are the rest).

Rounds are interleaved, odd rounds timing two workers before one (the machine may be
shared: the load average is printed), and the last line gives the median and best
speedup over the rounds.

    python benchmarks/bench_sweep.py [--duration 628] [--repeat 4]
"""

from __future__ import annotations

import argparse
import concurrent.futures
import multiprocessing
import os
import statistics
import tempfile
import time

from auv_mujoco.sweep import RunConfig, SweepSpec, dask_executor, run_one, run_sweep
from auv_mujoco.sweep.executors import local_executor

DT = 1e-3
WARM_HOLD_S = 0.5  # a warm-up task holds its worker so that every worker gets one
PROBE_LOOPS = 3_000_000  # iterations of the compute probe (~0.3 s of pure Python)
PROBE_COPIES = 10  # round trips of the memory probe between two 64 MB arrays (~0.2 s)


def warm_task(_: int) -> None:
    """Import and run one tiny simulation in a worker, then hold it briefly."""
    run_one(RunConfig("hybrid", duration=10 * DT, dt=DT))
    time.sleep(WARM_HOLD_S)


def warmed(executor, workers: int):
    for future in [executor.submit(warm_task, i) for i in range(workers)]:
        future.result()
    return executor


def compute_probe() -> float:
    """Wall seconds of a pure-Python arithmetic loop (no memory traffic)."""
    start = time.perf_counter()
    s = 0.0
    for i in range(PROBE_LOOPS):
        s += (i * 0.5) % 3.1
    return time.perf_counter() - start


def memory_probe() -> float:
    """Wall seconds of copying 64 MB back and forth (memory bandwidth)."""
    import numpy as np

    a = np.ones(8_000_000)
    b = np.empty_like(a)
    start = time.perf_counter()
    for _ in range(PROBE_COPIES):
        np.copyto(b, a)
        np.copyto(a, b)
    return time.perf_counter() - start


def _call(fn):
    return fn()


def probe_slowdowns(repeat: int = 3) -> tuple[float, float]:
    """(compute, memory): median probe time in two processes at once over alone."""
    ctx = multiprocessing.get_context("spawn")
    out = []
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as ex:
        list(ex.map(time.sleep, [0.1, 0.1]))  # both workers started
        for probe in (compute_probe, memory_probe):
            alone = [ex.submit(probe).result() for _ in range(repeat)]
            pair = [t for _ in range(repeat) for t in ex.map(_call, [probe] * 2)]
            out.append(statistics.median(pair) / statistics.median(alone))
    return out[0], out[1]


def timed(spec: SweepSpec, **where) -> tuple[float, list[float]]:
    """(sweep wall time, each run's own wall time) of ``spec`` computed from scratch."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        report = run_sweep(spec, out, **where)
        wall = time.perf_counter() - start
    if report.failed or report.computed != report.total:
        raise SystemExit(f"benchmark sweep incomplete: {report.computed}/{report.total} "
                         f"computed, failures: {report.failed[:3]}")
    return wall, [r["metrics"]["wall_s"] for r in report.records]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--duration", type=float, default=628.0,
                   help="simulated seconds of each run (default: the paper's 628 s path)")
    p.add_argument("--repeat", type=int, default=4, help="interleaved rounds")
    args = p.parse_args()
    from distributed import LocalCluster

    spec = SweepSpec(controllers=("fsmc", "hybrid"), seeds=tuple(range(8)), noise=(10.0,),
                     duration=args.duration, dt=DT)
    n_runs = len(spec.runs())
    print(f"{n_runs} runs of {args.duration:g} s simulated at dt={DT:g} s; cores: "
          f"{os.cpu_count()}; load average before: {os.getloadavg()[0]:.2f}")
    ratios: dict[str, list[float]] = {"cold": [], "warm": [], "dask": []}
    causes: dict[str, list[float]] = {"run slowdown": [], "compute probe": [],
                                      "memory probe": [], "scheduling (warm, 2 workers)": []}
    for r in range(args.repeat):
        order = (1, 2) if r % 2 == 0 else (2, 1)  # cancels a drift of the host
        cold = {n: timed(spec, workers=n)[0] for n in order}
        warm, runs = {}, {}
        for n in order:
            with local_executor(n) as ex:
                warm[n], runs[n] = timed(spec, executor=warmed(ex, n))
        # The cluster lives only for its own measurement: idle, its scheduler and two
        # workers still take ~12 % of a core (heartbeats, ~100 wake-ups/s per worker),
        # which would slow the local two-worker sweeps on a two-core machine.
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, \
                dask_executor(cluster.scheduler_address) as ex:
            dask = timed(spec, executor=warmed(ex, 2))[0]
        compute, memory = probe_slowdowns()
        slowdown = statistics.mean(runs[2]) / statistics.mean(runs[1])
        scheduling = sum(runs[2]) / (2 * warm[2])
        for key, value in (("cold", cold[1] / cold[2]), ("warm", warm[1] / warm[2]),
                           ("dask", warm[1] / dask)):
            ratios[key].append(value)
        for key, value in zip(causes, (slowdown, compute, memory, scheduling), strict=True):
            causes[key].append(value)
        print(f"round {r}: cold 1 worker {cold[1]:5.2f} s, 2 workers {cold[2]:5.2f} s "
              f"(x{cold[1] / cold[2]:.2f}) | warm {warm[1]:5.2f} s, {warm[2]:5.2f} s "
              f"(x{warm[1] / warm[2]:.2f}) | dask 2 workers {dask:5.2f} s "
              f"(x{warm[1] / dask:.2f} vs warm 1) | run slowdown x{slowdown:.2f}, "
              f"probes: compute x{compute:.2f}, memory x{memory:.2f} | "
              f"scheduling {scheduling:.3f} | load {os.getloadavg()[0]:.2f}", flush=True)
    print("where it goes (median over rounds): " + ", ".join(
        f"{k} {statistics.median(v):.3f}" for k, v in causes.items()))
    print("median speedup over rounds: " + ", ".join(
        f"{k} x{statistics.median(v):.2f} (best x{max(v):.2f})" for k, v in ratios.items()))


if __name__ == "__main__":
    main()
