"""Reference paths eta_d(t) (x, y) with analytic derivatives (the paper's Section 6)."""

from __future__ import annotations

import math

from auv_mujoco.laws.jit import law
from auv_mujoco.laws.options import SINE

__all__ = ["reference_xy", "sample_xy"]


@law
def reference_xy(path, t):
    """(x, y) of eta_d, eta_d_dot and eta_d_ddot at ``t`` for a :class:`PathParams`:
    ``A sin(omega t)`` (sine) or ``c + R (cos, sin)(omega t)`` (circle)."""
    if path.kind == SINE:
        ax, ay, w = path.amplitude_x, path.amplitude_y, path.omega
        s, c = math.sin(w * t), math.cos(w * t)
        return ax * s, ay * s, ax * (w * c), ay * (w * c), ax * (-w * w * s), ay * (-w * w * s)
    R, w, cx, cy = path.radius, path.omega, path.center_x, path.center_y
    s, c = math.sin(w * t), math.cos(w * t)
    return (cx + R * c, cy + R * s, -R * w * s, R * w * c, -R * w * w * c, -R * w * w * s)


@law
def sample_xy(path, t, out):
    """Rows ``out[i, :2]`` = (x, y) of eta_d at each time ``t[i]`` (the recorded path)."""
    for i in range(t.shape[0]):
        x, y, _, _, _, _ = reference_xy(path, t[i])
        out[i, 0], out[i, 1] = x, y
