"""Robustness sweeps at scale: Monte Carlo over seeds, noise sigma, plant
parameter error (Eq. 8), gains, controllers and engines, on a local process pool or an
existing Dask cluster, resumable run by run.

    spec = SweepSpec(controllers=("fsmc", "hybrid"), seeds=range(8), noise=(0.1, 10, 100),
                     perturb={"mass": (-0.2, 0.0, 0.2)}, duration=20.0)
    report = run_sweep(spec, "sweeps/study", workers=2)       # or dask="tcp://host:8786"
    write_summary(report.records, "sweeps/study", spec.tolerance)

Command line: ``python -m auv_mujoco.sweep --help``.
"""

from auv_mujoco.runconfig import RunConfig
from auv_mujoco.sweep.draws import RandomDraws
from auv_mujoco.sweep.executors import InlineExecutor, dask_executor, local_executor
from auv_mujoco.sweep.grid import SweepSpec
from auv_mujoco.sweep.runner import SweepReport, run_sweep
from auv_mujoco.sweep.store import RunStore
from auv_mujoco.sweep.summary import aggregate, summary_rows, write_summary
from auv_mujoco.sweep.worker import run_one

__all__ = [
    "InlineExecutor",
    "RandomDraws",
    "RunConfig",
    "RunStore",
    "SweepReport",
    "SweepSpec",
    "aggregate",
    "dask_executor",
    "local_executor",
    "run_one",
    "run_sweep",
    "summary_rows",
    "write_summary",
]
