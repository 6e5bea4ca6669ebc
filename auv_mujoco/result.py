"""The typed, time-major result of a run and its file formats.

A run is planar (3-DOF: ``eta = (x, y, psi)``, ``nu = (u, v, r)``, ``tau = (X, Y, N)``)
or 6-DOF (``eta = (x, y, z, phi, theta, psi)``, ``nu = (u, v, w, p, q, r)``,
``tau = (X, Y, Z, K, M, N)``); the reference ``eta_d = (x_d, y_d, psi_d)`` is planar in
both. :attr:`Result.dof` is the width of ``eta``, :attr:`Result.vehicle` the vehicle of
that width (:mod:`auv_mujoco.vehicles`); ``planar_eta()``, ``planar_nu()`` and
``planar_tau()`` are the (x, y, psi), (u, v, r) and (X, Y, N) columns, the vehicle's
``planar_slots`` (the arrays themselves for the planar vehicle), on which the error and
every planar metric are computed.

A saved run is a directory (:meth:`Result.save`, :meth:`Result.load`): ``metrics.json``,
``metadata.json`` and the trajectory, one row per sample with the columns
:data:`COLUMNS` ``[dof]`` (:func:`columns_of` its vehicle; planar: :data:`CSV_COLUMNS`),
in one of :data:`FORMATS` (``trajectory.parquet``, ``trajectory.csv`` or none), written
as a unit and checked as a unit when read: :mod:`auv_mujoco.result_files` describes the
files and their checks.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from auv_mujoco import result_files
from auv_mujoco.errors import AUVError, ConfigError
from auv_mujoco.metrics import compute_metrics, out_of_plane_excursions
from auv_mujoco.result_files import (
    BY_WIDTH,
    COLUMNS,
    CSV_COLUMNS,
    DOFS,
    FORMATS,
    columns_of,
)
from auv_mujoco.vehicles import Vehicle

__all__ = ["BY_WIDTH", "COLUMNS", "CSV_COLUMNS", "DOFS", "FORMATS", "Result", "columns_of"]

@dataclasses.dataclass
class Result:
    """A closed-loop run: ``t (N,)`` [s]; ``eta`` earth frame and ``nu``, ``tau`` body
    frame, each ``(N, dof)`` with dof 3 or 6; ``eta_d (N, 3)`` earth frame (x_d, y_d,
    psi_d); ``metadata`` (controller, engine, scenario, parameters, versions,
    ``wall_s``...). A run with thrusters (``simulate(..., actuators="thrusters")``) also
    has ``thrust`` (N, k) [N], the force each thruster gave over the step from each
    sample, ``thrust_command`` (N, k) [N], what allocation asked of it, and ``unmet``
    (N, dof), the wrench allocation could not deliver (``tau`` is then the wrench the
    controller asked for); ``metadata["actuators"]`` the layout, its limits and the
    faults. None for a run on ideal forces. A run with sensors
    (``simulate(..., sensors=...)``) has ``measured`` (N, k): what the controller saw of
    each measured component (:attr:`measured_names`, e.g. ``x``, ``y``), beside the
    true ``eta`` and ``nu``; ``metadata["sensors"]`` the sensors' settings. None for a
    run on the exact state. A run with the free vehicle's disturbance observer
    (``observer="disturbance"``) has ``disturbance_estimate`` (N, 3) [N], its body-frame
    estimate of (X, Y, Z) at each sample, in memory only (:meth:`save` does not write
    it; a loaded run has None). A field of another shape raises :class:`ConfigError`
    naming it."""

    t: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    eta_d: np.ndarray
    tau: np.ndarray
    metadata: dict = dataclasses.field(default_factory=dict)
    thrust: np.ndarray | None = None
    thrust_command: np.ndarray | None = None
    unmet: np.ndarray | None = None
    measured: np.ndarray | None = None
    disturbance_estimate: np.ndarray | None = None

    def __post_init__(self):
        _check_shapes(self)

    def __repr__(self) -> str:
        """A few lines: what ran, its shape and its tracking (the arrays are attributes)."""
        meta = self.metadata if isinstance(self.metadata, Mapping) else {}
        n = int(np.shape(self.t)[0])
        span = float(self.t[-1] - self.t[0]) if n > 1 else 0.0
        what = ", ".join(f"{key}={meta[key]!r}" for key in ("controller", "engine")
                         if key in meta)
        lines = [f"Result({what + ', ' if what else ''}vehicle={self.vehicle.name!r},",
                 f"       {span:g} s in {n} sample{'s' if n != 1 else ''}, "
                 f"eta/nu/tau {n} x {self.dof}"]
        try:
            m = self.metrics()
        except (AUVError, ValueError, FloatingPointError):
            m = None  # a window or an array the metrics refuse: the shape says enough
        if m is not None:
            lines[-1] += ","
            lines.append(f"       rms error x {_length(m['rms_e_x'])}, y {_length(m['rms_e_y'])};"
                         f" final x {_length(m['final_e_x'])}, y {_length(m['final_e_y'])})")
        else:
            lines[-1] += ")"
        return "\n".join(lines)

    @property
    def dof(self) -> int:
        """3 (planar) or 6: the width of ``eta``, ``nu`` and ``tau``."""
        return int(np.shape(self.eta)[1])

    @property
    def vehicle(self) -> Vehicle:
        """The vehicle this run moved: the registered one its metadata names
        (``metadata["scenario"]["vehicle"]``, as ``simulate`` records it) when its state
        is that wide, else the built-in vehicle of that width (:data:`BY_WIDTH`), so
        ``vehicles.vehicle_of(result)`` is it."""
        from auv_mujoco.vehicles import VEHICLES

        meta = self.metadata if isinstance(self.metadata, Mapping) else {}
        scenario = meta.get("scenario")
        name = scenario.get("vehicle") if isinstance(scenario, Mapping) else None
        named = VEHICLES.get(name) if isinstance(name, str) else None
        if named is not None and named.dof == self.dof:
            return named
        return BY_WIDTH[self.dof]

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
        """The columns of ``a`` at the vehicle's ``planar_slots`` (``a`` itself when they
        are all of its columns, in order)."""
        slots = list(self.vehicle.planar_slots)
        return a if slots == list(range(a.shape[1])) else np.ascontiguousarray(a[:, slots])

    @property
    def error(self) -> np.ndarray:
        """Tracking error ``e = eta_d - (x, y, psi)``, shape (N, 3)."""
        return self.eta_d - self.planar_eta()

    def metrics(self, t_from: float = 0.0) -> dict[str, float]:
        """:func:`~auv_mujoco.metrics.compute_metrics` on the planar columns, plus the
        largest excursion of each out-of-plane coordinate the vehicle moves over the
        same window (the free vehicle: ``max_abs_z`` [m], ``max_abs_phi``,
        ``max_abs_theta`` [rad]; none for the planar one), with thrusters
        (:func:`_thrust_metrics`) ``unmet_share``, ``rms_unmet_<tau name>`` and
        ``max_abs_thrust``, and ``wall_s``."""
        out = compute_metrics(self.t, self.planar_eta(), self.eta_d, self.planar_tau(),
                              t_from=t_from)
        out.update(out_of_plane_excursions(self.t, self.eta, vehicle=self.vehicle,
                                           t_from=t_from))
        if self.thrust is not None:
            out.update(_thrust_metrics(self, t_from))
        out["wall_s"] = float(self.metadata.get("wall_s", float("nan")))
        return out

    @property
    def thruster_names(self) -> tuple[str, ...]:
        """The thrusters' names, in the order of ``thrust``'s columns (() without)."""
        if self.thrust is None:
            return ()
        layout = self.metadata.get("actuators", {}).get("layout", {})
        names = tuple(t.get("name") for t in layout.get("thrusters", ()))
        k = int(np.shape(self.thrust)[1])
        return names if len(names) == k else tuple(f"t{j}" for j in range(k))

    @property
    def measured_names(self) -> tuple[str, ...]:
        """The state names of ``measured``'s columns (() without sensors)."""
        if self.measured is None:
            return ()
        names = tuple(self.metadata.get("sensors", {}).get("columns", ()))
        k = int(np.shape(self.measured)[1])
        return names if len(names) == k else tuple(f"m{j}" for j in range(k))

    def columns(self) -> tuple[str, ...]:
        """The names of :meth:`table`'s columns (:data:`COLUMNS` of this dof; with
        thrusters, then ``thrust_<name>``, ``thrust_command_<name>`` and ``unmet_<tau>``
        columns: :func:`~auv_mujoco.result_files.thruster_columns`)."""
        return (COLUMNS[self.dof] + result_files.thruster_columns(self)
                + result_files.measured_columns(self))

    def table(self) -> np.ndarray:
        """Every column, in :meth:`columns` order: shape (N, 4 + 3 dof) (with
        thrusters: 2 k + dof more)."""
        parts = [self.t, self.eta, self.nu, self.eta_d, self.tau]
        if self.thrust is not None:
            parts += [self.thrust, self.thrust_command, self.unmet]
        if self.measured is not None:
            parts.append(self.measured)
        return np.column_stack(parts)

    def save(self, directory, *, t_from: float = 0.0, format: str = "parquet",
             extra: Mapping[str, object] | None = None) -> Path:
        """Write the run as the folder ``directory``: the trajectory (``format``: one of
        :data:`FORMATS`), ``metrics.json`` (over ``t >= t_from``), ``metadata.json`` and
        the ``extra`` JSON files (name -> content), as one unit that replaces a run
        saved there before (see :mod:`auv_mujoco.result_files`); returns the
        directory. Bad metadata, non-finite arrays or a directory holding other things
        raise :class:`ConfigError` before anything is written."""
        return result_files.save(self, directory, t_from=t_from, format=format, extra=extra)

    @classmethod
    def load(cls, directory) -> Result:
        """Read a run saved by :meth:`save` (Parquet or CSV trajectory, 3 or 6 DOF), every
        file checked against the record in its ``metadata.json``; one
        :class:`ConfigError` naming the file and what failed otherwise."""
        return result_files.load(directory, cls)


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
    if r.measured is not None:
        m_shape = np.shape(r.measured)
        if len(m_shape) != 2 or m_shape[0] != n or m_shape[1] < 1:
            raise ConfigError("Result.measured", f"array of shape {m_shape}",
                              f"shape ({n}, k): one row per sample, a column per measured "
                              "component")
    if r.disturbance_estimate is not None and np.shape(r.disturbance_estimate) != (n, 3):
        raise ConfigError("Result.disturbance_estimate",
                          f"array of shape {np.shape(r.disturbance_estimate)}",
                          f"shape ({n}, 3): the observer's (X, Y, Z) at each sample")
    records = (r.thrust, r.thrust_command, r.unmet)
    if all(a is None for a in records):
        return
    if any(a is None for a in records):
        raise ConfigError("Result.thrust", "thrust, thrust_command and unmet in part",
                          "all three (a run with thrusters) or none")
    k_shape = np.shape(r.thrust)
    if len(k_shape) != 2 or k_shape[0] != n or k_shape[1] < 1:
        raise ConfigError("Result.thrust", f"array of shape {k_shape}",
                          f"shape ({n}, k): one row per sample, a column per thruster")
    for name, width in (("thrust_command", k_shape[1]), ("unmet", dof)):
        shape = np.shape(getattr(r, name))
        if shape != (n, width):
            raise ConfigError(f"Result.{name}", f"array of shape {shape}",
                              f"shape ({n}, {width})")


def _thrust_metrics(r: Result, t_from: float) -> dict[str, float]:
    """Over ``t >= t_from``: ``unmet_share``, the share of samples whose wrench the
    thrusters could not deliver (an unmet component above 1e-9 of the wrench asked, or
    1e-9 N); ``rms_unmet_<tau name>`` [N or N m]; ``max_abs_thrust`` [N]."""
    i0 = int(np.searchsorted(r.t, t_from, side="left"))
    tau, unmet = np.asarray(r.tau)[i0:], np.asarray(r.unmet)[i0:]
    scale = 1e-9 * np.maximum(1.0, np.abs(tau).max(axis=1))
    out = {"unmet_share": float(np.mean(np.abs(unmet).max(axis=1) > scale))}
    for j, name in enumerate(r.vehicle.tau_names):
        out[f"rms_unmet_{name}"] = float(np.sqrt(np.mean(unmet[:, j] ** 2)))
    out["max_abs_thrust"] = float(np.abs(np.asarray(r.thrust)[i0:]).max())
    return out


def _length(metres: float) -> str:
    """A length [m] in the unit that reads best (0 as 0)."""
    a = abs(metres)
    if a == 0.0 or not np.isfinite(metres):
        return f"{metres:g} m"
    for scale, unit in ((1.0, "m"), (1e-2, "cm"), (1e-3, "mm"), (1e-6, "um")):
        if a >= scale:
            return f"{metres / scale:.3g} {unit}"
    return f"{metres:.3g} m"
