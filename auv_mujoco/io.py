"""Whole-or-nothing writes: write to a temporary name beside the target, then rename.

- :func:`atomic_path`: one file, renamed onto its target.
- :func:`atomic_directory`: a whole folder (e.g. a saved run), written complete under a
  temporary name beside the target, every file and the folder synced to disk, then put
  in the target's place in one step; a folder already there is replaced as a whole (on
  Linux by an atomic exchange of the two names, elsewhere by renaming the old one aside
  first), so the target holds either the old folder or the new one, never a mixture.

Every temporary (``.<name>.<random>.tmp`` beside the target) is deleted on any error,
KeyboardInterrupt included, and listed by :func:`partial_files` while it exists, so a
worker process that is ended removes it (:func:`discard`) before it exits.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import shutil
import sys
import tempfile
import threading
from pathlib import Path

__all__ = ["atomic_directory", "atomic_path", "discard", "json_text", "naming",
           "partial_files", "write_json", "write_text"]

def _read_umask() -> int:
    """The process umask, read without changing it where the OS tells it (Linux)."""
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    umask = os.umask(0o022)  # elsewhere: once, at import, before any thread writes
    os.umask(umask)
    return umask


_UMASK = _read_umask()
_partial: set[str] = set()  # temporaries being written now, in this process
_partial_lock = threading.Lock()


def partial_files() -> list[str]:
    """The temporaries :func:`atomic_path` and :func:`atomic_directory` are writing now
    in this process, files and folders (a worker that is ended removes them before it
    exits, with :func:`discard`)."""
    with _partial_lock:
        return list(_partial)


def discard(path) -> None:
    """Remove the file or the folder (with everything in it) at ``path``, if any."""
    with contextlib.suppress(FileNotFoundError):
        if os.path.isdir(path) and not os.path.islink(path):
            shutil.rmtree(path)
        else:
            os.unlink(path)


def _register(path: str) -> None:
    with _partial_lock:
        _partial.add(path)


def _unregister(path: str) -> None:
    with _partial_lock:
        _partial.discard(path)


@contextlib.contextmanager
def naming(path, *temporaries):
    """Raise an OSError of the body again naming ``path``, the file being written, when
    it names no file or only one of ``temporaries`` (a writer's error often names none,
    e.g. pyarrow's ``Error writing bytes to file`` on a full disk): the same errno (so
    the same OSError subclass), its system message, ``filename`` = ``path``; without an
    errno, an OSError whose message starts with ``path``."""
    try:
        yield
    except OSError as exc:
        if exc.filename not in (None, *map(str, temporaries)):
            raise
        if exc.errno:
            raise OSError(exc.errno, os.strerror(exc.errno), str(path)) from exc
        raise OSError(f"{path}: {exc}") from exc


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path in the target's directory; rename it onto ``path`` on
    success, delete it on any error (including KeyboardInterrupt). An OSError that
    names no other file is raised again naming ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    with _partial_lock:
        _partial.add(tmp)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp's 0600 would make results private
    try:
        with naming(path, tmp):
            yield Path(tmp)
            os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    finally:
        with _partial_lock:
            _partial.discard(tmp)


def _fsync(path, directory: bool = False) -> None:
    """Flush ``path`` (a file, or a folder's entries) to disk."""
    if directory and sys.platform == "win32":  # a folder cannot be opened there
        return
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _exchange(a: str, b: str) -> bool:
    """Swap the names ``a`` and ``b`` in one step (Linux ``renameat2(RENAME_EXCHANGE)``);
    False where the system or the file system cannot."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (AttributeError, OSError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP):
        return False
    raise OSError(code, os.strerror(code), b)


def _put_in_place(tmp: str, path: Path) -> None:
    """Make the complete folder ``tmp`` the folder ``path``; the folder that was there
    (if any) ends up under the name ``tmp`` (still a registered temporary, removed by
    the caller)."""
    if not os.path.lexists(path):
        os.rename(tmp, path)
        return
    if _exchange(tmp, str(path)):
        return
    aside = f"{tmp}.old"  # elsewhere: the old folder aside, the new one in, the old out
    os.rename(path, aside)
    try:
        os.rename(tmp, path)
    except BaseException:
        os.rename(aside, path)
        raise
    os.rename(aside, tmp)


@contextlib.contextmanager
def atomic_directory(path):
    """Yield an empty temporary folder beside ``path``; once the body has written it,
    sync it and put it in place of ``path`` (replacing a folder there as a whole); on
    any error delete it and leave ``path`` as it was. The caller decides whether a
    folder already at ``path`` may be replaced."""
    path = Path(path)
    tmp = tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    _register(tmp)
    try:
        os.chmod(tmp, 0o777 & ~_UMASK)  # mkdtemp's 0700 would make results private
        yield Path(tmp)
        for root, _, files in os.walk(tmp):
            for name in files:
                _fsync(os.path.join(root, name))
            _fsync(root, directory=True)
        _put_in_place(tmp, path)
        _fsync(path.parent, directory=True)
    finally:
        discard(tmp)  # the temporary, or after success the folder it replaced
        _unregister(tmp)


def json_text(obj) -> str:
    """``obj`` as the package writes JSON files: sorted keys, indented, one final newline."""
    return json.dumps(obj, indent=2, sort_keys=True) + "\n"


def write_text(path, text: str) -> None:
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def write_json(path, obj) -> None:
    write_text(path, json_text(obj))
