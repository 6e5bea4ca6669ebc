"""Run a sweep on an executor, resuming from the result files already on disk.

:func:`run_sweep` skips every run whose file in ``out/runs`` is valid, submits the rest
(at most ``max_in_flight`` at a time, so a huge sweep does not sit in memory as
futures), and writes each record the moment it arrives, from this process: workers
need no shared file system, and a sweep killed at any point keeps every run that
finished. A run whose worker raised stays missing and is reported; the next call
computes it again. A record from a worker that runs another auv_mujoco version than
this process (a Dask cluster with a stale install) is refused the same way. A
progress bar shows counts, rate and ETA.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import time
from collections.abc import Callable, Iterable

from auv_mujoco.io import write_json
from auv_mujoco.sweep.config import RunConfig
from auv_mujoco.sweep.executors import executor_slots, open_executor
from auv_mujoco.sweep.grid import SweepSpec
from auv_mujoco.sweep.store import RunStore
from auv_mujoco.sweep.worker import run_one

__all__ = ["SweepReport", "run_sweep"]

IN_FLIGHT_PER_SLOT = 2


@dataclasses.dataclass
class SweepReport:
    """What one call of :func:`run_sweep` did: ``total`` runs in the sweep,
    ``skipped`` (already valid on disk), ``computed`` now, ``failed`` as
    ``[(key, message)]``, the valid ``records`` in sweep order, and ``wall_s``."""

    total: int
    skipped: int
    computed: int
    failed: list[tuple[str, str]]
    records: list[dict]
    wall_s: float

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
              worker: Callable[[RunConfig], dict] = run_one) -> SweepReport:
    """Compute the missing runs of ``sweep`` into ``out`` and return a report.

    ``executor`` is used as given (not shut down); otherwise one is opened from
    ``workers`` (local processes, ``0`` for in-process) or ``dask`` (a scheduler
    address). ``worker`` must be a picklable top-level function.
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
        with open_executor(workers, dask) as ex:
            drive.run(ex, pending)
    elif pending:
        drive.run(executor, pending)
    records = [found[c.key()] for c in runs if found[c.key()] is not None]
    return SweepReport(total=len(runs), skipped=drive.skipped, computed=drive.computed,
                       failed=drive.failed, records=records,
                       wall_s=time.perf_counter() - start)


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

    def run(self, executor, pending: list[RunConfig]) -> None:
        cap = self.max_in_flight or IN_FLIGHT_PER_SLOT * executor_slots(executor)
        todo = iter(pending)
        in_flight: dict[concurrent.futures.Future, RunConfig] = {}
        with _progress(len(pending), self.skipped, self.progress) as bar:
            self._fill(executor, todo, in_flight, cap)
            while in_flight:
                done, _ = concurrent.futures.wait(
                    in_flight, return_when=concurrent.futures.FIRST_COMPLETED)
                for future in done:
                    self._land(future, in_flight.pop(future), bar)
                self._fill(executor, todo, in_flight, cap)

    def _fill(self, executor, todo, in_flight: dict, cap: int) -> None:
        while len(in_flight) < cap:
            config = next(todo, None)
            if config is None:
                return
            in_flight[executor.submit(self.worker, config)] = config

    def _land(self, future, config: RunConfig, bar) -> None:
        """Store the future's record, or note why the run failed (the sweep goes on)."""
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
        except Exception as exc:
            self.failed.append((key, f"{type(exc).__name__}: {exc}"))
            bar.set_postfix(skipped=self.skipped, failed=len(self.failed))
        else:
            self.store.write(record)
            self.found[key] = self.store.load(key)
            self.computed += 1
        bar.update(1)
