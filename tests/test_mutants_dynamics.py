"""Hand values that the mutation run found unpinned in actuation/dynamics.py: a command
exactly at the dead band is kept (``|u| < dead_band`` gives 0, not ``<=``); a fault at
``t_n`` is in force for step ``n`` itself; a fault at exactly the run's end is allowed;
faults given as the key-value pairs a Scenario stores are read as dicts, and anything
else is passed on untouched for check_faults to refuse."""

from __future__ import annotations

import numpy as np
import pytest

from auv_mujoco.actuation import Thruster, ThrusterLayout
from auv_mujoco.actuation.dynamics import Actuation, canonical_faults, check_faults, fault_dicts
from auv_mujoco.errors import ConfigError
from auv_mujoco.vehicles import PLANAR

DT = 1e-3


def _layout():
    """Three lag-free thrusters whose planar matrix (X, Y, N) is [[1, 0, 0], [0, 1, 1],
    [0, 0, 1]]: the pseudo-inverse is exact, so the commands are hand values."""
    def t(name, position, direction):
        return Thruster(name, position, direction, 100.0, 80.0, 0.0, 0.5)
    return ThrusterLayout("three", (t("a", (0, 0, 0), (1, 0, 0)), t("b", (0, 0, 0), (0, 1, 0)),
                                    t("c", (1, 0, 0), (0, 1, 0))))


def test_the_layout_by_hand():
    np.testing.assert_array_equal(_layout().matrix(PLANAR.slots),
                                  [[1, 0, 0], [0, 1, 1], [0, 0, 1]])


def test_a_command_exactly_at_the_dead_band_is_kept_and_a_fault_at_t_acts_at_once():
    layout = _layout()
    faults = check_faults([{"thruster": "b", "at": 0.0, "efficiency": 0.5}], layout, 0.002)
    act = Actuation(layout, PLANAR.slots, DT, 2, faults=faults)
    given = act.step(0, 0.0, (0.5, 0.5, 0.0))
    # a: asked 0.5 = its dead band, kept; b at half efficiency from t = 0: asked twice
    # the 0.5 N of sway, gives 0.5; c: nothing
    assert act.commanded[0, 0] == 0.5
    np.testing.assert_allclose(act.commanded[0], [0.5, 1.0, 0.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(given, [0.5, 0.5, 0.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(act.unmet[0], 0.0, rtol=0, atol=1e-12)
    # just below the dead band: nothing
    act.step(1, DT, (0.4999, 0.0, 0.0))
    assert act.commanded[1].tolist() == [0.0, 0.0, 0.0]


def test_a_fault_at_exactly_the_run_s_end_is_allowed():
    layout = _layout()
    assert check_faults([{"thruster": "c", "at": 1.0, "efficiency": 0.0}], layout,
                        1.0) == ((2, 1.0, 0.0),)
    with pytest.raises(ConfigError) as err:
        check_faults([{"thruster": "c", "at": 1.5, "efficiency": 0.0}], layout, 1.0)
    assert str(err.value) == ("thruster_faults[0].at=1.5 is invalid: expected a time within "
                              "the run, 0..1 s (a later fault has no effect)")


def test_faults_as_stored_pairs_are_dicts_and_anything_else_is_left_alone():
    pairs = [[["thruster", "a"], ["at", 0.1], ["efficiency", 0.5]]]  # as saved in JSON
    assert fault_dicts(pairs) == [{"thruster": "a", "at": 0.1, "efficiency": 0.5}]
    assert fault_dicts((tuple(map(tuple, pairs[0])),)) == [
        {"thruster": "a", "at": 0.1, "efficiency": 0.5}]
    assert canonical_faults(pairs, _layout(), 1.0) == (
        (("at", 0.1), ("efficiency", 0.5), ("thruster", "a")),)
    assert fault_dicts([[0, 0.1, 0.5]]) == [[0, 0.1, 0.5]]  # not pairs: passed on
    assert fault_dicts("none") == "none"
    with pytest.raises(ConfigError) as err:
        canonical_faults([[0, 0.1, 0.5]], _layout(), 1.0)
    assert str(err.value) == ("thruster_faults[0]=[0, 0.1, 0.5] is invalid: expected a dict "
                              'with exactly the keys "thruster", "at" and "efficiency"')
