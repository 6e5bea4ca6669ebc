"""The typed, time-major result of a run and its file formats.

A run is planar (3-DOF: ``eta = (x, y, psi)``, ``nu = (u, v, r)``, ``tau = (X, Y, N)``)
or 6-DOF (``eta = (x, y, z, phi, theta, psi)``, ``nu = (u, v, w, p, q, r)``,
``tau = (X, Y, Z, K, M, N)``); the reference ``eta_d = (x_d, y_d, psi_d)`` is planar in
both. :attr:`Result.dof` is the width of ``eta``; ``planar_eta()``, ``planar_nu()`` and
``planar_tau()`` are the (x, y, psi), (u, v, r) and (X, Y, N) columns (the arrays
themselves for a 3-DOF run), on which the error and every planar metric are computed.

A saved run is a directory: ``metrics.json``, ``metadata.json`` and the trajectory, one
row per sample with the columns :data:`COLUMNS` ``[dof]`` (3-DOF: :data:`CSV_COLUMNS`,
``t x y psi u v r x_d y_d psi_d tau_X tau_Y tau_N``; 6-DOF:
``t x y z phi theta psi u v w p q r x_d y_d psi_d tau_X tau_Y tau_Z tau_K tau_M tau_N``),
in one of :data:`FORMATS`:

- ``"parquet"`` (the default): ``trajectory.parquet``, Apache Parquet as written by
  pyarrow (float64 columns, byte-stream-split encoding, zstd level 19, one row group),
  lossless and about a fifth of the CSV's size (a 100 s run at 1 ms: ~4.2 MB against
  ~21 MB). Read it with :meth:`Result.load`, ``pyarrow.parquet.read_table`` or
  ``pandas.read_parquet``. **The reference columns ``x_d, y_d, psi_d`` are not stored**
  when they are exactly the path named in ``metadata["scenario"]["reference"]`` sampled
  at the run's ``t`` (as :func:`~auv_mujoco.simulate.simulate` builds them; checked bit
  for bit before they are left out, else they are stored): they would be ~17 % of the
  file. The file's schema metadata, key ``auv_mujoco`` (JSON), says so: ``columns``
  (every column of the run, stored or not), ``derived`` (the columns left out) and
  ``eta_d`` (``reference``, ``params``: the path, ``make_reference(reference,
  **params).sample(t)``; ``sha256`` of the left-out values). :meth:`Result.load`
  rebuilds them and checks the digest (a mismatch, e.g. a changed path law, raises
  :class:`~auv_mujoco.errors.ConfigError` rather than returning other values); for the
  default path ``x_d = 8 sin(0.01 t)``, ``y_d = 10 sin(0.01 t)``, ``psi_d = 0``.
- ``"csv"``: ``trajectory.csv``, every column (every value with 17 significant digits,
  lossless).
- ``"none"``: no trajectory, the metrics and metadata only.

For one seed and one version the files are byte-identical on a rerun, in both formats.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.io import atomic_path, write_json
from auv_mujoco.metrics import compute_metrics, out_of_plane_excursions

__all__ = ["COLUMNS", "CSV_COLUMNS", "DOFS", "FORMATS", "Result"]

DOFS = (3, 6)
ETA_NAMES = {3: ("x", "y", "psi"), 6: ("x", "y", "z", "phi", "theta", "psi")}
NU_NAMES = {3: ("u", "v", "r"), 6: ("u", "v", "w", "p", "q", "r")}
TAU_NAMES = {3: ("X", "Y", "N"), 6: ("X", "Y", "Z", "K", "M", "N")}
ETA_D_NAMES = ("x_d", "y_d", "psi_d")
PLANAR = {3: slice(None), 6: [0, 1, 5]}  # the (x, y, psi) / (u, v, r) / (X, Y, N) columns
COLUMNS = {dof: ("t", *ETA_NAMES[dof], *NU_NAMES[dof], *ETA_D_NAMES,
                 *(f"tau_{n}" for n in TAU_NAMES[dof])) for dof in DOFS}
CSV_COLUMNS = COLUMNS[3]
FORMATS = ("parquet", "csv", "none")
TRAJECTORY_FILES = {"parquet": "trajectory.parquet", "csv": "trajectory.csv"}
# Measured on the default job's 12 runs (100 s at 1 ms): byte-stream-split + zstd 19 is
# 17 % smaller than plain + zstd 19; zstd 22 and smaller statistics gain < 0.1 %;
# brotli 11 gains 2 % at 30x the write time (19 s a run); zstd 15 is 0.3 % larger.
_PARQUET = {"compression": "zstd", "compression_level": 19, "use_dictionary": False,
            "use_byte_stream_split": True}
_SCHEMA_KEY = b"auv_mujoco"


@dataclasses.dataclass
class Result:
    """A closed-loop run: ``t (N,)`` [s]; ``eta`` earth frame and ``nu``, ``tau`` body
    frame, each ``(N, dof)`` with dof 3 or 6; ``eta_d (N, 3)`` earth frame (x_d, y_d,
    psi_d); ``metadata`` (controller, engine, scenario, parameters, versions,
    ``wall_s``...). A field of another shape raises :class:`ConfigError` naming it."""

    t: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    eta_d: np.ndarray
    tau: np.ndarray
    metadata: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        _check_shapes(self)

    @property
    def dof(self) -> int:
        """3 (planar) or 6: the width of ``eta``, ``nu`` and ``tau``."""
        return int(np.shape(self.eta)[1])

    def planar_eta(self) -> np.ndarray:
        """(x, y, psi), shape (N, 3): ``eta`` itself for a 3-DOF run."""
        return self._planar(self.eta)

    def planar_nu(self) -> np.ndarray:
        """(u, v, r), shape (N, 3): ``nu`` itself for a 3-DOF run."""
        return self._planar(self.nu)

    def planar_tau(self) -> np.ndarray:
        """(X, Y, N), shape (N, 3): ``tau`` itself for a 3-DOF run."""
        return self._planar(self.tau)

    def _planar(self, a: np.ndarray) -> np.ndarray:
        return a if self.dof == 3 else np.ascontiguousarray(a[:, PLANAR[6]])

    @property
    def error(self) -> np.ndarray:
        """Tracking error ``e = eta_d - (x, y, psi)``, shape (N, 3)."""
        return self.eta_d - self.planar_eta()

    def metrics(self, t_from: float = 0.0) -> dict[str, float]:
        """:func:`~auv_mujoco.metrics.compute_metrics` on the planar columns, plus for a
        6-DOF run ``max_abs_z`` [m], ``max_abs_phi``, ``max_abs_theta`` [rad] over the
        same window, and ``wall_s``."""
        out = compute_metrics(self.t, self.planar_eta(), self.eta_d, self.planar_tau(),
                              t_from=t_from)
        if self.dof == 6:
            out.update(out_of_plane_excursions(self.t, self.eta, t_from=t_from))
        out["wall_s"] = float(self.metadata.get("wall_s", float("nan")))
        return out

    def columns(self) -> tuple[str, ...]:
        """The names of :meth:`table`'s columns (:data:`COLUMNS` of this dof)."""
        return COLUMNS[self.dof]

    def table(self) -> np.ndarray:
        """Every column, in :meth:`columns` order: shape (N, 4 + 3 dof)."""
        return np.column_stack([self.t, self.eta, self.nu, self.eta_d, self.tau])

    def save(self, directory, *, t_from: float = 0.0, format: str = "parquet") -> Path:
        """Write the trajectory (``format``: one of :data:`FORMATS`), ``metrics.json``
        and ``metadata.json``, each whole or not at all; returns the directory."""
        if format not in FORMATS:
            raise ConfigError("format", format, "one of " + ", ".join(map(repr, FORMATS)))
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        if format != "none":
            with atomic_path(d / TRAJECTORY_FILES[format]) as tmp:
                if format == "parquet":
                    _write_parquet(tmp, self)
                else:
                    _write_csv(tmp, self.table(), self.columns())
        write_json(d / "metrics.json", self.metrics(t_from))
        write_json(d / "metadata.json", self.metadata)
        return d

    @classmethod
    def load(cls, directory) -> Result:
        """Read a run saved by :meth:`save` (Parquet or CSV trajectory, 3 or 6 DOF)."""
        d = Path(directory)
        found = [d / name for name in TRAJECTORY_FILES.values() if (d / name).is_file()]
        if not found:
            raise ConfigError("directory", str(d), "a directory holding trajectory.parquet "
                              "or trajectory.csv (a run saved with format='none' has none)")
        read = _read_parquet if found[0].suffix == ".parquet" else _read_csv
        columns = read(found[0])
        meta_path = d / "metadata.json"
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
        dof = 6 if "z" in columns else 3

        def stack(names):
            return np.column_stack([columns[n] for n in names])

        return cls(t=columns["t"], eta=stack(ETA_NAMES[dof]), nu=stack(NU_NAMES[dof]),
                   eta_d=stack(ETA_D_NAMES), tau=stack([f"tau_{n}" for n in TAU_NAMES[dof]]),
                   metadata=meta)


def _check_shapes(r: Result) -> None:
    """``t (N,)``, ``eta``, ``nu``, ``tau`` ``(N, dof)`` with one dof of :data:`DOFS`,
    ``eta_d (N, 3)``; else a ConfigError naming the field."""
    t_shape = np.shape(r.t)
    if len(t_shape) != 1:
        raise ConfigError("Result.t", f"array of shape {t_shape}", "shape (N,)")
    n = t_shape[0]
    eta_shape = np.shape(r.eta)
    if len(eta_shape) != 2 or eta_shape[0] != n or eta_shape[1] not in DOFS:
        raise ConfigError("Result.eta", f"array of shape {eta_shape}",
                          f"shape ({n}, 3) or ({n}, 6): one row per sample of t")
    dof = eta_shape[1]
    for name, width in (("nu", dof), ("tau", dof), ("eta_d", 3)):
        shape = np.shape(getattr(r, name))
        if shape != (n, width):
            why = f", as eta (dof {dof})" if name != "eta_d" else " (x_d, y_d, psi_d)"
            raise ConfigError(f"Result.{name}", f"array of shape {shape}",
                              f"shape ({n}, {width}){why}")


def _write_csv(path, table: np.ndarray, columns: tuple[str, ...]) -> None:
    np.savetxt(path, table, delimiter=",", header=",".join(columns), comments="",
               fmt="%.17g")


def _eta_d_digest(eta_d: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(eta_d, dtype="<f8").tobytes()).hexdigest()


def _reference_of(result: Result):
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


def _write_parquet(path, result: Result) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = result.columns()
    table = result.table()
    info = {"columns": list(names), "dof": result.dof, "derived": []}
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


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    with open(path, encoding="utf-8") as f:
        header = tuple(f.readline().strip().split(","))
    if header not in COLUMNS.values():
        raise ConfigError(str(path), ",".join(header), "header " + " or ".join(
            ",".join(COLUMNS[dof]) for dof in DOFS))
    a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: a[:, i] for i, name in enumerate(header)}


def _read_parquet(path: Path) -> dict[str, np.ndarray]:
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    raw = (table.schema.metadata or {}).get(_SCHEMA_KEY)
    info = json.loads(raw) if raw else {}  # none: a file written before it, every column
    derived = tuple(info.get("derived", ()))
    stored = tuple(table.column_names)
    expected = {dof: tuple(c for c in COLUMNS[dof] if c not in derived) for dof in DOFS}
    if stored not in expected.values():
        raise ConfigError(str(path), ",".join(stored), "columns " + " or ".join(
            ",".join(expected[dof]) for dof in DOFS))
    columns = {name: table.column(name).to_numpy() for name in stored}
    if derived:
        if derived != ETA_D_NAMES or "eta_d" not in info:
            raise ConfigError(str(path), derived, "derived columns x_d, y_d, psi_d")
        columns.update(_rebuild_eta_d(path, columns["t"], info["eta_d"]))
    return columns


def _rebuild_eta_d(path: Path, t: np.ndarray, spec: dict) -> dict[str, np.ndarray]:
    from auv_mujoco.reference import make_reference

    eta_d = make_reference(spec["reference"], **spec["params"]).sample(t)
    if _eta_d_digest(eta_d) != spec["sha256"]:
        raise ConfigError(f"{path}: eta_d", spec["reference"], "a reference path that "
                          "rebuilds the saved x_d, y_d, psi_d bit for bit (sha256 "
                          f"{spec['sha256'][:16]}...): this version computes other values")
    return {name: np.ascontiguousarray(eta_d[:, i]) for i, name in enumerate(ETA_D_NAMES)}
