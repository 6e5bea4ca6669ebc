"""The typed, time-major result of a run and its file formats.

A saved run is a directory: ``metrics.json``, ``metadata.json`` and the trajectory, one
row per sample with the columns :data:`CSV_COLUMNS`, in one of :data:`FORMATS`:

- ``"parquet"`` (the default): ``trajectory.parquet``, Apache Parquet as written by
  pyarrow (float64 columns, byte-stream-split encoding, zstd level 19), lossless and
  about a quarter of the CSV's size (a 100 s run at 1 ms: ~5 MB against ~21 MB). Read
  it with :meth:`Result.load`, ``pyarrow.parquet.read_table`` or ``pandas.read_parquet``.
- ``"csv"``: ``trajectory.csv`` (every value with 17 significant digits, lossless).
- ``"none"``: no trajectory, the metrics and metadata only.

For one seed and one version the files are byte-identical on a rerun, in both formats.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.io import atomic_path, write_json
from auv_mujoco.metrics import compute_metrics

__all__ = ["CSV_COLUMNS", "FORMATS", "Result"]

CSV_COLUMNS = ("t", "x", "y", "psi", "u", "v", "r", "x_d", "y_d", "psi_d",
               "tau_X", "tau_Y", "tau_N")
FORMATS = ("parquet", "csv", "none")
TRAJECTORY_FILES = {"parquet": "trajectory.parquet", "csv": "trajectory.csv"}
_PARQUET = {"compression": "zstd", "compression_level": 19, "use_dictionary": False,
            "use_byte_stream_split": True}


@dataclasses.dataclass
class Result:
    """A closed-loop run: ``t (N,)`` [s]; ``eta``, ``eta_d`` earth frame, ``nu`` body
    frame, ``tau`` body frame, each ``(N, 3)``; ``metadata`` (controller, engine,
    scenario, parameters, versions, ``wall_s``...)."""

    t: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    eta_d: np.ndarray
    tau: np.ndarray
    metadata: dict = dataclasses.field(default_factory=dict)

    @property
    def error(self) -> np.ndarray:
        """Tracking error ``e = eta_d - eta``, shape (N, 3)."""
        return self.eta_d - self.eta

    def metrics(self, t_from: float = 0.0) -> dict[str, float]:
        out = compute_metrics(self.t, self.eta, self.eta_d, self.tau, t_from=t_from)
        out["wall_s"] = float(self.metadata.get("wall_s", float("nan")))
        return out

    def table(self) -> np.ndarray:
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
                (_write_parquet if format == "parquet" else _write_csv)(tmp, self.table())
        write_json(d / "metrics.json", self.metrics(t_from))
        write_json(d / "metadata.json", self.metadata)
        return d

    @classmethod
    def load(cls, directory) -> Result:
        """Read a run saved by :meth:`save` (Parquet or CSV trajectory)."""
        d = Path(directory)
        found = [d / name for name in TRAJECTORY_FILES.values() if (d / name).is_file()]
        if not found:
            raise ConfigError("directory", str(d), "a directory holding trajectory.parquet "
                              "or trajectory.csv (a run saved with format='none' has none)")
        a = _read_parquet(found[0]) if found[0].suffix == ".parquet" else _read_csv(found[0])
        meta_path = d / "metadata.json"
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
        return cls(t=a[:, 0], eta=a[:, 1:4], nu=a[:, 4:7], eta_d=a[:, 7:10],
                   tau=a[:, 10:13], metadata=meta)


def _write_csv(path, table: np.ndarray) -> None:
    np.savetxt(path, table, delimiter=",", header=",".join(CSV_COLUMNS), comments="",
               fmt="%.17g")


def _write_parquet(path, table: np.ndarray) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns = {name: np.ascontiguousarray(table[:, i]) for i, name in enumerate(CSV_COLUMNS)}
    pq.write_table(pa.table(columns), str(path), **_PARQUET)


def _read_csv(path: Path) -> np.ndarray:
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    if tuple(header) != CSV_COLUMNS:
        raise ConfigError(str(path), ",".join(header), "header " + ",".join(CSV_COLUMNS))
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def _read_parquet(path: Path) -> np.ndarray:
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    if tuple(table.column_names) != CSV_COLUMNS:
        raise ConfigError(str(path), ",".join(table.column_names),
                          "columns " + ",".join(CSV_COLUMNS))
    return np.column_stack([table.column(name).to_numpy() for name in CSV_COLUMNS])
