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
- Once the lock is held, the package's own temporaries that a killed earlier job left
  behind (:func:`leftover_temporaries`) are removed, whatever else the directory holds:
  no job of the package can be writing them any more.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import tempfile
import time
from pathlib import Path

from auv_mujoco.errors import ConfigError

__all__ = ["LOCK_NAME", "DirectoryLock", "check_writable", "claim_directory",
           "leftover_temporaries", "new_default_directory"]

LOCK_NAME = ".auv_mujoco.lock"
_RESULT_FILES = ("study.json", "report.html", "report.md", "claims.json")
_RESULT_DIRS = ("figures", "videos")
_PROBE_PREFIX = ".write-check."
# The package's own temporary names, and only those (tempfile's random part is 8 of
# [a-z0-9_]): auv_mujoco.io.atomic_path's ".<name>.<random>.tmp", the write probe of
# check_writable ".write-check.<random>", and auv_mujoco.io.atomic_directory's
# whole-folder saves ".<name>.<random>.tmp" (directories: the run being written, or the
# run it replaced, not yet removed).
_TEMP_FILES = (re.compile(r"\..+\.[a-z0-9_]{8}\.tmp"),
               re.compile(re.escape(_PROBE_PREFIX) + r"[a-z0-9_]{8}"))
_TEMP_DIR = re.compile(r"\..+\.[a-z0-9_]{8}\.tmp")


def check_writable(option: str, directory: Path) -> Path:
    """Create ``directory`` and prove it takes a file; else a ConfigError naming
    ``option``. Run it before the first simulation."""
    directory = Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=_PROBE_PREFIX, dir=directory)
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
    return sorted(set(found))


def leftover_temporaries(directory: Path) -> list[Path]:
    """The package's temporaries in ``directory`` and its immediate subdirectories (where
    a job writes: its run folders, figures/, videos/, runs/): files and folders named
    as the package names its temporaries (see ``_TEMP_FILES``, ``_TEMP_DIR``), nothing
    else; symbolic links are not followed."""
    found = []
    folders = [Path(directory)]
    for depth in (0, 1):
        below = []
        for folder in folders:
            try:
                entries = list(os.scandir(folder))
            except OSError:
                continue
            for entry in entries:
                is_dir = entry.is_dir(follow_symlinks=False)
                if is_dir and _TEMP_DIR.fullmatch(entry.name):
                    found.append(Path(entry.path))
                elif not is_dir and any(p.fullmatch(entry.name) for p in _TEMP_FILES):
                    found.append(Path(entry.path))
                elif is_dir and depth == 0:
                    below.append(Path(entry.path))
        folders = below
    return sorted(found)


def _remove(path: Path) -> None:
    with contextlib.suppress(FileNotFoundError):
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink()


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
    for path in leftover_temporaries(directory):  # a killed job's: none is being written
        _remove(path)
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
        _remove(path)
    return lock
