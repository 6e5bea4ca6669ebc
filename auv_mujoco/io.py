"""Whole-or-nothing file writes: write to a temporary name beside the target, then rename."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
import threading
from pathlib import Path

__all__ = ["atomic_path", "partial_files", "write_json", "write_text"]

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
    """The temporaries :func:`atomic_path` is writing now in this process (a worker
    that is ended removes them before it exits)."""
    with _partial_lock:
        return list(_partial)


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
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and exc.errno and exc.filename in (None, tmp):
            # name the file being written (a writer's error often names none)
            raise OSError(exc.errno, os.strerror(exc.errno), str(path)) from exc
        raise
    finally:
        with _partial_lock:
            _partial.discard(tmp)


def write_text(path, text: str) -> None:
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def write_json(path, obj) -> None:
    write_text(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")
