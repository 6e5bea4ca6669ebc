"""Thruster layouts: where each thruster sits, where it pushes and how hard it can.

A :class:`Thruster` is a force along a unit direction ``d`` through a point ``r`` of the
body frame (x forward, y to port, z up; m); it adds ``f d`` to the body force and
``f (r x d)`` to the body moment, so a layout's configuration matrix (:meth:`ThrusterLayout.
matrix`) has one column ``(d, r x d)`` per thruster in the rows of Fossen's
``tau = (X, Y, Z, K, M, N)``. A vehicle uses the rows of the degrees of freedom it moves
(:meth:`ThrusterLayout.matrix` with its ``slots``).

Each thruster pushes at most ``forward`` N along ``d`` and ``reverse`` N against it
(propellers are weaker astern: ``reverse <= forward``), follows its command with a
first-order lag of time constant ``tau`` [s] (0: at once) and gives nothing for a command
smaller than its ``dead_band`` [N].

The built-in layouts (sizes: docs/thrusters.md):

- :data:`PLANAR_LAYOUT`: four horizontal thrusters at the corners of a 1.0 m x 0.4 m
  rectangle, each at 45 degrees to the hull's axis (the vectored layout of work-class
  ROVs), which give surge, sway and yaw in any combination.
- :data:`FREE_LAYOUT`: those four plus four vertical ones at the corners of a
  0.8 m x 0.4 m rectangle (heave, roll and pitch), like a BlueROV2 Heavy.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.errors import ConfigError

__all__ = ["FREE_LAYOUT", "PLANAR_LAYOUT", "TAU_ROWS", "Thruster", "ThrusterLayout"]

TAU_ROWS = ("X", "Y", "Z", "K", "M", "N")  # the rows of the full configuration matrix


def _vector(field: str, value, *, unit: bool) -> tuple[float, float, float]:
    """Three finite floats (a non-zero vector, normalised, if ``unit``)."""
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ConfigError(field, value, "three finite numbers (body frame x, y, z)")
    if unit:
        norm = float(np.linalg.norm(v))
        if norm < 1e-9:
            raise ConfigError(field, value, "a non-zero direction (it is normalised)")
        v = v / norm
    return tuple(float(x) for x in v)


def _number(field: str, value, lo: float, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ConfigError(field, value, what)
    x = float(value)
    if not math.isfinite(x) or x < lo:
        raise ConfigError(field, value, what)
    return x


@dataclasses.dataclass(frozen=True)
class Thruster:
    """One thruster (module docstring): ``name``; ``position`` [m] and ``direction``
    (normalised here) in the body frame; ``forward`` and ``reverse`` the largest force
    along and against ``direction`` [N] (``0 <= reverse <= forward``, ``forward > 0``);
    ``tau`` the time constant of its lag [s] (>= 0); ``dead_band`` [N] (>= 0, below
    ``forward``): a command of smaller magnitude gives no force."""

    name: str
    position: tuple[float, float, float]
    direction: tuple[float, float, float]
    forward: float
    reverse: float
    tau: float = 0.1
    dead_band: float = 0.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ConfigError("thruster.name", self.name,
                              "a non-empty identifier (letters, digits, underscores)")
        where = f"thruster {self.name!r}"
        set_ = object.__setattr__
        set_(self, "position", _vector(f"{where}: position", self.position, unit=False))
        set_(self, "direction", _vector(f"{where}: direction", self.direction, unit=True))
        set_(self, "forward", _number(f"{where}: forward", self.forward, 0.0,
                                      "a finite force > 0 [N]"))
        if self.forward == 0.0:
            raise ConfigError(f"{where}: forward", self.forward, "a finite force > 0 [N]")
        set_(self, "reverse", _number(f"{where}: reverse", self.reverse, 0.0,
                                      f"a finite force in [0, forward = {self.forward:g}] [N]"))
        if self.reverse > self.forward:
            raise ConfigError(f"{where}: reverse", self.reverse,
                              f"a finite force in [0, forward = {self.forward:g}] [N] "
                              "(a propeller is not stronger astern)")
        set_(self, "tau", _number(f"{where}: tau", self.tau, 0.0,
                                  "a finite time constant >= 0 [s]"))
        set_(self, "dead_band", _number(f"{where}: dead_band", self.dead_band, 0.0,
                                        f"a finite force in [0, forward = {self.forward:g}) "
                                        "[N]"))
        if self.dead_band >= self.forward:
            raise ConfigError(f"{where}: dead_band", self.dead_band,
                              f"a finite force in [0, forward = {self.forward:g}) [N]")

    @property
    def column(self) -> np.ndarray:
        """Its column of the configuration matrix: ``(d, r x d)``, shape (6,)."""
        d = np.array(self.direction)
        return np.concatenate([d, np.cross(np.array(self.position), d)])

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class ThrusterLayout:
    """The thrusters of a vehicle, in order (``name``: the layout's own). Thruster names
    must be distinct. :meth:`check_axes` says whether it can push every degree of
    freedom a vehicle moves (the vehicle checks it when it is built)."""

    name: str
    thrusters: tuple[Thruster, ...]

    def __post_init__(self):
        thrusters = tuple(self.thrusters) if isinstance(self.thrusters, (list, tuple)) else None
        if not thrusters or not all(isinstance(t, Thruster) for t in thrusters):
            raise ConfigError(f"layout {self.name!r}: thrusters", self.thrusters,
                              "a non-empty sequence of Thruster values")
        names = [t.name for t in thrusters]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ConfigError(f"layout {self.name!r}: thrusters", twice[0],
                              "distinct thruster names (this one is used twice)")
        object.__setattr__(self, "thrusters", thrusters)

    def __len__(self) -> int:
        return len(self.thrusters)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.thrusters)

    def matrix(self, slots=(0, 1, 2, 3, 4, 5)) -> np.ndarray:
        """The configuration matrix ``B``, shape (len(slots), k): ``tau[slots] = B f``."""
        full = np.column_stack([t.column for t in self.thrusters])
        return full[list(slots)]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` force limits [N], shape (k,) each: ``(-reverse, forward)``."""
        return (np.array([-t.reverse for t in self.thrusters]),
                np.array([t.forward for t in self.thrusters]))

    def index(self, thruster, field: str = "thruster") -> int:
        """The index of ``thruster`` (its name or index); else a ConfigError naming
        ``field`` and the thrusters there are."""
        k = len(self.thrusters)
        if isinstance(thruster, str) and thruster in self.names:
            return self.names.index(thruster)
        if (not isinstance(thruster, bool) and isinstance(thruster, (int, np.integer))
                and 0 <= int(thruster) < k):
            return int(thruster)
        raise ConfigError(field, thruster, f"a thruster of layout {self.name!r}: an index "
                          f"0..{k - 1} or one of " + ", ".join(map(repr, self.names)))

    def check_axes(self, slots, who: str) -> None:
        """A ConfigError unless ``B`` of ``slots`` has full row rank (every degree of
        freedom of ``who`` can be pushed in both directions by some combination)."""
        b = self.matrix(slots)
        s = np.linalg.svd(b, compute_uv=False)
        rank = int(np.sum(s > 1e-9 * max(1.0, float(s.max(initial=0.0)))))
        if rank < len(slots):
            # the axes the layout cannot reach: those the left null space touches
            u, sv, _ = np.linalg.svd(b)
            null = u[:, rank:]
            missing = [TAU_ROWS[s_] for s_, row in zip(slots, null, strict=True)
                       if np.abs(row).max() > 1e-6]
            raise ConfigError(f"{who}: thrusters", self.name,
                              "a layout whose thrusters can produce every controlled axis ("
                              + ", ".join(TAU_ROWS[s_] for s_ in slots) + "); this one "
                              "cannot produce " + ", ".join(missing)
                              + " independently")

    def as_dict(self) -> dict:
        return {"name": self.name, "thrusters": [t.as_dict() for t in self.thrusters]}


# Sizes (docs/thrusters.md): 200 N ahead, 160 N astern per thruster, a lag of 0.1 s and
# a 0.5 N dead band. Four at 45 degrees give 566 N of surge or sway and 396 N m of yaw
# moment at most: the paper's gains ask tens of newtons on its path (the PD 10-20 N,
# the sliding laws' smooth part likewise) but switch +-1000 N, which saturates.
_H = math.sqrt(0.5)
_FORWARD, _REVERSE, _TAU, _DEAD = 200.0, 160.0, 0.1, 0.5


def _horizontal(z: float = 0.0) -> tuple[Thruster, ...]:
    corners = (("front_starboard", 0.5, -0.2, (_H, _H, 0.0)),
               ("front_port", 0.5, 0.2, (_H, -_H, 0.0)),
               ("rear_starboard", -0.5, -0.2, (_H, -_H, 0.0)),
               ("rear_port", -0.5, 0.2, (_H, _H, 0.0)))
    return tuple(Thruster(name, (x, y, z), d, _FORWARD, _REVERSE, _TAU, _DEAD)
                 for name, x, y, d in corners)


PLANAR_LAYOUT = ThrusterLayout("vectored4", _horizontal())
FREE_LAYOUT = ThrusterLayout("vectored8", _horizontal() + tuple(
    Thruster(name, (x, y, 0.0), (0.0, 0.0, 1.0), _FORWARD, _REVERSE, _TAU, _DEAD)
    for name, x, y in (("vertical_front_starboard", 0.4, -0.2),
                       ("vertical_front_port", 0.4, 0.2),
                       ("vertical_rear_starboard", -0.4, -0.2),
                       ("vertical_rear_port", -0.4, 0.2))))
