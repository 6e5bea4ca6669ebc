"""Where the runs execute: any ``concurrent.futures.Executor``.

- :class:`InlineExecutor` runs each task at submission, in this process (``workers=0``;
  debugging and tests).
- :func:`local_executor` is the embedded default: a local process pool, no server to
  start (:func:`auv_mujoco.processes.process_pool`: spawned interpreters that end
  with this process and leave no partial file).
- :func:`dask_executor` submits to an existing ``dask.distributed`` cluster at an
  address such as ``tcp://127.0.0.1:8786`` (or a ``Cluster`` object), through
  ``Client.get_executor()``; the workers must be able to import ``auv_mujoco``.
  :meth:`DaskExecutor.check_alive` raises :class:`~auv_mujoco.errors.ClusterError`
  once the cluster has had no worker (or no scheduler) for ``lost_after`` seconds.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import time

from auv_mujoco.errors import ClusterError, ConfigError
from auv_mujoco.processes import process_pool
from auv_mujoco.validation import check_int

__all__ = ["DaskExecutor", "InlineExecutor", "LOST_AFTER_S", "dask_executor",
           "executor_slots", "local_executor", "open_executor"]

CONNECT_TIMEOUT = "10s"  # how long to try reaching a Dask scheduler
LOST_AFTER_S = 60.0  # a cluster with no worker (or scheduler) this long is lost [s]


class InlineExecutor(concurrent.futures.Executor):
    """Runs ``fn(*args)`` immediately in the caller; returns a finished future."""

    def submit(self, fn, /, *args, **kwargs):
        future = concurrent.futures.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # the caller reads it from the future
            future.set_exception(exc)
        return future


def local_executor(workers: int) -> concurrent.futures.Executor:
    """A process pool of ``workers`` spawned processes (``0``: :class:`InlineExecutor`)."""
    workers = check_int("workers", workers, minimum=0)
    if workers == 0:
        return InlineExecutor()
    return process_pool(workers)


class DaskExecutor(concurrent.futures.Executor):
    """``Client.get_executor()`` of a Dask client, plus what a sweep needs to know: how
    many tasks run at once and whether the cluster is still there."""

    def __init__(self, client, lost_after: float = LOST_AFTER_S):
        self.client = client
        self.lost_after = lost_after
        self._executor = client.get_executor()
        self._alone_since: float | None = None

    def submit(self, fn, /, *args, **kwargs):
        return self._executor.submit(fn, *args, **kwargs)

    def shutdown(self, wait=True, *, cancel_futures=False):
        self._executor.shutdown(wait=wait, cancel_futures=cancel_futures)

    def slots(self) -> int:
        with contextlib.suppress(Exception):
            return sum(self.client.nthreads().values())
        return 0

    def check_alive(self) -> None:
        """ClusterError once no worker (or no scheduler) has been seen for
        ``lost_after`` seconds; call it while waiting for results."""
        workers = 0
        if self.client.status == "running":
            with contextlib.suppress(Exception):
                workers = len(self.client.scheduler_info(n_workers=-1).get("workers", {}))
        now = time.monotonic()
        if workers:
            self._alone_since = None
            return
        if self._alone_since is None:
            self._alone_since = now
        elif now - self._alone_since >= self.lost_after:
            state = ("the scheduler is unreachable" if self.client.status != "running"
                     else "it has no workers")
            raise ClusterError(f"the Dask cluster is lost: {state} for "
                               f"{now - self._alone_since:.0f} s; finished runs are kept, "
                               "rerun the same command to resume")


@contextlib.contextmanager
def dask_executor(address, lost_after: float = LOST_AFTER_S):
    """Yield a :class:`DaskExecutor` on the cluster at ``address``; close the client
    after."""
    try:
        from distributed import Client
    except ImportError as exc:  # pragma: no cover - dask[distributed] is a dependency
        raise ConfigError("dask", address, "dask.distributed installed") from exc
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError("dask", str(address), f"a reachable Dask scheduler ({exc})") from None
    try:
        yield DaskExecutor(client, lost_after)
    finally:
        with contextlib.suppress(Exception):
            client.close(timeout=5)


@contextlib.contextmanager
def open_executor(workers: int = 1, dask=None, lost_after: float = LOST_AFTER_S):
    """The executor a sweep runs on: Dask if ``dask`` is an address, else local. On an
    error or an interrupt a local pool's workers are ended at once."""
    if dask is not None:
        with dask_executor(dask, lost_after) as executor:
            yield executor
        return
    executor = local_executor(workers)
    try:
        yield executor
    except BaseException:
        stop = getattr(executor, "stop", None)
        if stop is not None:
            stop()
        raise
    executor.shutdown(wait=True, cancel_futures=True)


def executor_slots(executor, default: int = 1) -> int:
    """How many tasks ``executor`` runs at once, where it can say (for the in-flight cap)."""
    if isinstance(executor, DaskExecutor):
        return max(default, executor.slots())
    slots = getattr(executor, "max_workers", None)  # a WorkerPool
    if isinstance(slots, int) and slots > 0:
        return slots
    return default
