"""The current's added-mass and Coriolis terms by Galilean invariance: in a constant,
uniform current the free vehicle moves relative to the water exactly as in still water
(the same body forces, the same start relative to the water), shifted by V_c t; at the
law's level (any state, any current) and over whole runs on both engines."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auv_mujoco import AUVParams, simulate
from auv_mujoco.laws import free as free_law
from auv_mujoco.laws.records import free_vehicle
from auv_mujoco.studies.comparison import OpenLoop6

P = free_vehicle(AUVParams(), (0.05, 0.02, -0.1))
SPEED, DIRECTION = 0.4, 0.7
V_C = np.array([SPEED * math.cos(DIRECTION), SPEED * math.sin(DIRECTION), 0.0])
ETA0 = (0.0, 0.0, 0.0, 0.25, -0.15, 0.4)  # tilted: the attitude turns the current
NU0 = (0.6, -0.2, 0.1, 0.5, -0.3, 0.35)  # relative to the water; every rate nonzero


def _rates(y, f, c_x, c_y):
    out = np.empty(12)
    free_law.derivative(P, y, f, c_x, c_y, out)
    return out


finite = st.floats(-1.0, 1.0)
angles = st.floats(-1.2, 1.2)


@settings(max_examples=60, deadline=None)
@given(st.tuples(angles, angles, st.floats(-3.0, 3.0)), st.tuples(*[finite] * 6),
       st.floats(0.0, 2.0), st.floats(-math.pi, math.pi), st.tuples(*[finite] * 6))
def test_the_law_moves_with_the_water(attitude, nu_r, speed, direction, tau):
    """At any attitude, relative velocity and force, adding a uniform current V_c to the
    earth velocity adds V_c to the position rate and nothing to any acceleration."""
    q = free_law.quaternion(*attitude)
    R = free_law.rotation(*q)
    c_x, c_y = speed * math.cos(direction), speed * math.sin(direction)
    still = np.array([0.0, 0.0, 0.0, *q, *free_law.to_earth(R, *nu_r[:3]), *nu_r[3:]])
    moving = still.copy()
    moving[7] += c_x
    moving[8] += c_y
    f = np.array(tau) * (100.0, 100.0, 100.0, 10.0, 10.0, 10.0)
    a, b = _rates(still, f, 0.0, 0.0), _rates(moving, f, c_x, c_y)
    scale = 1.0 + np.abs(a)
    np.testing.assert_allclose((b[6:] - a[6:]) / scale[6:], 0.0, atol=1e-13)
    np.testing.assert_allclose(b[:3] - a[:3], (c_x, c_y, 0.0), atol=1e-15)
    np.testing.assert_array_equal(b[3:6], a[3:6])


def _body(eta, vector):
    """``vector`` (earth frame, per row) in the body frame of each row's attitude."""
    out = np.empty((eta.shape[0], 3))
    for i, row in enumerate(eta):
        out[i] = free_law.to_body(free_law.rotation(*free_law.quaternion(*row[3:])), *vector)
    return out


@pytest.mark.parametrize("engine", ["analytic", "mujoco"])
def test_a_run_in_a_current_is_the_still_run_carried_by_the_water(engine):
    """2 s of all six forces varying on a tilted, turning vehicle: position minus V_c t,
    the attitude and the velocity relative to the water are the still-water run's (to
    rounding, measured 3e-15: both engines integrate both runs with the same RK4
    stages, so the step error cancels)."""
    tol = 1e-12
    R0 = free_law.rotation(*free_law.quaternion(*ETA0[3:]))
    nu0 = np.array(NU0)
    nu0[:3] += free_law.to_body(R0, *V_C)  # the same start relative to the water
    kw = {"duration": 2.0, "vehicle": "free", "eta0": ETA0, "thrust_offset": (0.05, 0.02, -0.1)}
    still = simulate(OpenLoop6(), engine, nu0=NU0, **kw)
    moving = simulate(OpenLoop6(), engine, nu0=tuple(nu0),
                      current={"speed": SPEED, "direction": DIRECTION}, **kw)
    t = moving.t[:, None]
    np.testing.assert_allclose(moving.eta[:, :3] - V_C * t, still.eta[:, :3], rtol=0, atol=tol)
    np.testing.assert_allclose(moving.eta[:, 3:], still.eta[:, 3:], rtol=0, atol=tol)
    relative = moving.nu.copy()
    relative[:, :3] -= _body(moving.eta, V_C)
    np.testing.assert_allclose(relative, still.nu, rtol=0, atol=tol)
    # the run did turn the current in the body frame and drift with it
    assert np.ptp(_body(moving.eta, V_C), axis=0).max() > 0.05
    assert np.abs(moving.eta[-1, :2] - still.eta[-1, :2]).min() > 0.3
