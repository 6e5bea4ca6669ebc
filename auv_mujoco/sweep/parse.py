"""Parsers of the sweep's command-line values; each error names the flag.

- names ``a,b``; numbers ``0.1,1,10``; seeds ``0:10,42`` (``START:STOP`` is a Python
  range, stop excluded);
- assignments ``FIELD=V1,V2``: numbers, words (``sign``), ``none``, ``true``/``false``,
  and vectors with ``/`` (``500/800``);
- engine options ``KEY=VALUE``: one number, word or string, never a vector; an option
  named ``*_path`` (``model_path``) is a file path and stays the string as written;
- typed flag values (:func:`number`, shared with every command line): one line naming
  the flag and the allowed range; numbers are plain ASCII (never ``1_0`` or `` 3``).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from auv_mujoco.clitools import comma_list, number, parse_float, parse_int
from auv_mujoco.errors import ConfigError

__all__ = ["number", "parse_assignment", "parse_floats", "parse_names", "parse_option",
           "parse_scalar", "parse_seeds", "parse_value", "path_text"]

WORDS = {"none": None, "true": True, "false": False}
MAX_SEEDS = 1_000_000  # seeds one list may expand to


def _items(flag: str, text: str) -> list[str]:
    try:
        return list(comma_list(text))
    except ValueError:
        raise ConfigError(flag, text, "a comma list without empty or repeated items") \
            from None


def parse_names(flag: str, text: str | None) -> tuple[str, ...] | None:
    return None if text is None else tuple(_items(flag, text))


def parse_floats(flag: str, text: str | None) -> tuple[float, ...] | None:
    if text is None:
        return None
    try:
        return tuple(parse_float(t) for t in _items(flag, text))
    except ValueError:
        raise ConfigError(flag, text, "a comma list of numbers") from None


SEEDS_RULE = ("integers and START:STOP ranges, comma separated; a range stops before STOP, "
              "as Python's range: 0:4 is the 4 seeds 0, 1, 2, 3")


def parse_seeds(flag: str, text: str | None) -> tuple[int, ...] | None:
    """Seeds as :data:`SEEDS_RULE` says: ``0:4,10`` -> (0, 1, 2, 3, 10)."""
    if text is None:
        return None
    seeds: list[int] = []
    for item in _items(flag, text):
        try:
            bounds = [parse_int(p) for p in item.split(":")]
        except ValueError:
            raise ConfigError(flag, text, "integers and START:STOP ranges, comma separated") \
                from None  # the rule's first words, as ever
        if len(bounds) == 1:
            seeds.append(bounds[0])
        elif len(bounds) == 2 and bounds[1] > bounds[0]:
            if len(seeds) + bounds[1] - bounds[0] > MAX_SEEDS:  # before it fills memory
                raise ConfigError(flag, item, f"at most {MAX_SEEDS} seeds in all")
            seeds.extend(range(*bounds))
        else:
            raise ConfigError(flag, item, "a range START:STOP with STOP > START")
    return tuple(seeds)


def parse_value(text: str):
    """A number, a word of :data:`WORDS`, a vector ``a/b/c`` or a plain string."""
    if "/" in text and text.lower() not in WORDS:
        return [parse_scalar(t) for t in text.split("/")]
    return parse_scalar(text)


def parse_scalar(text: str):
    """A number, a word of :data:`WORDS` or the string itself (no vectors)."""
    if text.lower() in WORDS:
        return WORDS[text.lower()]
    for kind in (parse_int, parse_float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def parse_option(flag: str, text: str) -> tuple[str, object]:
    """``KEY=VALUE`` of an engine option: a ``*_path`` option keeps VALUE verbatim (a path
    may hold ``/`` and ``,``); any other is one :func:`parse_scalar` value."""
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError(flag, text, "KEY=VALUE")
    if key.endswith("_path"):
        if not value.strip():
            raise ConfigError(f"{flag} {key}", value, "a file path")
        return key, value
    value = value.strip()
    if not value:
        raise ConfigError(f"{flag} {key}", value, "a value")
    return key, parse_scalar(value)


def path_text(text: str) -> str:
    """An argparse ``type`` for a path: any non-empty string."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a path, got an empty string")
    return text


def parse_assignment(flag: str, text: str, kind: Callable | None, *, single: bool = False):
    """``FIELD=V1,V2`` -> ``(FIELD, [V1, V2])`` (``single``: ``FIELD=V`` -> ``(FIELD, V)``);
    ``kind`` converts each value (``None``: :func:`parse_value`)."""
    field, sep, values = text.partition("=")
    field = field.strip()
    if not sep or not field:
        raise ConfigError(flag, text, "FIELD=VALUE[,VALUE...]")
    convert = parse_value if kind is None else kind
    texts = _items(f"{flag} {field}", values)
    try:
        items = [convert(v) for v in texts]
    except ValueError:
        raise ConfigError(f"{flag} {field}", values, "a comma list of numbers") from None
    if single:
        if len(items) != 1:
            raise ConfigError(f"{flag} {field}", values, "one value")
        return field, items[0]
    return field, items
