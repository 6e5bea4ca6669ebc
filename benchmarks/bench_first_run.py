"""The main job's first run and its next: wall and CPU seconds, cold and warm.

``python -m auv_mujoco.run`` (the README's main job: the planar and 6-DOF studies,
figures, videos, report) is run twice in fresh processes, each into its own new output
directory:

- cold: an empty numba cache (``NUMBA_CACHE_DIR`` a new directory) and no Python bytecode
  cache (``PYTHONPYCACHEPREFIX`` a new directory), as on a fresh checkout: every kernel
  the job needs is compiled;
- warm: the same command again, with the caches the cold run wrote.

CPU seconds are user + system time of the job and every worker process it started
(``getrusage(RUSAGE_CHILDREN)``, as ``/usr/bin/time`` reports). The machine may be
shared: the load average is printed. Options after ``--`` go to the job, e.g.
``-- --no-video``.

    python benchmarks/bench_first_run.py [--repeat N] [--save PREFIX] [-- JOB OPTIONS]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def timed_job(job_args: list[str], env: dict, out: Path) -> tuple[float, float, str]:
    """(wall s, CPU s, stdout) of one ``python -m auv_mujoco.run`` into ``out``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "auv_mujoco.run", "--out", str(out),
                           *job_args], env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        sys.exit(f"the job failed (exit {done.returncode}):\n{done.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def phases(stdout: str) -> str:
    """The job's own 'wall time: ...' line."""
    return next((line for line in stdout.splitlines() if line.startswith("wall time:")), "")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1,
                        help="cold + warm pairs to run (each cold in a new cache)")
    parser.add_argument("--save", metavar="PREFIX", default=None,
                        help="also write each job's output to PREFIX-cold.txt, PREFIX-warm.txt")
    parser.add_argument("job", nargs="*", help="options of the job (after --)")
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()}, {os.cpu_count()} cores")
    print(f"{'':6s} {'wall s':>7s} {'CPU s':>7s}  job's phases")
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp / "numba"),
                   "PYTHONPYCACHEPREFIX": str(tmp / "pycache")}
            for name in ("cold", "warm"):
                wall, cpu, stdout = timed_job(args.job, env, tmp / name)
                print(f"{name:6s} {wall:7.1f} {cpu:7.1f}  {phases(stdout)}", flush=True)
                if args.save:
                    Path(f"{args.save}-{name}.txt").write_text(stdout)


if __name__ == "__main__":
    main()
