"""Tuning throughput: trials per second and the share of wall time inside simulation.

A hybrid study at 20 s simulated per trial (the tuner's default scenario), on a fresh
storage of each kind the tuner supports on one machine (the default SQLite file, and a
journal file: ``--storage journal:PATH``), with 1 and with 2 worker processes. For each
it prints trials/s, the share of the workers' wall time spent inside simulate() (the
rest is Optuna's sampler and storage, the objectives, process start-up and the claim
lock), the per-trial overhead, the share of the workers' own time once started (process
start-up and imports excluded: what a long study approaches) with that start-up, and the
1,000-trial study's time extrapolated from the measured rate (labelled as such). A last
row amortises the overhead over 5 simulations per trial (``--seeds 0:4``, robust
objectives) on the journal.

    python benchmarks/bench_tune.py [--trials 150] [--duration 20]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from auv_mujoco.tune.driver import run_study
from auv_mujoco.tune.report import write_outputs
from auv_mujoco.tune.spec import TuneSpec

STORAGES = ("sqlite", "journal")


def measure(trials: int, workers: int, duration: float, root: Path, storage: str,
            seeds=(0,)):
    out = root / f"{storage}-w{workers}-s{len(seeds)}"
    url = f"journal:{out / 'study.journal'}" if storage == "journal" else None
    spec = TuneSpec(trials=trials, workers=workers, duration=duration, confirm=False,
                    out=out, storage=url, seeds=seeds)
    start = time.perf_counter()
    study, run = run_study(spec)
    wall = time.perf_counter() - start
    return spec, study, run, wall


def row(label: str, run, wall: float, workers: int, sims: int) -> None:
    rate = run.run / wall
    per_sim = run.sim_s / run.run
    overhead = workers * wall / run.run - per_sim
    steady = run.sim_s / run.worker_s
    startup = wall - run.worker_s / workers
    print(f"{label:<23} {run.run:>4} trials in {wall:5.1f} s: {rate:6.2f} trials/s, "
          f"{100 * run.sim_share:3.0f} % inside simulation ({1e3 * per_sim:4.0f} ms simulated "
          f"per trial in {sims} run(s), {1e3 * overhead:4.0f} ms overhead per trial); "
          f"{100 * steady:3.0f} % of the workers' time after their {startup:.1f} s start-up; "
          f"1,000 trials (extrapolated): {1000 / rate / 60:.1f} min")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=150, help="trials per measurement (150)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated s per trial (20)")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        for storage in STORAGES:
            for workers in (1, 2):
                spec, study, run, wall = measure(args.trials, workers, args.duration, root,
                                                 storage)
                row(f"{storage}, {workers} worker(s)", run, wall, workers, 1)
                if storage == "sqlite" and workers == 1:
                    kept = spec, study
        seeds = tuple(range(5))
        _, _, run, wall = measure(max(10, args.trials // 4), 1, args.duration, root,
                                  "journal", seeds)
        row("journal, 1, seeds 0:4", run, wall, 1, len(seeds))
        spec, study = kept
        start = time.perf_counter()
        write_outputs(study, spec)
        print(f"outputs of the {args.trials}-trial study (tables, figures, 4 baselines, "
              f"report): {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
