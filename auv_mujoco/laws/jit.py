"""The decorators of the laws and the compiled loops, and their on-disk cache key.

numba's own cache watches only the file that defines a function, but the laws inline
each other across this package and into the loops. :func:`source_key` hashes every
file of the package (plus a loop's own extra files), and that hash is part of each
cached function's index key, so an edit anywhere recompiles instead of reusing a stale
binary.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
from pathlib import Path

__all__ = ["HAVE_NUMBA", "kernel", "law", "law_files", "source_key"]

HAVE_NUMBA = importlib.util.find_spec("numba") is not None
PACKAGE = Path(__file__).resolve().parent


def law_files() -> tuple[Path, ...]:
    """Every source file of the laws package (sorted)."""
    return tuple(sorted(PACKAGE.glob("*.py")))


@functools.cache
def source_key(extra: tuple[str, ...] = ()) -> str:
    """SHA-256 of the laws package's files and of ``extra`` files (paths)."""
    digest = hashlib.sha256()
    for path in (*law_files(), *map(Path, extra)):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def _keyed(dispatcher, key: str):
    """Cache ``dispatcher`` on disk with ``key`` added to numba's index key."""
    from numba.core.caching import FunctionCache

    class KeyedCache(FunctionCache):
        def _index_key(self, sig, codegen):
            return (*super()._index_key(sig, codegen), key)

    if hasattr(FunctionCache, "_index_key") and hasattr(dispatcher, "enable_caching"):
        dispatcher._cache = KeyedCache(dispatcher.py_func)
    return dispatcher  # otherwise: compiled once per process, never stale


def _compile(function, key: str, **options):
    if not HAVE_NUMBA:
        return function
    from numba import njit

    compiled = njit(**options)(function)
    return compiled if compiled is function else _keyed(compiled, key)  # DISABLE_JIT


def law(function):
    """A law: compiled (inlined into its compiled callers) or plain Python."""
    return _compile(function, source_key(), inline="always")


def kernel(*extra_files: str):
    """A compiled loop's entry point, cached under the laws' key and ``extra_files``."""
    return lambda function: _compile(function, source_key(tuple(extra_files)))
