"""What every command line of the package shares: one-line usage errors, values echoed
shortened, ``--version``, the one strict reader of numbers (:func:`parse_int`,
:func:`parse_float`: plain ASCII only, never ``1_0``, `` 3`` or full-width digits) and
the one reader of configuration files (:func:`read_toml`: the TOML document of a
regular file of at most :data:`MAX_CONFIG_BYTES`, :func:`read_config_text` its text)."""

from __future__ import annotations

import argparse
import os
import re
import stat
import tomllib

from auv_mujoco.errors import ConfigError
from auv_mujoco.versions import package_version

__all__ = ["HELP_WIDTH", "MAX_CONFIG_BYTES", "CommandParser", "comma_list", "number",
           "parse_float", "parse_int", "read_config_text", "read_toml", "terminal_text"]

MAX_CONFIG_BYTES = 1 << 20  # 1 MiB: a valid configuration file is a few kB
_INT = re.compile(r"[+-]?[0-9]+\Z", re.ASCII)
_FLOAT = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?\Z", re.ASCII)
_SPECIAL = re.compile(r"[+-]?(inf|infinity|nan)\Z", re.ASCII | re.IGNORECASE)


def parse_int(text: str) -> int:
    """``[+-]?digits`` in ASCII as an int; anything else (``1_0``, `` 3``, ``３``,
    ``1.0``) a ValueError."""
    if not isinstance(text, str) or not _INT.match(text):
        raise ValueError(f"not a plain integer: {text!r}")
    return int(text)


def parse_float(text: str) -> float:
    """A plain ASCII decimal with an optional exponent (``-1.5e3``, ``.5``), or
    ``inf``/``nan`` (the callers decide whether those are allowed); anything else
    (``1_0``, `` 3``, ``０.05``, ``0x10``) a ValueError."""
    if not isinstance(text, str) or not (_FLOAT.match(text) or _SPECIAL.match(text)):
        raise ValueError(f"not a plain number: {text!r}")
    return float(text)


def read_config_text(path, option: str = "--config") -> str:
    """The UTF-8 text of the configuration file ``path``: a regular file of at most
    :data:`MAX_CONFIG_BYTES` (never a device, a pipe or a directory, which could be
    read forever); else a ConfigError naming ``option``."""
    expected = f"a regular UTF-8 TOML file of at most {MAX_CONFIG_BYTES // 1024} KiB"
    try:
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            raise ConfigError(option, str(path), expected + " (this is not a regular file)")
        if info.st_size > MAX_CONFIG_BYTES:
            raise ConfigError(option, str(path), expected + f" (it has {info.st_size} bytes)")
        with open(path, "rb") as f:
            data = f.read(MAX_CONFIG_BYTES + 1)
        if len(data) > MAX_CONFIG_BYTES:  # it grew since stat()
            raise ConfigError(option, str(path), expected + " (it is larger)")
        return data.decode("utf-8")
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(option, str(path), f"{expected} ({exc})") from None


def read_toml(path, option: str = "--config") -> dict:
    """The parsed TOML document of the configuration file ``path`` (read as
    :func:`read_config_text` reads it), for the run's, the sweep's and the tuner's
    files alike; else one ConfigError: naming ``option`` for a file that cannot be read
    or is not TOML (tomllib's message gives the line and column), naming the file for
    tables and arrays nested deeper than the parser can follow. Each caller then checks
    its own tables (each value at most :data:`~auv_mujoco.validation.MAX_NESTING` deep)."""
    from auv_mujoco.validation import MAX_NESTING

    text = read_config_text(path, option)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(option, str(path), f"valid TOML ({exc})") from None
    except RecursionError:  # tomllib recurses once per nested inline table or array
        raise ConfigError(f"{path}: nesting", f"<TOML nested deeper than {MAX_NESTING}>",
                          f"tables and arrays nested at most {MAX_NESTING} deep") from None

_LONG_QUOTED = re.compile(r"'([^'\n]{60})[^'\n]{20,}'")


HELP_WIDTH = 88


def terminal_text(doc: str | None) -> str | None:
    """A module docstring as a help text: no reST markup (double backticks, ``::``), and
    each prose paragraph wrapped whole to :data:`HELP_WIDTH` columns (indented blocks,
    the examples, kept as written)."""
    if doc is None:
        return None
    import textwrap

    doc = doc.replace("``", "").replace("::\n", ":\n")
    out = []
    for block in doc.strip("\n").split("\n\n"):
        lines = block.split("\n")
        if any(line.startswith(" ") for line in lines):
            out.append(block)
        else:
            out.append(textwrap.fill(" ".join(lines), HELP_WIDTH,
                                     break_long_words=False, break_on_hyphens=False))
    return "\n\n".join(out)


class CommandParser(argparse.ArgumentParser):
    """argparse with a usage error as one line on stderr (exit status 2, no usage
    block), a long value echoed shortened, raw description formatting and
    ``--version``."""

    def __init__(self, prog: str, description: str, epilog: str | None = None):
        super().__init__(prog=prog, description=terminal_text(description), epilog=epilog,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
        self.add_argument("--version", action="version",
                          version=f"auv_mujoco {package_version()}")

    def error(self, message: str):
        message = _LONG_QUOTED.sub(lambda m: f"'{m.group(1)}...'", " ".join(message.split()))
        self.exit(2, f"error: {message}\n")


def number(kind: str, minimum: float | None = None, *, strict: bool = False,
           maximum: float | None = None):
    """An argparse ``type``: a plain int (``kind`` "int", :func:`parse_int`) or finite
    float (:func:`parse_float`), ``>= minimum`` (``>`` with ``strict``) and ``<=
    maximum``; a bad value is argparse's one-line error naming the flag."""
    if maximum is not None:
        bound = f" from {minimum:g} to {maximum:g}"
    else:
        bound = "" if minimum is None else f" {'>' if strict else '>='} {minimum:g}"
    name = ("an integer" if kind == "int" else "a finite number") + bound
    read = parse_int if kind == "int" else parse_float

    def parse(text: str):
        try:
            value = read(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {name}, got {text!r}") from None
        if value != value or value in (float("inf"), float("-inf")) or (
                minimum is not None and (value < minimum or (strict and value == minimum))) \
                or (maximum is not None and value > maximum):
            raise argparse.ArgumentTypeError(f"expected {name}, got {text!r}")
        return value

    return parse


def comma_list(text: str) -> tuple[str, ...]:
    """``a,b`` -> ``("a", "b")`` (items stripped); a ValueError for an empty item
    (``a,``, ``,``) or one given twice (``a,a``)."""
    items = tuple(t.strip() for t in text.split(","))
    if any(not t for t in items):
        raise ValueError(f"an empty item in {text!r}")
    if len(set(items)) != len(items):
        raise ValueError(f"an item given twice in {text!r}")
    return items
