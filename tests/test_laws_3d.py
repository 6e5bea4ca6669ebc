"""The paper's laws on four axes of the free vehicle (x, y, z and the yaw mode) tracking
a reference in depth: the 6-DOF equivalent-control force and the whole law's first step
by hand (sway's gains in heave, the GL weight, the discrete equivalent control), and the
hybrid tracking the helix in still water on both engines, which agree."""

import math

import numpy as np
import pytest

from auv_mujoco import AUVParams, simulate
from auv_mujoco.controllers import ControllerGains, make_controller
from auv_mujoco.controllers.six_dof import FourAxis, SixDof, on_vehicle
from auv_mujoco.laws import free as free_law
from auv_mujoco.laws.control import free_sliding_force
from auv_mujoco.laws.records import free_vehicle
from auv_mujoco.reference import make_reference
from auv_mujoco.vehicles import FREE

P = free_vehicle(AUVParams())  # m_u = 215, m_v = m_w = 265 kg
LEVEL = free_law.rotation(1.0, 0.0, 0.0, 0.0)
GAINS = ControllerGains(K_s=(700.0, 900.0), K1=(300.0, 350.0), K2=(450.0, 550.0),
                        K3=(15.0, 25.0))


def _law(name, reference="helix", gains=GAINS):
    return on_vehicle(make_controller(name, AUVParams(), gains, make_reference(reference),
                                      1e-3), FREE)


def test_the_equivalent_force_by_hand():
    """At rest and level: M_1 A + F. Surging at u = 0.5 and turning at r = 0.2: the
    damping and the Coriolis terms of the 6-DOF model, by hand."""
    f = free_sliding_force(P, LEVEL, 0, 0, 0, 0, 0, 0, 1.0, 2.0, 3.0, 10.0, 20.0, 30.0)
    assert f == pytest.approx((215 + 10, 530 + 20, 795 + 30), rel=1e-15)
    f = free_sliding_force(P, LEVEL, 0.5, 0, 0, 0, 0, 0.2, 1.0, 2.0, 3.0, 10.0, 20.0, 30.0)
    # X = 215 a_x + (70 + 100 |u|) u + F_x; Y = 265 (a_y - r u) + (m + a_u) r u + F_y
    assert f == pytest.approx((215 + 60 + 10, 265 * (2 - 0.1) + 215 * 0.1 + 20, 795 + 30),
                              rel=1e-14)
    yawed = free_law.rotation(*free_law.quaternion(0.0, 0.0, math.pi / 2))
    f = free_sliding_force(P, yawed, 0, 0, 0, 0, 0, 0, 1.0, 2.0, 3.0, 10.0, 20.0, 30.0)
    assert f == pytest.approx((215 * 2 + 20, -265 * 1 - 10, 795 + 30), rel=1e-14)


def test_the_first_step_of_the_hybrid_by_hand():
    """n = 0 on the helix, level, moving with the reference in (x, y), 0.3 m above it:
    only heave has an error. RL surface, discrete equivalent control (docs/readings.md):
    D^mu e_0 = h^-mu e_0, the pending sum of sample 1 is w_1 e_0 = -mu e_0."""
    h, alpha, mu = 1e-3, 10.0, 1.5
    ctrl = _law("hybrid")
    assert isinstance(ctrl, FourAxis)
    eta = np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.0])
    nu = np.array([0.08, 0.1, 0.0, 0.0, 0.0, 0.0])
    tau = ctrl(0.0, eta, nu)
    ah = alpha * h ** -mu
    den = h + ah * h * h
    ez = -0.3
    sz = ah * ez
    zd, vzd = -(1 - math.cos(0.05 * h)), -0.05 * math.sin(0.05 * h)
    az = (vzd + ah * ((zd - 0.3) - mu * ez) - sz) / den
    fz = -900.0 + 350.0 * ez + 25.0 * -math.sqrt(0.3)  # sway's K_s, K1, K3
    ax = (0.08 * math.cos(0.01 * h) - 0.08 + ah * (8 * math.sin(0.01 * h) - h * 0.08)) / den
    ay = (0.1 * math.cos(0.01 * h) - 0.1 + ah * (10 * math.sin(0.01 * h) - h * 0.1)) / den
    expected = (215 * ax + (70 + 100 * 0.08) * 0.08, 265 * ay + (100 + 200 * 0.1) * 0.1,
                265 * az + fz, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(tau, expected, rtol=1e-9, atol=1e-9)


def test_the_pd_on_three_axes_by_hand():
    """PD: R^T u_h, u_h = K1 e + K2 e_dot + K3 sign(e)|e|^(1/2) per earth axis, heave with
    sway's gains; yawed by 90 degrees so that R^T mixes x and y; roll and pitch by the
    attitude regulator."""
    ctrl = _law("pd")
    eta = np.array([1.0, -1.0, 0.5, 0.0, 0.0, math.pi / 2])
    nu = np.zeros(6)
    tau = ctrl(0.0, eta, nu)
    ux = 300 * -1 + 450 * 0.08 - 15
    uy = 350 * 1 + 550 * 0.1 + 25
    uz = 350 * -0.5 - 25 * math.sqrt(0.5)
    np.testing.assert_allclose(tau, (uy, -ux, uz, 0.0, 0.0, 0.0), rtol=1e-12, atol=1e-9)
    tilted = ctrl(0.0, np.array([0.0, 0.0, 0.0, 0.1, -0.2, 0.0]),
                  np.array([0, 0, 0, 0.3, 0.4, 0.0]))
    g = GAINS
    assert tilted[3:5] == pytest.approx((-g.roll_kp * 0.1 - g.roll_kd * 0.3,
                                         g.pitch_kp * 0.2 - g.pitch_kd * 0.4))


def test_a_reference_in_the_plane_keeps_the_planar_law():
    assert type(_law("hybrid", "paper")) is SixDof
    assert type(_law("fsmc", "lawnmower")) is FourAxis


@pytest.mark.parametrize("controller", ["hybrid", "fsmc"])
def test_the_laws_track_the_helix_on_both_engines(controller):
    """2 s from rest at the start of the helix: the engines agree (the same law, the same
    RK4); the hybrid's 3-D position error's RMS over [1, 2] s is under 5 mm on both
    (the FSMC alone drifts, 6 to 17 mm over the same window)."""
    kw = {"duration": 2.0, "vehicle": "free", "reference": "helix"}
    runs = {e: simulate(controller, e, **kw) for e in ("analytic", "mujoco")}
    ref = make_reference("helix").sample_xyz(runs["analytic"].t)
    window = runs["analytic"].t >= 1.0
    for r in runs.values():
        e = ref - r.eta[:, :3]
        rms = math.sqrt(np.mean(np.sum(e[window] ** 2, axis=1)))
        assert rms <= (5e-3 if controller == "hybrid" else 3e-2)
        assert not r.metadata["compiled"]
    tol = 1e-9 if controller == "hybrid" else 1e-6  # sign switching amplifies rounding
    assert np.abs(runs["mujoco"].eta - runs["analytic"].eta).max() <= tol
    assert np.abs(runs["analytic"].tau[:, 2]).max() > 10.0  # heave is commanded


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["analytic", "mujoco"])
def test_the_hybrid_tracks_the_helix_after_its_transient(engine):
    """30 s: RMS of the 3-D position error over t >= 5 s under 5 mm (measured 0.1 mm)."""
    r = simulate("hybrid", engine, duration=30.0, vehicle="free", reference="helix")
    e = make_reference("helix").sample_xyz(r.t) - r.eta[:, :3]
    assert math.sqrt(np.mean(np.sum(e[r.t >= 5.0] ** 2, axis=1))) <= 5e-3
    assert r.eta[:, 2].min() < -0.5  # it did dive
