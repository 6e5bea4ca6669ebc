"""A study's journal file: Optuna's ``JournalStorage`` on a local append-only file.

``journal:PATH`` (or a path ending ``.journal``) is for the processes of one machine.
:class:`LocalJournal` is the backend: one ``write`` per storage operation, under an
``flock``; it reads only what other processes appended since, and flushes the file to
disk in the background within :data:`SYNC_S` of a trial finishing (at once when the
study itself changes, and before a worker returns). A journal has no heartbeat: each
worker holds an ``flock`` on a mark file (:class:`WorkerMark`) listing the trials it
runs, and :func:`reap_orphans` fails and re-queues a running trial whose worker no
longer holds its mark (the process died), at once and with the same parameters.

A write that fails (a full disk) is undone before the error goes on: the file is cut
back to the whole lines it held, so no torn line is left for the next write to follow.
A line that is not a journal record is an error naming the file and the line.
"""

from __future__ import annotations

import contextlib
import json
import os
import threading
import time
from pathlib import Path

from auv_mujoco.errors import ConfigError
from auv_mujoco.tune.masking import masked

__all__ = ["JOURNAL_START", "SYNC_S", "LocalJournal", "WorkerMark", "journal_path", "open_journal",
           "reap_orphans", "sync_journal"]

SYNC_S = 0.5  # [s] the most a finished trial waits for its flush to disk
JOURNAL_START = b'{"op_code":'  # how every record of an Optuna journal begins


def journal_path(url: str) -> Path | None:
    """The file of a ``journal:PATH`` storage, or of a ``PATH.journal`` (else None)."""
    if not isinstance(url, str):
        return None
    if url.startswith("journal:"):
        return Path(url[len("journal:"):]) if url[len("journal:"):].strip() else None
    if url.endswith(".journal") and "://" not in url:
        return Path(url)
    return None


def open_journal(url: str, path: Path):
    """The Optuna ``JournalStorage`` on ``path`` (a ConfigError naming ``--storage`` if
    it cannot be opened)."""
    from optuna.storages import JournalStorage

    if not path.parent.is_dir():
        raise ConfigError("--storage", masked(url), f"a journal file in an existing directory "
                          f"({path.parent} does not exist)")
    _register_backend()
    try:
        return JournalStorage(LocalJournal(path))
    except JournalDamaged as exc:
        raise ConfigError("--storage", masked(url), f"an intact Optuna journal file ({exc})") \
            from None
    except (OSError, ValueError) as exc:
        raise ConfigError("--storage", masked(url), f"a readable Optuna journal file "
                          f"({type(exc).__name__}: {exc})") from None


class JournalDamaged(ValueError):
    """A journal line that is not a journal record (the message names file and line)."""


class LocalJournal:
    """An Optuna journal backend on a local file (see the module docstring).

    Each append is one ``os.write`` on an ``O_APPEND`` descriptor under an exclusive
    ``flock`` of the file, so the lines of several processes never interleave. A write
    that changes the study is flushed to disk (``fsync``) before it returns; a write
    that finishes a trial is flushed by a background thread within :data:`SYNC_S`
    (one ``fsync`` for every trial finished meanwhile), not while the worker waits:
    an ``fsync`` is 1-5 ms, a tenth of a 20 s trial's simulation. :meth:`sync` flushes
    what is pending now (the driver calls it as each worker ends). A killed process
    loses nothing it wrote (the kernel holds it); a power cut can lose the trials that
    were running and those finished in the last :data:`SYNC_S`, as a SQLite
    file in WAL mode with ``synchronous=NORMAL`` loses its last commits. A line cut
    short (a power cut during a write) is dropped when the file is next opened."""

    _SYNC_OPS = (0, 1, 2, 3, 10)  # study created, deleted, its attributes; trials discarded
    _STATE_OP = 6
    _RUNNING, _WAITING = 0, 4

    def __init__(self, path: Path):
        self.path = Path(path)
        self._fd: int | None = None
        self._pid: int | None = None
        self._offset = 0  # bytes of whole lines read
        self._count = 0  # lines read
        self._pending = threading.Event()  # a finished trial written, not yet flushed
        self._flusher: threading.Thread | None = None
        self._flusher_pid: int | None = None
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
            self._pending = threading.Event()
            self._flusher = None
        return self._fd

    @staticmethod
    def _drop_partial_tail(fd: int) -> None:
        size = os.fstat(fd).st_size
        if size == 0 or os.pread(fd, 1, size - 1) == b"\n":
            return
        os.ftruncate(fd, os.pread(fd, size, 0).rfind(b"\n") + 1)

    def read_logs(self, log_number_from: int):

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
        logs = []
        for number, line in enumerate(lines, start=first):
            try:
                log = json.loads(line)
            except ValueError:
                log = None
            if not isinstance(log, dict) or "op_code" not in log:
                raise JournalDamaged(f"{self.path} line {number + 1} is not a journal "
                                     f"record: {line[:40]!r}")
            logs.append(log)
        self._count += len(lines)
        self._offset += end
        yield from logs[max(0, log_number_from - first):]

    def append_logs(self, logs: list) -> None:
        import fcntl

        text = "".join(json.dumps(log, separators=(",", ":")) + "\n" for log in logs)
        data = text.encode("utf-8")
        fd = self._descriptor()
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            size = os.fstat(fd).st_size
            view = memoryview(data)
            try:
                while view:
                    view = view[os.write(fd, view):]
            except BaseException:  # a full disk, or an interrupt between partial writes
                with contextlib.suppress(OSError):
                    os.ftruncate(fd, size)
                raise
            if any(log.get("op_code") in self._SYNC_OPS for log in logs):
                os.fsync(fd)
                self._pending.clear()
                return
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
        if any(self._finishes(log) for log in logs):
            self._flush_soon()

    def _finishes(self, log: dict) -> bool:
        return log.get("op_code") == self._STATE_OP and int(log.get("state", -1)) not in (
            self._RUNNING, self._WAITING)

    def _flush_soon(self) -> None:
        self._pending.set()
        if self._flusher is None or self._flusher_pid != os.getpid():
            self._flusher_pid = os.getpid()
            self._flusher = threading.Thread(target=self._flush_loop, name="journal-sync",
                                             daemon=True)
            self._flusher.start()

    def _flush_loop(self) -> None:
        pending, fd = self._pending, self._fd
        while True:
            pending.wait()
            time.sleep(SYNC_S)  # one flush for the trials that finish meanwhile
            pending.clear()  # before the flush: a write after it sets it again
            with contextlib.suppress(OSError):
                os.fsync(fd)

    def sync(self) -> None:
        """Flush to disk what has been written and not yet flushed."""
        if self._fd is not None and self._pid == os.getpid() and self._pending.is_set():
            self._pending.clear()
            os.fsync(self._fd)


def _register_backend() -> None:
    from optuna.storages.journal import BaseJournalBackend

    BaseJournalBackend.register(LocalJournal)


def sync_journal(storage) -> None:
    """Flush ``storage``'s journal file now if it is a :class:`LocalJournal` (else
    nothing)."""
    backend = getattr(storage, "_backend", None)
    if isinstance(backend, LocalJournal):
        backend.sync()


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


def reap_orphans(study, url: str, fail_and_requeue) -> int:
    """On a journal storage, with the claim lock held: fail each running trial no live
    worker lists and re-queue it with the same parameters
    (``fail_and_requeue(study, trial_id)``: :func:`auv_mujoco.tune.storage.fail_and_requeue`,
    which builds on this module); returns how many. Every
    trial is created and listed under the claim lock, so a running trial nobody lists
    was left by a process that died. Other storages: 0 (their heartbeat does this)."""
    journal = journal_path(url)
    if journal is None:
        return 0
    from optuna.trial import TrialState

    running = [t for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,))]
    if not running:
        return 0
    live = _live_numbers(journal)
    return sum(1 for trial in running
               if trial.number not in live and fail_and_requeue(study, trial._trial_id))
