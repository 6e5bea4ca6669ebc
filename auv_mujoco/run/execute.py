"""Running a study's simulations: checks before the first run, then the runs in parallel.

Each run is simulated and saved (``save_run``: every file whole or not at all) in a
worker process; the results come back for the figures, videos and report. A run that
fails (diverges, or meets a bad input only a worker can see) does not stop the others:
they all finish and are written, then :class:`RunsFailed` names the first failure in
plan order, so the one line a user reads is the same for any number of workers. On
Ctrl-C or SIGTERM the workers are ended at once and remove their partial files.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import BrokenExecutor, as_completed
from pathlib import Path

from auv_mujoco.errors import AUVError
from auv_mujoco.processes import process_pool
from auv_mujoco.result import Result
from auv_mujoco.run.plan import estimated_cost
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.simulate import simulate
from auv_mujoco.study import RunSpec, save_run

__all__ = ["RunsFailed", "run_one", "run_specs"]


class RunsFailed(AUVError):
    """Some runs of a study failed; the others finished and were written.

    ``failures`` is ``[(label, exception)]`` in plan order; ``first`` the first one."""

    def __init__(self, failures: list[tuple[str, BaseException]], total: int):
        self.failures = failures
        label, self.first = failures[0]
        more = (f" ({len(failures) - 1} more of {total} runs failed)" if len(failures) > 1
                else "")
        super().__init__(f"run {label}: " + " ".join(str(self.first).split()) + more)


def run_one(spec: RunSpec, config: RunConfig, out: Path, format: str = "parquet") -> Result:
    """Simulate ``config`` (the run ``spec`` of the study) and save it under
    ``out / spec.label`` (trajectory in ``format``)."""
    result = simulate(config)
    save_run(out, spec, result, format)
    return result


def run_specs(specs: Sequence[RunSpec], configs: Sequence[RunConfig], out: Path, *,
              workers: int = 1,
              progress: Callable[[RunSpec], None] | None = None,
              format: str | Sequence[str] = "parquet") -> list[Result]:
    """Every run of ``specs`` (longest first over ``workers`` processes), in plan order;
    :class:`RunsFailed` after all of them if any failed. ``format``: the trajectory
    format of every run, or one per run."""
    formats = [format] * len(specs) if isinstance(format, str) else list(format)
    order = sorted(range(len(specs)), key=lambda i: -estimated_cost(specs[i]))
    results: list[Result | None] = [None] * len(specs)
    errors: dict[int, BaseException] = {}

    def land(i: int, outcome: Callable[[], Result]) -> None:
        try:
            results[i] = outcome()
        except (AUVError, OSError) as exc:
            errors[i] = exc
        except BrokenExecutor as exc:  # the worker process itself died (killed, no memory)
            errors[i] = AUVError(f"its worker process ended abruptly ({exc})")
        if progress:
            progress(specs[i])

    if workers <= 1 or len(specs) <= 1:
        for i in order:
            land(i, lambda i=i: run_one(specs[i], configs[i], out, formats[i]))
    else:
        pool = process_pool(min(workers, len(specs)))
        try:
            futures = {pool.submit(run_one, specs[i], configs[i], out, formats[i]): i
                       for i in order}
            for f in as_completed(futures):
                land(futures[f], f.result)
        except BaseException:
            pool.stop()  # Ctrl-C, SIGTERM: end the workers now; they leave no partial file
            raise
        pool.shutdown(wait=True)
    if errors:
        raise RunsFailed([(specs[i].label, errors[i]) for i in sorted(errors)], len(specs))
    return results
