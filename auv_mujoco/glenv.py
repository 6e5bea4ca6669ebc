"""An off-screen OpenGL backend chosen automatically on a machine without a display.

MuJoCo and dm_control read ``MUJOCO_GL`` once, when they are first imported. Left unset,
dm_control tries GLFW first, and on a machine without a display GLFW warns that
``DISPLAY`` is missing before dm_control falls back to an off-screen backend.
:func:`configure` runs before dm_control is imported (``auv_mujoco.suite`` calls it
first): when ``MUJOCO_GL`` is unset and there is no display (Linux without ``DISPLAY``
or ``WAYLAND_DISPLAY``), it sets ``MUJOCO_GL`` to the off-screen backend the video
renderer prefers too: ``egl`` if Mesa's or a GPU driver's EGL library loads, else
``osmesa`` if OSMesa does. A ``PYOPENGL_PLATFORM`` of ``egl`` or ``osmesa`` already set
is followed (dm_control refuses a different one). A ``MUJOCO_GL`` you set is never
changed, nor is anything on a machine with a display or on macOS and Windows.
"""

from __future__ import annotations

import ctypes
import os
import sys
from collections.abc import Callable, MutableMapping

__all__ = ["OFFSCREEN_BACKENDS", "choose_backend", "configure"]

# The preference of auv_mujoco.render.backend.BACKENDS: egl, then osmesa.
OFFSCREEN_BACKENDS = ("egl", "osmesa")
_LIBRARIES = {"egl": ("libEGL.so.1", "libEGL.so"), "osmesa": ("libOSMesa.so.8",
                                                              "libOSMesa.so.6", "libOSMesa.so")}


def _loads(backend: str) -> bool:
    """Whether a shared library of ``backend`` can be loaded."""
    for name in _LIBRARIES[backend]:
        try:
            ctypes.CDLL(name)
        except OSError:
            continue
        return True
    return False


def choose_backend(environ: MutableMapping[str, str] | None = None,
                   platform: str | None = None,
                   loads: Callable[[str], bool] = _loads) -> str | None:
    """The off-screen backend to set as ``MUJOCO_GL``, or None to leave it alone
    (``MUJOCO_GL`` set, a display present, not Linux, or no off-screen library)."""
    environ = os.environ if environ is None else environ
    platform = sys.platform if platform is None else platform
    if "MUJOCO_GL" in environ or not platform.startswith("linux"):
        return None
    if environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"):
        return None
    pyopengl = environ.get("PYOPENGL_PLATFORM", "").strip().lower()
    candidates = (pyopengl,) if pyopengl in OFFSCREEN_BACKENDS else OFFSCREEN_BACKENDS
    for backend in candidates:
        if loads(backend):
            return backend
    return None


def configure(environ: MutableMapping[str, str] | None = None) -> str | None:
    """Set ``MUJOCO_GL`` to :func:`choose_backend`'s answer, if any, and return it.

    Call it before ``dm_control`` (and ideally ``mujoco``) is first imported; later it
    has no effect on those imports.
    """
    environ = os.environ if environ is None else environ
    backend = choose_backend(environ)
    if backend is not None:
        environ["MUJOCO_GL"] = backend
    return backend
