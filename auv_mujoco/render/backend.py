"""Choosing the off-screen OpenGL backend: ``MUJOCO_GL=egl`` first, ``osmesa`` as fallback.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, so a process cannot
switch backends after that. Each candidate is therefore tried in a fresh interpreter
(about half a second) and the one that works is handed to the render worker processes
through their environment. A user's own ``MUJOCO_GL`` is tried first.

MuJoCo also refuses to be imported at all, physics included, when ``MUJOCO_GL`` holds a
value it does not know. Only rendering depends on it, so when this module is imported
(before ``mujoco``) such a value is set aside: removed from ``os.environ``, so that
``mujoco`` imports here and in the processes started later, and remembered, so that
asking for a video (:func:`check_mujoco_gl`, :func:`select_backend`) fails with one line
naming ``MUJOCO_GL`` and the values it may take.
"""

from __future__ import annotations

import contextlib
import functools
import os
import platform
import subprocess
import sys

from auv_mujoco.errors import ConfigError, RenderError

__all__ = ["BACKENDS", "MUJOCO_GL_VALUES", "backend_environment", "check_mujoco_gl",
           "offscreen_limit", "probe_backend", "select_backend"]

BACKENDS = ("egl", "osmesa")
# What MuJoCo's import accepts (mujoco/rendering/classic/gl_context.py), case-insensitive.
_MUJOCO_GL_COMMON = ("glfw", "disable", "disabled", "off", "false", "0", "enable", "enabled",
                     "on", "true", "1")
_MUJOCO_GL_PLATFORM = {"Linux": ("egl", "osmesa", "glx"), "Windows": ("wgl",),
                       "Darwin": ("cgl",)}
MUJOCO_GL_VALUES = _MUJOCO_GL_PLATFORM.get(platform.system(), ()) + _MUJOCO_GL_COMMON
PROBE_TIMEOUT_S = 60.0
# Also prints the largest off-screen framebuffer side (what MuJoCo's offscreen buffer
# can be given; the renderer sizes the model's offwidth/offheight to the frame itself).
_PROBE = ("import mujoco\n"
          "ctx = mujoco.GLContext(16, 16)\n"
          "ctx.make_current()\n"
          "try:\n"
          "    from OpenGL import GL\n"
          "    print(int(GL.glGetIntegerv(GL.GL_MAX_RENDERBUFFER_SIZE)))\n"
          "except Exception:\n"
          "    pass\n"
          "ctx.free()\n")
_MAX_SIDE: dict[str, int] = {}  # backend -> GL_MAX_RENDERBUFFER_SIZE, from its probe


def _environment(backend: str) -> dict[str, str]:
    """The variables that select ``backend`` for MuJoCo and PyOpenGL."""
    return {"MUJOCO_GL": backend, "PYOPENGL_PLATFORM": backend}


def probe_backend(backend: str) -> str | None:
    """Try to make an OpenGL context with ``backend`` in a fresh interpreter; None if
    it works, else a one-line reason."""
    env = {**os.environ, **_environment(backend)}
    try:
        proc = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                              text=True, timeout=PROBE_TIMEOUT_S, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"{type(exc).__name__}: {exc}"
    if proc.returncode == 0:
        words = proc.stdout.split()
        if words and words[-1].isdigit():
            _MAX_SIDE[backend] = int(words[-1])
        return None
    lines = [ln.strip() for ln in proc.stderr.splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit status {proc.returncode}"


def _set_aside_invalid_mujoco_gl() -> str | None:
    """Remove a ``MUJOCO_GL`` that MuJoCo would refuse from ``os.environ`` (unless
    ``mujoco`` is already imported) and return it; None if there is none."""
    value = os.environ.get("MUJOCO_GL")
    if value is None or value.strip().lower() in MUJOCO_GL_VALUES + ("",):
        return None
    if "mujoco" not in sys.modules:
        del os.environ["MUJOCO_GL"]
    return value


_SET_ASIDE = _set_aside_invalid_mujoco_gl()


def _user_mujoco_gl() -> str:
    """The user's ``MUJOCO_GL`` (the one set aside at import if it was invalid)."""
    value = os.environ.get("MUJOCO_GL")
    return _SET_ASIDE if value is None and _SET_ASIDE is not None else (value or "")


def check_mujoco_gl() -> None:
    """A ConfigError naming ``MUJOCO_GL`` if the user set it to a value MuJoCo refuses
    (checked before rendering; physics does not need it)."""
    value = _user_mujoco_gl()
    if value.strip().lower() in MUJOCO_GL_VALUES + ("",):
        return
    raise ConfigError("MUJOCO_GL", value,
                      "egl or osmesa (off-screen), glfw or glx (with a display), or unset, "
                      "to render a video (or run with --no-video)")


def offscreen_limit(backend: str) -> int | None:
    """The largest off-screen frame side [px] ``backend`` showed when it was probed
    (GL_MAX_RENDERBUFFER_SIZE), or None if unknown."""
    return _MAX_SIDE.get(backend)


def _candidates() -> tuple[str, ...]:
    user = _user_mujoco_gl().strip().lower()
    return tuple(dict.fromkeys(([user] if user else []) + list(BACKENDS)))


@functools.cache
def select_backend(candidates: tuple[str, ...] | None = None) -> str:
    """The first backend of ``candidates`` (default: the user's ``MUJOCO_GL``, then
    ``egl``, then ``osmesa``) that can make an off-screen context.

    Raises :class:`RenderError` with one line naming every backend tried and why it
    failed, or (default candidates) :class:`ConfigError` naming ``MUJOCO_GL`` if the
    user's value is one MuJoCo refuses. The answer is cached for the life of the process.
    """
    if candidates is None:
        check_mujoco_gl()
    reasons = []
    for backend in candidates or _candidates():
        reason = probe_backend(backend)
        if reason is None:
            return backend
        reasons.append(f"MUJOCO_GL={backend}: {reason}")
    raise RenderError("no off-screen OpenGL backend works (" + "; ".join(reasons)
                      + "); install Mesa's EGL (libegl1) or OSMesa (libosmesa6), "
                        "or run without video (--no-video)")


@contextlib.contextmanager
def backend_environment(backend: str, threads_per_process: int | None = 1):
    """Set the backend (and llvmpipe's ``LP_NUM_THREADS`` unless the user set it) in
    ``os.environ`` while worker processes are started, then restore it."""
    changes = _environment(backend)
    if threads_per_process is not None and "LP_NUM_THREADS" not in os.environ:
        changes["LP_NUM_THREADS"] = str(threads_per_process)
    saved = {k: os.environ.get(k) for k in changes}
    os.environ.update(changes)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
