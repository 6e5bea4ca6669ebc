"""The paper scenario closed loop: 100 s at 1 ms, sigma 0.1, seed 0."""

import numpy as np
import pytest

from auv_mujoco import DivergenceError, simulate

PAPER = dict(duration=100.0, dt=1e-3, seed=0, noise_std=0.1)


@pytest.fixture(scope="module")
def runs():
    return {
        "hybrid": simulate("hybrid", **PAPER),
        "fsmc": simulate("fsmc", **PAPER),
        "paper_sign": simulate("hybrid", hybrid_sign="paper", **PAPER),
    }


def _abs_error_after(result, t_from):
    keep = result.t >= t_from
    return np.abs(result.error[keep, :2])


def test_hybrid_tracks_to_a_centimetre_after_one_second(runs):
    assert _abs_error_after(runs["hybrid"], 1.0).max() < 0.01


def test_fsmc_alone_drifts_ten_times_further(runs):
    final_fsmc = np.linalg.norm(runs["fsmc"].error[-1, :2])
    final_hybrid = np.linalg.norm(runs["hybrid"].error[-1, :2])
    assert final_fsmc >= 10.0 * final_hybrid
    rms = [np.sqrt(np.mean(_abs_error_after(runs[k], 1.0) ** 2)) for k in ("fsmc", "hybrid")]
    assert rms[0] >= 10.0 * rms[1]


def test_paper_hybrid_sign_leaves_a_steady_offset(runs):
    late = _abs_error_after(runs["paper_sign"], 90.0)
    assert late.min() > 0.01  # never returns to the path
    assert late.mean() > 10.0 * _abs_error_after(runs["hybrid"], 90.0).mean()


def test_switching_chatters_in_both_sliding_laws(runs):
    # The paper's claim that the hybrid removes chattering does not hold with sign(s):
    # the +/-K_s switching stays (docs/readings.md); measured, not assumed.
    for key in ("fsmc", "hybrid"):
        assert runs[key].metrics(t_from=1.0)["hf_power_fraction"] > 0.9


def test_boundary_layer_removes_the_chattering():
    sharp = simulate("hybrid", duration=5.0, seed=0).metrics(t_from=1.0)
    smooth = simulate("hybrid", duration=5.0, seed=0, switching="sat",
                      boundary_layer=1.0).metrics(t_from=1.0)
    assert smooth["tv_tau_X"] < 1e-3 * sharp["tv_tau_X"]
    assert max(abs(smooth["e_x_max"]), abs(smooth["e_y_max"])) < 0.01


def test_continuous_equivalent_control_diverges_early_with_a_clear_error():
    with pytest.raises(DivergenceError) as info:
        simulate("hybrid", duration=10.0, equivalent="continuous")
    err = info.value
    assert err.t < 0.1 and err.step == round(err.t / 1e-3)
    assert err.variable in ("x", "y", "psi", "u", "v", "r", "tau_X", "tau_Y", "tau_N")
    assert f"t={err.t:.6g} s (step {err.step})" in str(err)


def test_same_seed_gives_identical_arrays():
    a = simulate("hybrid", duration=2.0, seed=7, noise_std=1.0)
    b = simulate("hybrid", duration=2.0, seed=7, noise_std=1.0)
    c = simulate("hybrid", duration=2.0, seed=8, noise_std=1.0)
    for name in ("eta", "nu", "tau"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(a.eta, c.eta)


def test_rl_surface_gives_step_size_dependent_spike_at_start():
    # e(0) = 0 but e_dot(0) = (0.08, 0.1) m/s: the one-step law asks ~ m_u e_dot(0) / h.
    coarse = simulate("fsmc", duration=0.05, dt=1e-2, noise_std=0.0).tau[0, 0]
    fine = simulate("fsmc", duration=0.05, dt=1e-3, noise_std=0.0).tau[0, 0]
    K_s = 1000.0  # the switching force rides on top, independent of h
    assert 9.0 < (fine - K_s) / (coarse - K_s) < 11.0
    assert fine == pytest.approx(215.0 * 0.08 / 1e-3 + K_s, rel=0.01)


@pytest.mark.parametrize("options", [dict(surface="caputo"), dict(equivalent="paper"),
                                     dict(yaw="hold"), dict(saturation=(2000.0, 2000.0, 50.0))])
def test_every_option_runs_and_stays_bounded(options):
    r = simulate("hybrid", duration=2.0, **options)
    assert np.all(np.isfinite(r.eta))
    if "saturation" in options:
        assert np.all(np.abs(r.tau) <= np.array([2000.0, 2000.0, 50.0]) + 1e-12)
    if options.get("yaw") == "hold":
        assert np.any(r.tau[:, 2] != 0.0)
    else:
        assert np.all(r.tau[:, 2] == 0.0)


def test_pd_baseline_tracks_but_lags():
    r = simulate("pd", duration=20.0, dt=1e-2)
    late = _abs_error_after(r, 10.0)
    assert 1e-3 < late.max() < 0.1  # steady lag against the drag, no model, no sliding
