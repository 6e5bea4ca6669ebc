"""Worker processes and signals: pools that end with their parent, interrupts that clean up.

- :func:`process_pool` is every local pool of the package (simulation runs, sweeps,
  rendering): *spawned* interpreters (safe beside threads, the same on every platform)
  whose initializer makes each worker end soon after its parent does. A watchdog thread
  notices the parent is gone (``os.getppid()`` changes when a process is re-parented)
  and ends the worker; SIGTERM and SIGINT end it too. Before it exits, a worker removes
  the partial files it was writing (every :func:`auv_mujoco.io.atomic_path` temporary)
  and any file registered with :func:`remove_on_exit`, so a killed job leaves nothing
  half-written.
- :func:`stop_pool` ends a pool's workers now (SIGTERM each; they clean up as above)
  instead of waiting for their runs to finish: what a job does on Ctrl-C or SIGTERM.
- :class:`InterruptWatch` turns SIGTERM into the same :class:`KeyboardInterrupt` as
  Ctrl-C in a command-line job and remembers which signal came, for the exit status
  (``128 + signal``: 130 for SIGINT, 143 for SIGTERM).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor

from auv_mujoco import io

__all__ = ["PARENT_POLL_S", "InterruptWatch", "WorkerPool", "process_pool", "remove_on_exit",
           "stop_pool"]

PARENT_POLL_S = 0.2  # how often a worker checks that its parent is alive [s]
_extra_paths: set[str] = set()
_exiting = threading.Lock()


def remove_on_exit(path) -> None:
    """In a worker: remove ``path`` if the worker is ended before its job completes
    (e.g. the partial video its parent's encoder writes)."""
    _extra_paths.add(str(path))


def _end_worker(status: int) -> None:
    """Remove this worker's partial files and leave at once (no further task runs)."""
    if not _exiting.acquire(blocking=False):
        return
    for path in [*io.partial_files(), *_extra_paths]:
        with contextlib.suppress(OSError):
            os.unlink(path)
    os._exit(status)


def _on_signal(signum, frame) -> None:
    _end_worker(128 + signum)


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    _end_worker(128 + signal.SIGTERM)


def _initialize(parent: int, initializer, initargs) -> None:
    """Runs first in every worker: signal handlers, the parent watchdog, then the
    pool's own initializer."""
    signal.signal(signal.SIGTERM, _on_signal)
    signal.signal(signal.SIGINT, _on_signal)
    if os.getppid() != parent:  # the parent died while this worker started
        _end_worker(128 + signal.SIGTERM)
    threading.Thread(target=_watch_parent, args=(parent,), name="auv-parent-watch",
                     daemon=True).start()
    if initializer is not None:
        initializer(*initargs)


class WorkerPool(ProcessPoolExecutor):
    """A pool of spawned processes that end with this process (see the module)."""

    def __init__(self, workers: int, initializer=None, initargs=()):
        self._children_before = {p.pid for p in multiprocessing.active_children()}
        self.max_workers = workers
        super().__init__(workers, mp_context=multiprocessing.get_context("spawn"),
                         initializer=_initialize,
                         initargs=(os.getpid(), initializer, tuple(initargs)))

    def worker_pids(self) -> list[int]:
        """Process ids of this pool's live workers."""
        return [p.pid for p in multiprocessing.active_children()
                if p.pid not in self._children_before]

    def stop(self) -> None:
        """End now: queued tasks cancelled, running workers sent SIGTERM (each removes
        its partial files and exits), then the pool joined."""
        self.shutdown(wait=False, cancel_futures=True)
        for child in multiprocessing.active_children():
            if child.pid not in self._children_before:
                with contextlib.suppress(OSError, ValueError):
                    child.terminate()
        self.shutdown(wait=True)


def process_pool(workers: int, initializer=None, initargs=()) -> WorkerPool:
    """A pool of ``workers`` spawned processes that end with this process."""
    return WorkerPool(workers, initializer, initargs)


def stop_pool(pool) -> None:
    """End ``pool`` now if it is a :class:`WorkerPool`, else shut it down (cancelling
    what has not started)."""
    if isinstance(pool, WorkerPool):
        pool.stop()
    else:
        pool.shutdown(wait=True, cancel_futures=True)


class InterruptWatch:
    """In the main thread of a command: SIGINT and SIGTERM raise KeyboardInterrupt and
    are remembered (``signum``): a child killed by the same signal makes its own error
    first, which must still read as an interruption."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.signum: int | None = None
        self._previous: dict[int, object] = {}

    @property
    def seen(self) -> bool:
        return self.signum is not None

    @property
    def status(self) -> int:
        """The exit status of an interrupted job: 128 + the signal (130 for Ctrl-C)."""
        return 128 + (self.signum or signal.SIGINT)

    def _handler(self, signum, frame):
        self.signum = signum
        raise KeyboardInterrupt

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for signum in self.SIGNALS:
                self._previous[signum] = signal.signal(signum, self._handler)
        return self

    def __exit__(self, *exc):
        for signum, previous in self._previous.items():
            signal.signal(signum, previous)
        self._previous.clear()
        return False
