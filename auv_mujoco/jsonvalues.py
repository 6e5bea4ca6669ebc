"""JSON as it will be read back: no value that the json module would coerce or refuse
on the way (a key 1 written as "1", NaN and infinity that JSON has no words for, values
nested too deeply or holding themselves).

- :func:`check_json` checks a value before it is written (a ConfigError naming where).
- :func:`refuse_constant` and :func:`finite_float` are ``json.loads``'s
  ``parse_constant`` and ``parse_float`` for reading finite numbers only.
"""

from __future__ import annotations

import math

from auv_mujoco.errors import ConfigError

__all__ = ["check_json", "finite_float", "refuse_constant"]


def check_json(value, where: str, *, finite: bool = True) -> None:
    """``value`` is JSON as it will be read back: str keys, JSON values (``finite``:
    finite numbers only); a value nested too deeply to write, or holding itself, is
    refused too."""
    try:
        _check_value(value, where, finite)
    except RecursionError:
        raise ConfigError(where, "a value nested too deeply or holding itself",
                          "JSON a few hundred levels deep at most") from None


def _check_value(value, where: str, finite: bool) -> None:
    if isinstance(value, float):
        if finite and not math.isfinite(value):
            raise ConfigError(where, value, "a finite number (JSON has no NaN or infinity)")
    elif value is None or isinstance(value, (str, int)):
        return
    elif isinstance(value, dict):
        for key, item in value.items():
            if not isinstance(key, str):
                raise ConfigError(f"{where}[{key!r}]", key, "a str key (JSON)")
            _check_value(item, f"{where}[{key!r}]", finite)
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            _check_value(item, f"{where}[{i}]", finite)
    else:
        raise ConfigError(where, value, "a JSON value: a str, int, " + (
            "finite " if finite else "") + "float, bool, None, list or dict")


def refuse_constant(name: str):
    raise ValueError(f"{name}: finite numbers only")


def finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"{text}: finite numbers only")
    return value
