"""The PID baseline with acceleration feed-forward (Fossen's standard form) on the free
vehicle's x, y and z: its first two steps by hand (the feed-forward, the damping of the
model, the backward-rectangle integral), and refused where it has no axes to act on."""

import math

import numpy as np
import pytest

from auv_mujoco import AUVParams, simulate
from auv_mujoco.controllers import ControllerGains, make_controller
from auv_mujoco.controllers.six_dof import FourAxis, on_vehicle
from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import make_reference
from auv_mujoco.vehicles import FREE

GAINS = ControllerGains(pid_kp=(100.0, 200.0, 300.0), pid_ki=(10.0, 20.0, 30.0),
                        pid_kd=(40.0, 50.0, 60.0))


def test_the_first_two_steps_by_hand():
    """Level, moving with the helix in (x, y) and 0.3 m above it at rest in heave, then
    the same state a step later: X and Y are the model's damping (the errors are 0,
    the reference's acceleration 0 at t = 0), Z = m_w a_z,d + Kp e_z + Ki I_z with
    I_0 = h e_0 and I_1 = h (e_0 + e_1)."""
    h = 1e-3
    ctrl = on_vehicle(make_controller("pid", AUVParams(), GAINS, make_reference("helix"), h),
                      FREE)
    assert isinstance(ctrl, FourAxis)
    eta = np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.0])
    nu = np.array([0.08, 0.1, 0.0, 0.0, 0.0, 0.0])
    tau = ctrl(0.0, eta, nu)
    e0 = -0.3
    damping = ((70 + 100 * 0.08) * 0.08, (100 + 200 * 0.1) * 0.1)  # -f_1, Table 1
    az0 = -1.0 * 0.05 ** 2  # z_d'' = -(depth / 2) omega_z^2 cos(omega_z t)
    np.testing.assert_allclose(tau, (*damping, 265 * az0 + 300 * e0 + 30 * h * e0, 0, 0, 0),
                               rtol=1e-12, atol=1e-12)
    tau = ctrl(h, eta, nu)
    zd, vzd = -(1 - math.cos(0.05 * h)), -0.05 * math.sin(0.05 * h)
    azd = -0.05 ** 2 * math.cos(0.05 * h)
    ex, ey = 8 * math.sin(0.01 * h), 10 * math.sin(0.01 * h)
    edx, edy = 0.08 * math.cos(0.01 * h) - 0.08, 0.1 * math.cos(0.01 * h) - 0.1
    axd, ayd = -8e-4 * math.sin(0.01 * h), -10e-4 * math.sin(0.01 * h)
    e1 = zd - 0.3
    expected = (215 * axd + damping[0] + 100 * ex + 10 * h * ex + 40 * edx,
                265 * ayd + damping[1] + 200 * ey + 20 * h * ey + 50 * edy,
                265 * azd + 300 * e1 + 30 * h * (e0 + e1) + 60 * vzd, 0, 0, 0)
    np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("kw", [{}, {"vehicle": "free"}, {"vehicle": "free",
                                                          "reference": "circle"}])
def test_pid_without_four_axes_is_refused(kw):
    with pytest.raises(ConfigError) as err:
        simulate("pid", duration=0.01, **kw)
    assert str(err.value) == (
        "controller='pid' is invalid: expected a law of the paper ('fsmc', 'hybrid', "
        "'pd'): the pid baseline acts on the free vehicle (vehicle='free' or dof=6) "
        "tracking a reference in depth ('helix' or 'lawnmower')")


def test_pid_gains_are_its_own():
    """The pid's gains are refused on the paper's laws (they would act on nothing), and
    a negative one names its axis."""
    with pytest.raises(ConfigError, match=r"^pid_ki=.* read by the 'pid' controller"):
        simulate("hybrid", duration=0.01, vehicle="free", reference="helix",
                 gains=ControllerGains(pid_ki=(1.0, 1.0, 1.0)))
    with pytest.raises(ConfigError) as err:
        ControllerGains(pid_kd=(1.0, -1.0, 1.0))
    assert str(err.value) == "ControllerGains.pid_kd[1]=-1.0 is invalid: expected >= 0"


@pytest.mark.slow
def test_pid_tracks_the_helix():
    """20 s from rest: RMS of the 3-D error over t >= 5 s under 0.1 mm (measured 0.017 mm;
    the hybrid 0.124 mm)."""
    r = simulate("pid", duration=20.0, vehicle="free", reference="helix")
    e = make_reference("helix").sample_xyz(r.t) - r.eta[:, :3]
    assert math.sqrt(np.mean(np.sum(e[r.t >= 5.0] ** 2, axis=1))) <= 1e-4
