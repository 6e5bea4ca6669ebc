"""Run a study to its total: worker processes sharing one storage, resumable, exact.

Every worker (a process of :func:`auv_mujoco.processes.process_pool`, or this process
with ``workers=0``) runs ``optuna.load_study(...).optimize(...)`` against the same
storage. Before each trial it takes the claim lock, counts the study's trials (see
:func:`auv_mujoco.tune.storage.counted`) and either stops (the total is reached) or
asks Optuna for the next trial, releasing the lock once the trial exists: however many
workers run, the study never passes ``trials``. Many machines can run the same command
against one PostgreSQL database, whose advisory lock is the claim lock of every machine
(:class:`~.locks.ServerLock`), so the count is exact across them; give each machine
its own ``--seed``. (On another server database the lock is per machine.)

A rerun continues the study: finished trials are kept, never recomputed; a trial left
running by a killed process is failed once its heartbeat is ``GRACE_S`` old (on a
journal file: as soon as its worker's mark is free) and re-queued with the same
parameters. The driver waits for such trials (and for trials
other machines are running) until the study has ``trials`` finished ones.

An interrupted worker (Ctrl-C, SIGTERM: in this process or in a worker process) leaves no
trial running: the signal interrupts only the objective (:mod:`.interrupts`), where
Optuna's own ``optimize`` ends the trial failed; the worker then re-queues that trial
once with the same parameters under the claim lock (failed without a reason, it does
not count; its copy does, so the count never drops below or passes the total), and the
signal goes on to its usual handler.
A storage that fails while the study runs is a :class:`~.storage.StorageError`.

Seeding: worker ``i`` samples with the seed ``SeedSequence([seed, n, i])`` where ``n``
is the number of trials in the study when the round started. With one worker, the same
seed gives the same trials, run after run; with several, each worker's draws are
seeded but the order in which they see each other's results is not, so the trials are
not reproducible (their count is).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import json
import time
import warnings

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.processes import process_pool, stop_pool
from auv_mujoco.tune.interrupts import TrialInterrupts
from auv_mujoco.tune.journal import WorkerMark, journal_path, reap_orphans, sync_journal
from auv_mujoco.tune.locks import ClaimLock
from auv_mujoco.tune.spec import TuneSpec
from auv_mujoco.tune.storage import (
    fail_and_requeue,
    finished,
    may_ask,
    open_storage,
    sqlite_path,
    storage_errors,
)
from auv_mujoco.tune.trial import Objective, TrialFailed

__all__ = ["StudyRun", "load_or_create", "make_sampler", "run_study", "run_worker",
           "stored_study"]

POLL_S = 0.5


@contextlib.contextmanager
def quiet_optuna():
    """Optuna's per-trial log lines and experimental-feature warnings off."""
    import optuna

    level = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.ERROR)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        warnings.simplefilter("ignore", FutureWarning)
        try:
            yield
        finally:
            optuna.logging.set_verbosity(level)


def make_sampler(spec: TuneSpec, existing: int = 0, index: int = 0):
    """The spec's Optuna sampler, seeded from (seed, trials existing, worker index)."""
    import optuna

    seed = int(np.random.SeedSequence([spec.seed, existing, index]).generate_state(1)[0])
    if spec.sampler == "tpe":
        return optuna.samplers.TPESampler(seed=seed)
    return optuna.samplers.NSGAIISampler(population_size=spec.population, seed=seed)


def _normal(value):
    return json.loads(json.dumps(value))


def load_or_create(spec: TuneSpec, storage):
    """The spec's study in ``storage``: created with its definition, or loaded after
    checking that its definition is the spec's (else a ConfigError naming the field)."""
    import optuna

    study = optuna.create_study(storage=storage, study_name=spec.study_name,
                                directions=["minimize"] * len(spec.objectives),
                                load_if_exists=True)
    if study.user_attrs.get("definition") is None:
        study.set_user_attr("definition", _normal(spec.definition()))
        return study
    return _checked_definition(spec, study)


def _checked_definition(spec: TuneSpec, study):
    """``study`` if its stored definition is the spec's (else a ConfigError naming the
    field); a study stored without one is taken as it is."""
    stored = study.user_attrs.get("definition")
    mine = _normal(spec.definition())
    if stored is None:
        return study
    for key in mine:
        if stored.get(key) != mine[key]:
            raise ConfigError(f"--{key.replace('_', '-')}", mine[key],
                              f"the value study {spec.study_name!r} in {spec.storage_shown} was "
                              f"made with ({stored.get(key)!r}): rerun with it, or choose "
                              "another --study or --storage")
    return study


def stored_study(spec: TuneSpec):
    """The spec's study as stored (its definition checked as :func:`load_or_create`
    does); a storage file or a study that does not exist is a ConfigError naming
    ``--storage`` or ``--study``: nothing is created, nothing written to the storage."""
    import optuna

    path = sqlite_path(spec.storage_url) or journal_path(spec.storage_url)
    if path is not None and not path.is_file():
        raise ConfigError("--storage", spec.storage_shown, f"an existing study storage "
                          f"(--report-only reads one; {path} does not exist)")
    storage = open_storage(spec.storage_url)
    names = [s.study_name for s in optuna.get_all_study_summaries(storage,
                                                                  include_best_trial=False)]
    if spec.study_name not in names:
        raise ConfigError("--study", spec.study_name, f"a study in {spec.storage_shown} "
                          f"(it holds {', '.join(map(repr, names)) or 'none'})")
    # loaded, not created: a report writes nothing to the storage
    return _checked_definition(spec, optuna.load_study(study_name=spec.study_name,
                                                       storage=storage))


def run_worker(spec: TuneSpec, index: int, existing: int, on_trial=None) -> dict:
    """One worker's share of the study (see the module docstring); returns its
    ``trials`` run, ``sim_s`` inside simulate() and ``wall_s``. Interrupted, it ends
    its trial failed, then hands the signal on (see the module and :mod:`.interrupts`)."""
    with TrialInterrupts() as interrupts, storage_errors(spec.storage_url):
        return _work(spec, index, existing, on_trial, interrupts)


def _fail_unfinished(study, started: list[int], lock: ClaimLock) -> None:
    """Interrupted: fail and re-queue the trial left unfinished, if any (a storage that
    fails meanwhile: it is left for the next run's heartbeat or reaping)."""
    with contextlib.suppress(Exception):
        lock.acquire()
        try:
            for trial_id in started:
                fail_and_requeue(study, trial_id)
            sync_journal(study._storage)
        finally:
            lock.release()


def _note_asked(study) -> list[int]:
    """The id of the trial this worker asked for last (the one that can be unfinished:
    a worker runs one trial at a time), noted as Optuna creates it."""
    started: list[int] = []
    ask = study.ask

    def noted_ask(*args, **kwargs):
        trial = ask(*args, **kwargs)
        started[:] = [trial._trial_id]
        return trial

    study.ask = noted_ask
    return started


def _work(spec: TuneSpec, index: int, existing: int, on_trial,
          interrupts: TrialInterrupts) -> dict:
    import optuna

    start = time.perf_counter()
    with quiet_optuna():
        storage = open_storage(spec.storage_url, check=False)  # checked by the caller
        study = optuna.load_study(study_name=spec.study_name, storage=storage,
                                  sampler=make_sampler(spec, existing, index))
        lock = ClaimLock.for_storage(spec.storage_url, spec.out)
        journal = journal_path(spec.storage_url)
        mark = WorkerMark(journal) if journal is not None else None
        started = _note_asked(study)

        def begin(trial):
            if mark is not None:
                mark.add(trial.number)  # before the lock goes: see reap_orphans
            lock.release()

        objective = Objective(spec, on_start=begin)
        ran = [0]

        def interruptible(trial):
            with interrupts.live():
                return objective(trial)

        def allowed() -> bool:  # with the claim lock held
            reap_orphans(study, spec.storage_url, fail_and_requeue)
            return may_ask(study.get_trials(deepcopy=False), spec.trials)

        def gate(study, trial):
            ran[0] += 1
            interrupts.check()
            if on_trial is not None:
                on_trial(study)
            lock.acquire()
            if not allowed():
                study.stop()
                lock.release()

        try:
            while True:
                interrupts.check()
                lock.acquire()
                if not allowed():
                    break
                try:
                    study.optimize(interruptible, catch=(TrialFailed,), callbacks=[gate])
                except optuna.exceptions.UpdateFinishedTrialError:
                    continue  # a slow trial judged stale elsewhere: its copy is queued
                break
        except KeyboardInterrupt:
            _fail_unfinished(study, started, lock)
            raise
        finally:
            lock.release()
            sync_journal(storage)  # the last trials on disk before the worker returns
            if mark is not None:
                mark.close()
    return {"trials": ran[0], "sim_s": objective.sim_s, "wall_s": time.perf_counter() - start}


class StudyRun:
    """What :func:`run_study` did: trials ``run`` now, ``sim_s`` summed over workers,
    ``worker_s`` (the workers' own time, from their study loaded to their last trial:
    no process start-up), ``wall_s``, ``workers``."""

    def __init__(self, workers: int):
        self.workers, self.run, self.sim_s, self.wall_s, self.rounds = workers, 0, 0.0, 0.0, 0
        self.worker_s = 0.0

    def add(self, stats: dict) -> None:
        self.run += stats["trials"]
        self.sim_s += stats["sim_s"]
        self.worker_s += stats["wall_s"]

    @property
    def sim_share(self) -> float:
        """Share of the workers' wall time spent inside simulate()."""
        busy = self.wall_s * max(1, self.workers)
        return self.sim_s / busy if busy > 0 else float("nan")


def _progress(spec: TuneSpec, study, enabled: bool):
    from tqdm import tqdm

    done = finished(study.get_trials(deepcopy=False))
    return tqdm(total=spec.trials, initial=done, desc=f"tune {spec.study_name}",
                unit="trial", disable=not enabled, dynamic_ncols=True)


def _update(bar, study, *, every: float = 0.0) -> None:
    """Trials done and the current front size on the bar (at most once per ``every`` s)."""
    now = time.monotonic()
    if bar.disable or now - getattr(bar, "_auv_shown", -1e9) < every:
        return
    bar._auv_shown = now
    trials = study.get_trials(deepcopy=False)
    bar.n = finished(trials)
    failed = sum(1 for t in trials if t.state.name == "FAIL" and "failure" in t.user_attrs)
    bar.set_postfix(front=len(study.best_trials) if bar.n > failed else 0, failed=failed)
    bar.refresh()


def run_study(spec: TuneSpec, *, progress: bool = False) -> tuple[object, StudyRun]:
    """Run ``spec`` until its study holds ``spec.trials`` finished trials; returns the
    study (loaded in this process) and what this call did."""
    import optuna

    start = time.perf_counter()
    report = StudyRun(spec.workers)
    spec.out.mkdir(parents=True, exist_ok=True)  # the default storage and claim lock
    with quiet_optuna(), storage_errors(spec.storage_url):
        storage = open_storage(spec.storage_url)
        study = load_or_create(spec, storage)
        primed: set[int] = set()
        with _progress(spec, study, progress) as bar:
            while True:
                trials = study.get_trials(deepcopy=False)
                if finished(trials) >= spec.trials:
                    break
                if not may_ask(trials, spec.trials):  # running elsewhere, or stale
                    if journal_path(spec.storage_url) is not None:
                        _reap(spec, study)
                    else:
                        _prime(storage, trials, primed)
                    time.sleep(POLL_S)
                    optuna.storages.fail_stale_trials(study)
                    _update(bar, study)
                    continue
                report.rounds += 1
                _round(spec, study, len(trials), bar, report)
                _update(bar, study)
    report.wall_s = time.perf_counter() - start
    return study, report


def _reap(spec: TuneSpec, study) -> None:
    lock = ClaimLock.for_storage(spec.storage_url, spec.out)
    lock.acquire()
    try:
        reap_orphans(study, spec.storage_url, fail_and_requeue)
    finally:
        lock.release()


def _prime(storage, trials, primed: set[int]) -> None:
    """Record one heartbeat for each running trial not seen before: a process killed
    between creating its trial and its first heartbeat left a trial Optuna cannot
    judge stale; with this heartbeat it goes stale after ``GRACE_S`` (a live trial's
    own heartbeats keep it fresh)."""
    for trial in trials:
        if trial.state.name == "RUNNING" and trial._trial_id not in primed:
            primed.add(trial._trial_id)
            storage.record_heartbeat(trial._trial_id)


def _round(spec: TuneSpec, study, existing: int, bar, report: StudyRun) -> None:
    if spec.workers == 0:
        report.add(run_worker(spec, 0, existing, on_trial=lambda s: _update(bar, s, every=POLL_S)))
        return
    pool = process_pool(spec.workers)
    try:
        futures = [pool.submit(run_worker, spec, i, existing) for i in range(spec.workers)]
        pending = set(futures)
        while pending:
            done, pending = concurrent.futures.wait(pending, timeout=POLL_S)
            _update(bar, study)
        for future in futures:
            report.add(future.result())
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown(wait=True)
