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
  local append-only file, for the processes of one machine (:mod:`.journal`).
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
from auv_mujoco.tune.journal import journal_path, open_journal

__all__ = ["FAILURE_ATTR", "GRACE_S", "HEARTBEAT_S", "ClaimLock", "counted", "finished",
           "may_ask", "open_storage", "sqlite_path"]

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
        return open_journal(url, journal)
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

