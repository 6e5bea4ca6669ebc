"""``python -m auv_mujoco.run`` checks every input before the first step: one line on
stderr naming the option (or config field) and the allowed range, exit status 2,
nothing simulated."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from auv_mujoco import ConfigError, Scenario, simulate
from auv_mujoco import memory as memory_module
from auv_mujoco.render.settings import MAX_FRAMES, RenderSettings, check_video, frame_times
from auv_mujoco.run import execute as execute_module
from auv_mujoco.run import main
from auv_mujoco.run import plan as plan_module
from auv_mujoco.run.plan import estimated_peak_bytes, plan_study

ROOT = Path(__file__).resolve().parents[1]
MIB = 2**20


def _must_not_simulate(*args, **kwargs):
    raise AssertionError("simulated before the options were checked")


@pytest.fixture
def refused(tmp_path, capsys, monkeypatch):
    """``refused(argv)``: the one stderr line of a job that must exit 2 unsimulated."""
    monkeypatch.setattr(execute_module, "simulate", _must_not_simulate)
    out = tmp_path / "out"

    def run(argv):
        status = main([*argv, "--out", str(out)])
        err = capsys.readouterr().err
        assert status == 2, err
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert not out.exists() or not [p for p in out.iterdir() if p.is_dir()]
        return err.rstrip("\n")

    return run


# --- video settings ---------------------------------------------------------------------
@pytest.mark.parametrize("argv, line", [
    (["--speed", "1e-9"], "error: --speed=1e-09 is invalid: expected >= 0.0301 for 100 s at "
     "30 fps (a video of at most 100000 frames; this one would have 3e+12)"),
    (["--speed", "0.03"], "error: --speed=0.03 is invalid: expected >= 0.0301 for 100 s at "
     "30 fps (a video of at most 100000 frames; this one would have 100001)"),
    (["--fps", "1000000"], "error: argument --fps: expected an integer from 1 to 240, got "
     "'1000000'"),
    (["--width", "100000"], "error: argument --width: expected an integer from 16 to 16384, "
     "got '100000'"),
    (["--height", "16386"], "error: argument --height: expected an integer from 16 to 16384, "
     "got '16386'"),
    (["--width", "8200"], "error: --width=8200 is invalid: expected an even number of pixels "
     "from 16 to 8192 (the frame, 2 panes side by side, is at most 16384 px wide)"),
    (["--width", "8192", "--height", "4352"], "error: --width=8192 is invalid: expected an "
     "even number of pixels from 16 to 4096 at height 4352 (H.264 takes frames of at most "
     "35651584 px; 2 panes of 8192 x 4352 make 71303168)"),
    (["--render-workers", "100000"], "error: argument --render-workers: expected an integer "
     "from 1 to 256, got '100000'"),
])
def test_video_settings_are_bounded(argv, line, refused):
    assert refused(argv) == line


def test_one_pane_may_be_twice_as_wide(refused):
    line = refused(["--controller", "hybrid", "--width", "16384", "--height", "4096"])
    assert line.startswith("error: --width=16384 is invalid: expected an even number of "
                           "pixels from 16 to 8704 at height 4096 (H.264")


def test_video_bounds_hold_for_the_api_too():
    with pytest.raises(ConfigError, match=r"RenderSettings.fps=241 .*from 1 to 240"):
        RenderSettings(fps=241)
    with pytest.raises(ConfigError, match=r"RenderSettings.speed=1e-09 .*at most 100000"):
        frame_times(100.0, RenderSettings(speed=1e-9))  # no 224 GiB allocation
    assert check_video(RenderSettings(), 100.0, panes=2) == 301
    assert check_video(RenderSettings(speed=100 * 30 / (MAX_FRAMES - 1)), 100.0) == MAX_FRAMES
    with pytest.raises(ConfigError, match=r"RenderSettings.height=8192 .*on this OpenGL"):
        check_video(RenderSettings(height=8192, width=16), 1.0, max_side=8192 - 2)


# --- memory -----------------------------------------------------------------------------
def test_a_job_larger_than_the_memory_available_is_refused(refused, monkeypatch):
    monkeypatch.setattr(plan_module, "available_memory", lambda: 1024 * MIB)
    line = refused(["--duration", "3600", "--workers", "2"])
    assert line == ("error: --duration=3600.0 is invalid: expected a job that fits in memory: "
                    "16 runs of 3600000 steps each (--duration 3600 s / --dt 0.001 s) on 2 "
                    "processes need about 11.2 GiB, and 1.0 GiB is available; shorten "
                    "--duration, raise --dt, lower --workers or run fewer runs")


def test_the_largest_scenario_is_refused_on_this_machine(refused):
    line = refused(["--duration", "50000", "--workers", "1"])  # 5e7 steps: ~100 GiB
    assert line.startswith("error: --duration=50000.0 is invalid: expected a job that fits "
                           "in memory: 16 runs of 50000000 steps each")


def test_memory_estimate_matches_the_measured_jobs():
    """Measured peaks (RSS of the process tree) of the default study: 1 process 235 /
    390 / 729 MiB, 2 processes 588 / 811 / 1243 MiB at 1 / 100 / 300 s."""
    specs = plan_study(("fsmc", "hybrid", "pd"), ("analytic", "mujoco"), noise=0.1, dof=3)
    for workers, measured in ((1, (235, 390, 729)), (2, (588, 811, 1243))):
        for seconds, mib in zip((1, 100, 300), measured, strict=True):
            estimate = estimated_peak_bytes(specs, seconds * 1000, workers) / MIB
            assert mib * 0.98 <= estimate <= mib * 1.15, (workers, seconds, estimate)


def test_memory_estimate_counts_the_fractional_histories():
    from auv_mujoco.controllers import ControllerGains

    specs = plan_study(("hybrid",), ("analytic",), noise=0.1, noise_run=0, sat=False)
    pd = plan_study(("pd",), ("analytic",), noise=0.1, noise_run=0, sat=False)
    n = 10**6
    one = estimated_peak_bytes(specs, n, 1)
    two = estimated_peak_bytes(specs, n, 1, ControllerGains(equivalent="paper"))
    assert two - one == n * plan_module.GL_BYTES_PER_STEP
    assert one - estimated_peak_bytes(pd, n, 1) == n * plan_module.GL_BYTES_PER_STEP


def test_available_memory_falls_back_without_meminfo(monkeypatch):
    assert memory_module.available_memory() > 0  # MemAvailable here
    monkeypatch.setattr(memory_module, "_meminfo", lambda: {"MemFree": 1, "Cached": 2})
    monkeypatch.setattr(memory_module, "_cgroup_room", lambda: None)
    assert memory_module.available_memory() == 3

    def missing():
        raise FileNotFoundError("/proc/meminfo")

    monkeypatch.setattr(memory_module, "_meminfo", missing)
    expected = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    assert abs(memory_module.available_memory() - expected) < 512 * MIB


# --- whole number of steps --------------------------------------------------------------
def test_duration_must_be_a_whole_number_of_steps(refused):
    assert refused(["--duration", "1", "--dt", "0.3"]) == (
        "error: --duration=1.0 is invalid: expected a whole number of steps of dt=0.3 s: the "
        "nearest are 0.9 s (3 steps) and 1.2 s (4 steps)")


def test_whole_steps_in_the_api_with_float_rounding_tolerated():
    with pytest.raises(ConfigError, match=r"^Scenario.duration=1.0 is invalid: expected a "
                                          r"whole number of steps of dt=0.3 s"):
        simulate("pd", duration=1.0, dt=0.3)
    assert Scenario(duration=100.0, dt=0.001).n_steps == 100_000  # 100000.00000000001
    assert Scenario(duration=0.3, dt=0.1).n_steps == 3  # 2.9999999999999996
    assert simulate("pd", duration=0.9, dt=0.3).t[-1] == pytest.approx(0.9)


# --- conflicts --------------------------------------------------------------------------
@pytest.mark.parametrize("argv, line", [
    (["--fluid", "hybrid", "--engine", "analytic"], "error: --fluid hybrid conflicts with "
     "--engine analytic: the fluid runs are on MuJoCo (add mujoco to --engine, or give "
     "--fluid none)"),
    (["--video-each", "--no-video"], "error: --video-each conflicts with --no-video (which "
     "renders no video)"),
    (["--videos", "v", "--no-video"], "error: --videos conflicts with --no-video (which "
     "renders no video)"),
    (["--actuators", "thrusters"], "error: --actuators thrusters conflicts with the 6-DOF "
     "study (its cases move the thrust line off the centre of gravity, which thrusters, each "
     "at its own position, do not have): add --dof 3"),
    (["--actuators", "thrusters", "--dof", "6"], "error: --actuators thrusters conflicts "
     "with the 6-DOF study (its cases move the thrust line off the centre of gravity, which "
     "thrusters, each at its own position, do not have): add --dof 3"),
    (["--figure-format", "svg", "--no-figures"], "error: --figure-format conflicts with "
     "--no-figures (which draws no figures)"),
    (["--figure-format", "svg,svg"], "error: argument --figure-format: 'svg,svg': expected a "
     "comma list of png, svg, each once"),
    (["--figure-format", "pdf"], "error: argument --figure-format: 'pdf': expected a comma "
     "list of png, svg"),
])
def test_conflicting_options_are_refused(argv, line, refused):
    assert refused(argv) == line


# --- config files -----------------------------------------------------------------------
def test_a_wrong_type_in_the_config_names_the_toml_field(refused, tmp_path):
    path = tmp_path / "study.toml"
    path.write_text("[scenario]\nseed = true\n")
    assert refused(["--config", str(path)]) == (
        f"error: {path}: [scenario] seed=True is invalid: expected an integer")
    path.write_text("[vehicle]\nmass = -1.0\n")
    assert refused(["--config", str(path)]).startswith(
        f"error: {path}: [vehicle] mass=-1.0 is invalid: expected")


@pytest.mark.parametrize("text", [
    "[scenario]\neta0 = " + "[" * 2000 + "1" + "]" * 2000 + "\n",
    "[vehicle]\nmass = " + "{a = " * 2000 + "1" + "}" * 2000 + "\n",
    "[scenario." + ".".join(["a"] * 2000) + "]\nx = 1\n",
])
def test_deeply_nested_config_is_one_line(text, refused, tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text(text)
    line = refused(["--config", str(path)])
    assert line.startswith(f"error: {path}: nesting=")
    assert line.endswith("is invalid: expected tables and arrays nested at most 16 deep")


# --- MUJOCO_GL --------------------------------------------------------------------------
def _run_cli(args, tmp_path, gl="bogus"):
    env = {**os.environ, "MUJOCO_GL": gl}
    return subprocess.run([sys.executable, "-m", "auv_mujoco.run", *args], cwd=tmp_path,
                          env={**env, "PYTHONPATH": str(ROOT)}, capture_output=True,
                          text=True, timeout=300)


def test_an_invalid_mujoco_gl_only_matters_for_videos(tmp_path):
    proc = _run_cli(["--help"], tmp_path)
    assert proc.returncode == 0 and "--no-video" in proc.stdout and not proc.stderr
    proc = _run_cli(["--duration", "0.01", "--controller", "hybrid", "--noise-run", "0",
                     "--no-sat", "--fluid", "none", "--dof", "3", "--workers", "2", "--no-video",
                     "--no-figures", "--quiet", "--out", "ok"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert {p.name for p in (tmp_path / "ok").iterdir() if p.is_dir()} == {
        "analytic-hybrid", "mujoco-hybrid"}
    proc = _run_cli(["--duration", "0.01", "--out", "video"], tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        "error: MUJOCO_GL='bogus' is invalid: expected egl or osmesa (off-screen), glfw or "
        "glx (with a display), or unset, to render a video (or run with --no-video)"]
    assert not (tmp_path / "video").exists()


@pytest.mark.parametrize("option", ["--controller", "--engine", "--camera", "--duration"])
def test_a_huge_value_is_echoed_shortened(option, capsys):
    from auv_mujoco.run import main

    assert main([option, "x" * 100_000]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and len(err) < 300
    assert f"argument {option}: " in err and "'" + "x" * 60 + "...'" in err


def test_a_thrust_line_off_the_centre_with_thrusters_is_refused_by_the_scenario():
    with pytest.raises(ConfigError) as info:
        Scenario(vehicle="free", thrust_offset=(0.0, 0.0, -0.1), actuators="thrusters")
    assert str(info.value) == ("Scenario.thrust_offset=(0.0, 0.0, -0.1) is invalid: expected "
                               "(0, 0, 0) with thrusters (each thruster has its own position)")
