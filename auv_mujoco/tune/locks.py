"""The claim locks of a study's storage: whoever holds one may count the trials and ask
for the next (see :mod:`auv_mujoco.tune.driver`).

- :class:`ClaimLock`: an exclusive ``flock`` on a file beside a storage file (SQLite,
  journal) or in the job's ``--out``: the processes of one machine.
- :class:`ServerLock`: a PostgreSQL storage's own advisory lock: every machine sharing
  the database.

:meth:`ClaimLock.for_storage` picks the lock of a storage URL.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from pathlib import Path

from auv_mujoco.tune.journal import journal_path
from auv_mujoco.tune.storage import sqlite_path

__all__ = ["ClaimLock", "ServerLock"]


class _Reentrant:
    """A lock taken once however often it is acquired (nested acquires are counted):
    ``_take`` on the first acquire, ``_drop`` on the last release."""

    def __init__(self):
        self._depth = 0

    def _take(self) -> None:
        raise NotImplementedError

    def _drop(self) -> None:
        raise NotImplementedError

    def acquire(self) -> None:
        if self._depth == 0:
            self._take()
        self._depth += 1

    def release(self) -> None:
        if self._depth == 0:
            return
        self._depth -= 1
        if self._depth == 0:
            self._drop()

    @property
    def held(self) -> bool:
        return self._depth > 0


class ClaimLock(_Reentrant):
    """An exclusive ``flock`` on ``path`` (re-entrant: nested acquires are counted)."""

    def __init__(self, path: Path):
        super().__init__()
        self.path = Path(path)
        self._fd: int | None = None

    def _take(self) -> None:
        import fcntl

        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
        except BaseException:
            os.close(fd)
            raise
        self._fd = fd

    def _drop(self) -> None:
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._fd)  # closing drops the lock
            self._fd = None

    @classmethod
    def for_storage(cls, url: str, out: Path) -> ClaimLock | ServerLock:
        """The lock every process claiming trials in ``url`` takes: beside a storage file,
        in a PostgreSQL database itself (every machine takes the same one), else in
        ``out`` (one machine's processes)."""
        if isinstance(url, str) and url.startswith("postgresql"):
            return ServerLock(url)
        path = sqlite_path(url) or journal_path(url)
        return cls(Path(str(path) + ".claim") if path is not None else out / ".study.claim")


class ServerLock(_Reentrant):
    """The claim lock of a PostgreSQL storage: a session-level advisory lock
    (``pg_advisory_lock``) of the database, held on a connection of its own, so the
    processes of every machine sharing the database take turns (re-entrant like
    :class:`ClaimLock`; closing the connection drops it, also when a process dies)."""

    KEY = int.from_bytes(hashlib.sha256(b"auv_mujoco.tune claim").digest()[:8], "big",
                         signed=True)

    def __init__(self, url: str):
        super().__init__()
        self.url = url
        self._engine = None
        self._connection = None

    def _take(self) -> None:
        from sqlalchemy import create_engine, text
        from sqlalchemy.pool import NullPool

        if self._engine is None:
            self._engine = create_engine(self.url, poolclass=NullPool)
        connection = self._engine.connect()
        try:
            connection.execute(text("SELECT pg_advisory_lock(:key)"), {"key": self.KEY})
        except BaseException:
            connection.close()
            raise
        self._connection = connection

    def _drop(self) -> None:
        if self._connection is not None:
            with contextlib.suppress(Exception):
                self._connection.close()  # the session ends: its advisory lock goes
            self._connection = None
