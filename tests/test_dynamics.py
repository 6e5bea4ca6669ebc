"""Kinematics and dynamics invariants (Eqs. 1-7)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auv_mujoco import AUVParams, simulate
from auv_mujoco.dynamics import (
    C_matrix,
    D_matrix,
    R_matrix,
    body_acceleration,
    earth_acceleration_split,
    eta_dot,
    kinetic_energy,
)
from auv_mujoco.engines import rk4_step

P = AUVParams()
finite = st.floats(-5.0, 5.0, allow_nan=False)
vec3 = st.tuples(finite, finite, finite).map(np.array)


def test_table1_masses():
    assert (P.m_u, P.m_v, P.m_r) == (215.0, 265.0, 80.0)


@given(st.floats(-10.0, 10.0))
def test_rotation_is_orthonormal(psi):
    R = R_matrix(psi)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0)


@given(vec3)
def test_coriolis_does_no_work(nu):
    assert nu @ C_matrix(P, nu) @ nu == pytest.approx(0.0, abs=1e-9)


@given(vec3)
def test_damping_dissipates(nu):
    assert nu @ D_matrix(P, nu) @ nu >= 0.0


@given(vec3, vec3)
def test_body_acceleration_matches_matrix_form(nu, tau):
    expected = np.linalg.solve(P.M, -C_matrix(P, nu) @ nu - D_matrix(P, nu) @ nu + tau)
    np.testing.assert_allclose(body_acceleration(P, nu, tau), expected, rtol=1e-12, atol=1e-12)


def test_body_acceleration_hand_values():
    # nu = (1, 0, 0), tau = 0: surge drag 70 + 100 = 170 N over m_u = 215 kg
    np.testing.assert_allclose(body_acceleration(P, np.array([1.0, 0, 0]), np.zeros(3)),
                               [-170.0 / 215.0, 0.0, 0.0])
    # nu = (0, 0.5, 0), tau = (0, 10, 0): sway (10 - (100 + 200*0.5)*0.5) / 265
    np.testing.assert_allclose(body_acceleration(P, np.array([0, 0.5, 0]), np.array([0, 10.0, 0])),
                               [0.0, (10.0 - 100.0) / 265.0, 0.0])
    # nu = (1, 1, 1): Coriolis couples every axis
    nu = np.array([1.0, 1.0, 1.0])
    expected = [(265 - 170) / 215.0, (-215 - 300) / 265.0, ((215 - 265) - 150) / 80.0]
    np.testing.assert_allclose(body_acceleration(P, nu, np.zeros(3)), expected)


@given(st.floats(-3.0, 3.0), vec3, vec3)
def test_earth_split_equals_derivative_of_kinematics(psi, nu, tau):
    eta = np.array([0.0, 0.0, psi])
    a0, Q = earth_acceleration_split(P, eta, nu)
    nu_dot = body_acceleration(P, nu, tau)
    # d/dt (R nu) = R_dot nu + R nu_dot, R_dot = r dR/dpsi
    dR = np.array([[-np.sin(psi), -np.cos(psi), 0], [np.cos(psi), -np.sin(psi), 0], [0, 0, 0]])
    expected = nu[2] * dR @ nu + R_matrix(psi) @ nu_dot
    np.testing.assert_allclose(a0 + Q @ tau, expected, rtol=1e-10, atol=1e-10)


@settings(max_examples=20, deadline=None)
@given(vec3)
def test_kinetic_energy_non_increasing_unforced(nu0):
    x = np.concatenate([np.zeros(3), nu0])
    energy = [kinetic_energy(P, x[3:])]
    for _ in range(200):
        x = rk4_step(P, x, np.zeros(3), 0.01)
        energy.append(kinetic_energy(P, x[3:]))
    assert np.all(np.diff(energy) <= 1e-12)


def test_eta_dot_rotates_body_velocity():
    np.testing.assert_allclose(eta_dot(np.array([0, 0, np.pi / 2]), np.array([1.0, 0, 0.3])),
                               [0.0, 1.0, 0.3], atol=1e-15)


def test_constant_surge_force_reaches_damping_balance():
    X = 50.0
    # X = (70 + 100 u) u  ->  u* = (-70 + sqrt(70^2 + 400 X)) / 200
    u_star = (-70.0 + np.sqrt(70.0**2 + 4 * 100.0 * X)) / 200.0
    result = simulate(lambda t, eta, nu: np.array([X, 0.0, 0.0]), duration=30.0, dt=0.01,
                      noise_std=0.0)
    assert result.nu[-1, 0] == pytest.approx(u_star, rel=1e-6)
    np.testing.assert_allclose(result.nu[-1, 1:], 0.0, atol=1e-12)
    assert np.all(np.diff(result.nu[:, 0]) >= -1e-12)  # monotone approach from rest


# --- hand values and closed forms on both paths: numpy and the numba kernels ---------------
numba = pytest.importorskip("numba", reason="the compiled kernels need numba")
import kernel_api as K  # noqa: E402
from kernel_api import vehicle_array  # noqa: E402

PV = vehicle_array(P)
UNDAMPED = AUVParams(X_u=0.0, Y_v=0.0, N_r=0.0, X_uu=0.0, Y_vv=0.0, N_rr=0.0)


def _nu_dot_kernel(vehicle, nu, tau):
    return np.array(K.body_acceleration(vehicle, *nu, *tau))


def _nu_dot_numpy(params, nu, tau):
    return body_acceleration(params, np.asarray(nu, float), np.asarray(tau, float))


def test_vehicle_array_is_table1():
    np.testing.assert_array_equal(PV, [215.0, 265.0, 80.0, 70.0, 100.0, 50.0,
                                       100.0, 200.0, 100.0])


@pytest.mark.parametrize("path", ["numpy", "kernel"])
@pytest.mark.parametrize("nu, tau, expected", [
    # surge drag (70 + 100 |u|) u over m_u = 215; Coriolis m_v v r, -m_u u r, (m_u - m_v) u v
    ((1.0, 0.0, 0.0), (0.0, 0.0, 0.0), (-170.0 / 215.0, 0.0, 0.0)),
    ((-1.0, 0.0, 0.0), (0.0, 0.0, 0.0), (170.0 / 215.0, 0.0, 0.0)),
    ((0.0, 0.5, 0.0), (0.0, 10.0, 0.0), (0.0, (10.0 - 100.0) / 265.0, 0.0)),
    ((0.0, -0.5, 0.0), (0.0, 0.0, 0.0), (0.0, 100.0 / 265.0, 0.0)),
    ((0.0, 0.0, 2.0), (0.0, 0.0, 40.0), (0.0, 0.0, (40.0 - (50.0 + 200.0) * 2.0) / 80.0)),
    ((0.0, 0.0, -2.0), (0.0, 0.0, 0.0), (0.0, 0.0, 500.0 / 80.0)),
    ((1.0, 1.0, 1.0), (0.0, 0.0, 0.0),
     ((265 - 170) / 215.0, (-215 - 300) / 265.0, ((215 - 265) - 150) / 80.0)),
    ((0.5, -2.0, 0.3), (30.0, -20.0, 5.0),
     ((265 * -2.0 * 0.3 - (70 + 50) * 0.5 + 30) / 215.0,
      (-215 * 0.5 * 0.3 - (100 + 400) * -2.0 - 20) / 265.0,
      ((215 - 265) * 0.5 * -2.0 - (50 + 30) * 0.3 + 5) / 80.0)),
])
def test_body_acceleration_hand_values_both_paths(path, nu, tau, expected):
    got = _nu_dot_numpy(P, nu, tau) if path == "numpy" else _nu_dot_kernel(PV, nu, tau)
    np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-15)


def test_disturbance_adds_to_tau():
    nu, tau, E = np.array([0.3, -0.2, 0.1]), np.array([5.0, 6.0, 7.0]), np.array([1.0, -2, 3])
    np.testing.assert_allclose(body_acceleration(P, nu, tau, E),
                               body_acceleration(P, nu, tau + E), rtol=1e-15)
    np.testing.assert_allclose(body_acceleration(P, nu, tau, E) - body_acceleration(P, nu, tau),
                               E / [215.0, 265.0, 80.0], rtol=1e-12)


@pytest.mark.parametrize("path", ["numpy", "kernel"])
@pytest.mark.parametrize("nu", [(1.0, 0.5, -0.3), (-2.0, 1.5, 0.7), (0.2, -0.1, 3.0)])
def test_power_balance(path, nu):
    # d/dt (1/2 nu^T M nu) = nu^T tau - nu^T D nu: the Coriolis term does no work
    nu = np.array(nu)
    tau = np.array([12.0, -7.0, 3.0])
    M = np.array([215.0, 265.0, 80.0])
    for params in (P, UNDAMPED):
        if path == "numpy":
            nu_dot = _nu_dot_numpy(params, nu, tau)
        else:
            nu_dot = _nu_dot_kernel(vehicle_array(params), nu, tau)
        d = np.array([70.0, 100.0, 50.0]) + np.array([100.0, 200.0, 100.0]) * np.abs(nu)
        dissipated = nu @ (d * nu) if params is P else 0.0
        assert nu @ (M * nu_dot) == pytest.approx(nu @ tau - dissipated, rel=1e-12, abs=1e-12)


def test_matrices_hand_values():
    nu = np.array([0.5, -2.0, 0.3])
    np.testing.assert_allclose(C_matrix(P, nu), [[0, 0, 530.0], [0, 0, 107.5],
                                                 [-530.0, -107.5, 0]], rtol=1e-15)
    np.testing.assert_allclose(D_matrix(P, nu), np.diag([120.0, 500.0, 80.0]), rtol=1e-15)
    np.testing.assert_allclose(R_matrix(math.pi / 2), [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
                               atol=1e-16)
    assert kinetic_energy(P, nu) == pytest.approx(0.5 * (215 * 0.25 + 265 * 4 + 80 * 0.09))
    np.testing.assert_allclose(P.M, np.diag([215.0, 265.0, 80.0]))


def _a0_by_hand(psi, u, v, r):
    """d/dt (R(psi) nu) at tau = 0 for Table 1, written out."""
    nu_dot = ((265 * v * r - (70 + 100 * abs(u)) * u) / 215,
              (-215 * u * r - (100 + 200 * abs(v)) * v) / 265,
              ((215 - 265) * u * v - (50 + 100 * abs(r)) * r) / 80)
    c, s = math.cos(psi), math.sin(psi)
    return np.array([c * nu_dot[0] - s * nu_dot[1] - r * (s * u + c * v),
                     s * nu_dot[0] + c * nu_dot[1] + r * (c * u - s * v), nu_dot[2]])


@pytest.mark.parametrize("psi, nu", [(0.0, (1.0, 0.0, 0.0)), (math.pi / 2, (0.0, 1.0, 0.5)),
                                     (0.7, (0.4, -0.3, 0.2)), (-2.5, (-1.0, 0.8, -0.6))])
def test_earth_split_hand_values_both_paths(psi, nu):
    expected = _a0_by_hand(psi, *nu)
    a0, Q = earth_acceleration_split(P, np.array([3.0, -4.0, psi]), np.array(nu))
    np.testing.assert_allclose(a0, expected, rtol=1e-12, atol=1e-14)
    c, s = math.cos(psi), math.sin(psi)
    np.testing.assert_allclose(Q, [[c / 215, -s / 265, 0], [s / 215, c / 265, 0],
                                   [0, 0, 1 / 80]], rtol=1e-14, atol=1e-18)
    np.testing.assert_allclose(K.earth_a0(PV, psi, *nu), expected[:2], rtol=1e-12, atol=1e-14)


# RK4: a linear system has the closed form z_1 = z_0 + (h + h^2 A/2 + h^3 A^2/6 + h^4 A^3/24)
# (A z_0 + b) for one step. Surge only, no quadratic damping: x' = u, u' = (X - 70 u) / 215.
LINEAR = AUVParams(X_uu=0.0, Y_vv=0.0, N_rr=0.0)


def _rk4_kernel(params, x, force, h):
    # state and scratch are views of larger buffers: the kernel (compiled without bounds
    # checks) must not write past them
    guard = 123.0
    xb, kb, yb = np.full(8, guard), np.full((5, 6), guard), np.full(8, guard)
    xb[:6] = x
    K.rk4_step(vehicle_array(params), xb[:6], *force, h, kb[:4], yb[:6])
    assert np.all(xb[6:] == guard) and np.all(kb[4] == guard) and np.all(yb[6:] == guard)
    return xb[:6].copy()


def _rk4_numpy(params, x, force, h):
    return rk4_step(params, np.array(x, float), np.array(force, float), h)


@pytest.mark.parametrize("step", [_rk4_numpy, _rk4_kernel])
@pytest.mark.parametrize("h", [0.1, 0.7])
def test_rk4_one_step_closed_form_on_a_linear_system(step, h):
    X, a = 50.0, -70.0 / 215.0
    A = np.array([[0.0, 1.0], [0.0, a]])
    b = np.array([0.0, X / 215.0])
    z0 = np.array([0.3, 1.2])
    poly = h * np.eye(2) + h**2 / 2 * A + h**3 / 6 * A @ A + h**4 / 24 * A @ A @ A
    z1 = z0 + poly @ (A @ z0 + b)
    x1 = step(LINEAR, [z0[0], 0.0, 0.0, z0[1], 0.0, 0.0], (X, 0.0, 0.0), h)
    np.testing.assert_allclose(x1, [z1[0], 0.0, 0.0, z1[1], 0.0, 0.0], rtol=1e-14, atol=1e-15)
    # and differs from the exact flow by O(h^5) only
    exact_u = X / 70.0 + (z0[1] - X / 70.0) * math.exp(a * h)
    assert abs(x1[3] - exact_u) < 1e-3 * h**5


@pytest.mark.parametrize("step", [_rk4_numpy, _rk4_kernel])
def test_rk4_one_step_against_a_hand_written_rk4(step):
    # the full planar model (rotation, Coriolis, quadratic damping), a generic RK4 here
    def f(x):
        psi, u, v, r = x[2], x[3], x[4], x[5]
        c, s = math.cos(psi), math.sin(psi)
        nu_dot = ((265 * v * r - (70 + 100 * abs(u)) * u + 30.0) / 215,
                  (-215 * u * r - (100 + 200 * abs(v)) * v - 20.0) / 265,
                  ((215 - 265) * u * v - (50 + 100 * abs(r)) * r + 5.0) / 80)
        return np.array([c * u - s * v, s * u + c * v, r, *nu_dot])

    x0, h = np.array([1.0, -2.0, 0.7, 0.8, -0.4, 0.3]), 0.05
    k1 = f(x0)
    k2 = f(x0 + h / 2 * k1)
    k3 = f(x0 + h / 2 * k2)
    k4 = f(x0 + h * k3)
    expected = x0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(step(P, x0, (30.0, -20.0, 5.0), h), expected, rtol=1e-13,
                               atol=1e-15)


def test_rk4_is_fourth_order():
    # error of one step against a fine reference shrinks ~2^5 when h halves
    x0, force = np.array([0.0, 0.0, 0.4, 1.0, -0.5, 0.6]), np.array([40.0, 10.0, -3.0])

    def fine(h, n=64):
        x = x0.copy()
        for _ in range(n):
            x = rk4_step(P, x, force, h / n)
        return x

    errors = [np.max(np.abs(rk4_step(P, x0, force, h) - fine(h))) for h in (0.2, 0.1)]
    assert 20.0 < errors[0] / errors[1] < 45.0, errors


def test_wrap_angle_hand_values():
    from auv_mujoco.dynamics import wrap_angle

    np.testing.assert_allclose(wrap_angle([0.5, 3 * math.pi / 2, -3 * math.pi / 2, 7.0]),
                               [0.5, -math.pi / 2, math.pi / 2, 7.0 - 2 * math.pi], rtol=1e-14)
    assert wrap_angle(math.pi) == pytest.approx(-math.pi)
