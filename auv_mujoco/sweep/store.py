"""Per-run result files: one small JSON file per run, named by the run's key.

``<root>/runs/<key>.json`` holds one record of :func:`auv_mujoco.sweep.worker.run_one`
plus a ``checksum`` (:func:`auv_mujoco.versions.config_hash` of the record without it). Files are
written whole or not at all (:func:`auv_mujoco.io.atomic_path`). A file is *valid*
only if it parses, has this schema, its checksum matches, its key is its name, its
stored configuration hashes to that key and it was computed by this version of
auv_mujoco; anything else (truncated by a kill, edited, from another schema, *stale*:
from another package version, whose numerics may differ, or not a record at all, e.g.
JSON nested thousands deep) is treated as missing and recomputed, never an error.
"""

from __future__ import annotations

import json
from pathlib import Path

from auv_mujoco.io import write_text
from auv_mujoco.outputs import check_writable
from auv_mujoco.runconfig import SCHEMA, RunConfig
from auv_mujoco.validation import MAX_NESTING, nesting_depth
from auv_mujoco.versions import config_hash, package_version

__all__ = ["RunStore"]

REQUIRED = ("schema", "key", "config", "outcome", "metrics", "versions", "checksum")


def _checksum(record: dict) -> str:
    body = {k: v for k, v in record.items() if k != "checksum"}
    return config_hash(body)


class RunStore:
    """The run files of one sweep directory ``root``; records of a ``version`` other
    than ``version`` (default: the installed auv_mujoco's) are stale."""

    def __init__(self, root, version: str | None = None):
        self.root = Path(root)
        self.runs = self.root / "runs"
        self.version = package_version() if version is None else version

    def record_version(self, record: dict) -> str | None:
        """The auv_mujoco version that computed ``record`` (``None`` if it does not say)."""
        versions = record.get("versions")
        return versions.get("auv_mujoco") if isinstance(versions, dict) else None

    def check_writable(self, option: str = "out") -> None:
        """Create the sweep directory and prove it and ``runs/`` take a file; else a
        ConfigError naming ``option`` (run it before the first run)."""
        for directory in (self.root, self.runs):
            check_writable(option, directory)

    def path(self, key: str) -> Path:
        return self.runs / f"{key}.json"

    def write(self, record: dict) -> Path:
        """Write ``record`` atomically under its key; returns the path."""
        self.runs.mkdir(parents=True, exist_ok=True)
        record = dict(record)
        record["checksum"] = _checksum(record)
        path = self.path(record["key"])
        write_text(path, json.dumps(record, indent=1, sort_keys=True, allow_nan=False) + "\n")
        return path

    def load(self, key: str) -> dict | None:
        """The valid record stored under ``key``, or ``None`` if missing or corrupt."""
        try:
            record = json.loads(self.path(key).read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError, RecursionError):
            return None  # RecursionError: JSON nested deeper than the parser recurses
        return record if self._valid(key, record) else None

    def has(self, key: str) -> bool:
        return self.load(key) is not None

    def missing(self, configs) -> list[RunConfig]:
        """The configurations without a valid result file, in order."""
        return [c for c in configs if not self.has(c.key())]

    def _valid(self, key: str, record) -> bool:
        if not isinstance(record, dict) or any(k not in record for k in REQUIRED):
            return False
        if nesting_depth(record, MAX_NESTING) > MAX_NESTING:
            return False  # no record nests this deep; hashing it would exhaust recursion
        if record["schema"] != SCHEMA or record["key"] != key:
            return False
        if self.record_version(record) != self.version:
            return False
        if record["checksum"] != _checksum(record):
            return False
        try:
            return RunConfig.from_dict(record["config"]).key() == key
        except (TypeError, ValueError, AttributeError, KeyError, OverflowError):
            return False  # a config of the wrong shape or types
