"""Running a study's simulations: checks before the first run, then the runs in parallel.

Each run is simulated and saved (``save_run``: every file whole or not at all) in a
worker process; the compiled loops are prepared first, each in one worker only
(:func:`kernel_group`, :func:`prepare_loop`), so that on a fresh machine the workers
compile different loops in parallel instead of each compiling every loop, and the runs
that use a loop start once it is in numba's on-disk cache; the results come back for
the figures, videos and report. A run that
fails (diverges, or meets a bad input only a worker can see) does not stop the others:
they all finish and are written, then :class:`RunsFailed` names the first failure in
plan order, so the one line a user reads is the same for any number of workers. On
Ctrl-C or SIGTERM the workers are ended at once and remove their partial files.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, BrokenExecutor, wait
from pathlib import Path

from auv_mujoco.errors import AUVError
from auv_mujoco.processes import process_pool
from auv_mujoco.result import Result
from auv_mujoco.run.plan import estimated_cost
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.simulate import simulate
from auv_mujoco.study import RunSpec, save_run

__all__ = ["RunsFailed", "kernel_group", "prepare_loop", "run_one", "run_specs"]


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


def kernel_group(spec: RunSpec, config: RunConfig) -> tuple:
    """Runs of one group use the same compiled loop (engine, vehicle, and on the analytic
    engine whether a current carries it onto the free law). A wrong guess costs time
    only: a run whose loop is not cached yet compiles it itself."""
    current = any("current" in name for name, _ in (*config.scenario, *config.engine_options))
    return config.engine, spec.vehicle.name, current and config.engine == "analytic"


def prepare_loop(config: RunConfig) -> None:
    """Compile ``config``'s loop (or load it from numba's cache, then it is written
    there): ``config`` run for two steps, its result dropped. Any failure is left to the
    run itself to report."""
    try:
        simulate(dataclasses.replace(config, duration=2 * config.dt, t_from=0.0))
    except Exception:  # noqa: BLE001 - the real run raises it, with its label
        pass


def run_specs(specs: Sequence[RunSpec], configs: Sequence[RunConfig], out: Path, *,
              workers: int = 1,
              progress: Callable[[RunSpec], None] | None = None,
              format: str | Sequence[str] = "parquet",
              preparing: Callable[[int], None] | None = None) -> list[Result]:
    """Every run of ``specs`` (longest first over ``workers`` processes), in plan order;
    :class:`RunsFailed` after all of them if any failed. ``format``: the trajectory
    format of every run, or one per run. ``preparing(n)``: called with the number of
    compiled loops still being prepared (compiled, or loaded from the cache), down to 0."""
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
            _run_grouped(pool, specs, configs, out, formats, order, land, preparing)
        except BaseException:
            pool.stop()  # Ctrl-C, SIGTERM: end the workers now; they leave no partial file
            raise
        pool.shutdown(wait=True)
    if errors:
        raise RunsFailed([(specs[i].label, errors[i]) for i in sorted(errors)], len(specs))
    return results


def _run_grouped(pool, specs, configs, out, formats, order, land, preparing) -> None:
    """The pool's share of :func:`run_specs`: for each group of runs on one loop
    (:func:`kernel_group`) of more than one run, :func:`prepare_loop` first, then its
    runs; a lone run of its loop starts at once (it prepares the loop itself)."""
    groups: dict[tuple, list[int]] = {}
    for i in order:
        groups.setdefault(kernel_group(specs[i], configs[i]), []).append(i)
    runs, waiting = {}, {}

    def submit(i):
        try:
            runs[pool.submit(run_one, specs[i], configs[i], out, formats[i])] = i
        except BrokenExecutor as exc:  # a worker died while the loop was prepared
            land(i, lambda exc=exc: _raise(exc))  # bound now: the name goes with the block

    for members in groups.values():  # the costliest group's loop first
        if len(members) > 1:
            waiting[pool.submit(prepare_loop, configs[members[0]])] = members
    for members in groups.values():
        if len(members) == 1:
            submit(members[0])
    if preparing:
        preparing(len(waiting))
    while runs or waiting:
        finished, _ = wait([*runs, *waiting], return_when=FIRST_COMPLETED)
        for f in finished:
            if f in waiting:
                for i in waiting.pop(f):
                    submit(i)
                if preparing:
                    preparing(len(waiting))
            else:
                land(runs.pop(f), f.result)


def _raise(exc: BaseException):
    raise exc
