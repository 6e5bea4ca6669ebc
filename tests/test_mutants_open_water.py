"""What the mutation run found unpinned in studies/open_water.py: ``measure``'s defaults
and the runs it asks for (the free vehicle on the helix, each water's current, the
observer on every second row), its RMS over ``t >= t_from`` by hand on a stand-in run;
and ``main``: the arguments it hands to ``measure``, its progress bar's total (every law,
with and without the observer, in every water: 12 runs) and the lines it prints; a
margin of exactly 0 is the aim met."""

import math
import types

import numpy as np

from auv_mujoco.reference import make_reference
from auv_mujoco.studies import open_water


def test_measure_asks_for_each_run_and_takes_the_rms_from_five_seconds(monkeypatch):
    calls = []
    t = np.array([4.0, 5.0, 6.0])
    xyz = make_reference("helix").sample_xyz(t)

    def fake(law, engine, **kw):
        calls.append((law, engine, kw))
        eta = np.zeros((3, 6))
        eta[:, :3] = xyz - np.array([[9.0, 0, 0], [3.0, 0, 0], [0, 4.0, 0]])  # errors 9, 3, 4
        return types.SimpleNamespace(t=t, eta=eta)

    monkeypatch.setattr(open_water, "simulate", fake)
    rows = open_water.measure()
    assert len(calls) == 12
    law, engine, kw = calls[3]  # hybrid with the observer, still water
    assert (law, engine) == ("hybrid", "analytic")
    assert kw["duration"] == 20.0 and kw["vehicle"] == "free" and kw["reference"] == "helix"
    assert kw["current"] is None and kw["gains"].observer == "disturbance"
    assert calls[0][2]["gains"] is None
    assert [c[2]["current"] for c in calls[:3]] == [
        None, {"speed": 0.2}, {"speed": 0.2, "std": 0.05, "time_constant": 30.0}]
    # over t >= 5 s only: sqrt((3^2 + 4^2) / 2)
    assert rows[0].rms == (math.sqrt(12.5),) * 3


def test_main_hands_its_defaults_to_measure_and_prints_the_table(monkeypatch, capsys):
    seen = []

    def fake(duration, t_from, engine, progress):
        seen.append((duration, t_from, engine))
        for _ in range(12):
            progress()
        return [open_water.Row("pid", True, (0.001, 0.0025, 0.004))]

    monkeypatch.setattr(open_water, "measure", fake)
    open_water.main([])
    assert seen == [(20.0, 5.0, "analytic")]
    out, err = capsys.readouterr()
    lines = out.splitlines()
    assert lines[0] == ("RMS of the 3-D error on the helix, 20 s on the analytic engine, "
                        "over t >= 5 s; aim: at most 2 x still water + 1 mm")
    assert lines[3].split()[:5] == ["pid", "+", "observer", "1.000", "mm"]
    assert lines[3].endswith("met by 0.5 mm, missed by 1 mm")
    assert "12/12" in err  # the bar's total: 2 laws x 2 x 3 waters
    open_water.main(["--duration", "3", "--t-from", "1", "--engine", "mujoco"])
    assert seen[1] == (3.0, 1.0, "mujoco")


def test_a_run_exactly_on_the_aim_s_bound_meets_it():
    row = open_water.Row("hybrid", True, (0.0, 0.001, 0.0015))  # bound 2 * 0 + 1 mm
    assert row.margins == (0.0, -0.0005)
    assert open_water.format_table([row])[2].endswith("met by 0 mm, missed by 0.5 mm")
