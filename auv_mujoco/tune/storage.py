"""Where a study lives: an Optuna storage, shared by every worker and every rerun.

- :func:`open_storage` opens any Optuna RDB URL (``sqlite:///runs/tune/study.db``,
  ``postgresql://user@host/db``, ``mysql+pymysql://...``) with Optuna's heartbeat: a
  running trial records a heartbeat every :data:`HEARTBEAT_S`; one silent for
  :data:`GRACE_S` (its process was killed) is failed by the next worker that asks for a
  trial and re-queued with the same parameters (Optuna's
  ``RetryHeartbeatStaleTrialCallback``), so a killed trial is computed again, never lost.
  A SQLite file is opened in WAL mode (readers never wait for the writer; commits
  without a disk flush each), with a 60 s busy timeout for workers that write at once.
  An unreachable or malformed URL is a ConfigError naming ``--storage``.
- ``journal:PATH`` (or a path ending ``.journal``) is an Optuna ``JournalStorage`` on a
  local append-only file (:class:`LocalJournal`): one ``write`` per storage operation,
  under an ``flock``, reads only what other processes appended since; the file is
  flushed to disk when a trial finishes. For the processes of one machine. It has no
  heartbeat: each worker holds an ``flock`` on a mark file (:class:`WorkerMark`) listing
  the trials it runs, and :func:`reap_orphans` fails and re-queues a running trial whose
  worker no longer holds its mark (the process died), at once and with the same
  parameters.
- :func:`counted` is the study's progress toward its total: trials complete, failed
  with a reason (a measured failure), running or waiting; a trial failed without a
  reason (interrupted, stale) does not count, its re-queued copy does.
- :class:`ClaimLock` makes "count, then ask for a trial" one step across the processes
  of one machine (an ``flock`` beside the SQLite or journal file, else in the output
  directory), so the study stops at its total exactly.
"""

from __future__ import annotations

import contextlib
import os
import sqlite3
import warnings
from pathlib import Path

from auv_mujoco.errors import ConfigError

__all__ = ["FAILURE_ATTR", "GRACE_S", "HEARTBEAT_S", "ClaimLock", "LocalJournal", "WorkerMark",
           "counted", "finished", "journal_path", "may_ask", "open_storage", "reap_orphans",
           "sqlite_path"]

HEARTBEAT_S = 1
GRACE_S = 4
FAILURE_ATTR = "failure"
BUSY_TIMEOUT_S = 60.0


def sqlite_path(url: str) -> Path | None:
    """The file of a ``sqlite:///PATH`` URL (None for another database or in-memory)."""
    if not url.startswith("sqlite:///"):
        return None
    path = url[len("sqlite:///"):].split("?", 1)[0]
    return None if path in ("", ":memory:") else Path(path)


def journal_path(url: str) -> Path | None:
    """The file of a ``journal:PATH`` storage, or of a ``PATH.journal`` (else None)."""
    if not isinstance(url, str):
        return None
    if url.startswith("journal:"):
        return Path(url[len("journal:"):]) if url[len("journal:"):].strip() else None
    if url.endswith(".journal") and "://" not in url:
        return Path(url)
    return None


def _sqlite_engine(path: Path) -> dict:
    def connect():
        connection = sqlite3.connect(str(path), timeout=BUSY_TIMEOUT_S,
                                     check_same_thread=False)
        connection.execute("PRAGMA journal_mode=WAL")
        connection.execute("PRAGMA synchronous=NORMAL")
        return connection

    return {"creator": connect}


def open_storage(url: str, *, heartbeat: bool = True):
    """An ``optuna.storages.RDBStorage`` for ``url`` (see the module docstring)."""
    import optuna
    from optuna.storages import RDBStorage, RetryHeartbeatStaleTrialCallback

    journal = journal_path(url)
    if journal is not None:
        return _open_journal(url, journal)
    if not isinstance(url, str) or "://" not in url:
        raise ConfigError("--storage", url, "an Optuna RDB URL or a journal file, e.g. "
                          "sqlite:///runs/tune/study.db, journal:runs/tune/study.journal "
                          "or postgresql://user@host/db")
    path = sqlite_path(url)
    kwargs = {}
    if path is not None:
        if not path.parent.is_dir():
            raise ConfigError("--storage", url, f"a SQLite file in an existing directory "
                              f"({path.parent} does not exist)")
        kwargs["engine_kwargs"] = _sqlite_engine(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            if heartbeat:
                kwargs.update(heartbeat_interval=HEARTBEAT_S, grace_period=GRACE_S,
                              heartbeat_stale_trial_callback=RetryHeartbeatStaleTrialCallback())
            return RDBStorage(url, **kwargs)
    except ImportError as exc:
        raise ConfigError("--storage", url, f"a URL whose database driver is installed "
                          f"({exc.name or exc})") from None
    except Exception as exc:  # SQLAlchemy: malformed URL, refused connection, bad file
        reason = " ".join(str(exc).split("\n")[0].split())[:160]
        raise ConfigError("--storage", url, f"a reachable Optuna RDB URL "
                          f"({type(exc).__name__}: {reason})") from None


def _open_journal(url: str, path: Path):
    from optuna.storages import JournalStorage

    if not path.parent.is_dir():
        raise ConfigError("--storage", url, f"a journal file in an existing directory "
                          f"({path.parent} does not exist)")
    _register_backend()
    try:
        return JournalStorage(LocalJournal(path))
    except (OSError, ValueError) as exc:
        raise ConfigError("--storage", url, f"a readable Optuna journal file "
                          f"({type(exc).__name__}: {exc})") from None


class LocalJournal:
    """An Optuna journal backend on a local file (see the module docstring).

    Each append is one ``os.write`` on an ``O_APPEND`` descriptor under an exclusive
    ``flock`` of the file, so the lines of several processes never interleave. The file
    is flushed to disk (``fsync``) after a write that finishes a trial or changes the
    study, not after each parameter: a killed process loses nothing it wrote (the
    kernel holds it), a power cut can lose the trials that were still running. A line
    cut short (a power cut during a write) is dropped when the file is next opened."""

    _SYNC_OPS = (0, 1, 2, 3, 10)  # study created, deleted, its attributes; trials discarded
    _STATE_OP = 6
    _RUNNING, _WAITING = 0, 4

    def __init__(self, path: Path):
        self.path = Path(path)
        self._fd: int | None = None
        self._pid: int | None = None
        self._offset = 0  # bytes of whole lines read
        self._count = 0  # lines read
        fd = self._descriptor()
        import fcntl

        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            self._drop_partial_tail(fd)
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)

    def __getstate__(self) -> dict:
        return {"path": self.path}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["path"])

    def _descriptor(self) -> int:
        if self._fd is None or self._pid != os.getpid():  # a forked child opens its own
            self._fd = os.open(self.path, os.O_RDWR | os.O_APPEND | os.O_CREAT, 0o644)
            self._pid = os.getpid()
        return self._fd

    @staticmethod
    def _drop_partial_tail(fd: int) -> None:
        size = os.fstat(fd).st_size
        if size == 0 or os.pread(fd, 1, size - 1) == b"\n":
            return
        os.ftruncate(fd, os.pread(fd, size, 0).rfind(b"\n") + 1)

    def read_logs(self, log_number_from: int):
        import json

        if log_number_from < self._count:  # a fresh reader (JournalStorage restarted)
            self._offset = self._count = 0
        fd = self._descriptor()
        size = os.fstat(fd).st_size
        if size <= self._offset:
            return
        data = os.pread(fd, size - self._offset, self._offset)
        end = data.rfind(b"\n") + 1  # only whole lines: a writer may be mid-line
        lines = data[:end].splitlines()
        first = self._count
        self._count += len(lines)
        self._offset += end
        for number, line in enumerate(lines, start=first):
            if number >= log_number_from:
                yield json.loads(line)

    def append_logs(self, logs: list) -> None:
        import fcntl
        import json

        text = "".join(json.dumps(log, separators=(",", ":")) + "\n" for log in logs)
        data = text.encode("utf-8")
        fd = self._descriptor()
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            if any(self._durable(log) for log in logs):
                os.fsync(fd)
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)

    def _durable(self, log: dict) -> bool:
        op = log.get("op_code")
        if op == self._STATE_OP:
            return int(log.get("state", -1)) not in (self._RUNNING, self._WAITING)
        return op in self._SYNC_OPS


def _register_backend() -> None:
    from optuna.storages.journal import BaseJournalBackend

    BaseJournalBackend.register(LocalJournal)


class WorkerMark:
    """A journal worker's mark: a file beside the journal, ``flock``-ed while the worker
    lives, listing the numbers of the trials it started (see :func:`reap_orphans`)."""

    def __init__(self, journal: Path):
        import fcntl
        import uuid

        self.path = Path(f"{journal}.worker-{os.getpid()}-{uuid.uuid4().hex[:8]}")
        self._fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        fcntl.flock(self._fd, fcntl.LOCK_EX)

    def add(self, number: int) -> None:
        os.write(self._fd, f"{number}\n".encode())

    def close(self) -> None:
        if self._fd is not None:
            with contextlib.suppress(OSError):
                self.path.unlink()
            with contextlib.suppress(OSError):
                os.close(self._fd)
            self._fd = None


def _live_numbers(journal: Path) -> set[int]:
    """Trial numbers listed by live workers' marks; a dead worker's mark is removed."""
    import fcntl

    live: set[int] = set()
    for mark in journal.parent.glob(journal.name + ".worker-*"):
        try:
            fd = os.open(mark, os.O_RDONLY)
        except OSError:
            continue
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:  # its worker holds it: alive
                text = os.pread(fd, os.fstat(fd).st_size, 0).decode(errors="replace")
                live.update(int(n) for n in text.split() if n.isdigit())
            else:  # nobody holds it: its worker is gone
                with contextlib.suppress(OSError):
                    mark.unlink()
        finally:
            os.close(fd)
    return live


def reap_orphans(study, url: str) -> int:
    """On a journal storage, with the claim lock held: fail each running trial no live
    worker lists and re-queue it with the same parameters; returns how many. Every
    trial is created and listed under the claim lock, so a running trial nobody lists
    was left by a process that died. Other storages: 0 (their heartbeat does this)."""
    journal = journal_path(url)
    if journal is None:
        return 0
    import optuna
    from optuna.storages import RetryHeartbeatStaleTrialCallback
    from optuna.trial import TrialState

    running = [t for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,))]
    if not running:
        return 0
    live = _live_numbers(journal)
    reaped = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        retry = RetryHeartbeatStaleTrialCallback()
    for trial in running:
        if trial.number in live:
            continue
        try:
            if not study._storage.set_trial_state_values(trial._trial_id, TrialState.FAIL):
                continue
        except optuna.exceptions.UpdateFinishedTrialError:
            continue
        retry(study, study._storage.get_trial(trial._trial_id))
        reaped += 1
    return reaped


def _state_names(trial) -> str:
    return trial.state.name


def counted(trials) -> int:
    """Trials that count toward the study's total (see the module docstring)."""
    n = 0
    for t in trials:
        state = _state_names(t)
        if state in ("COMPLETE", "RUNNING", "WAITING") or (
                state == "FAIL" and FAILURE_ATTR in t.user_attrs):
            n += 1
    return n


def may_ask(trials, total: int) -> bool:
    """Whether a worker may ask for a trial: the count is below ``total``, or a queued
    (re-queued) trial waits, which Optuna's ask hands out first without adding one."""
    return counted(trials) < total or any(_state_names(t) == "WAITING" for t in trials)


def finished(trials) -> int:
    """Trials done: complete, or failed with a reason."""
    return sum(1 for t in trials if _state_names(t) == "COMPLETE" or (
        _state_names(t) == "FAIL" and FAILURE_ATTR in t.user_attrs))


class ClaimLock:
    """An exclusive ``flock`` on ``path`` (re-entrant: nested acquires are counted)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self._fd: int | None = None
        self._depth = 0

    def acquire(self) -> None:
        if self._depth == 0:
            import fcntl

            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX)
            except BaseException:
                os.close(fd)
                raise
            self._fd = fd
        self._depth += 1

    def release(self) -> None:
        if self._depth == 0:
            return
        self._depth -= 1
        if self._depth == 0 and self._fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._fd)  # closing drops the lock
            self._fd = None

    @property
    def held(self) -> bool:
        return self._depth > 0

    @classmethod
    def for_storage(cls, url: str, out: Path) -> ClaimLock:
        path = sqlite_path(url) or journal_path(url)
        return cls(Path(str(path) + ".claim") if path is not None else out / ".study.claim")

