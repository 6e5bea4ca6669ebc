"""Worker processes and signals: pools that end with their parent, interrupts that clean up.

- :func:`process_pool` is every local pool of the package (simulation runs, sweeps,
  rendering), of at most :data:`MAX_WORKERS` processes: *spawned* interpreters (safe
  beside threads, the same on every platform) whose initializer makes each worker end
  soon after its parent does. A watchdog thread notices the parent is gone
  (``os.getppid()`` changes when a process is re-parented) and ends the worker; SIGTERM
  and SIGINT end it too. Before it exits, a worker removes the partial files it was
  writing (every :mod:`auv_mujoco.io` temporary, file or folder) and any file registered
  with :func:`remove_on_exit`, so a killed job leaves nothing half-written.
- ``process_pool(n, main_module=False)`` starts workers that do not re-import the parent's
  ``__main__``: spawn otherwise runs a plain script again in every worker (all of it,
  unless guarded by ``if __name__ == "__main__":``), and a script that starts a pool at
  its top level then breaks the pool. Only for pools whose tasks and initializer are
  functions of importable modules (the render pool's are), since ``__main__``'s own
  functions cannot be found in such a worker.
- :func:`stop_pool` ends a pool's workers now (SIGTERM each; they clean up as above)
  instead of waiting for their runs to finish: what a job does on Ctrl-C or SIGTERM.
- :class:`InterruptWatch` turns SIGTERM into the same :class:`KeyboardInterrupt` as
  Ctrl-C in a command-line job and remembers which signal came, for the exit status
  (``128 + signal``: 130 for SIGINT, 143 for SIGTERM).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import multiprocessing.context
import multiprocessing.spawn
import os
import signal
import sys
import threading
import time
import weakref
from concurrent.futures import ProcessPoolExecutor

from auv_mujoco import io
from auv_mujoco.errors import ConfigError
from auv_mujoco.validation import check_int

__all__ = ["MAX_WORKERS", "PARENT_POLL_S", "InterruptWatch", "WorkerPool", "check_workers",
           "discard_partial", "process_pool", "remove_on_exit", "stop_pool"]

PARENT_POLL_S = 0.2  # how often a worker checks that its parent is alive [s]
# The most worker processes one pool may have: each is a whole interpreter (about 150 MB
# with the package loaded); more than this exhausts a machine's memory or process table.
MAX_WORKERS = 256


def check_workers(field: str, workers, minimum: int = 1) -> int:
    """A worker count from ``minimum`` to :data:`MAX_WORKERS`, else a ConfigError
    naming ``field``."""
    n = check_int(field, workers)
    if not minimum <= n <= MAX_WORKERS:
        raise ConfigError(field, workers, f"an integer from {minimum} to {MAX_WORKERS}")
    return n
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
    discard_partial([*io.partial_files(), *_extra_paths])
    os._exit(status)


def discard_partial(paths, tries: int = 50, pause: float = 0.002) -> None:
    """Remove each of ``paths`` (a file, or a folder being written whole), again while it
    is still there: when the parent has died, this runs in the watcher thread while the
    worker's own thread may still be writing a file into the folder (``rmtree`` then
    fails on the folder that file has just made non-empty, and one try would leave the
    folder behind); once the folder is gone, the writer's next file cannot be opened."""
    for path in paths:
        for _ in range(tries):
            with contextlib.suppress(OSError):
                io.discard(path)
            if not os.path.lexists(path):
                break
            time.sleep(pause)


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


# Main-module-free spawning. multiprocessing.spawn.get_preparation_data tells a new
# process how to re-import __main__; it is wrapped once so that, only while a process of
# a main_module=False pool is being started in this thread, that part is left out.
_launching = threading.local()
_MAIN_KEYS = ("init_main_from_path", "init_main_from_name")


def _preparation_data(name, _original=multiprocessing.spawn.get_preparation_data):
    data = _original(name)
    if getattr(_launching, "main_free", False):
        for key in _MAIN_KEYS:
            data.pop(key, None)
    return data


def _install_preparation_hook() -> None:
    if multiprocessing.spawn.get_preparation_data is not _preparation_data:
        multiprocessing.spawn.get_preparation_data = _preparation_data


def _spawn_popen_class():
    if sys.platform == "win32":
        from multiprocessing.popen_spawn_win32 import Popen
    else:
        from multiprocessing.popen_spawn_posix import Popen
    return Popen


class _MainFreeProcess(multiprocessing.context.SpawnProcess):
    """A spawned process that starts without re-importing the parent's ``__main__``."""

    @staticmethod
    def _Popen(process_obj):
        _launching.main_free = True
        try:
            return _spawn_popen_class()(process_obj)
        finally:
            _launching.main_free = False


class _MainFreeContext(multiprocessing.context.SpawnContext):
    Process = _MainFreeProcess


def _spawn_context(main_module: bool):
    if main_module:
        return multiprocessing.get_context("spawn")
    _install_preparation_hook()
    return _MainFreeContext()


class WorkerPool(ProcessPoolExecutor):
    """A pool of spawned processes that end with this process (see the module);
    ``main_module=False``: the workers do not re-import the parent's ``__main__``."""

    def __init__(self, workers: int, initializer=None, initargs=(), *,
                 main_module: bool = True):
        workers = check_workers("workers", workers)
        self._children_before = {p.pid for p in multiprocessing.active_children()}
        self.max_workers = workers
        super().__init__(workers, mp_context=_spawn_context(main_module),
                         initializer=_initialize,
                         initargs=(os.getpid(), initializer, tuple(initargs)))

    def submit(self, fn, /, *args, **kwargs):
        future = super().submit(fn, *args, **kwargs)
        manager = getattr(self, "_executor_manager_thread", None)
        if manager is not None:
            QUIET_THREADS.add(manager)
        return future

    def worker_pids(self) -> list[int]:
        """Process ids of this pool's live workers."""
        return [p.pid for p in multiprocessing.active_children()
                if p.pid not in self._children_before]

    def stop(self) -> None:
        """End now: queued tasks cancelled, running workers sent SIGTERM (each removes
        its partial files and exits), then the pool joined.

        A worker ended that way may be half-way through a message in one of the pool's
        pipes, and concurrent.futures would then wait for the rest of it forever (this
        process would hang at exit). So the task queue is not joined at exit (its feeder
        may be blocked writing to a worker that is gone; the tasks are cancelled anyway),
        and once every worker is gone this process closes its own copy of the result
        pipe's write end: the pool's manager thread then reads end-of-file instead of
        waiting, and treats the pool as broken, as it is."""
        queue = getattr(self, "_call_queue", None)  # concurrent.futures' task queue
        results = getattr(self, "_result_queue", None)  # and result pipe (shutdown drops them)
        if queue is not None:
            with contextlib.suppress(Exception):
                queue.cancel_join_thread()
        self.shutdown(wait=False, cancel_futures=True)
        children = [c for c in multiprocessing.active_children()
                    if c.pid not in self._children_before]
        for child in children:
            with contextlib.suppress(OSError, ValueError):
                child.terminate()
        for child in children:
            child.join(timeout=5)
            if child.is_alive():
                child.kill()
                child.join(timeout=5)
        writer = getattr(results, "_writer", None)
        if writer is not None:
            with contextlib.suppress(Exception):
                writer.close()
        self.shutdown(wait=True)


def process_pool(workers: int, initializer=None, initargs=(), *,
                 main_module: bool = True) -> WorkerPool:
    """A pool of ``workers`` spawned processes that end with this process.

    ``main_module=False``: the workers do not re-import the parent's ``__main__`` (see
    the module); every task and the initializer must then live in importable modules.
    """
    return WorkerPool(workers, initializer, initargs, main_module=main_module)


def stop_pool(pool) -> None:
    """End ``pool`` now if it is a :class:`WorkerPool`, else shut it down (cancelling
    what has not started)."""
    if isinstance(pool, WorkerPool):
        pool.stop()
    else:
        pool.shutdown(wait=True, cancel_futures=True)


# The manager threads of our pools (concurrent.futures' own, one per pool). A worker
# killed by a signal (Ctrl-C reaches the whole process group) or ended by
# WorkerPool.stop can leave that thread failing on a pipe closed under it; the failure
# reaches the job through the pool's futures (BrokenProcessPool: one line and an exit
# status), so the thread's own traceback is not printed. Every other thread's still is.
QUIET_THREADS: weakref.WeakSet = weakref.WeakSet()
_previous_excepthook = threading.excepthook


def _excepthook(args) -> None:
    if args.thread in QUIET_THREADS:
        return
    _previous_excepthook(args)


threading.excepthook = _excepthook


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
