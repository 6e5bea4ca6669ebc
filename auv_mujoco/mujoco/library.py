"""libmujoco's own C functions for compiled code (the closed loops call ``mj_step``).

:func:`mj_step_address` finds ``mj_step`` in the bindings' own libmujoco
(``libmujoco.so*``, ``libmujoco*.dylib`` or ``mujoco.dll`` beside the bindings). Where it
cannot be found the compiled MuJoCo closed loop is unavailable and ``simulate`` uses the
pure loop, which steps through the bindings (:func:`unavailable_reason` says why).
"""

from __future__ import annotations

import ctypes
import functools
from pathlib import Path

import mujoco

__all__ = ["library", "mj_step_address", "unavailable_reason"]

_LIBRARY_GLOBS = ("libmujoco.so*", "libmujoco*.dylib", "mujoco.dll")


@functools.cache
def library() -> ctypes.CDLL | None:
    """The bindings' own libmujoco (dlopen of the loaded file gives its handle), or None."""
    folder = Path(mujoco.__file__).parent
    for pattern in _LIBRARY_GLOBS:
        for path in sorted(folder.glob(pattern)):
            try:
                return ctypes.CDLL(str(path))
            except OSError:
                continue
    return None


def unavailable_reason() -> str | None:
    """Why compiled code cannot call ``mj_step`` here (None if it can)."""
    lib = library()
    if lib is None:
        return ("libmujoco was not found beside the MuJoCo bindings ("
                + ", ".join(_LIBRARY_GLOBS) + ")")
    if not hasattr(lib, "mj_step"):
        return "libmujoco exports no mj_step"
    return None


def mj_step_address() -> int:
    """Machine address of libmujoco's ``mj_step`` (the function ``mujoco.mj_step`` wraps)."""
    reason = unavailable_reason()
    if reason is not None:
        raise RuntimeError(reason)
    return int(ctypes.cast(library().mj_step, ctypes.c_void_p).value)
