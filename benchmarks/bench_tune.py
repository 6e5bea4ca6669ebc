"""Tuning throughput: trials per second and the share of wall time inside simulation.

A hybrid study at 20 s simulated per trial (the tuner's default scenario), on a fresh
storage of each kind the tuner supports on one machine (the default, a journal file
``OUT/study.journal``, and a SQLite file, ``--storage sqlite:///OUT/study.db``), in this
process (``--workers 0``) and with
1 and 2 worker processes. For each it prints trials/s, the share of the workers' wall
time spent inside simulate() (the rest is Optuna's sampler and storage, the objectives,
process start-up and the claim lock), the overhead per trial, the share of the workers'
own time once started (process start-up and imports excluded: what a long study
approaches) with that start-up, and the 1,000-trial study's time extrapolated from the
measured rate. A row amortises the overhead over 5 simulations per trial (``--seeds
0:5``); the last row *runs* a 1,000-trial study (journal, 2 workers) and prints its
measured time. Every row ends with whether it reaches the aim, 90 % inside simulation.

    python benchmarks/bench_tune.py [--trials 150] [--duration 20] [--long 1000]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from auv_mujoco.tune.driver import run_study
from auv_mujoco.tune.report import write_outputs
from auv_mujoco.tune.spec import TuneSpec

AIM = 0.90
STORAGES = ("journal", "sqlite")
LABELS = {"journal": "journal (default)", "sqlite": "SQLite"}


def measure(trials: int, workers: int, duration: float, root: Path, storage: str,
            seeds=(0,)):
    out = root / f"{storage}-w{workers}-s{len(seeds)}-n{trials}"
    out.mkdir()
    url = None if storage == "journal" else f"sqlite:///{out / 'study.db'}"  # None: default
    spec = TuneSpec(trials=trials, workers=workers, duration=duration, confirm=False,
                    out=out, storage=url, seeds=seeds)
    start = time.perf_counter()
    study, run = run_study(spec)
    wall = time.perf_counter() - start
    return spec, study, run, wall


def row(label: str, run, wall: float, workers: int, sims: int) -> None:
    processes = max(1, workers)
    rate = run.run / wall
    per_sim = run.sim_s / run.run
    overhead = processes * wall / run.run - per_sim
    steady = run.sim_s / run.worker_s
    startup = wall - run.worker_s / processes
    share = run.sim_share
    aim = "reached" if share >= AIM else ("reached after start-up" if steady >= AIM
                                          else "not reached")
    print(f"{label:<34} {run.run:>5} trials in {wall:6.1f} s: {rate:6.2f} trials/s, "
          f"{100 * share:3.0f} % inside simulation ({1e3 * per_sim:4.0f} ms simulated "
          f"per trial in {sims} run(s), {1e3 * overhead:5.1f} ms overhead per trial); "
          f"{100 * steady:3.0f} % after {startup:.1f} s start-up; 1,000 trials "
          f"(extrapolated): {1000 / rate / 60:.1f} min; aim 90 %: {aim}", flush=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=150, help="trials per measurement (150)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated s per trial (20)")
    p.add_argument("--long", type=int, default=1000,
                   help="trials of the study run in full at the end (1000; 0: none)")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        measure(2, 0, args.duration, root, "journal")  # compiled kernels loaded, cached
        for storage in STORAGES:
            for workers in (0, 1, 2):
                spec, study, run, wall = measure(args.trials, workers, args.duration, root,
                                                 storage)
                where = "in-process" if workers == 0 else f"{workers} worker(s)"
                row(f"{LABELS[storage]}, {where}", run, wall, workers, 1)
                if storage == "journal" and workers == 1:
                    kept = spec, study
        seeds = tuple(range(5))
        _, _, run, wall = measure(max(10, args.trials // 4), 1, args.duration, root,
                                  "journal", seeds)
        row("journal (default), 1, seeds 0:5", run, wall, 1, len(seeds))
        if args.long:
            _, _, run, wall = measure(args.long, 2, args.duration, root, "journal")
            row("journal (default), 2 (full study)", run, wall, 2, 1)
            print(f"a {args.long}-trial hybrid study at {args.duration:g} s per trial on 2 "
                  f"workers took {wall / 60:.1f} min (measured), {100 * run.sim_share:.0f} % "
                  f"of it inside simulation", flush=True)
        spec, study = kept
        start = time.perf_counter()
        write_outputs(study, spec)
        print(f"outputs of the {args.trials}-trial study (tables, figures, 4 baselines, "
              f"report): {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
