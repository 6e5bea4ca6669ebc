"""Output directories that two jobs never share: unique defaults, a lock, no silent reuse.

- :func:`new_default_directory` creates ``runs/<timestamp>`` (``-2``, ``-3``... when two
  jobs start in the same second): ``mkdir`` either creates the directory or fails, so
  two jobs cannot get the same one.
- :func:`claim_directory` takes an exclusive lock on ``DIR/.auv_mujoco.lock`` for the
  life of the job (``fcntl.flock``: the operating system drops it when the process ends,
  however it ends, so a killed job never leaves a stale lock). A directory locked by a
  running job is refused; so is one that already holds results, unless the user asks
  to overwrite (then the previous results are removed first, so old and new runs
  cannot mix), or the caller resumes by design (a sweep: ``reuse=True``).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
import time
from pathlib import Path

from auv_mujoco.errors import ConfigError

__all__ = ["LOCK_NAME", "DirectoryLock", "check_writable", "claim_directory",
           "new_default_directory"]

LOCK_NAME = ".auv_mujoco.lock"
_RESULT_FILES = ("study.json", "report.html", "report.md", "claims.json")
_RESULT_DIRS = ("figures", "videos")


def check_writable(option: str, directory: Path) -> Path:
    """Create ``directory`` and prove it takes a file; else a ConfigError naming
    ``option``. Run it before the first simulation."""
    directory = Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".write-check.", dir=directory)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ConfigError(option, str(directory),
                          f"a directory this user can write ({reason})") from None
    return directory


def new_default_directory(root: Path = Path("runs"), stamp: str | None = None) -> Path:
    """Create and return a new ``root/<timestamp>[-k]`` directory."""
    stamp = stamp or time.strftime("%Y%m%d-%H%M%S")
    root.mkdir(parents=True, exist_ok=True)
    for k in range(1, 10_000):
        path = root / (stamp if k == 1 else f"{stamp}-{k}")
        try:
            path.mkdir()
        except FileExistsError:
            continue
        return path
    raise ConfigError("--out", str(root / stamp), "a directory name not yet taken")


class DirectoryLock:
    """An exclusive lock held on a directory until :meth:`release` (or process exit)."""

    def __init__(self, directory: Path, fd: int):
        self.directory = directory
        self._fd: int | None = fd

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor drops the lock
            self._fd = None

    def __del__(self):
        self.release()

    def __enter__(self) -> DirectoryLock:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def _lock(fd: int) -> bool:
    """Try to take the lock on ``fd`` without waiting."""
    try:
        import fcntl
    except ImportError:  # Windows: lock the first byte instead
        import msvcrt

        try:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        except OSError:
            return False
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return False
    return True


def _results_in(directory: Path) -> list[Path]:
    """What a previous study left in ``directory`` (run folders hold metadata.json)."""
    found = [directory / n for n in _RESULT_FILES if (directory / n).exists()]
    found += [directory / n for n in _RESULT_DIRS
              if (directory / n).is_dir() and any((directory / n).iterdir())]
    found += [p for p in directory.iterdir()
              if p.is_dir() and (p / "metadata.json").exists()]
    found += list(directory.glob(".*.tmp"))
    return sorted(set(found))


def claim_directory(directory: Path, option: str, *, overwrite: bool = False,
                    reuse: bool = False) -> DirectoryLock:
    """Create ``directory`` and lock it for this job; a ConfigError naming ``option`` if
    another job holds it or (unless ``overwrite`` or ``reuse``) it holds results."""
    directory = Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd = os.open(directory / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise ConfigError(option, str(directory),
                          f"a directory this user can write ({exc.strerror})") from None
    if not _lock(fd):
        os.close(fd)
        raise ConfigError(option, str(directory),
                          "a directory no other job is using (another auv_mujoco job is "
                          "writing there now: wait for it or choose another directory)")
    lock = DirectoryLock(directory, fd)
    if reuse:
        return lock
    previous = _results_in(directory)
    if previous and not overwrite:
        lock.release()
        names = ", ".join(p.name for p in previous[:4]) + (", ..." if len(previous) > 4
                                                             else "")
        raise ConfigError(option, str(directory),
                          f"a new or empty directory: it holds earlier results ({names}); "
                          "pass --overwrite to replace them")
    for path in previous:
        with contextlib.suppress(FileNotFoundError):
            if path.is_dir():
                shutil.rmtree(path)
            else:
                path.unlink()
    return lock
