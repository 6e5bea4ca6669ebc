"""The tuner's default storage and its command line: a study given no storage lives in
the journal file ``OUT/study.journal``; an ``OUT`` holding a ``study.db`` from an earlier
version resumes it (exact total, no trial redone); both files there is one line naming
``--storage``; ``--help`` names exactly the ``[tune]`` keys a config file may hold;
``spec_from_args`` leaves its arguments alone; the hypervolume figure is Optuna's
hypervolume, drawn without touching pyplot's global style, its title inside the figure.
Trials run a stand-in objective (no simulation)."""

from __future__ import annotations

import re

import matplotlib
import numpy as np
import optuna
import pytest

from auv_mujoco.tune import trial as trial_module
from auv_mujoco.tune import tune
from auv_mujoco.tune.cli import build_parser, main, spec_from_args
from auv_mujoco.tune.spec import TuneSpec
from auv_mujoco.tune.storage import finished, open_storage

CLI = ["--duration", "0.1", "--population", "4", "--workers", "0", "--family", "pd",
       "--no-progress", "--no-confirm"]


def stand_in(spec, values):
    return {"tracking": 1.0 / values["K1"], "chattering": values["K2"],
            "effort": values["K3"]}, 0.0


@pytest.fixture
def fake(monkeypatch):
    monkeypatch.setattr(trial_module, "evaluate", stand_in)


def _spec(out, trials, storage=None) -> TuneSpec:
    return TuneSpec(family="pd", duration=0.1, population=4, workers=0, trials=trials,
                    out=out, storage=storage, confirm=False)


def _done(url: str) -> dict:
    study = optuna.load_study(study_name="pd", storage=open_storage(url))
    trials = study.get_trials()
    assert finished(trials) == len(trials)
    return {t.number: (t.params, t.values) for t in trials}


def test_the_default_is_the_journal_and_an_earlier_study_db_resumes(tmp_path, fake):
    new = tmp_path / "new"
    result = tune(_spec(new, 2), write=False)
    assert {p.name for p in new.iterdir()} & {"study.journal", "study.db"} == {"study.journal"}
    assert len(_done(f"journal:{new / 'study.journal'}")) == 2 == finished(
        result.study.get_trials())
    # an --out made by an earlier version: its SQLite study goes on, to the exact total
    old = tmp_path / "old"
    old.mkdir()
    db = f"sqlite:///{old / 'study.db'}"
    tune(_spec(old, 2, storage=db), write=False)
    before = _done(db)
    assert _spec(old, 3).storage_url == db
    tune(_spec(old, 3), write=False)
    after = _done(db)
    assert len(after) == 3 and all(after[n] == before[n] for n in before)
    assert not (old / "study.journal").exists()


def test_an_out_holding_both_default_storages_is_one_line(tmp_path, capsys, fake):
    out = tmp_path / "o"
    tune(_spec(out, 1), write=False)
    tune(_spec(out, 1, storage=f"sqlite:///{out / 'study.db'}"), write=False)
    assert main(["--out", str(out), "--trials", "2", *CLI]) == 2
    assert capsys.readouterr().err == (
        f"error: --storage=None is invalid: expected the storage to use: {out} holds both "
        f"study.db and study.journal; give --storage sqlite:///{out / 'study.db'} or "
        f"--storage journal:{out / 'study.journal'}\n")
    assert len(_done(f"journal:{out / 'study.journal'}")) == 1  # neither study touched
    assert len(_done(f"sqlite:///{out / 'study.db'}")) == 1
    # naming one goes on with it
    tune(_spec(out, 2, storage=f"journal:{out / 'study.journal'}"), write=False)
    assert len(_done(f"journal:{out / 'study.journal'}")) == 2


def _help_keys() -> set[str]:
    text = " ".join(build_parser().format_help().split())
    listed = re.search(r"a \[tune\] table with the keys ([a-z_, ]+) \(", text)
    assert listed, "--help lists no [tune] keys"
    keys = {k.strip() for k in listed.group(1).split(",")}
    tables = set(re.findall(r"\[tune\.([a-z]+)\]", text))
    flags = {"confirm"} if "confirm = true|false" in text else set()
    return keys | tables | flags


# a valid value of every key a [tune] table may hold
VALUES = {"family": '"pd"', "objectives": '["tracking", "effort"]', "engine": '"analytic"',
          "duration": "1.0", "dt": "0.001", "reference": '"circle"', "t_from": "0.5",
          "seeds": '"0:2"', "noise": "[0.1, 1.0]", "aggregate": '"worst"',
          "sampler": '"tpe"', "seed": "3", "population": "4", "trials": "5", "workers": "0",
          "storage": '"journal:x.journal"', "study": '"s"', "out": '"o"', "confirm": "false",
          "ranges": "{K1 = [20.0, 900.0]}", "fixed": "{K3 = 30.0}", "perturb": "{mass = 0.1}"}


def test_help_names_exactly_the_config_keys_the_reader_accepts(tmp_path):
    assert _help_keys() == set(TuneSpec.__dataclass_fields__) == set(VALUES)
    path = tmp_path / "all.toml"
    path.write_text("[tune]\n" + "".join(f"{k} = {v}\n" for k, v in VALUES.items()))
    spec, out_given = spec_from_args(build_parser().parse_args(["--config", str(path)]))
    assert out_given and spec.trials == 5 and spec.seeds == (0, 1) and not spec.confirm
    assert dict(spec.ranges) == {"K1": (20.0, 900.0)} and spec.reference == "circle"
    for flag in ("report_only", "no_progress", "config"):  # command-line only: refused
        path.write_text(f"[tune]\n{flag} = true\n")
        with pytest.raises(Exception, match=rf"\[tune\] {flag}=True is invalid"):
            spec_from_args(build_parser().parse_args(["--config", str(path)]))


def test_spec_from_args_returns_the_spec_and_leaves_the_arguments_alone():
    for argv, given in ((["--family", "pd"], False), (["--out", "somewhere"], True)):
        args = build_parser().parse_args(argv)
        before = dict(vars(args))
        spec, out_given = spec_from_args(args)
        assert vars(args) == before and out_given is given and spec.family == \
            ("pd" if not given else "hybrid")


def test_hypervolume_is_optunas_and_the_figure_leaves_pyplot_alone(tmp_path):
    from optuna.visualization._hypervolume_history import _get_hypervolume_history_info

    from auv_mujoco.tune.figures import (
        hypervolume_figure,
        hypervolume_history,
        hypervolume_reference,
        write_figures,
    )

    optuna.logging.set_verbosity(optuna.logging.ERROR)
    rng = np.random.default_rng(1)
    study = optuna.create_study(directions=["minimize"] * 3)
    for i in range(60):
        trial = study.ask()
        if i % 7 == 3:
            study.tell(trial, state=optuna.trial.TrialState.FAIL)
        else:
            study.tell(trial, list(rng.normal(size=3)))
    reference = hypervolume_reference(study)
    numbers, history = hypervolume_history(study, reference)
    info = _get_hypervolume_history_info(study, np.asarray(reference))
    assert numbers == info.trial_numbers
    np.testing.assert_allclose(history, info.values, rtol=1e-12, atol=1e-12)
    assert history[-1] > history[0] > 0
    style = dict(matplotlib.rcParams)
    rows = [{"tracking": 0.1, "chattering": 2.0, "effort": 3.0}]
    write_figures(study, rows, rows, {}, ["tracking", "chattering", "effort"], "PD", tmp_path)
    assert (tmp_path / "hypervolume.png").is_file()
    assert dict(matplotlib.rcParams) == style  # no global style change (Optuna's: ggplot)
    fig = hypervolume_figure(study, reference)
    fig.canvas.draw()
    title = fig.axes[0].title.get_window_extent()
    box = fig.bbox
    assert box.x0 <= title.x0 and title.x1 <= box.x1 and title.y1 <= box.y1
