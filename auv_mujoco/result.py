"""The typed, time-major result of a run and its file formats."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.io import atomic_path, write_json
from auv_mujoco.metrics import compute_metrics

__all__ = ["CSV_COLUMNS", "Result"]

CSV_COLUMNS = ("t", "x", "y", "psi", "u", "v", "r", "x_d", "y_d", "psi_d",
               "tau_X", "tau_Y", "tau_N")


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

    def save(self, directory, *, t_from: float = 0.0) -> Path:
        """Write ``trajectory.csv``, ``metrics.json`` and ``metadata.json``, each whole
        or not at all; returns the directory."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        with atomic_path(d / "trajectory.csv") as tmp:
            np.savetxt(tmp, self.table(), delimiter=",", header=",".join(CSV_COLUMNS),
                       comments="", fmt="%.17g")
        write_json(d / "metrics.json", self.metrics(t_from))
        write_json(d / "metadata.json", self.metadata)
        return d

    @classmethod
    def load(cls, directory) -> Result:
        d = Path(directory)
        path = d / "trajectory.csv"
        if not path.is_file():
            raise ConfigError("directory", str(d), "a directory holding trajectory.csv")
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
        if tuple(header) != CSV_COLUMNS:
            raise ConfigError(str(path), ",".join(header), "header " + ",".join(CSV_COLUMNS))
        a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        meta_path = d / "metadata.json"
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
        return cls(t=a[:, 0], eta=a[:, 1:4], nu=a[:, 4:7], eta_d=a[:, 7:10],
                   tau=a[:, 10:13], metadata=meta)
