"""The open-water study: its table's numbers are the runs' own RMS errors on the helix,
and each margin is the aim's bound (twice still water's RMS plus 1 mm) minus the RMS."""

import math

import numpy as np
import pytest

from auv_mujoco import simulate
from auv_mujoco.controllers import ControllerGains
from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import make_reference
from auv_mujoco.studies import open_water


@pytest.fixture(scope="module")
def rows():
    return open_water.measure(duration=0.3, t_from=0.1)


def test_every_law_with_and_without_the_observer_in_every_water(rows):
    assert [(r.law, r.observer) for r in rows] == [
        ("hybrid", False), ("hybrid", True), ("pid", False), ("pid", True)]
    assert all(len(r.rms) == len(open_water.WATERS) for r in rows)


def test_an_rms_is_the_runs_own_distance_to_the_helix(rows):
    r = simulate("hybrid", "analytic", duration=0.3, vehicle="free", reference="helix",
                 current={"speed": 0.2}, gains=ControllerGains(observer="disturbance"))
    e = make_reference("helix").sample_xyz(r.t) - r.eta[:, :3]
    by_hand = math.sqrt(np.mean(np.sum(e[r.t >= 0.1] ** 2, axis=1)))
    assert rows[1].rms[1] == by_hand
    assert open_water.rms_3d(r, 0.1) == by_hand


def test_margins_and_the_printed_verdicts():
    row = open_water.Row("hybrid", False, (0.001, 0.0025, 0.004))
    assert row.margins == pytest.approx((0.0005, -0.001))  # bound 2 * 1 mm + 1 mm = 3 mm
    line = open_water.format_table([row])[2]
    assert line.split()[:4] == ["hybrid", "1.000", "mm", "2.500"]
    assert line.endswith("met by 0.5 mm, missed by 1 mm")


@pytest.mark.parametrize("argv, line", [
    (["--duration", "1"], "error: --t-from=5.0 is invalid: expected a time from 0 to 0.9 s "
                          "(at least 100 samples of the 1 s run after it)"),
    (["--duration", "0"], "error: argument --duration: expected a finite number > 0, got '0'"),
    (["--t-from", "nan"], "error: argument --t-from: expected a finite number >= 0, got "
                          "'nan'"),
    (["--duration", "0.05", "--t-from", "0"], "error: --t-from=0.0 is invalid: expected a run "
                                              "longer than 0.1 s for any window"),
])
def test_a_window_without_samples_is_one_line_before_any_run(argv, line, capsys):
    with pytest.raises(SystemExit) as info:
        open_water.main(argv)
    assert info.value.code == 2
    assert capsys.readouterr().err == line + "\n"


def test_measure_refuses_an_empty_window_instead_of_a_nan():
    with pytest.raises(ConfigError, match="t_from=5.0 is invalid"):
        open_water.measure(duration=1.0)
