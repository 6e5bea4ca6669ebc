"""Reference paths eta_d(t) with analytic derivatives (the paper's Section 6), earth frame.

Each path's law is :func:`auv_mujoco.laws.reference.reference_xy` (and, in depth,
:func:`~auv_mujoco.laws.reference.reference_z`) on its record (:attr:`Reference.path`),
the functions the compiled loops inline. ``"helix"`` and ``"lawnmower"`` move in depth
too (:attr:`Reference.has_depth`): they need a vehicle that moves in heave.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.laws.records import PathParams, path_params
from auv_mujoco.laws.reference import reference_xy, reference_z, sample_xy, sample_xyz
from auv_mujoco.registry import Registry
from auv_mujoco.validation import check_finite, check_positive, check_range

__all__ = ["REFERENCES", "CircleReference", "HelixReference", "LawnmowerReference", "Reference",
           "SineReference", "make_reference"]


class Reference:
    """A path: ``__call__(t) -> (eta_d, eta_d_dot, eta_d_ddot)``, each shape (3,)
    (x, y, psi); :meth:`z_at` gives z_d and its derivatives."""

    has_depth = False  # whether z_d moves (a path in depth needs a vehicle in heave)

    @property
    def path(self) -> PathParams:
        """The record of this path (``reference_xy``'s argument)."""
        raise NotImplementedError

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x, y, vx, vy, ax, ay = reference_xy(self.path, float(t))
        return np.array([x, y, 0.0]), np.array([vx, vy, 0.0]), np.array([ax, ay, 0.0])

    def sample(self, t: np.ndarray) -> np.ndarray:
        """eta_d at every time of ``t``: shape (len(t), 3)."""
        if type(self).path is Reference.path:  # a path without a record: call it
            return np.array([self(float(ti))[0] for ti in np.asarray(t)])
        t = np.ascontiguousarray(t, dtype=float)
        out = np.zeros((t.shape[0], 3))
        sample_xy(self.path, t, out)
        return out

    def z_at(self, t: float) -> tuple[float, float, float]:
        """(z_d, z_d_dot, z_d_ddot) at ``t`` [m, m/s, m/s^2], earth frame, z up."""
        return reference_z(self.path, float(t))

    def sample_xyz(self, t: np.ndarray) -> np.ndarray:
        """(x_d, y_d, z_d) at every time of ``t``: shape (len(t), 3)."""
        t = np.ascontiguousarray(t, dtype=float)
        out = np.zeros((t.shape[0], 3))
        sample_xyz(self.path, t, out)
        return out


@dataclasses.dataclass(frozen=True)
class SineReference(Reference):
    """The paper's path: ``x_d = A_x sin(omega t)``, ``y_d = A_y sin(omega t)``, psi_d = 0.

    Defaults are Section 6: A_x = 8 m, A_y = 10 m, omega = 0.01 rad/s (period 628 s).
    """

    amplitude_x: float = 8.0
    amplitude_y: float = 10.0
    omega: float = 0.01

    def __post_init__(self):
        check_finite("reference.amplitude_x", self.amplitude_x)
        check_finite("reference.amplitude_y", self.amplitude_y)
        check_positive("reference.omega", self.omega)

    @functools.cached_property  # built once: a 2 s pure-loop run is 9 % faster
    def path(self) -> PathParams:
        return path_params("sine", amplitude_x=self.amplitude_x,
                           amplitude_y=self.amplitude_y, omega=self.omega)


@dataclasses.dataclass(frozen=True)
class CircleReference(Reference):
    """A circle of ``radius`` [m] about ``(center_x, center_y)`` at ``omega`` [rad/s],
    starting at the centre's +x side; psi_d = 0."""

    radius: float = 5.0
    omega: float = 0.05
    center_x: float = -5.0
    center_y: float = 0.0

    def __post_init__(self):
        check_positive("reference.radius", self.radius)
        check_positive("reference.omega", self.omega)
        check_finite("reference.center_x", self.center_x)
        check_finite("reference.center_y", self.center_y)

    @functools.cached_property  # built once: a 2 s pure-loop run is 9 % faster
    def path(self) -> PathParams:
        return path_params("circle", radius=self.radius, omega=self.omega,
                           center_x=self.center_x, center_y=self.center_y)


@dataclasses.dataclass(frozen=True)
class HelixReference(SineReference):
    """The paper's ``x_d``, ``y_d`` with ``z_d = -depth (1 - cos(omega_z t)) / 2``: a dive
    to ``depth`` [m] below the start and back every ``2 pi / omega_z`` seconds; psi_d = 0.
    Defaults: a 2 m dive over 125.7 s (omega_z = 0.05 rad/s)."""

    depth: float = 2.0
    omega_z: float = 0.05
    has_depth = True

    def __post_init__(self):
        super().__post_init__()
        check_range("reference.depth", self.depth, 0.0, MAX_DEPTH, hi_open=False)
        check_range("reference.omega_z", self.omega_z, 0.0, MAX_OMEGA_Z, hi_open=False)

    @functools.cached_property  # built once: a 2 s pure-loop run is 9 % faster
    def path(self) -> PathParams:
        return path_params("helix", amplitude_x=self.amplitude_x,
                           amplitude_y=self.amplitude_y, omega=self.omega,
                           depth=self.depth, omega_z=self.omega_z)


@dataclasses.dataclass(frozen=True)
class LawnmowerReference(Reference):
    """A survey pattern from the origin at ``speed`` [m/s]: legs of ``leg_length`` [m]
    along +x and -x, lanes ``spacing`` [m] apart in +y joined by half circles, the legs
    alternating between z = 0 and z = -``depth`` [m], the depth changing along each half
    circle (:mod:`auv_mujoco.laws.reference`); psi_d = 0."""

    speed: float = 0.5
    leg_length: float = 20.0
    spacing: float = 5.0
    depth: float = 1.5
    has_depth = True

    def __post_init__(self):
        check_range("reference.speed", self.speed, 0.0, MAX_SPEED, hi_open=False)
        check_range("reference.leg_length", self.leg_length, 0.0, MAX_LENGTH, hi_open=False)
        check_range("reference.spacing", self.spacing, 0.0, MAX_LENGTH, hi_open=False)
        check_range("reference.depth", self.depth, 0.0, MAX_DEPTH, hi_open=False)

    @functools.cached_property  # built once: a 2 s pure-loop run is 9 % faster
    def path(self) -> PathParams:
        return path_params("lawnmower", speed=self.speed, leg_length=self.leg_length,
                           spacing=self.spacing, depth=self.depth)


MAX_DEPTH = 100.0  # [m]
MAX_OMEGA_Z = 2.0 * math.pi  # [rad/s]
MAX_SPEED = 5.0  # [m/s]
MAX_LENGTH = 1000.0  # [m]

REFERENCES = Registry("reference")
REFERENCES.update(paper=SineReference, circle=CircleReference, helix=HelixReference,
                  lawnmower=LawnmowerReference)


def make_reference(name: str = "paper", **kwargs) -> Reference:
    """Build a registered reference by name (``"paper"``, ``"circle"``, ``"helix"`` or
    ``"lawnmower"``) with its parameters; an unknown one is a :class:`ConfigError`
    naming it and the reference's own."""
    cls = REFERENCES.lookup(name)
    known = [f.name for f in dataclasses.fields(cls)] if dataclasses.is_dataclass(cls) else []
    unknown = sorted(set(kwargs) - set(known))
    if unknown:
        raise ConfigError(f"reference.{unknown[0]}", kwargs[unknown[0]],
                          f"a parameter of reference {name!r}: "
                          + (", ".join(known) if known else "it takes none"))
    return cls(**kwargs)
