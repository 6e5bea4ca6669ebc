"""Planar AUV kinematics and dynamics (paper Eqs. 1-7; docs/readings.md).

Frames: ``eta = (x, y, psi)`` earth frame [m, m, rad]; ``nu = (u, v, r)`` body frame
[m/s, m/s, rad/s]; ``tau = (X, Y, N)`` body-frame force [N, N] and moment [N m].
All functions are pure and take numpy arrays of shape (3,); the laws themselves are
:mod:`auv_mujoco.laws.planar` (the compiled loops inline the same functions).
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.laws import planar as law
from auv_mujoco.laws.records import vehicle
from auv_mujoco.params import AUVParams

__all__ = [
    "C_matrix",
    "D_matrix",
    "R_matrix",
    "body_acceleration",
    "earth_acceleration_split",
    "eta_dot",
    "kinetic_energy",
    "wrap_angle",
]


def R_matrix(psi: float) -> np.ndarray:
    """Rotation body -> earth about z (Eq. 3)."""
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def C_matrix(params: AUVParams, nu: np.ndarray) -> np.ndarray:
    """Coriolis and centripetal matrix C(nu) (Eq. 4; the paper mislabels it R)."""
    u, v, _ = nu
    mu_u, mv_v = params.m_u * u, params.m_v * v
    return np.array([[0.0, 0.0, -mv_v], [0.0, 0.0, mu_u], [mv_v, -mu_u, 0.0]])


def D_matrix(params: AUVParams, nu: np.ndarray) -> np.ndarray:
    """Hydrodynamic damping D(nu) = diag(d_u, d_v, d_r), linear plus quadratic."""
    return np.diag(params.linear_damping + params.quadratic_damping * np.abs(nu))


def eta_dot(eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """Kinematics eta_dot = R(psi) nu (Eq. 1), earth frame."""
    return np.array(law.kinematics(float(eta[2]), *map(float, nu)))


def body_acceleration(params: AUVParams, nu: np.ndarray, tau: np.ndarray,
                      disturbance: np.ndarray | None = None) -> np.ndarray:
    """nu_dot = M^-1 (-C(nu) nu - D(nu) nu + tau + E) (Eq. 2), body frame."""
    f = np.asarray(tau, float) if disturbance is None else np.asarray(tau, float) + disturbance
    return np.array(law.body_acceleration(vehicle(params), *map(float, nu), *map(float, f)))


def earth_acceleration_split(params: AUVParams, eta: np.ndarray,
                             nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact split eta_ddot = a0(eta, nu) + Q tau with Q = R(psi) M^-1 (Eqs. 5-7).

    Returns ``(a0, Q)``: ``a0 = R_dot nu + R M^-1 (-C nu - D nu)`` [m/s^2, m/s^2,
    rad/s^2] and the 3x3 input matrix ``Q``. (The paper's ``R_dot / R`` is R_dot R^T.)
    """
    p, (u, v, r) = vehicle(params), map(float, nu)
    a0_x, a0_y = law.earth_a0(p, float(eta[2]), u, v, r)
    a0 = np.array([a0_x, a0_y, law.body_acceleration(p, u, v, r, 0.0, 0.0, 0.0)[2]])
    Q = R_matrix(eta[2]) / np.array([params.m_u, params.m_v, params.m_r])
    return a0, Q


def kinetic_energy(params: AUVParams, nu: np.ndarray) -> float:
    """T = 1/2 nu^T M nu [J]; non-increasing when tau = E = 0."""
    return 0.5 * float(nu @ (np.array([params.m_u, params.m_v, params.m_r]) * nu))


def wrap_angle(angle):
    """Wrap to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi
