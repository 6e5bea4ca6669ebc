"""Small validators shared by the frozen configuration dataclasses.

A number may be a Python or numpy scalar (``np.int64(3)``, ``np.float32(0.5)``, a 0-d
array); a vector a sequence or a 1-d numpy array. Booleans are not numbers here.
"""

from __future__ import annotations

import difflib
import math
import numbers
import os
from collections.abc import Iterable, Sequence

import numpy as np

from auv_mujoco.errors import ConfigError

__all__ = [
    "closest_name",
    "MAX_NESTING",
    "check_choice",
    "check_finite",
    "check_int",
    "check_negative",
    "check_nesting",
    "check_path",
    "check_positive",
    "check_range",
    "check_vector",
    "nesting_depth",
    "shown",
]

MAX_NESTING = 16  # configuration values nest far less (a table of lists of vectors)


def _scalar(value: object) -> object:
    """A 0-d numeric array as its Python scalar; anything else unchanged."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        return value.item()
    return value


def _shown(value: object) -> object:
    """What an error echoes: an array by its shape and dtype (its repr spans lines)."""
    if isinstance(value, np.ndarray):
        return f"array(shape={value.shape}, dtype={value.dtype})"
    return value


shown = _shown  # public: other modules' errors echo values the same way


def _as_float(field: str, value: object) -> float:
    x = _scalar(value)
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
        raise ConfigError(field, _shown(value), "a real number")
    try:
        return float(x)
    except (OverflowError, TypeError, ValueError):  # an int too large for a float
        raise ConfigError(field, value, "a finite real number") from None


def check_finite(field: str, value: object) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    x = _as_float(field, value)
    if not math.isfinite(x):
        raise ConfigError(field, value, "a finite real number")
    return x


def check_positive(field: str, value: object, *, allow_zero: bool = False) -> float:
    x = check_finite(field, value)
    if x < 0 or (x == 0 and not allow_zero):
        raise ConfigError(field, value, ">= 0" if allow_zero else "> 0")
    return x


def check_negative(field: str, value: object, *, allow_zero: bool = True) -> float:
    """Hydrodynamic derivatives are <= 0 (they damp or add mass)."""
    x = check_finite(field, value)
    if x > 0 or (x == 0 and not allow_zero):
        raise ConfigError(field, value, "<= 0 (a hydrodynamic derivative)" if allow_zero
                          else "< 0")
    return x


def check_range(field: str, value: object, lo: float, hi: float, *,
                lo_open: bool = True, hi_open: bool = True) -> float:
    x = check_finite(field, value)
    below = x <= lo if lo_open else x < lo
    above = x >= hi if hi_open else x > hi
    if below or above:
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        raise ConfigError(field, value, f"a value in {lb}{lo:g}, {hi:g}{rb}")
    return x


def check_int(field: str, value: object, *, minimum: int | None = None) -> int:
    """An integer (Python or numpy; not a bool, not a float such as 3.0) as an int."""
    x = _scalar(value)
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Integral):
        raise ConfigError(field, _shown(value), "an integer")
    x = int(x)
    if minimum is not None and x < minimum:
        raise ConfigError(field, value, f"an integer >= {minimum}")
    return x


def closest_name(name: str, choices: Iterable[str]) -> str | None:
    """The valid name closest to a misspelt ``name`` (None if none is close)."""
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.5)
    if not close:  # case and underscores are the usual slips: K_1, k1, Duration
        folded = {c.replace("_", "").lower(): c for c in choices}
        return folded.get(name.replace("_", "").lower())
    return close[0]


def check_choice(field: str, value: object, choices: Iterable[str]) -> str:
    """One of the (string) ``choices``."""
    choices = tuple(choices)
    if not isinstance(value, str) or value not in choices:
        raise ConfigError(field, _shown(value), "one of " + ", ".join(repr(c) for c in choices))
    return str(value)


def check_vector(field: str, value: object, length: int, *,
                 positive: bool = False, allow_zero: bool = True) -> tuple[float, ...]:
    """A fixed-length tuple of finite floats (e.g. a diagonal gain matrix), from a
    sequence or a 1-d numpy array."""
    if isinstance(value, np.ndarray):
        ok = value.ndim == 1
    else:
        ok = isinstance(value, Sequence) and not isinstance(value, (str, bytes))
    if not ok or len(value) != length:
        raise ConfigError(field, _shown(value), f"a sequence of {length} numbers")
    out = []
    for i, v in enumerate(value):
        name = f"{field}[{i}]"
        out.append(check_positive(name, v, allow_zero=allow_zero) if positive
                   else check_finite(name, v))
    return tuple(out)


def check_path(field: str, value: object) -> str | os.PathLike:
    """A file path: a non-empty string or an ``os.PathLike``."""
    if isinstance(value, os.PathLike) or (isinstance(value, str) and value.strip()):
        return value
    raise ConfigError(field, _shown(value), "a file path (a string)")


def nesting_depth(value: object, limit: int) -> int:
    """How deep lists, tuples and dicts nest in ``value`` (a scalar: 0), counted
    without recursion and only up to ``limit + 1``: a deeper value is not walked."""
    deepest = 0
    stack = [(value, 0)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, dict):
            children = item.values()
        elif isinstance(item, (list, tuple)):
            children = item
        else:
            continue
        depth += 1
        deepest = max(deepest, depth)
        if depth > limit:
            return depth
        stack.extend((child, depth) for child in children)
    return deepest


def check_nesting(field: str, value: object, limit: int = MAX_NESTING) -> object:
    """``value`` unchanged, or a ConfigError if its tables/arrays nest deeper than
    ``limit`` (a value that deep is never a configuration, and would exhaust the
    recursion of every later step)."""
    if nesting_depth(value, limit) > limit:
        raise ConfigError(field, f"<{type(value).__name__} nested deeper than {limit}>",
                          f"tables and arrays nested at most {limit} deep")
    return value
