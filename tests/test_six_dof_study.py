"""The 6-DOF study of the main job: --dof, the report section's numbers against the saved
metrics, the adequacy verdict, and the 6-DOF video."""

import json
import math

import numpy as np
import pytest

from auv_mujoco import RenderError, simulate
from auv_mujoco.render import RenderSettings, VideoRenderer
from auv_mujoco.render import backend as backend_module
from auv_mujoco.report.six_dof import SIX_DOF_COLUMNS
from auv_mujoco.report.tables import fmt_excursion
from auv_mujoco.run import build_parser, main
from auv_mujoco.run.plan import plan_study
from auv_mujoco.studies.six_dof import CASES, AdequacyThresholds, adequacy, measure, six_dof_rows


def _row(**changes):
    m = {"max_abs_z": 0.01, "max_abs_roll_deg": 0.5, "max_abs_pitch_deg": 0.5,
         "rms_ratio": 1.05, "rms_planar": 0.1, "rms_6dof": 0.105}
    m.update(changes)
    return [("case", m)]


def test_verdict_flips_at_each_threshold():
    th = AdequacyThresholds(max_z_m=0.05, max_tilt_deg=2.0, max_rms_change=0.10,
                            rms_floor_m=0.001)
    assert adequacy(_row(), th).adequate
    assert not adequacy(_row(max_abs_z=0.05), th).adequate
    assert adequacy(_row(max_abs_z=0.0499), th).adequate
    assert not adequacy(_row(max_abs_roll_deg=2.0), th).adequate
    assert not adequacy(_row(max_abs_pitch_deg=2.5), th).adequate
    assert adequacy(_row(max_abs_pitch_deg=1.99), th).adequate
    assert not adequacy(_row(rms_ratio=1.1001), th).adequate
    assert not adequacy(_row(rms_ratio=0.89), th).adequate
    assert adequacy(_row(rms_ratio=0.91), th).adequate
    assert not adequacy(_row(rms_ratio=math.nan, rms_6dof=math.nan), th).adequate
    # a change below the floor passes, however large relative to a tiny planar error
    tiny = {"rms_planar": 2e-4, "rms_6dof": 1.1e-3}
    assert adequacy(_row(rms_ratio=5.5, **tiny), th).adequate
    assert not adequacy(_row(rms_ratio=6.5, rms_planar=2e-4, rms_6dof=1.3e-3), th).adequate
    assert not adequacy(_row(rms_ratio=1.2, rms_6dof=0.12), th).adequate
    assert not adequacy([], th).adequate
    one_bad = _row() + [("other", dict(_row()[0][1], max_abs_z=1.0))]
    verdict = adequacy(one_bad, th)
    assert not verdict.adequate and verdict.failures[0].startswith("other: max |z|")
    assert adequacy(_row(max_abs_z=0.2), AdequacyThresholds(max_z_m=0.3)).adequate


def test_measure_from_metrics():
    planar = {"rms_e_x": 3.0, "rms_e_y": 4.0, "e_x_max": 0.1, "e_x_min": -0.4,
              "e_y_max": 0.2, "e_y_min": 0.0}
    six = {"rms_e_x": 6.0, "rms_e_y": 8.0, "e_x_max": 0.5, "e_x_min": -0.1,
           "e_y_max": 0.2, "e_y_min": 0.0, "max_abs_z": 0.02,
           "max_abs_phi": math.radians(1.0), "max_abs_theta": math.radians(3.0)}
    m = measure(planar, six)
    assert m["rms_ratio"] == pytest.approx(2.0)
    assert m["max_error_diff"] == pytest.approx(0.1)
    assert m["max_abs_roll_deg"] == pytest.approx(1.0)
    assert m["max_abs_pitch_deg"] == pytest.approx(3.0)


def test_plan_by_dof():
    both = plan_study(("fsmc", "hybrid", "pd"), ("analytic", "mujoco"), noise=0.1)
    planar = plan_study(("fsmc", "hybrid", "pd"), ("analytic", "mujoco"), noise=0.1, dof=3)
    six = plan_study(("fsmc", "hybrid", "pd"), ("analytic", "mujoco"), noise=0.1, dof=6)
    assert both == planar + [s for s in six if s not in planar]
    assert all(dict(s.options).get("dof") is None for s in planar)
    assert [s.label for s in six] == ["mujoco-hybrid", "mujoco-hybrid-planar-current",
                                      "mujoco-hybrid-6dof", "mujoco-hybrid-6dof-offset",
                                      "mujoco-hybrid-6dof-current"]


@pytest.mark.parametrize("bad", ["4", "0", "six", "3.0"])
def test_cli_rejects_bad_dof(bad, capsys):
    assert main(["--dof", bad, "--no-video", "--out", "unused"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--dof" in err[0]


def test_cli_accepts_dof():
    for value in ("3", "6"):
        assert build_parser().parse_args(["--dof", value]).dof == int(value)
    assert build_parser().parse_args([]).dof is None
    assert "--dof" in build_parser().format_help()


def test_cli_dof_conflicts(capsys, tmp_path):
    assert main(["--dof", "3", "--six-dof-controller", "fsmc", "--no-video",
                 "--out", str(tmp_path / "o")]) == 2
    assert "--six-dof-controller" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


@pytest.fixture(scope="module")
def six_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("six") / "run"
    status = main(["--dof", "6", "--duration", "5", "--no-video", "--quiet",
                   "--figure-format", "svg,png", "--workers", "2", "--out", str(out)])
    assert status == 0
    return out


def test_report_numbers_equal_saved_metrics(six_dir):
    md = (six_dir / "report.md").read_text(encoding="utf-8")
    assert "## The plane released (6-DOF)" in md
    rows = []
    for case in CASES:
        ref = "mujoco-hybrid" + ("" if case.reference == "paper" else f"-{case.reference}")
        planar = json.loads((six_dir / ref / "metrics.json").read_text())
        label = f"mujoco-hybrid-{case.role}"
        m = measure(planar, json.loads((six_dir / label / "metrics.json").read_text()))
        cells = [label, case.description, *(fmt_excursion(k, m[k]) for k, _ in SIX_DOF_COLUMNS)]
        line = "| " + " | ".join(cells) + " |"
        assert line in md
        rows.append((label, m))
    verdict = adequacy(rows)
    assert f"{verdict.verdict.upper()} (computed" in md
    assert "The current itself, on the planar vehicle" in md
    assert "not from the paper" in md and "inertia_x" in md
    for name in ("six_dof_attitude", "six_dof_errors"):
        assert (six_dir / "figures" / f"{name}.png").is_file()
        assert (six_dir / "figures" / f"{name}.svg").is_file()
    # by default the 6-DOF runs keep their metrics, not their trajectories
    assert not list((six_dir / "mujoco-hybrid-6dof").glob("trajectory.*"))
    assert (six_dir / "mujoco-hybrid" / "trajectory.parquet").is_file()


def test_six_dof_video_renders(tmp_path):
    try:
        backend_module.select_backend()
    except RenderError as exc:
        pytest.skip(f"no off-screen OpenGL backend: {exc}")
    r = simulate("hybrid", "mujoco", dof=6, duration=0.5, thrust_offset=(0.0, 0.0, -0.1))
    settings = RenderSettings(width=64, height=64, fps=10, speed=1.0, workers=1, chunk=3,
                              camera="astern")
    with VideoRenderer(settings) as renderer:
        path = renderer.write([r], tmp_path / "six.mp4")
        with pytest.raises(RenderError, match="planar and 6-DOF"):
            planar = simulate("hybrid", "mujoco", duration=0.5)
            renderer.write([r, planar], tmp_path / "mixed.mp4")
    import imageio_ffmpeg

    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    frames = np.stack([np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in gen])
    assert frames.shape == (6, 64, 64, 3)
    assert frames[0].std() > 5.0


def test_the_terminal_verdict_names_each_failing_case_and_by_how_much(six_dir):
    """The summary's verdict line is followed by one line per broken threshold, as the
    verdict lists them (a looser and a stricter threshold set on the same runs)."""
    from auv_mujoco.run.summary import six_dof_lines
    from auv_mujoco.study import RunSpec, Study

    runs = json.loads((six_dir / "study.json").read_text())["runs"]
    specs = [RunSpec(r["controller"], r["engine"], r["noise_std"], r["role"],
                     tuple(r["options"].items())) for r in runs]
    folders = [six_dir / r["label"] for r in runs]
    study = Study(specs, [], metrics=[json.loads((d / "metrics.json").read_text())
                                      for d in folders],
                  steady=[json.loads((d / "steady_metrics.json").read_text())
                          for d in folders])
    loose = AdequacyThresholds(max_z_m=1e9, max_tilt_deg=1e9, max_rms_change=1e9)
    strict = AdequacyThresholds(max_z_m=1e-300, max_tilt_deg=1e-300)
    for thresholds in (loose, strict):
        lines = six_dof_lines(study, thresholds)
        verdict = adequacy([(s.label, m) for _, s, m in six_dof_rows(study)], thresholds)
        failed = [line.strip() for line in lines if line.strip().startswith("failed: ")]
        assert failed == [f"failed: {f}" for f in verdict.failures]
        assert bool(failed) == (thresholds is strict)
    assert any("max |z|" in f and ">= 1e-300 m" in f for f in failed)
