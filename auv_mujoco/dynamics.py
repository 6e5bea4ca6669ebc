"""Planar AUV kinematics and dynamics (paper Eqs. 1-7; docs/readings.md).

Frames: ``eta = (x, y, psi)`` earth frame [m, m, rad]; ``nu = (u, v, r)`` body frame
[m/s, m/s, rad/s]; ``tau = (X, Y, N)`` body-frame force [N, N] and moment [N m].
All functions are pure and take numpy arrays of shape (3,).
"""

from __future__ import annotations

import numpy as np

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
    c, s = np.cos(eta[2]), np.sin(eta[2])
    u, v, r = nu
    return np.array([c * u - s * v, s * u + c * v, r])


def body_acceleration(params: AUVParams, nu: np.ndarray, tau: np.ndarray,
                      disturbance: np.ndarray | None = None) -> np.ndarray:
    """nu_dot = M^-1 (-C(nu) nu - D(nu) nu + tau + E) (Eq. 2), body frame."""
    u, v, r = nu
    m_u, m_v, m_r = params.m_u, params.m_v, params.m_r
    d = params.linear_damping + params.quadratic_damping * np.abs(nu)
    f = np.array([m_v * v * r, -m_u * u * r, (m_u - m_v) * u * v]) - d * nu + tau
    if disturbance is not None:
        f = f + disturbance
    return f / np.array([m_u, m_v, m_r])


def earth_acceleration_split(params: AUVParams, eta: np.ndarray,
                             nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact split eta_ddot = a0(eta, nu) + Q tau with Q = R(psi) M^-1 (Eqs. 5-7).

    Returns ``(a0, Q)``: ``a0 = R_dot nu + R M^-1 (-C nu - D nu)`` [m/s^2, m/s^2,
    rad/s^2] and the 3x3 input matrix ``Q``. (The paper's ``R_dot / R`` is R_dot R^T.)
    """
    R = R_matrix(eta[2])
    r = nu[2]
    R_dot = r * np.array([[-R[1, 0], -R[0, 0], 0.0], [R[0, 0], -R[1, 0], 0.0],
                          [0.0, 0.0, 0.0]])
    nu_dot0 = body_acceleration(params, nu, np.zeros(3))
    # Explicit products, not `@`: numpy's 3x3 matmul goes through BLAS, whose rounding
    # (FMA, order) varies by platform; auv_mujoco.compiled repeats these exactly.
    a0 = np.array([R_dot[i, 0] * nu[0] + R_dot[i, 1] * nu[1] + R_dot[i, 2] * nu[2]
                   + (R[i, 0] * nu_dot0[0] + R[i, 1] * nu_dot0[1] + R[i, 2] * nu_dot0[2])
                   for i in range(3)])
    Q = R / np.array([params.m_u, params.m_v, params.m_r])
    return a0, Q


def kinetic_energy(params: AUVParams, nu: np.ndarray) -> float:
    """T = 1/2 nu^T M nu [J]; non-increasing when tau = E = 0."""
    return 0.5 * float(nu @ (np.array([params.m_u, params.m_v, params.m_r]) * nu))


def wrap_angle(angle):
    """Wrap to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi
