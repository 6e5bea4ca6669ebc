"""Figures: every one is written as PNG and SVG, with the axes and labels it promises."""

import numpy as np
import pytest

from auv_mujoco import simulate
from auv_mujoco.errors import ConfigError
from auv_mujoco.figures import FIGURES, envelope, make_figures
from auv_mujoco.figures.style import save_figure
from auv_mujoco.report.build import figure_caption
from auv_mujoco.studies.six_dof import CASES as SIX_DOF_CASES
from auv_mujoco.study import RunSpec, Study

DURATION = 1.0  # [s] short runs: the figures' layout does not depend on the length


def _study(engines=("analytic", "mujoco"), controllers=("fsmc", "hybrid", "pd")) -> Study:
    specs = [RunSpec(c, e) for e in engines for c in controllers]
    if "mujoco" in engines:
        specs += [RunSpec("hybrid", "mujoco", options=(("hydrodynamics", "fluid"),))]
    specs += [RunSpec(c, "analytic", s, role)
              for c in ("fsmc", "hybrid") for s, role in ((0.0, "noise-free"), (10.0, "noise"))]
    specs += [RunSpec("hybrid", role="boundary-layer", options=(("switching", "sat"),))]
    if "mujoco" in engines and "hybrid" in controllers:  # the 6-DOF study's cases
        specs += [RunSpec("hybrid", "mujoco", role=c.role, options=c.spec_options())
                  for c in SIX_DOF_CASES]
    results = [simulate(s.controller, s.engine, duration=DURATION, noise_std=s.noise_std,
                        **dict(s.options)) for s in specs]
    return Study(specs, results)


@pytest.fixture(scope="module")
def study():
    return _study()


@pytest.fixture(scope="module")
def written(study, tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    return out, make_figures(study, out)


def test_every_figure_written_as_png_and_svg(written):
    out, figures = written
    assert set(figures) == set(FIGURES)
    for name, paths in figures.items():
        assert [p.name for p in paths] == [f"{name}.png", f"{name}.svg"]
        png, svg = paths
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert png.stat().st_size > 10_000
        assert svg.read_text().lstrip().startswith("<?xml")
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary left


def test_figures_in_the_formats_asked_for(study, tmp_path):
    paths = make_figures(study, tmp_path, names=["fig4_psi"], formats=("svg",))
    assert paths == {"fig4_psi": [tmp_path / "fig4_psi.svg"]}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig4_psi.svg"]
    both = make_figures(study, tmp_path / "b", names=["fig4_psi"], formats=("svg", "png"))
    assert [p.name for p in both["fig4_psi"]] == ["fig4_psi.png", "fig4_psi.svg"]  # PNG first
    for bad in ((), ("png", "png"), ("pdf",), 3):
        with pytest.raises(ConfigError) as info:
            make_figures(study, tmp_path / "c", names=["fig4_psi"], formats=bad)
        assert str(info.value) == (f"formats={bad!r} is invalid: expected one or more of "
                                   "png, svg, each once")
    assert not (tmp_path / "c").exists()  # refused before anything is drawn


def _labels(fig):
    return [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes]


@pytest.mark.parametrize("name, expected", [
    ("fig3_xy_tracking", [("", "x [m]"), ("t [s]", "y [m]")]),
    ("fig4_psi", [("t [s]", "psi [rad]")]),
    ("fig5_errors", [("", "e_x [m]"), ("", "|e_x| [m] (floor 1e-12 m)"), ("t [s]", "e_y [m]"),
                     ("t [s]", "|e_y| [m] (floor 1e-12 m)")]),
    ("fig6_velocities", [("", "u [m/s]"), ("", "v [m/s]"), ("t [s]", "r [rad/s]")]),
    ("fig7_noise", [("", "x [m]"), ("", "y [m]"),
                    ("t [s]", "|eta - eta(sigma=0)| [m]\n(floor 1e-12 m)")]),
    ("control_signals", [("", "tau_X [N]"), ("", "tau_X [N]"), ("t [s]", "tau_Y [N]"),
                         ("t [s] (window of 0.2 s)", "tau_Y [N]")]),
    ("baselines", [("HF RMS tau after the transient [N] (chattering)",
                    "RMS |e| [m] (tracking)"), ("t [s]", "|e| [m] (floor 1e-12 m)")]),
])
def test_axes_and_labels(study, name, expected):
    assert _labels(FIGURES[name](study)) == expected


def test_paper_figures_compare_fsmc_and_hybrid_against_the_reference(study):
    fig = FIGURES["fig3_xy_tracking"](study)
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    assert labels == ["reference", "fsmc", "hybrid"]
    assert "(mujoco engine)" in fig.get_suptitle()


def test_engines_overlay_has_one_column_per_controller_and_log_differences(study):
    fig = FIGURES["engines_overlay"](study)
    tops, bottoms = fig.axes[:3], fig.axes[3:]  # row-major: 2 rows x 3 controllers
    assert [ax.get_title() for ax in tops] == ["fsmc", "hybrid", "pd"]
    assert all(ax.get_yscale() == "log" for ax in bottoms)
    assert [ln.get_label() for ln in bottoms[1].get_lines()] == ["mujoco", "mujoco-fluid"]
    # the plotted analytic-vs-MuJoCo difference is the trajectories' difference
    hybrid_diff = bottoms[1].get_lines()[0].get_ydata()
    a, m = study.get("paper", "analytic", "hybrid"), study.get("paper", "mujoco", "hybrid")
    assert hybrid_diff.max() == pytest.approx(max(np.hypot(*(m.eta - a.eta)[:, :2].T).max(),
                                                  1e-12))


def test_engines_overlay_tells_x_from_y_and_states_its_log_floor(study):
    fig = FIGURES["engines_overlay"](study)
    tops, bottoms = fig.axes[:3], fig.axes[3:]
    for ax in tops:
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert legend == list(lines)  # every line is in the legend
        for engine in ("analytic", "mujoco"):
            x, y = lines[f"x {engine}"], lines[f"y {engine}"]
            assert x.get_color() != y.get_color()  # x and y differ in colour...
            assert x.get_linestyle() == y.get_linestyle()  # ...an engine in line style
        assert lines["x analytic"].get_linestyle() != lines["x mujoco"].get_linestyle()
        assert lines["x analytic"].get_color() == lines["x mujoco"].get_color()
    for ax in bottoms:
        assert "floor 1e-12 m" in ax.get_ylabel()
        assert min(ln.get_ydata().min() for ln in ax.get_lines()) >= 1e-12
    assert "floored at 1e-12 m" in figure_caption("engines_overlay", study)


def test_titles_and_captions_name_only_the_runs_there(study):
    specs = [RunSpec("hybrid")]
    hybrid_only = Study(specs, [simulate("hybrid", duration=DURATION)])
    assert FIGURES["baselines"](hybrid_only).get_suptitle().startswith("hybrid (analytic")
    for name in ("baselines", "fig3_xy_tracking", "control_signals"):
        assert "FSMC" not in figure_caption(name, hybrid_only)
    assert FIGURES["baselines"](study).get_suptitle().startswith(
        "FSMC vs hybrid vs PD vs hybrid-sat")
    assert figure_caption("baselines", study).startswith(
        "FSMC, hybrid, PD and the boundary-layer hybrid:")


def test_figures_missing_their_runs_are_skipped():
    only_pd = _study(engines=("analytic",), controllers=("pd",))
    assert FIGURES["fig3_xy_tracking"](only_pd) is None
    assert FIGURES["fig7_noise"](only_pd) is not None  # the noise runs are there
    assert FIGURES["engines_overlay"](only_pd) is None  # one engine only


def test_envelope_keeps_chattering_visible():
    t = np.arange(100_000) * 1e-3
    chatter = np.where(np.arange(t.size) % 2, 1000.0, -1000.0)
    tt, yy = envelope(t, chatter, buckets=500)
    assert tt.shape == yy.shape == (1000,)
    assert set(yy[0::2]) == {-1000.0} and set(yy[1::2]) == {1000.0}  # a band, not a line
    assert chatter[::200].min() == chatter[::200].max()  # a plain stride would hide it
    short = np.arange(10.0)
    assert envelope(short, short)[1] is short


def test_save_figure_is_atomic_on_failure(tmp_path, study):
    fig = FIGURES["fig4_psi"](study)
    fig.savefig = lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt())
    with pytest.raises(KeyboardInterrupt):
        save_figure(fig, tmp_path, "psi")
    assert list(tmp_path.iterdir()) == []


def test_saved_figures_are_byte_identical_on_a_rerun(tmp_path, study):
    # A regenerated figure is the same file: no date, no version, fixed SVG ids.
    first = save_figure(FIGURES["baselines"](study), tmp_path / "a", "baselines")
    second = save_figure(FIGURES["baselines"](study), tmp_path / "b", "baselines")
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    png, svg = (p.read_bytes() for p in first)
    assert b"Matplotlib version" not in png and b"<dc:date>" not in svg
