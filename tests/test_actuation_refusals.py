"""Refusals and robustness of the thrusters' allocation and faults: a huge wrench never
gives non-finite forces nor poisons later solves, a hand-built allocator refuses bad
arguments with one ConfigError, a fault off the step grid or contradicting another is
refused before any run, and the run CLI names ``--thruster-fault`` as given."""

import warnings

import numpy as np
import pytest

from auv_mujoco import simulate
from auv_mujoco.actuation import PLANAR_LAYOUT
from auv_mujoco.actuation.allocation import WRENCH_MAX, Allocator
from auv_mujoco.errors import ConfigError, DivergenceError
from auv_mujoco.scenario import Scenario

SLOTS = (0, 1, 5)


def planar():
    return Allocator.for_layout(PLANAR_LAYOUT, SLOTS)


def test_huge_wrench_never_poisons_later_solves():
    alloc = planar()
    before = alloc([1e4, 0, 0]).forces.copy()
    k = len(before)
    forces, unmet = np.zeros(k), np.zeros(3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for w in ([1e308, 0, 0], [-1e300, 1e300, 1e299], [1e6, -3e6, 2e5]):
            alloc.solve_into(np.array(w), forces, unmet)
            assert np.all(np.isfinite(forces))
            assert np.all(forces >= alloc.lower) and np.all(forces <= alloc.upper)
    np.testing.assert_array_equal(alloc([1e4, 0, 0]).forces, before)
    np.testing.assert_allclose(alloc([1e4, 0, 0]).forces, [200.0] * 4)


def test_allocator_refuses_a_wrench_whose_square_overflows():
    with pytest.raises(ConfigError, match=r"^wrench=.*magnitude <= 1e\+150"):
        planar()([1e200, 0, 0])
    assert WRENCH_MAX ** 2 < np.finfo(float).max


def test_closed_loop_stops_a_control_beyond_the_measurable():
    def ctrl(t, eta, nu):
        return np.array([1e200, 0.0, 0.0])

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(DivergenceError, match="tau_X=1e\\+200"):
            simulate(ctrl, "analytic", duration=0.01, actuators="thrusters")


B = PLANAR_LAYOUT.matrix(SLOTS)
LO, HI = PLANAR_LAYOUT.bounds()


@pytest.mark.parametrize("args, field", [
    ((np.full_like(B, np.nan), LO, HI), "allocation matrix"),
    (([[1, 2], [3]], LO, HI), "allocation matrix"),
    ((B, np.full(4, np.nan), HI), "allocation lower"),
    ((B, LO, [200.0, 200.0, np.nan, 200.0]), "allocation upper"),
    ((B, LO, HI[:3]), "allocation upper"),
    ((B, LO, HI, [1e-300, 1, 1, 1]), "allocation weights"),
    ((B, LO, HI, [1, 1, 1]), "allocation weights"),
])
def test_hand_built_allocator_refusals(args, field):
    with pytest.raises(ConfigError) as info:
        Allocator(*args)
    assert info.value.field == field


def test_uniformly_tiny_weights_are_the_default_weights():
    tiny = Allocator(B, LO, HI, [1e-300] * 4)
    np.testing.assert_allclose(tiny([2e3, 300, 50]).forces, planar()([2e3, 300, 50]).forces,
                               atol=1e-9)


@pytest.mark.parametrize("wrench", [[1.0, 2.0], [[1.0, 2.0, 3.0]], "abc"])
def test_wrench_of_the_wrong_shape(wrench):
    with pytest.raises(ConfigError, match="^wrench=.*3 finite values"):
        planar()(wrench)


@pytest.mark.parametrize("efficiency", [[np.nan, 1, 1, 1], 2, -1, [1.5, 1, 1, 1],
                                        [-0.1, 1, 1, 1], [1, 1, 1]])
def test_set_efficiency_refusals(efficiency):
    with pytest.raises(ConfigError, match=r"^efficiency=.*in \[0, 1\]"):
        planar().set_efficiency(efficiency)


def fault(at, eff=0.0, thruster=0):
    return {"thruster": thruster, "at": at, "efficiency": eff}


def test_fault_off_the_step_grid_is_refused_with_the_nearest_times():
    with pytest.raises(ConfigError, match=r"thruster_faults\[0\]\.at=0\.0105 .*whole number "
                       r"of steps of dt=0\.001 s \(the nearest: 0\.01 or 0\.011 s\)"):
        Scenario(duration=0.05, actuators="thrusters", thruster_faults=[fault(0.0105)])


def test_fault_on_the_grid_takes_effect_at_its_sample():
    r = simulate("hybrid", "analytic", duration=0.02, actuators="thrusters",
                 thruster_faults=[fault(0.007)])
    assert r.thrust[6, 0] != 0.0
    np.testing.assert_array_equal(r.thrust[7:, 0], 0.0)


def test_contradictory_faults_are_refused_naming_both():
    for a, b in ((0.5, 0.2), (0.2, 0.5)):
        with pytest.raises(ConfigError, match=r"^thruster_faults\[1\]=.*thruster_faults\[0\] "
                           "already sets thruster 'front_starboard' at t=0.01 s"):
            Scenario(duration=0.05, actuators="thrusters",
                     thruster_faults=[fault(0.01, a), fault(0.01, b, "front_starboard")])
    Scenario(duration=0.05, actuators="thrusters",
             thruster_faults=[fault(0.01, 0.5), fault(0.02, 0.2)])


def test_run_cli_names_the_option_as_given(capsys):
    from auv_mujoco.run import main

    code = main(["--dof", "6", "--actuators", "thrusters", "--thruster-fault", "7@0.01:0",
                 "--no-video", "--duration", "0.05", "--out", "/nonexistent/never"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("error: --thruster-fault='7@0.01:0' is invalid")
    assert "thruster_faults" not in err
