"""The control laws against hand-computed values and an independent oracle, on both paths.

Numpy path: the controller classes of ``auv_mujoco.controllers``; compiled path: the numba
kernels of ``auv_mujoco.compiled.kernels`` called directly, or the compiled closed loop
(``simulate(..., compiled=True)``) where a kernel needs the loop's state.

The closed-loop check recomputes every recorded tau_n from the recorded state alone with
a separate implementation of the laws written here (direct Grünwald–Letnikov sums, the
discrete equivalent control found by solving ``s_(n+1) = s_n`` numerically, Table 1
written out by hand), so it pins the laws rather than the agreement of the two paths.
"""

import math

import numpy as np
import pytest

from auv_mujoco import AUVParams, simulate
from auv_mujoco.controllers import (
    Controller,
    ControllerGains,
    FSMCController,
    HybridController,
    PDController,
)
from auv_mujoco.controllers.sliding import _sat, _sign
from auv_mujoco.reference import CircleReference, SineReference

numba = pytest.importorskip("numba", reason="the compiled kernels need numba")
import kernel_api as K  # noqa: E402

P = AUVParams()  # Table 1: m_u = 215, m_v = 265, m_r = 80 (kg, kg, kg m^2)
REF = SineReference()  # x_d = 8 sin(0.01 t), y_d = 10 sin(0.01 t)
SINE_RP = np.array([8.0, 10.0, 0.01])


def _gains_vector(**values):
    """The kernels' float gains array with the named entries set (``K.G_<NAME>``)."""
    G = np.zeros(K.GAINS_SIZE)
    for name, value in values.items():
        G[getattr(K, "G_" + name)] = value
    return G


def _options(**values):
    opts = np.zeros(K.OPTIONS_SIZE, dtype=np.int64)
    for name, value in values.items():
        opts[getattr(K, "O_" + name)] = value
    return opts


# --- Eq. 23: u_h = K1 e + K2 e_dot + K3 sign(e) |e|^(1/2) ---------------------------------
HYB = ControllerGains(K1=(400.0, 300.0), K2=(500.0, 600.0), K3=(20.0, 30.0))
G_HYB = _gains_vector(K1_X=400.0, K1_Y=300.0, K2_X=500.0, K2_Y=600.0, K3_X=20.0, K3_Y=30.0)


def _hybrid_numpy(e, e_dot):
    ctrl = PDController(P, HYB, REF, 1e-3)
    return ctrl.hybrid_force(np.array(e, float), np.array(e_dot, float))


def _hybrid_kernel(e, e_dot):
    return np.array(K.hybrid_force(G_HYB, e[0], e[1], e_dot[0], e_dot[1]))


@pytest.mark.parametrize("hybrid_force", [_hybrid_numpy, _hybrid_kernel])
def test_hybrid_term_hand_values(hybrid_force):
    # x: 400 (-4) + 500 (0.5) + 20 sign(-4) sqrt(4) = -1600 + 250 - 40 = -1390
    # y: 300 (9) + 600 (-1) + 30 sign(9) sqrt(9) = 2700 - 600 + 90 = 2190
    np.testing.assert_allclose(hybrid_force((-4.0, 9.0), (0.5, -1.0)), [-1390.0, 2190.0],
                               rtol=1e-15)
    # the root term alone: e = -4 gives -2 K3, e = +4 gives +2 K3 (a signed square root)
    np.testing.assert_allclose(hybrid_force((-4.0, 4.0), (0.0, 0.0)) - [400 * -4.0, 300 * 4.0],
                               [-2.0 * 20.0, 2.0 * 30.0], rtol=1e-15)
    np.testing.assert_allclose(hybrid_force((-0.25, 0.25), (0.0, 0.0)),
                               [-100.0 - 10.0, 75.0 + 15.0], rtol=1e-15)
    # e = 0: no root term, only K2 e_dot
    np.testing.assert_array_equal(hybrid_force((0.0, 0.0), (2.0, -3.0)), [1000.0, -1800.0])


@pytest.mark.parametrize("hybrid_force", [_hybrid_numpy, _hybrid_kernel])
def test_hybrid_term_is_odd(hybrid_force):
    e, e_dot = np.array([0.7, -1.3]), np.array([-0.2, 0.4])
    np.testing.assert_allclose(hybrid_force(-e, -e_dot), -hybrid_force(e, e_dot), rtol=1e-15)


def test_kernel_sign():
    assert (K._sign(-2.0), K._sign(0.0), K._sign(3.0)) == (-1.0, 0.0, 1.0)
    assert (K._sign(-1e-300), K._sign(1e-300)) == (-1.0, 1.0)
    assert math.isnan(K._sign(math.nan))


# --- switching: K_s sign(s) or K_s sat(s / phi) --------------------------------------------
def test_numpy_switching_functions():
    s = np.array([0.2, -3.0, 0.5, -0.5, 0.0])
    np.testing.assert_array_equal(_sign(s, 0.5), [1.0, -1.0, 1.0, -1.0, 0.0])
    np.testing.assert_allclose(_sat(s, 0.5), [0.4, -1.0, 1.0, -1.0, 0.0], rtol=1e-15)
    np.testing.assert_allclose(_sat(np.array([0.9, -0.1]), 2.0), [0.45, -0.05], rtol=1e-15)


@pytest.mark.parametrize("s, expected_sign, expected_sat", [
    ((0.2, -3.0), (1000.0, -2000.0), (400.0, -2000.0)),   # inside / outside the layer
    ((0.5, -0.5), (1000.0, -2000.0), (1000.0, -2000.0)),  # on its edge: |s / phi| = 1
    ((-0.1, 0.45), (-1000.0, 2000.0), (-200.0, 1800.0)),
    ((0.0, 0.0), (0.0, 0.0), (0.0, 0.0)),
])
def test_kernel_switching_force(s, expected_sign, expected_sat):
    G = _gains_vector(KS_X=1000.0, KS_Y=2000.0, PHI=0.5)
    sign = K.switching_force(G, _options(SWITCH=K.SWITCH_SIGN), *s)
    sat = K.switching_force(G, _options(SWITCH=K.SWITCH_SAT), *s)
    np.testing.assert_allclose(sign, expected_sign, rtol=1e-15)
    np.testing.assert_allclose(sat, expected_sat, rtol=1e-15)


def test_kernel_clip():
    assert (K._clip(3.0, 2.0), K._clip(-3.0, 2.0), K._clip(1.5, 2.0)) == (2.0, -2.0, 1.5)
    assert (K._clip(2.0, 2.0), K._clip(-2.0, 2.0)) == (2.0, -2.0)


# --- yaw hold and saturation (Controller.__call__ / kernels.yaw_and_limits) ----------------
class _Fixed(Controller):
    """A law returning a fixed tau, to exercise what ``Controller.__call__`` adds."""

    def control(self, t, eta, nu):
        return np.array([700.0, -900.0, 123.0])


@pytest.mark.parametrize("psi, r, expected", [
    (0.3, 0.2, -50.0 * 0.3 - 40.0 * 0.2),                  # -15 - 8 = -23
    (1.5 * math.pi, 0.0, 50.0 * math.pi / 2),               # wraps to -pi/2
    (-1.5 * math.pi, 0.1, -50.0 * math.pi / 2 - 4.0),       # wraps to +pi/2
    (2 * math.pi + 0.1, -0.5, -50.0 * 0.1 + 20.0),          # wraps to 0.1
])
def test_yaw_hold_is_pd_toward_zero_heading(psi, r, expected):
    gains = ControllerGains(yaw="hold", yaw_kp=50.0, yaw_kd=40.0)
    ctrl = _Fixed(P, gains, REF, 1e-3)
    eta, nu = np.array([0.0, 0.0, psi]), np.array([0.0, 0.0, r])
    assert ctrl.yaw_moment(eta, nu) == pytest.approx(expected, rel=1e-12)
    assert ctrl(0.0, eta, nu)[2] == pytest.approx(expected, rel=1e-12)
    G = _gains_vector(YAW_KP=50.0, YAW_KD=40.0)
    x = np.array([0.0, 0.0, psi, 0.0, 0.0, r])
    tX, tY, tN = K.yaw_and_limits(G, _options(YAW=K.YAW_HOLD), x, 700.0, -900.0)
    assert (tX, tY) == (700.0, -900.0)
    assert tN == pytest.approx(expected, rel=1e-12)
    # yaw "free": tau_N = 0 whatever the law returned
    assert _Fixed(P, ControllerGains(), REF, 1e-3)(0.0, eta, nu)[2] == 0.0
    assert K.yaw_and_limits(G, _options(YAW=K.YAW_FREE), x, 1.0, 2.0) == (1.0, 2.0, 0.0)


def test_saturation_clips_each_axis():
    gains = ControllerGains(yaw="hold", yaw_kp=50.0, yaw_kd=40.0, saturation=(500, 950, 10))
    eta, nu = np.array([0.0, 0.0, 0.3]), np.array([0.0, 0.0, 0.2])  # tau_N = -23
    np.testing.assert_array_equal(_Fixed(P, gains, REF, 1e-3)(0.0, eta, nu),
                                  [500.0, -900.0, -10.0])
    G = _gains_vector(YAW_KP=50.0, YAW_KD=40.0, SAT_X=500.0, SAT_Y=950.0, SAT_N=10.0)
    x = np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.2])
    out = K.yaw_and_limits(G, _options(YAW=K.YAW_HOLD, SATURATE=1), x, 700.0, -900.0)
    assert out == (500.0, -900.0, -10.0)
    out = K.yaw_and_limits(G, _options(YAW=K.YAW_HOLD, SATURATE=1), x, -700.0, 990.0)
    assert out == (-500.0, 950.0, -10.0)
    # no saturation: unchanged
    out = K.yaw_and_limits(G, _options(YAW=K.YAW_HOLD), x, -700.0, 990.0)
    assert out[:2] == (-700.0, 990.0)


def test_to_body_rotates_by_minus_psi():
    np.testing.assert_allclose(Controller.to_body(math.pi / 2, np.array([1.0, 0.0])),
                               [0.0, -1.0], atol=1e-16)
    np.testing.assert_allclose(Controller.to_body(math.pi / 6, np.array([2.0, 1.0])),
                               [math.sqrt(3) + 0.5, -1.0 + math.sqrt(3) / 2], rtol=1e-14)


# --- PD (the hybrid term alone, in the body frame) -----------------------------------------
def test_pd_hand_values_both_paths():
    # t = 0: eta_d = 0, eta_d_dot = (0.08, 0.1). psi = pi/2, nu = (0.5, 0.2, 0.1) gives
    # earth velocity (-0.2, 0.5); e = (-1, 2), e_dot = (0.28, -0.4).
    # u_h = (-400 + 140 - 20, 800 - 200 + 20 sqrt 2) = (-280, 600 + 20 sqrt 2);
    # body frame at psi = pi/2: (u_h_y, -u_h_x).
    expected = [600.0 + 20.0 * math.sqrt(2.0), 280.0]
    eta, nu = np.array([1.0, -2.0, math.pi / 2]), np.array([0.5, 0.2, 0.1])
    tau = PDController(P, ControllerGains(), REF, 1e-3)(0.0, eta, nu)
    np.testing.assert_allclose(tau, expected + [0.0], rtol=1e-12, atol=1e-12)
    G = _gains_vector(K1_X=400.0, K1_Y=400.0, K2_X=500.0, K2_Y=500.0, K3_X=20.0, K3_Y=20.0)
    x = np.concatenate([eta, nu])
    np.testing.assert_allclose(K.pd_tau(0.0, x, G, _options(REF=K.REF_SINE), SINE_RP),
                               expected, rtol=1e-12, atol=1e-12)


# --- FSMC and hybrid at the first step, by hand --------------------------------------------
# h = 0.01, mu = 1.5, alpha = 10: h^-mu = 1000. eta0 = (1, -2, 0), nu0 = 0, so a0 = 0,
# e_0 = (-1, 2), e_dot_0 = eta_d_dot(0) = (0.08, 0.1) and (Eq. 11)
#   s_0 = e_dot_0 + alpha h^-mu e_0 = (0.08 - 10000, 0.1 + 20000).
# Discrete equivalent control: s_1 = s_0 with the one-step prediction p_1 = p_0 + h v_0 +
# h^2 A, v_1 = v_0 + h A and D_1 = h^-mu (e_1 + w_1 e_0), w_1 = -mu:
#   s_1 = v_d(h) - h A + 1e4 (p_d(h) - p_0 - 1e-4 A - 1.5 e_0) = s_0
#   =>  A = (v_d(h) + 1e4 (p_d(h) + 0.5 p_0) - s_0) / 1.01   (e_0 = -p_0)
# x: (0.08 + 1e4 (8e-4 + 0.5) + 9999.92) / 1.01 = 15008 / 1.01;
# y: (0.1 + 1e4 (1e-3 - 1) - 20000.1) / 1.01 = -29990 / 1.01 (to ~1e-12 relative).
# tau_xy = diag(215, 265) A + K_s sign(s_0), K_s = 1000 (psi = 0: body = earth).
FIRST = dict(dt=0.01, eta0=(1.0, -2.0, 0.0))
TAU_FSMC_0 = np.array([215.0 * 15008.0 / 1.01 - 1000.0, 265.0 * -29990.0 / 1.01 + 1000.0, 0.0])
# the hybrid adds u_h(e_0, e_dot_0) = (-400 + 40 - 20, 800 + 50 + 20 sqrt 2)
TAU_HYBRID_0 = TAU_FSMC_0 + [-380.0, 850.0 + 20.0 * math.sqrt(2.0), 0.0]


@pytest.mark.parametrize("cls, expected", [(FSMCController, TAU_FSMC_0),
                                           (HybridController, TAU_HYBRID_0)])
def test_first_step_hand_values_numpy(cls, expected):
    ctrl = cls(P, ControllerGains(), REF, 0.01)
    tau = ctrl(0.0, np.array([1.0, -2.0, 0.0]), np.zeros(3))
    np.testing.assert_allclose(tau, expected, rtol=1e-11)
    np.testing.assert_allclose(ctrl.last_surface, [0.08 - 10000.0, 0.1 + 20000.0], rtol=1e-14)


@pytest.mark.parametrize("name, expected", [("fsmc", TAU_FSMC_0), ("hybrid", TAU_HYBRID_0)])
@pytest.mark.parametrize("compiled", [False, True])
def test_first_step_hand_values_closed_loop(name, expected, compiled):
    result = simulate(name, duration=0.01, noise_std=0.0, compiled=compiled, **FIRST)
    assert result.metadata["compiled"] is compiled
    np.testing.assert_allclose(result.tau[0], expected, rtol=1e-11)


def test_hybrid_paper_sign_subtracts_the_hybrid_term():
    gains = ControllerGains(hybrid_sign="paper")
    tau = HybridController(P, gains, REF, 0.01)(0.0, np.array([1.0, -2.0, 0.0]), np.zeros(3))
    np.testing.assert_allclose(tau, 2 * TAU_FSMC_0 - TAU_HYBRID_0, rtol=1e-11)


# --- the oracle: every tau_n of a closed-loop run from its recorded state ------------------
def _weights(mu, n, window=None):
    w = np.empty(n)
    w[0] = 1.0
    for j in range(1, n):
        w[j] = w[j - 1] * (1.0 - (mu + 1.0) / j)
    if window is not None:
        w[window + 1:] = 0.0
    return w


def _free_acceleration(psi, u, v, r):
    """Earth-frame (x, y) acceleration at tau = 0, Table 1 written out (Eqs. 1-2)."""
    u_dot = (265.0 * v * r - (70.0 + 100.0 * abs(u)) * u) / 215.0
    v_dot = (-215.0 * u * r - (100.0 + 200.0 * abs(v)) * v) / 265.0
    c, s = math.cos(psi), math.sin(psi)
    # d/dt (R2 (u, v)) = R2 (u_dot, v_dot) + r R2' (u, v)
    return np.array([c * u_dot - s * v_dot - r * (s * u + c * v),
                     s * u_dot + c * v_dot + r * (c * u - s * v)])


def _oracle(result, name, gains, reference):
    """tau_n recomputed from (t_n, eta_n, nu_n) and the history of e, law by law."""
    t, eta, nu = result.t, result.eta, result.nu
    h, mu, alpha = t[1] - t[0], gains.mu, gains.alpha
    n_all = t.shape[0]
    refs = [reference(float(tn)) for tn in t]
    psi = eta[:, 2]
    c, s = np.cos(psi), np.sin(psi)
    v = np.stack([c * nu[:, 0] - s * nu[:, 1], s * nu[:, 0] + c * nu[:, 1]], axis=1)
    e = np.array([r[0][:2] for r in refs]) - eta[:, :2]
    e_dot = np.array([r[1][:2] for r in refs]) - v
    if gains.surface == "caputo":
        offset = lambda tn: e[0] + tn * e_dot[0]  # noqa: E731
    else:
        offset = lambda tn: np.zeros(2)  # noqa: E731
    g = e - np.array([offset(tn) for tn in t])
    w = _weights(mu, n_all + 1, gains.memory_window)
    w_paper = _weights(mu - 1.0, n_all + 1, gains.memory_window)
    K_s, K1, K2, K3 = (np.array(x) for x in (gains.K_s, gains.K1, gains.K2, gains.K3))
    sign = {"+": 1.0, "paper": -1.0}[gains.hybrid_sign] if name == "hybrid" else 0.0
    tau = np.zeros((n_all, 3))
    D_prev = np.zeros(2)
    for n in range(n_all):
        u_h = K1 * e[n] + K2 * e_dot[n] + K3 * np.sign(e[n]) * np.sqrt(np.abs(e[n]))
        if name == "pd":
            f, A, a0 = u_h, None, None
        else:
            D = h ** -mu * (w[: n + 1] @ g[n::-1])
            surf = e_dot[n] + alpha * D
            if gains.equivalent == "discrete":
                p_next, v_next, _ = reference(float(t[n] + h))

                def s_next(A, n=n, p_next=p_next, v_next=v_next):
                    p1 = eta[n, :2] + h * v[n] + h * h * A
                    g1 = p_next[:2] - p1 - offset(t[n] + h)
                    D1 = h ** -mu * (w[: n + 2] @ np.vstack([g1, g[n::-1]]))
                    return v_next[:2] - (v[n] + h * A) + alpha * D1

                s0, s1 = s_next(np.zeros(2)), s_next(np.ones(2))
                A = (surf - s0) / (s1 - s0)  # s_next is affine in A, axis by axis
            elif gains.equivalent == "continuous":
                A = refs[n][2][:2] + alpha * (D - D_prev) / h
                D_prev = D
            else:  # Eq. 13 as printed
                A = refs[n][2][:2] + alpha * mu * h ** (1.0 - mu) * (w_paper[: n + 1] @ g[n::-1])
            sw = (np.sign(surf) if gains.switching == "sign"
                  else np.clip(surf / gains.boundary_layer, -1.0, 1.0))
            f = K_s * sw + sign * u_h
            a0 = _free_acceleration(psi[n], *nu[n])
        R2 = np.array([[c[n], -s[n]], [s[n], c[n]]])
        tau[n, :2] = R2.T @ f
        if A is not None:  # eta_ddot_xy = a0 + R2 M2^-1 tau_xy must equal A + R2 M2^-1 R2^T f
            tau[n, :2] += np.linalg.solve(R2 @ np.diag([1 / 215.0, 1 / 265.0]), A - a0)
        if gains.yaw == "hold":
            wrapped = math.remainder(psi[n], 2 * math.pi)
            tau[n, 2] = -gains.yaw_kp * wrapped - gains.yaw_kd * nu[n, 2]
        if gains.saturation is not None:
            tau[n] = np.clip(tau[n], -np.array(gains.saturation), gains.saturation)
    return tau


START = dict(eta0=(0.05, -0.03, 0.2), nu0=(0.1, -0.05, 0.02), noise_std=0.0)
CASES = [
    ("fsmc", {}),
    ("hybrid", {}),
    ("hybrid", dict(hybrid_sign="paper")),
    ("hybrid", dict(surface="caputo")),
    ("fsmc", dict(equivalent="paper")),
    ("fsmc", dict(equivalent="continuous", mu=0.5, alpha=2.0)),  # unstable for mu > 1
    ("hybrid", dict(switching="sat", boundary_layer=2.0)),
    ("hybrid", dict(memory_window=40, yaw="hold")),
    ("fsmc", dict(saturation=(3000.0, 3000.0, 5.0), yaw="hold", yaw_kp=80.0)),
    ("pd", dict(yaw="hold")),
    ("hybrid", dict(reference="circle", alpha=4.0, mu=1.3, K_s=(300.0, 500.0),
                    K3=(15.0, 25.0))),
]


@pytest.mark.parametrize("compiled", [False, True])
@pytest.mark.parametrize("name, options", CASES)
def test_closed_loop_tau_follows_the_law(name, options, compiled):
    # 0.6 s at 1 ms: 601 steps, past FastGL's first block (256) and its first FFT level.
    options = {"duration": 0.6, **START, **options}
    result = simulate(name, compiled=compiled, **options)
    assert result.metadata["compiled"] is compiled
    g_opts = {k: v for k, v in options.items() if k in ControllerGains.field_names()}
    reference = CircleReference() if options.get("reference") == "circle" else REF
    expected = _oracle(result, name, ControllerGains(**g_opts), reference)
    scale = np.max(np.abs(expected), axis=0)
    assert np.all(np.abs(result.tau - expected) <= 1e-8 * scale + 1e-9), \
        np.max(np.abs(result.tau - expected) / scale, axis=0)
    # the run moved: the law was pinned on a non-trivial trajectory
    assert np.ptp(result.eta[:, 0]) > 1e-3 and np.ptp(result.eta[:, 2]) > 1e-4


def test_discrete_equivalent_keeps_the_predicted_surface():
    # s_(n+1) = s_n under the law's one-step prediction: here checked through the surface
    # the controller itself reports, on a plant that is that prediction (h^2 A, h A).
    h = 1e-3
    ctrl = FSMCController(P, ControllerGains(K_s=(1e-9, 1e-9)), REF, h)
    p, vel, psi = np.array([0.05, -0.03]), np.array([0.1, -0.05]), 0.0
    surfaces = []
    for n in range(300):
        nu = np.array([vel[0], vel[1], 0.0])  # psi = 0: body = earth
        tau = ctrl(n * h, np.array([p[0], p[1], psi]), nu)
        a = _free_acceleration(psi, *nu) + tau[:2] / [215.0, 265.0]
        surfaces.append(ctrl.last_surface.copy())
        p, vel = p + h * vel + h * h * a, vel + h * a
    surfaces = np.array(surfaces)
    np.testing.assert_allclose(surfaces[1:], surfaces[:-1], rtol=1e-6,
                               atol=1e-6 * np.max(np.abs(surfaces)))
    assert np.max(np.abs(surfaces)) > 1.0


# --- gains: the paper's Section 6 values and the accepted edges ------------------------------
def test_default_gains_are_section_6():
    g = ControllerGains()
    assert (g.alpha, g.mu) == (10.0, 1.5)
    assert (g.K_s, g.K1, g.K2, g.K3) == ((1000.0, 1000.0), (400.0, 400.0), (500.0, 500.0),
                                         (20.0, 20.0))
    assert (g.surface, g.equivalent, g.hybrid_sign, g.yaw, g.switching) == (
        "rl", "discrete", "+", "free", "sign")
    assert (g.yaw_kp, g.yaw_kd, g.boundary_layer) == (50.0, 50.0, 1.0)
    assert g.saturation is None and g.memory_window is None


def test_gains_accept_their_edges():
    g = ControllerGains(yaw_kp=0.0, yaw_kd=0.0, memory_window=1, mu=1.999, alpha=1e-6)
    assert (g.yaw_kp, g.yaw_kd, g.memory_window) == (0.0, 0.0, 1)
    assert ControllerGains(saturation=(1.0, 2.0, 3.0)).saturation == (1.0, 2.0, 3.0)


def test_gains_replace():
    from auv_mujoco.errors import ConfigError

    assert ControllerGains().replace(alpha=3.0).alpha == 3.0
    with pytest.raises(ConfigError, match="bogus"):
        ControllerGains().replace(bogus=1.0)
    with pytest.raises(ConfigError, match="a_field"):
        ControllerGains().replace(z_field=1.0, a_field=2.0)  # the first name, sorted
