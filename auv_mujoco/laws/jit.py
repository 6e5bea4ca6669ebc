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

__all__ = ["HAVE_NUMBA", "callback", "kernel", "law", "law_files", "source_key"]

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


def _keyed_cache(py_func, key: str, closure: bool = True):
    """numba's on-disk cache of ``py_func`` with ``key`` added to its index key, or None
    if this numba has no such hook. ``closure=False``: the values of ``py_func``'s
    closure are left out of the key (numba pickles them, and intrinsics pickle
    differently in every process); they must then follow from the keyed files."""
    from numba.core.caching import FunctionCache

    if not hasattr(FunctionCache, "_index_key"):
        return None

    class KeyedCache(FunctionCache):
        def _index_key(self, sig, codegen):
            sig_, magic, (code, cells) = super()._index_key(sig, codegen)
            return (sig_, magic, (code, cells if closure else ""), key)

    return KeyedCache(py_func)


def _keyed(dispatcher, key: str):
    """Cache ``dispatcher`` on disk with ``key`` added to numba's index key."""
    if hasattr(dispatcher, "enable_caching"):
        cache = _keyed_cache(dispatcher.py_func, key)
        if cache is not None:
            dispatcher._cache = cache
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


def callback(signature, *extra_files: str):
    """A C callback (a numba ``cfunc`` of ``signature``), compiled at once and cached on
    disk under the laws' key and ``extra_files``, as :func:`kernel`. Its code must hold
    no process-specific address as a constant (a cached binary is loaded by later
    processes), and the values of its closure must follow from those files."""

    def compile_callback(function):
        from numba.core import sigutils
        from numba.core.ccallback import CFunc

        compiled = CFunc(function, sigutils.normalize_signature(signature), locals={},
                         options={"nopython": True})
        cache = _keyed_cache(function, source_key(tuple(extra_files)), closure=False)
        if cache is not None:
            compiled._cache = cache
        compiled.compile()
        return compiled

    return compile_callback
