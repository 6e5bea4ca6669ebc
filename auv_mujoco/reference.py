"""Reference paths eta_d(t) with analytic derivatives (the paper's Section 6), earth frame.

Each path's law is :func:`auv_mujoco.laws.reference.reference_xy` on its record
(:attr:`Reference.path`), the function the compiled loops inline.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from auv_mujoco.laws.records import PathParams, path_params
from auv_mujoco.laws.reference import reference_xy, sample_xy
from auv_mujoco.registry import Registry
from auv_mujoco.validation import check_finite, check_positive

__all__ = ["REFERENCES", "CircleReference", "Reference", "SineReference", "make_reference"]


class Reference:
    """A path: ``__call__(t) -> (eta_d, eta_d_dot, eta_d_ddot)``, each shape (3,)."""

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

    @property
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

    @property
    def path(self) -> PathParams:
        return path_params("circle", radius=self.radius, omega=self.omega,
                           center_x=self.center_x, center_y=self.center_y)


REFERENCES = Registry("reference")
REFERENCES.update(paper=SineReference, circle=CircleReference)


def make_reference(name: str = "paper", **kwargs) -> Reference:
    """Build a registered reference by name (``"paper"`` or ``"circle"``)."""
    return REFERENCES.lookup(name)(**kwargs)
