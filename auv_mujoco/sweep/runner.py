"""Run a sweep on an executor, resuming from the result files already on disk.

:func:`run_sweep` skips every run whose file in ``out/runs`` is valid, submits the rest
(at most ``max_in_flight`` at a time, so a huge sweep does not sit in memory as
futures), and writes each record the moment it arrives, from this process: workers
need no shared file system, and a sweep killed at any point keeps every run that
finished. A run whose worker raised (any error: it arrives pickled, type and message
intact) stays missing and is reported with its reason in ``failed`` and in the summary;
the next call computes it again. A record from a worker that runs another auv_mujoco
version than this process (a Dask cluster with a stale install) is refused the same
way. A local worker process that dies (killed, out of memory) fails only the runs it
and its pool held at that moment; a fresh pool takes the rest (up to
``MAX_POOL_RESTARTS`` times). A Dask cluster left without workers or scheduler for
``lost_after`` seconds ends the sweep with a :class:`~auv_mujoco.errors.ClusterError`.
A progress bar shows counts, rate and ETA.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import itertools
import time
from collections.abc import Callable, Iterable

from auv_mujoco.io import write_json
from auv_mujoco.runconfig import RunConfig
from auv_mujoco.sweep.executors import (
    LOST_AFTER_S,
    DaskExecutor,
    executor_slots,
    local_executor,
    open_executor,
)
from auv_mujoco.sweep.grid import SweepSpec
from auv_mujoco.sweep.store import RunStore
from auv_mujoco.sweep.worker import run_one

__all__ = ["SweepReport", "failure_record", "run_sweep"]

IN_FLIGHT_PER_SLOT = 2
MAX_POOL_RESTARTS = 3
POLL_S = 1.0  # how often a waiting sweep checks that its Dask cluster is still there [s]


@dataclasses.dataclass
class SweepReport:
    """What one call of :func:`run_sweep` did: ``total`` runs in the sweep,
    ``skipped`` (already valid on disk), ``computed`` now, ``failed`` as
    ``[(key, message)]``, the valid ``records`` in sweep order, ``wall_s``, and
    ``summary_records``: every run in sweep order, a failed one as a record with
    outcome ``"failed"`` and its ``failure`` (for the summary tables)."""

    total: int
    skipped: int
    computed: int
    failed: list[tuple[str, str]]
    records: list[dict]
    wall_s: float
    summary_records: list[dict] = dataclasses.field(default_factory=list)

    @property
    def complete(self) -> bool:
        return len(self.records) == self.total


def _progress(total: int, skipped: int, enabled: bool):
    from tqdm import tqdm

    bar = tqdm(total=total, desc="sweep", unit="run", disable=not enabled, dynamic_ncols=True)
    bar.set_postfix(skipped=skipped, failed=0)
    return bar


def run_sweep(sweep: SweepSpec | Iterable[RunConfig], out, *,
              executor: concurrent.futures.Executor | None = None, workers: int = 1,
              dask=None, progress: bool = False, max_in_flight: int | None = None,
              worker: Callable[[RunConfig], dict] = run_one,
              lost_after: float = LOST_AFTER_S) -> SweepReport:
    """Compute the missing runs of ``sweep`` into ``out`` and return a report.

    ``executor`` is used as given (not shut down); otherwise one is opened from
    ``workers`` (local processes, ``0`` for in-process) or ``dask`` (a scheduler
    address). ``worker`` must be a picklable top-level function. ``lost_after`` [s]:
    how long a Dask cluster may have no worker before the sweep gives up.
    """
    start = time.perf_counter()
    runs = sweep.runs() if isinstance(sweep, SweepSpec) else list(sweep)
    store = RunStore(out)
    store.root.mkdir(parents=True, exist_ok=True)
    if isinstance(sweep, SweepSpec):
        write_json(store.root / "sweep.json", sweep.to_dict())
    found = {c.key(): store.load(c.key()) for c in runs}
    pending = [c for c in runs if found[c.key()] is None]
    drive = _Drive(worker, store, found, skipped=len(runs) - len(pending),
                   progress=progress, max_in_flight=max_in_flight)
    if pending and executor is None:
        with open_executor(workers, dask, lost_after) as ex:
            reopen = (lambda: local_executor(workers)) if dask is None and workers else None
            drive.run(ex, pending, reopen)
    elif pending:
        drive.run(executor, pending)
    records = [found[c.key()] for c in runs if found[c.key()] is not None]
    reasons = dict(drive.failed)
    every = [found[c.key()] if found[c.key()] is not None else failure_record(
        c, reasons.get(c.key(), "not computed")) for c in runs]
    return SweepReport(total=len(runs), skipped=drive.skipped, computed=drive.computed,
                       failed=drive.failed, records=records,
                       wall_s=time.perf_counter() - start, summary_records=every)


def failure_record(config: RunConfig, reason: str) -> dict:
    """The summary's record of a run that could not be computed."""
    return {"key": config.key(), "config": config.to_dict(), "outcome": "failed",
            "metrics": {}, "divergence": None, "failure": reason}


@dataclasses.dataclass
class _Drive:
    """Keeps up to ``max_in_flight`` runs submitted and stores each result as it lands
    (into the files and into ``found``, key -> record)."""

    worker: Callable
    store: RunStore
    found: dict
    skipped: int
    progress: bool
    max_in_flight: int | None
    computed: int = 0
    failed: list = dataclasses.field(default_factory=list)

    def run(self, executor, pending: list[RunConfig], reopen=None) -> None:
        """Drive ``pending`` through ``executor``; ``reopen()`` makes a fresh local pool
        when a worker process died (the broken pool fails only the runs it held)."""
        cap = self.max_in_flight or IN_FLIGHT_PER_SLOT * executor_slots(executor)
        todo = iter(pending)
        in_flight: dict[concurrent.futures.Future, RunConfig] = {}
        extra_pools, restarts = [], 0
        try:
            with _progress(len(pending), self.skipped, self.progress) as bar:
                while True:
                    unsent = self._fill(executor, todo, in_flight, cap)
                    broken = unsent is not None
                    if not in_flight and not broken:
                        break
                    if in_flight:
                        for future in self._wait(executor, in_flight):
                            broken |= self._land(future, in_flight.pop(future), bar)
                    if not broken:
                        continue
                    self._fail(list(in_flight.values()), bar,
                               "its worker pool broke (a worker process died)")
                    in_flight.clear()
                    todo = itertools.chain([] if unsent is None else [unsent], todo)
                    if reopen is None or restarts >= MAX_POOL_RESTARTS:
                        self._fail(list(todo), bar, "not run: the worker pool is broken")
                        break
                    restarts += 1
                    executor = reopen()
                    extra_pools.append(executor)
        finally:
            for pool in extra_pools:
                pool.shutdown(wait=True, cancel_futures=True)

    @staticmethod
    def _wait(executor, in_flight: dict) -> set:
        """The futures done next; meanwhile check that a Dask cluster is still there."""
        while True:
            done, _ = concurrent.futures.wait(
                in_flight, timeout=POLL_S, return_when=concurrent.futures.FIRST_COMPLETED)
            if done:
                return done
            if isinstance(executor, DaskExecutor):
                executor.check_alive()

    def _fill(self, executor, todo, in_flight: dict, cap: int) -> RunConfig | None:
        """Submit up to ``cap`` runs; the run that could not be sent if the executor
        turned out broken, else None."""
        while len(in_flight) < cap:
            config = next(todo, None)
            if config is None:
                return None
            try:
                in_flight[executor.submit(self.worker, config)] = config
            except concurrent.futures.BrokenExecutor:
                return config
        return None

    def _fail(self, configs: list[RunConfig], bar, reason: str) -> None:
        for config in configs:
            self.failed.append((config.key(), reason))
            bar.update(1)
        bar.set_postfix(skipped=self.skipped, failed=len(self.failed))

    def _land(self, future, config: RunConfig, bar) -> bool:
        """Store the future's record, or note why the run failed (the sweep goes on);
        True if the run failed because its worker process died."""
        key = config.key()
        try:
            record = future.result()
            if not isinstance(record, dict) or record.get("key") != key:
                raise TypeError(f"worker returned no record of run {key}: {str(record)[:80]}")
            theirs = self.store.record_version(record)
            if theirs != self.store.version:
                raise RuntimeError(f"the worker runs auv_mujoco {theirs}, this process "
                                   f"{self.store.version}: install the same version on "
                                   "every worker")
        except concurrent.futures.BrokenExecutor:
            self.failed.append((key, "its worker process ended abruptly (killed or out of "
                                     "memory)"))
            bar.set_postfix(skipped=self.skipped, failed=len(self.failed))
            bar.update(1)
            return True
        except Exception as exc:
            self.failed.append((key, f"{type(exc).__name__}: " + " ".join(str(exc).split())))
            bar.set_postfix(skipped=self.skipped, failed=len(self.failed))
        else:
            self.store.write(record)
            self.found[key] = self.store.load(key)
            self.computed += 1
        bar.update(1)
        return False
