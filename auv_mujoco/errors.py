"""Error types raised by auv_mujoco.

Every error a user can provoke is one of these; each message names the offending
field or variable, the value, and what was expected. All of them survive pickling
(a worker process or a Dask worker raises them; the caller gets the same type, fields
and message), and a value is echoed shortened (:func:`short_repr`), never in full.
"""

from __future__ import annotations

import reprlib

__all__ = ["AUVError", "ClosedError", "ClusterError", "ConfigError", "DivergenceError",
           "RenderError",
           "short_repr"]

_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 80
_REPR.maxlist = _REPR.maxtuple = _REPR.maxset = 8
_REPR.maxdict, _REPR.maxlevel = 6, 3


def short_repr(value: object, limit: int = 100) -> str:
    """``repr(value)`` on one line, cut to about ``limit`` characters (``...`` marks
    the cut)."""
    try:
        text = " ".join(_REPR.repr(value).split())
    except Exception:  # a repr that raises: name the type instead
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _rebuilt(cls, fields: tuple, args: tuple) -> AUVError:
    """Unpickle an error: its fields, and its message exactly as it was raised."""
    error = cls(*fields)
    error.args = args
    return error


class AUVError(Exception):
    """Base class of the package's own errors."""


class ConfigError(AUVError, ValueError):
    """An invalid parameter, gain, option or scenario value.

    Attributes:
        field: dotted name of the offending field (e.g. ``"AUVParams.mass"``).
        value: the value that was rejected.
        expected: what would have been accepted.
    """

    def __init__(self, field: str, value: object, expected: str):
        self.field = field
        self.value = value
        self.expected = expected
        super().__init__(f"{field}={short_repr(value)} is invalid: expected {expected}")

    def __reduce__(self):
        # The value may not pickle (a lambda, an open file): send its short repr instead.
        import pickle

        value = self.value
        try:
            pickle.dumps(value)
        except Exception:
            value = short_repr(value)
        return (_rebuilt, (type(self), (self.field, value, self.expected), self.args))


class DivergenceError(AUVError, RuntimeError):
    """A simulation produced a non-finite or runaway state.

    Attributes:
        t: simulated time [s] of the first bad sample.
        step: index of that sample.
        variable: name of the first bad variable (``"x"``, ``"u"``, ``"tau_X"``...).
        value: its value.
        reason: why it counts as diverged.
    """

    def __init__(self, t: float, step: int, variable: str, value: float, reason: str):
        self.t = t
        self.step = step
        self.variable = variable
        self.value = value
        self.reason = reason
        super().__init__(
            f"simulation diverged at t={t:.6g} s (step {step}): {variable}={value!r} ({reason})"
        )

    def __reduce__(self):
        return (_rebuilt, (type(self), (self.t, self.step, self.variable, self.value,
                                        self.reason), self.args))


class RenderError(AUVError, RuntimeError):
    """Off-screen rendering or video encoding is unavailable or failed."""


class ClusterError(AUVError, RuntimeError):
    """The workers a sweep runs on are gone or unreachable (a lost Dask cluster, a
    process pool whose workers died)."""


class ClosedError(AUVError, RuntimeError):
    """An environment was used after ``close()`` freed its simulation.

    Attributes:
        operation: what was asked of it (``"step"``, ``"reset"``, ``"copy"``...).
    """

    def __init__(self, operation: str):
        self.operation = operation
        super().__init__(f"{operation} of a closed environment: close() freed its "
                         f"simulation; make a new environment")

    def __reduce__(self):
        return (_rebuilt, (type(self), (self.operation,), self.args))
