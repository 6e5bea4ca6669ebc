"""Reference paths eta_d(t) with analytic derivatives: (x, y) (the paper's Section 6)
and the depth z (earth frame, z up: a dive is z < 0).

- sine (the paper's): ``(x, y) = (A_x, A_y) sin(omega t)``, z = 0;
- circle: ``c + R (cos, sin)(omega t)``, z = 0;
- helix: the sine's (x, y) with ``z = -depth (1 - cos(omega_z t)) / 2``: it dives to
  ``-depth`` and climbs back every ``2 pi / omega_z`` seconds;
- lawnmower: a survey at ``speed`` along legs of ``leg_length`` in +x and -x, lanes
  ``spacing`` apart in +y joined by half circles of radius ``spacing / 2``; the legs
  alternate between z = 0 and z = -depth, the depth changing along each half circle
  as ``(1 - cos)`` of its angle (position and velocity continuous everywhere, the
  acceleration bounded, stepping only where a leg meets an arc).
"""

from __future__ import annotations

import math

from auv_mujoco.laws.jit import law
from auv_mujoco.laws.options import HELIX, LAWNMOWER, SINE

__all__ = ["lawnmower", "reference_xy", "reference_z", "sample_xy", "sample_xyz"]


@law
def lawnmower(path, t):
    """(x, y, z) of the lawnmower's eta_d, eta_d_dot and eta_d_ddot at ``t`` (9 floats,
    position, velocity, acceleration)."""
    U, L, r, D = path.speed, path.leg_length, 0.5 * path.spacing, path.depth
    arc = math.pi * r
    period = 2.0 * (L + arc)
    s = U * t
    k = math.floor(s / period)
    q = s - k * period
    y0 = 4.0 * r * k
    uu = U * U
    if q < L:  # out along +x at z = 0
        return q, y0, 0.0, U, 0.0, 0.0, 0.0, 0.0, 0.0
    if q < L + arc:  # turning left, diving
        f = (q - L) / r
        sf, cf = math.sin(f), math.cos(f)
        return (L + r * sf, y0 + r - r * cf, -0.5 * D * (1.0 - cf),
                U * cf, U * sf, -0.5 * D * U * sf / r,
                -uu * sf / r, uu * cf / r, -0.5 * D * uu * cf / (r * r))
    if q < 2.0 * L + arc:  # back along -x at z = -depth
        return L - (q - L - arc), y0 + 2.0 * r, -D, -U, 0.0, 0.0, 0.0, 0.0, 0.0
    f = (q - 2.0 * L - arc) / r  # turning right, climbing
    sf, cf = math.sin(f), math.cos(f)
    return (-r * sf, y0 + 3.0 * r - r * cf, -0.5 * D * (1.0 + cf),
            -U * cf, U * sf, 0.5 * D * U * sf / r,
            uu * sf / r, uu * cf / r, 0.5 * D * uu * cf / (r * r))


@law
def reference_xy(path, t):
    """(x, y) of eta_d, eta_d_dot and eta_d_ddot at ``t`` for a :class:`PathParams`."""
    if path.kind == SINE or path.kind == HELIX:
        ax, ay, w = path.amplitude_x, path.amplitude_y, path.omega
        s, c = math.sin(w * t), math.cos(w * t)
        return ax * s, ay * s, ax * (w * c), ay * (w * c), ax * (-w * w * s), ay * (-w * w * s)
    if path.kind == LAWNMOWER:
        x, y, _, vx, vy, _, ax, ay, _ = lawnmower(path, t)
        return x, y, vx, vy, ax, ay
    R, w, cx, cy = path.radius, path.omega, path.center_x, path.center_y
    s, c = math.sin(w * t), math.cos(w * t)
    return (cx + R * c, cy + R * s, -R * w * s, R * w * c, -R * w * w * c, -R * w * w * s)


@law
def reference_z(path, t):
    """z_d, z_d_dot and z_d_ddot at ``t`` (0 for the paths in the plane)."""
    if path.kind == HELIX:
        D, w = path.depth, path.omega_z
        s, c = math.sin(w * t), math.cos(w * t)
        return -0.5 * D * (1.0 - c), -0.5 * D * w * s, -0.5 * D * w * w * c
    if path.kind == LAWNMOWER:
        _, _, z, _, _, vz, _, _, az = lawnmower(path, t)
        return z, vz, az
    return 0.0, 0.0, 0.0


@law
def sample_xy(path, t, out):
    """Rows ``out[i, :2]`` = (x, y) of eta_d at each time ``t[i]`` (the recorded path)."""
    for i in range(t.shape[0]):
        x, y, _, _, _, _ = reference_xy(path, t[i])
        out[i, 0], out[i, 1] = x, y


@law
def sample_xyz(path, t, out):
    """Rows ``out[i, :3]`` = (x, y, z) of eta_d at each time ``t[i]``."""
    for i in range(t.shape[0]):
        x, y, _, _, _, _ = reference_xy(path, t[i])
        z, _, _ = reference_z(path, t[i])
        out[i, 0], out[i, 1], out[i, 2] = x, y, z
