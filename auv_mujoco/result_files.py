"""A saved run: one folder, written as a unit and checked as a unit when read.

:meth:`Result.save <auv_mujoco.result.Result.save>` writes a directory holding
``metrics.json``, ``metadata.json`` and the trajectory, one row per sample with the
columns :data:`COLUMNS` ``[dof]``, those of the vehicle that moves
``dof`` degrees of freedom (:func:`columns_of`; 3-DOF: ``t x y psi u v r x_d y_d
psi_d tau_X tau_Y tau_N``; 6-DOF: ``t x y z phi theta psi u v w p q r x_d y_d psi_d
tau_X tau_Y tau_Z tau_K tau_M tau_N``), in one of :data:`FORMATS`:

- ``"parquet"`` (the default): ``trajectory.parquet``, Apache Parquet as written by
  pyarrow (float64 columns, byte-stream-split encoding, zstd level 11, one row group, a
  CRC-32 checksum on every page), lossless and about a fifth of the CSV's size (a 100 s
  run at 1 ms: ~4.3 MB against ~21 MB). Read it with :meth:`Result.load`,
  ``pyarrow.parquet.read_table`` or ``pandas.read_parquet``. **The reference columns
  ``x_d, y_d, psi_d`` are not stored** when they are exactly the path named in
  ``metadata["scenario"]["reference"]`` sampled at the run's ``t`` (as
  :func:`~auv_mujoco.simulate.simulate` builds them; checked bit for bit before they
  are left out, else they are stored): they would be ~17 % of the file. The file's
  schema metadata, key ``auv_mujoco`` (JSON), says so: ``columns`` (every column of the
  run, stored or not), ``derived`` (the columns left out) and ``eta_d`` (``reference``,
  ``params``: the path, ``make_reference(reference, **params).sample(t)``; ``sha256``
  of the left-out values); it also holds ``rows`` (the row count), ``sha256`` (the
  SHA-256 of every column's float64 values, little-endian, stored or derived) and
  ``config_hash`` (the run's ``metadata["config_hash"]``, null when it has none), so
  that the file checks itself. :meth:`Result.load` rebuilds the left-out columns and
  checks them (a mismatch, e.g. a changed path law, raises
  :class:`~auv_mujoco.errors.ConfigError` rather than returning other values); for the
  default path ``x_d = 8 sin(0.01 t)``, ``y_d = 10 sin(0.01 t)``, ``psi_d = 0``.
- ``"csv"``: ``trajectory.csv``, every column (every value with 17 significant digits,
  lossless).
- ``"none"``: no trajectory, the metrics and metadata only.

``metadata.json`` is the run's metadata (a dict of JSON values: finite numbers only,
str keys) plus one key the package keeps for itself, :data:`RECORD_KEY`
(``"saved_run"``), the record of the unit: ``version`` (:data:`VERSION`), ``format``,
``config_hash``, ``metadata_sha256`` (the SHA-256 of the rest of the file as canonical
JSON: sorted keys, no spaces), ``files`` (every other file of the run, by name:
``bytes`` and the ``sha256`` of its bytes; ``metrics.json``, the trajectory and any
further file the caller saved with the run, e.g. a study's ``steady_metrics.json`` and
``spec.json``) and ``trajectory`` (``file``, ``dof``, ``rows``, ``sha256`` of every
column as in the Parquet schema metadata; null for ``"none"``). ``metrics.json`` may
hold ``NaN`` for a metric that is undefined (e.g. ``wall_s`` of a run that records
none), written as Python's JSON does.

**Written as a unit.** The folder is written complete under a temporary name beside
the target (``.<name>.<random>.tmp``), every file and the folder synced to disk, then
put in the target's place in one step (:func:`auv_mujoco.io.atomic_directory`); a run
saved there before is replaced as a whole, so two trajectory formats are never side by
side and nothing of the old run remains. A directory that exists and holds anything
else (any entry not a file of the run saved there: another folder, a user's file) is
refused with a :class:`~auv_mujoco.errors.ConfigError` naming it, and nothing is
deleted; an empty directory is used. Before anything is written, the metadata is
checked (a dict, str keys, JSON values, finite numbers, no key ``saved_run``; metadata
holding ``run`` and ``config_hash``, as :func:`~auv_mujoco.simulate.simulate` writes it,
only with ``config_hash == RunConfig.from_dict(run).run_key()``), so are the ``extra``
contents (str keys, JSON values; NaN allowed, as in metrics.json) and the arrays
(finite: a run that diverged is not a result); a bad field is named in a ConfigError.
An OSError while writing a file (e.g. a full disk) names the run's file. An error
while writing (or Ctrl-C, or the end of a worker process) leaves the old run as it was
and removes the temporary.

**Checked as a unit.** :meth:`Result.load` reads ``metadata.json`` and refuses, with one
ConfigError naming the file and what failed, a folder whose files do not agree: a file
missing, of another size or another SHA-256 than recorded (a flipped bit, a truncated
file, a file from another run), a ``metadata.json`` that is not JSON, not a dict, has
no record or a malformed one, holds a non-finite number, or whose metadata digest or
``config_hash`` does not check (against the record, and against its ``run``), a
trajectory file besides the recorded one (or any, for ``"none"``), a Parquet
file whose page checksums, schema metadata, row count or column digests do not agree
with the record, a CSV whose header, row count or column digests do not. It never
returns numbers or metadata other than those saved, and no pyarrow, JSON or numpy
exception reaches the caller. A run saved with ``format="none"`` is refused too (it
has no trajectory to load). **Runs saved by earlier versions** (a ``metadata.json``
without the record, or none at all) are refused with a ConfigError saying so, since
nothing could show that their files belong together: run them again (their
trajectories are still plain Parquet or CSV, readable with pyarrow or pandas).

For one seed and one version the files are byte-identical on a rerun, in every format.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io as _bytes_io
import json
import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.io import atomic_directory, json_text, naming
from auv_mujoco.jsonvalues import check_json, finite_float, refuse_constant
from auv_mujoco.vehicles import PLANAR, VEHICLES, Vehicle

__all__ = ["BY_WIDTH", "COLUMNS", "CSV_COLUMNS", "DOFS", "ETA_D_NAMES", "FORMATS", "RECORD_KEY",
           "TRAJECTORY_FILES", "VERSION", "columns_of", "load", "measured_columns", "save",
           "thruster_columns"]

ETA_D_NAMES = ("x_d", "y_d", "psi_d")


def columns_of(vehicle: Vehicle) -> tuple[str, ...]:
    """The trajectory columns of a run of ``vehicle``: ``t``, its ``eta``, its ``nu``,
    ``x_d y_d psi_d``, then ``tau_`` and each of its ``tau`` names."""
    return ("t", *vehicle.eta_names, *vehicle.nu_names, *ETA_D_NAMES,
            *(f"tau_{n}" for n in vehicle.tau_names))


def _thruster_columns(names, dof: int) -> tuple[str, ...]:
    return (*(f"thrust_{n}" for n in names), *(f"thrust_command_{n}" for n in names),
            *(f"unmet_{n}" for n in TAU_NAMES[dof]))


def thruster_columns(result) -> tuple[str, ...]:
    """The columns a run with thrusters adds after :data:`COLUMNS` (none without):
    ``thrust_<name>`` and ``thrust_command_<name>`` per thruster, ``unmet_<tau name>``
    per degree of freedom; its trajectory record lists the thrusters' names
    (``thrusters``)."""
    if result.thrust is None:
        return ()
    return _thruster_columns(result.thruster_names, result.dof)


def measured_columns(result) -> tuple[str, ...]:
    """The columns a run with sensors adds last (none without): ``measured_<name>`` per
    measured component, what the controller saw; its trajectory record lists the
    components (``measured``)."""
    return tuple(f"measured_{n}" for n in result.measured_names)


def _columns(trajectory: dict) -> tuple[str, ...]:
    """Every column of a recorded trajectory (with its thrusters' and its measured
    columns, if any)."""
    names = trajectory.get("thrusters")
    extra = () if names is None else _thruster_columns(names, trajectory["dof"])
    measured = tuple(f"measured_{n}" for n in trajectory.get("measured") or ())
    return COLUMNS[trajectory["dof"]] + extra + measured


# A run's width (its vehicle's dof, the ``dof`` a saved trajectory records) -> its vehicle.
BY_WIDTH = {v.dof: v for v in VEHICLES.values()}
DOFS = tuple(BY_WIDTH)
ETA_NAMES = {dof: v.eta_names for dof, v in BY_WIDTH.items()}
NU_NAMES = {dof: v.nu_names for dof, v in BY_WIDTH.items()}
TAU_NAMES = {dof: v.tau_names for dof, v in BY_WIDTH.items()}
COLUMNS = {dof: columns_of(v) for dof, v in BY_WIDTH.items()}
CSV_COLUMNS = columns_of(PLANAR)
FORMATS = ("parquet", "csv", "none")
TRAJECTORY_FILES = {"parquet": "trajectory.parquet", "csv": "trajectory.csv"}


RECORD_KEY = "saved_run"
VERSION = 2  # files saved before the record existed count as version 1 (not read)
METADATA, METRICS = "metadata.json", "metrics.json"
RUN_FILES = (METADATA, METRICS, *TRAJECTORY_FILES.values())
FIELDS = ("t", "eta", "nu", "eta_d", "tau")
# Measured on the default job's 12 runs (100 s at 1 ms): byte-stream-split + zstd is
# 17 % smaller than plain + zstd; zstd 11 writes the 12 in 0.95 CPU-s (51.1 MB), zstd 19
# in 14.5 CPU-s (50.3 MB, 1.6 % smaller: 15x the CPU for it), zstd 10 in 0.51 (54.9 MB);
# brotli 11 gains 2 % at 30x zstd 19's write time.
_PARQUET = {"compression": "zstd", "compression_level": 11, "use_dictionary": False,
            "use_byte_stream_split": True, "write_page_checksum": True}
_SCHEMA_KEY = b"auv_mujoco"
_SAVED_BEFORE = ("a run saved by Result.save of this version, whose metadata.json records "
                 "its files' digests (a run saved by an earlier version is not read: run "
                 "it again)")


# ---------------------------------------------------------------------------- writing

def save(result, directory, *, t_from: float = 0.0, format: str = "parquet",
         extra: Mapping[str, object] | None = None) -> Path:
    """Write ``result`` as the folder ``directory`` (see the module); ``extra``: further
    JSON files of the run (file name -> content), written and checked with it. Every
    check runs before anything is written."""
    if format not in FORMATS:
        raise ConfigError("format", format, "one of " + ", ".join(map(repr, FORMATS)))
    meta = result.metadata
    _check_metadata(meta)
    _check_run_key(meta, "Result.metadata")
    extra = dict(extra or {})
    _check_extra(extra)
    _check_finite(result)
    d = _directory(directory)
    target = Path(os.path.abspath(d))  # "." and "a/.." name the folder itself
    if target.parent == target:
        raise ConfigError("directory", str(d), "a folder for the run, not the root")
    _check_replaceable(d, extra)
    documents = {METRICS: json_text(result.metrics(t_from))}
    documents.update((name, _extra_text(name, obj)) for name, obj in extra.items())
    config_hash = meta.get("config_hash")
    target.parent.mkdir(parents=True, exist_ok=True)
    with atomic_directory(target) as tmp:
        files, trajectory = {}, None
        if format != "none":
            name = TRAJECTORY_FILES[format]
            trajectory = {"file": name, "dof": result.dof, "rows": int(np.shape(result.t)[0]),
                          "sha256": _column_digests(result.table(), result.columns())}
            if result.thrust is not None:
                trajectory["thrusters"] = list(result.thruster_names)
            if result.measured is not None:
                trajectory["measured"] = list(result.measured_names)
            with naming(d / name, tmp / name):  # a writer's error names the run's file
                if format == "parquet":
                    _write_parquet(tmp / name, result, trajectory["sha256"], config_hash)
                else:
                    _write_csv(tmp / name, result.table(), result.columns())
            files[name] = _file_record((tmp / name).read_bytes())
        for name, text in documents.items():
            data = text.encode("utf-8")
            _write_bytes(tmp / name, data, d / name)
            files[name] = _file_record(data)
        record = {"version": VERSION, "format": format, "config_hash": config_hash,
                  "metadata_sha256": _metadata_digest(meta), "files": files,
                  "trajectory": trajectory}
        _write_bytes(tmp / METADATA, json_text({**meta, RECORD_KEY: record}).encode("utf-8"),
                     d / METADATA)
    return d


def _directory(directory) -> Path:
    """``directory`` as a Path; a ConfigError for anything but a str or os.PathLike."""
    try:
        if isinstance(directory, (str, os.PathLike)):
            return Path(directory)
    except TypeError:  # an os.PathLike naming bytes
        pass
    raise ConfigError("directory", directory, "a path: a str or os.PathLike")


def _write_bytes(path: Path, data: bytes, name: Path) -> None:
    with naming(name, path), open(path, "wb") as f:
        f.write(data)


def _write_csv(path, table: np.ndarray, columns: tuple[str, ...]) -> None:
    np.savetxt(path, table, delimiter=",", header=",".join(columns), comments="",
               fmt="%.17g")


def _write_parquet(path, result, digests: dict[str, str], config_hash) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = result.columns()
    table = result.table()
    info = {"columns": list(names), "dof": result.dof, "derived": [],
            "rows": int(table.shape[0]), "sha256": digests, "config_hash": config_hash}
    reference = (_reference_of(result)
                 if np.asarray(result.eta_d).dtype == np.float64 else None)
    if reference is not None:
        info["derived"] = list(ETA_D_NAMES)
        info["eta_d"] = {
            "reference": reference[0], "params": reference[1],
            "sha256": _eta_d_digest(result.eta_d),
            "rule": "x_d, y_d, psi_d = auv_mujoco.reference.make_reference(reference, "
                    "**params).sample(t), float64 (auv_mujoco.Result.load rebuilds them)"}
    columns = {name: np.ascontiguousarray(table[:, i]) for i, name in enumerate(names)
               if name not in info["derived"]}
    schema_meta = {_SCHEMA_KEY: json.dumps(info, sort_keys=True).encode()}
    pq.write_table(pa.table(columns).replace_schema_metadata(schema_meta), str(path),
                   **_PARQUET)


def _reference_of(result):
    """The reference path that rebuilds ``result.eta_d`` bit for bit from ``result.t``,
    as ``(name, params)``; None if there is none (no recorded reference, or other
    values)."""
    from auv_mujoco.reference import REFERENCES, make_reference

    scenario = result.metadata.get("scenario")
    name = scenario.get("reference") if isinstance(scenario, dict) else None
    if not isinstance(name, str) or name not in REFERENCES:
        return None
    ref = make_reference(name)
    if not dataclasses.is_dataclass(ref):
        return None
    params = dataclasses.asdict(ref)
    if not all(type(v) in (int, float) for v in params.values()):
        return None
    rebuilt = make_reference(name, **params).sample(result.t)
    eta_d = np.asarray(result.eta_d)
    if rebuilt.dtype != eta_d.dtype or not np.array_equal(rebuilt.view(np.uint64),
                                                          eta_d.view(np.uint64)):
        return None
    return name, params


# --------------------------------------------------------------- checks before writing

def _check_metadata(meta) -> None:
    if not isinstance(meta, dict):
        raise ConfigError("Result.metadata", meta, "a dict of JSON values")
    if RECORD_KEY in meta:
        raise ConfigError(f"Result.metadata[{RECORD_KEY!r}]", meta[RECORD_KEY],
                          "no such key: metadata.json keeps it for the record of the saved "
                          "files")
    check_json(meta, "Result.metadata")


def _check_run_key(meta: dict, where: str) -> None:
    """Metadata holding both ``run`` and ``config_hash`` (as :func:`simulate` writes it):
    the hash is the run's own, ``RunConfig.from_dict(meta["run"]).run_key()``; else a
    ConfigError naming ``where`` (the field, or the file read)."""
    if "run" not in meta or "config_hash" not in meta:
        return
    from auv_mujoco.actuation.dynamics import actuated_key
    from auv_mujoco.runconfig import RunConfig
    from auv_mujoco.sensing import sensed_key

    run = meta["run"]
    actuation = run.get("actuation") if isinstance(run, dict) else None
    sensing = run.get("sensing") if isinstance(run, dict) else None
    if isinstance(run, dict):
        run = {k: v for k, v in run.items() if k not in ("actuation", "sensing")}
    try:
        key = RunConfig.from_dict(run).run_key()
        if actuation is not None:
            key = actuated_key(key, actuation)
        if sensing is not None:
            key = sensed_key(key, sensing)
    except ConfigError as exc:
        raise ConfigError(f"{where}['run']", meta["run"], "a run RunConfig.from_dict "
                          f"reads ({exc})") from None
    except Exception as exc:  # anything else that is no run (a load reads any JSON)
        raise ConfigError(f"{where}['run']", meta["run"], "a run RunConfig.from_dict "
                          f"reads ({type(exc).__name__}: {exc})") from None
    if meta["config_hash"] != key:
        raise ConfigError(f"{where}['config_hash']", meta["config_hash"], f"{key!r}, the "
                          "hash of its run (RunConfig.from_dict(metadata['run']).run_key())")


def _check_extra(extra: dict) -> None:
    """Plain names, and contents that are JSON as they will be read back (str keys: JSON
    would write the key 1 as "1"; NaN may stand for an undefined metric, as in
    metrics.json)."""
    for name, obj in extra.items():
        if (not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*",
                                                          name)
                or name in RUN_FILES):
            raise ConfigError("extra", name, "a plain file name other than "
                              + ", ".join(RUN_FILES))
        check_json(obj, f"extra[{name!r}]", finite=False)


def _extra_text(name: str, obj) -> str:
    try:
        return json_text(obj)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"extra[{name!r}]", obj, f"JSON-serialisable content ({exc})") from None


def _check_finite(result) -> None:
    """Every array holds real, finite numbers; else a ConfigError naming the column."""
    vehicle = result.vehicle
    names = dict(zip(FIELDS[1:], (vehicle.eta_names, vehicle.nu_names, ETA_D_NAMES,
                                  vehicle.tau_names), strict=True))
    if result.thrust is not None:
        k = result.thruster_names
        names.update(thrust=k, thrust_command=k, unmet=vehicle.tau_names)
    if result.measured is not None:
        names["measured"] = result.measured_names
    for field in FIELDS + (("thrust", "thrust_command", "unmet")
                           if result.thrust is not None else ()) + (
            ("measured",) if result.measured is not None else ()):
        a = np.asarray(getattr(result, field))
        if a.dtype.kind not in "fiub":
            raise ConfigError(f"Result.{field}", f"array of dtype {a.dtype}", "real numbers")
        if a.dtype.kind != "f":
            continue
        bad = np.flatnonzero(~np.isfinite(a.reshape(a.shape[0], -1)).all(axis=1))
        if bad.size:
            row = int(bad[0])
            if a.ndim == 1:
                where, value = "", float(a[row])
            else:
                col = int(np.flatnonzero(~np.isfinite(a[row]))[0])
                column = (names[field][col] if field in ("eta", "nu", "eta_d")
                          else f"{field}_{names[field][col]}")
                where, value = f" ({column})", float(a[row, col])
            raise ConfigError(f"Result.{field}", f"{value!r} at row {row}{where}",
                              "finite values (a run that diverged is not saved)")


def _check_replaceable(d: Path, extra: dict) -> None:
    """``d`` is absent, an empty directory or a saved run (only files of a run)."""
    if not os.path.lexists(d):
        return
    if d.is_symlink() or not d.is_dir():
        raise ConfigError(str(d), "not a directory", "a directory for the run: a new one, "
                          "an empty one, or a run saved before (replaced as a whole)")
    entries = list(os.scandir(d))
    if not entries:
        return
    known = {*RUN_FILES, *extra, *_recorded_names(d / METADATA)}
    temporaries = re.compile(r"\.(.+)\.[^.]+\.tmp")  # what io.atomic_path leaves if killed
    has_metadata = any(e.name == METADATA and e.is_file(follow_symlinks=False)
                       for e in entries)

    def ours(e) -> bool:
        if not e.is_file(follow_symlinks=False):
            return False
        m = temporaries.fullmatch(e.name)
        return e.name in known or (m is not None and m.group(1) in known)

    foreign = sorted(e.name for e in entries if not (has_metadata and ours(e)))
    if foreign:
        raise ConfigError(str(d), foreign, "an empty directory or a run saved by "
                          "Result.save (replaced as a whole); it holds other things, which "
                          "are not deleted: remove them or choose another directory")


def _recorded_names(path: Path) -> set[str]:
    """The file names the run's record lists (none if it cannot be read)."""
    try:
        record = json.loads(path.read_bytes()).get(RECORD_KEY)
        return {n for n in record["files"] if isinstance(n, str)}
    except Exception:  # a damaged or foreign metadata.json: only the run's own names
        return set()


# ------------------------------------------------------------------------- digests

def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _column_digest(column: np.ndarray) -> str:
    return _digest(np.ascontiguousarray(column, dtype="<f8").tobytes())


def _column_digests(table: np.ndarray, names) -> dict[str, str]:
    return {name: _column_digest(table[:, i]) for i, name in enumerate(names)}


def _eta_d_digest(eta_d: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(eta_d, dtype="<f8").tobytes()).hexdigest()


def _metadata_digest(meta: dict) -> str:
    return _digest(json.dumps(meta, sort_keys=True, separators=(",", ":"),
                              allow_nan=False).encode("utf-8"))


def _file_record(data: bytes) -> dict:
    return {"bytes": len(data), "sha256": _digest(data)}


# ------------------------------------------------------------------------- reading

def load(directory, result_class):
    """The run saved in ``directory`` as a ``result_class``
    (:class:`~auv_mujoco.result.Result`, whose ``load`` calls this), every file checked
    (see the module); one ConfigError naming the file and what failed otherwise."""
    d = _directory(directory)
    meta_path = d / METADATA
    if not meta_path.is_file():
        raise ConfigError(str(d), "no metadata.json", "a directory holding a run saved by "
                          "Result.save: metadata.json, metrics.json and trajectory.parquet "
                          "or trajectory.csv (a run saved with format='none' has none)")
    meta = _read_metadata(meta_path)
    record = _record(meta_path, meta.pop(RECORD_KEY))
    _check(meta_path, _loaded_digest(meta_path, meta) == record["metadata_sha256"],
           "metadata digest", "the sha256 its record holds: the metadata changed after it "
           "was saved")
    _check(meta_path, meta.get("config_hash") == record["config_hash"], "config_hash",
           "the config_hash its record holds")
    _check_run_key(meta, f"{meta_path}: metadata")
    contents = {name: _read_checked(d / name, expected)
                for name, expected in record["files"].items()}
    trajectory = record["trajectory"]
    for name in TRAJECTORY_FILES.values():
        if (trajectory is None or name != trajectory["file"]) and os.path.lexists(d / name):
            raise ConfigError(str(d / name), "a file its metadata.json does not list",
                              f"only the files of the run saved there (format "
                              f"{record['format']!r})")
    if trajectory is None:
        raise ConfigError(str(d), "a run saved with format='none'", "a directory holding "
                          "trajectory.parquet or trajectory.csv (a run saved with "
                          "format='none' has none)")
    path = d / trajectory["file"]
    if record["format"] == "parquet":
        columns = _read_parquet(path, contents[trajectory["file"]], record)
    else:
        columns = _read_csv(path, contents[trajectory["file"]], _columns(trajectory))
    _check_columns(path, columns, trajectory)
    vehicle = BY_WIDTH[trajectory["dof"]]

    def stack(names):
        return np.column_stack([columns[n] for n in names])

    records = {}
    if trajectory.get("thrusters") is not None:
        k = trajectory["thrusters"]
        records = dict(thrust=stack([f"thrust_{n}" for n in k]),
                       thrust_command=stack([f"thrust_command_{n}" for n in k]),
                       unmet=stack([f"unmet_{n}" for n in vehicle.tau_names]))
    if trajectory.get("measured") is not None:
        records["measured"] = stack([f"measured_{n}" for n in trajectory["measured"]])
    return result_class(t=columns["t"], eta=stack(vehicle.eta_names),
                        nu=stack(vehicle.nu_names), eta_d=stack(ETA_D_NAMES),
                        tau=stack([f"tau_{n}" for n in vehicle.tau_names]), metadata=meta,
                        **records)


def _check(path: Path, ok: bool, what: str, expected: str) -> None:
    if not ok:
        raise ConfigError(str(path), f"a {what} that does not check", expected)


def _read_metadata(path: Path) -> dict:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ConfigError(str(path), "unreadable", f"a readable file ({exc.strerror})") from None
    try:
        meta = json.loads(data.decode("utf-8"), parse_constant=refuse_constant,
                          parse_float=finite_float)
    except (UnicodeDecodeError, ValueError) as exc:
        raise ConfigError(str(path), "not JSON", f"the JSON Result.save wrote ({exc})") from None
    except RecursionError:
        raise ConfigError(str(path), "JSON nested too deeply", "the JSON Result.save "
                          "wrote") from None
    if not isinstance(meta, dict):
        raise ConfigError(str(path), f"a JSON {type(meta).__name__}", "a JSON object")
    if RECORD_KEY not in meta:
        raise ConfigError(str(path), f"no {RECORD_KEY} record", _SAVED_BEFORE)
    return meta


def _loaded_digest(path: Path, meta: dict) -> str:
    """The metadata digest of what was read (a value JSON reads but cannot write back,
    e.g. nested too deeply, is refused)."""
    try:
        return _metadata_digest(meta)
    except (RecursionError, ValueError):
        raise ConfigError(str(path), "JSON nested too deeply", "the JSON Result.save "
                          "wrote") from None


def _record(path: Path, record) -> dict:
    """The record, each field of the type and range it must have."""
    def field(obj, key, kind, where):
        value = obj.get(key) if isinstance(obj, dict) else None
        if not isinstance(value, kind) or isinstance(value, bool):
            raise ConfigError(f"{path}: {where}{key}", value, _kind_name(kind))
        return value

    top = f"{RECORD_KEY}."
    if field(record, "version", int, top) != VERSION:
        raise ConfigError(f"{path}: {top}version", record["version"], f"{VERSION} ("
                          + _SAVED_BEFORE + ")")
    fmt = field(record, "format", str, top)
    if fmt not in FORMATS:
        raise ConfigError(f"{path}: {top}format", fmt, "one of " + ", ".join(map(repr,
                                                                                 FORMATS)))
    field(record, "metadata_sha256", str, top)
    if "config_hash" not in record or not isinstance(record["config_hash"], (str, type(None))):
        raise ConfigError(f"{path}: {top}config_hash", record.get("config_hash"),
                          "a str or null")
    files = field(record, "files", dict, top)
    for name, entry in files.items():
        if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", name) or name == METADATA:
            raise ConfigError(f"{path}: {top}files", name, "plain names of the run's files")
        field(entry, "bytes", int, f"{top}files[{name!r}].")
        field(entry, "sha256", str, f"{top}files[{name!r}].")
    if METRICS not in files:
        raise ConfigError(f"{path}: {top}files", sorted(files), f"a list holding {METRICS}")
    trajectory = record.get("trajectory")
    if fmt == "none":
        if trajectory is not None:
            raise ConfigError(f"{path}: {top}trajectory", trajectory, "null for format 'none'")
        return record
    where = f"{top}trajectory."
    field(record, "trajectory", dict, top)
    name = field(trajectory, "file", str, where)
    if name != TRAJECTORY_FILES[fmt] or name not in files:
        raise ConfigError(f"{path}: {where}file", name, f"{TRAJECTORY_FILES[fmt]!r}, listed "
                          "in its files")
    if field(trajectory, "dof", int, where) not in DOFS:
        raise ConfigError(f"{path}: {where}dof", trajectory["dof"],
                          " or ".join(map(str, DOFS)))
    if field(trajectory, "rows", int, where) < 0:
        raise ConfigError(f"{path}: {where}rows", trajectory["rows"], "a count (>= 0)")
    for key, what in (("thrusters", "thruster names"), ("measured", "measured state names")):
        names = trajectory.get(key)
        if names is not None and (
                not isinstance(names, list) or not names
                or not all(isinstance(n, str) and n.isidentifier() for n in names)
                or len(set(names)) != len(names)):
            raise ConfigError(f"{path}: {where}{key}", names,
                              f"a list of distinct {what}, or absent")
    digests = field(trajectory, "sha256", dict, where)
    if set(digests) != set(_columns(trajectory)) or not all(
            isinstance(v, str) for v in digests.values()):
        raise ConfigError(f"{path}: {where}sha256", list(digests),
                          "a digest of every column: " + ",".join(_columns(trajectory)))
    return record


def _kind_name(kind) -> str:
    return {int: "an int", str: "a str", dict: "a JSON object"}[kind]


def _read_checked(path: Path, expected: dict) -> bytes:
    """``path``'s bytes, of the size and SHA-256 the record holds."""
    if not path.is_file():
        raise ConfigError(str(path), "missing", "the file its metadata.json lists")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ConfigError(str(path), "unreadable", f"a readable file ({exc.strerror})") from None
    if len(data) != expected["bytes"]:
        raise ConfigError(str(path), f"{len(data)} bytes", f"{expected['bytes']} bytes, as "
                          "its metadata.json records (the file is truncated, damaged or "
                          "from another run)")
    digest = _digest(data)
    if digest != expected["sha256"]:
        raise ConfigError(str(path), f"sha256 {digest[:16]}...", f"the sha256 its "
                          f"metadata.json records ({expected['sha256'][:16]}...): the file "
                          "is damaged or from another run")
    return data


def _read_csv(path: Path, data: bytes, recorded=None) -> dict[str, np.ndarray]:
    first = data[:data.find(b"\n")].decode("ascii", "replace").strip()
    header = tuple(first.split(","))
    allowed = [recorded] if recorded is not None and recorded not in COLUMNS.values() \
        else list(COLUMNS.values())
    if header not in allowed:
        raise ConfigError(str(path), ",".join(header), "header " + " or ".join(
            ",".join(c) for c in allowed))
    try:
        a = np.loadtxt(_bytes_io.BytesIO(data), delimiter=",", skiprows=1, ndmin=2)
    except ValueError as exc:
        raise ConfigError(str(path), "unreadable", f"comma-separated numbers ({exc})") from None
    if a.shape[1] != len(header) and a.size:
        raise ConfigError(str(path), f"{a.shape[1]} values a row", f"{len(header)}")
    return {name: a[:, i] if a.size else np.zeros(0) for i, name in enumerate(header)}


def _read_parquet(path: Path, data: bytes, record: dict) -> dict[str, np.ndarray]:
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        table = pq.ParquetFile(pa.BufferReader(data), page_checksum_verification=True).read()
    except (pa.ArrowException, OSError, ValueError) as exc:
        raise ConfigError(str(path), "unreadable", "an Apache Parquet file ("
                          + " ".join(str(exc).split())[:200] + ")") from None
    trajectory = record["trajectory"]
    try:
        info = json.loads((table.schema.metadata or {})[_SCHEMA_KEY])
        derived = tuple(info["derived"])
        agrees = (info["rows"] == trajectory["rows"] == table.num_rows
                  and info["sha256"] == trajectory["sha256"]
                  and info["config_hash"] == record["config_hash"]
                  and info["dof"] == trajectory["dof"])
    except (KeyError, TypeError, ValueError, RecursionError):
        raise ConfigError(str(path), "schema metadata", "the auv_mujoco schema metadata Result"
                          ".save writes (columns, derived, rows, sha256, config_hash)") from None
    if not agrees:
        raise ConfigError(str(path), "schema metadata", "rows, column digests and "
                          "config_hash as its metadata.json records")
    stored = tuple(table.column_names)
    expected = {dof: tuple(c for c in COLUMNS[dof] if c not in derived) for dof in DOFS}
    if trajectory.get("thrusters") is not None or trajectory.get("measured") is not None:
        expected = {trajectory["dof"]: tuple(c for c in _columns(trajectory)
                                             if c not in derived)}
    if stored not in expected.values():
        raise ConfigError(str(path), ",".join(stored), "columns " + " or ".join(
            ",".join(cols) for cols in expected.values()))
    columns = {name: table.column(name).to_numpy() for name in stored}
    if derived:
        if derived != ETA_D_NAMES or not isinstance(info.get("eta_d"), dict):
            raise ConfigError(str(path), derived, "derived columns x_d, y_d, psi_d")
        columns.update(_rebuild_eta_d(path, columns["t"], info["eta_d"]))
    return columns


def _rebuild_eta_d(path: Path, t: np.ndarray, spec: dict) -> dict[str, np.ndarray]:
    from auv_mujoco.reference import make_reference

    try:
        eta_d = make_reference(spec["reference"], **spec["params"]).sample(t)
        ok = _eta_d_digest(eta_d) == spec["sha256"]
    except (KeyError, TypeError, ValueError, RecursionError):
        ok = False
    if not ok:
        raise ConfigError(f"{path}: eta_d", spec.get("reference"), "a reference path that "
                          "rebuilds the saved x_d, y_d, psi_d bit for bit (sha256 "
                          f"{str(spec.get('sha256'))[:16]}...): this version computes "
                          "other values")
    return {name: np.ascontiguousarray(eta_d[:, i]) for i, name in enumerate(ETA_D_NAMES)}


def _check_columns(path: Path, columns: dict, trajectory: dict) -> None:
    """The columns read are the ones saved: their names, count of rows and digests."""
    names = _columns(trajectory)
    if set(columns) != set(names):
        raise ConfigError(str(path), ",".join(columns), "columns " + ",".join(names))
    rows = {int(np.shape(c)[0]) for c in columns.values()}
    if rows != {trajectory["rows"]}:
        raise ConfigError(str(path), f"{sorted(rows)} rows", f"{trajectory['rows']} rows, as "
                          "its metadata.json records")
    for name in names:
        if _column_digest(columns[name]) != trajectory["sha256"][name]:
            raise ConfigError(f"{path}: {name}", "values whose sha256 does not check",
                              "the values its metadata.json records (sha256 "
                              f"{trajectory['sha256'][name][:16]}...)")
