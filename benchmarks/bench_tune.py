"""Tuning throughput: trials per second and the share of wall time inside simulation.

A hybrid study at 20 s simulated per trial (the tuner's default scenario), on a fresh
SQLite storage, with 1 and with 2 worker processes. For each it prints trials/s, the
share of the workers' wall time spent inside simulate() (the rest is Optuna's sampler
and storage, process start-up and the claim lock), the per-trial overhead, and the
1,000-trial study's time extrapolated from the measured rate (labelled as such).

    python benchmarks/bench_tune.py [--trials 60] [--duration 20]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from auv_mujoco.tune.driver import run_study
from auv_mujoco.tune.report import write_outputs
from auv_mujoco.tune.spec import TuneSpec


def measure(trials: int, workers: int, duration: float, root: Path):
    spec = TuneSpec(trials=trials, workers=workers, duration=duration, confirm=False,
                    out=root / f"w{workers}")
    start = time.perf_counter()
    study, run = run_study(spec)
    wall = time.perf_counter() - start
    return spec, study, run, wall


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=60, help="trials per measurement (60)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated s per trial (20)")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        for workers in (1, 2):
            spec, study, run, wall = measure(args.trials, workers, args.duration, root)
            rate = run.run / wall
            per_sim = run.sim_s / run.run
            overhead = workers * wall / run.run - per_sim
            print(f"{workers} worker(s): {run.run} trials in {wall:.1f} s: {rate:.2f} trials/s, "
                  f"{100 * run.sim_share:.0f} % of the workers' time inside simulation "
                  f"({1e3 * per_sim:.0f} ms simulated per trial, {1e3 * overhead:.0f} ms "
                  "overhead per trial)")
            print(f"  1,000-trial study at this rate (extrapolated): "
                  f"{1000 / rate / 60:.1f} min")
        start = time.perf_counter()
        write_outputs(study, spec)
        print(f"outputs of the {args.trials}-trial study (tables, figures, 4 baselines, "
              f"report): {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
