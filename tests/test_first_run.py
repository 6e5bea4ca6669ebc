"""A tidy first run: no GLFW warning on a headless machine, videos from a plain script,
examples writing under runs/."""

import importlib.util
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from auv_mujoco import glenv

ROOT = Path(__file__).resolve().parents[1]
_NO_DISPLAY = ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY")


def _headless_env(**extra) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in _NO_DISPLAY}
    return {**env, **extra}


@pytest.mark.parametrize("environ, platform, loadable, expected", [
    ({}, "linux", {"egl", "osmesa"}, "egl"),
    ({}, "linux", {"osmesa"}, "osmesa"),
    ({}, "linux", set(), None),
    ({"MUJOCO_GL": "glfw"}, "linux", {"egl"}, None),           # the user's choice stays
    ({"MUJOCO_GL": "nonsense"}, "linux", {"egl"}, None),       # ... even an invalid one
    ({"DISPLAY": ":0"}, "linux", {"egl"}, None),               # a display: GLFW works
    ({"WAYLAND_DISPLAY": "wayland-0"}, "linux", {"egl"}, None),
    ({"DISPLAY": ""}, "linux", {"egl"}, "egl"),                # empty is no display
    ({"PYOPENGL_PLATFORM": "osmesa"}, "linux", {"egl", "osmesa"}, "osmesa"),
    ({}, "darwin", {"egl"}, None),
    ({}, "win32", {"egl"}, None),
])
def test_backend_choice(environ, platform, loadable, expected):
    assert glenv.choose_backend(dict(environ), platform, loadable.__contains__) == expected
    assert glenv.OFFSCREEN_BACKENDS == ("egl", "osmesa")
    environ = dict(environ)
    if platform == "linux" and loadable == {"egl", "osmesa"} and not environ:
        assert glenv.configure(environ) == "egl" and environ == {"MUJOCO_GL": "egl"}


def test_backend_order_is_the_video_renderers():
    from auv_mujoco.render.backend import BACKENDS

    assert glenv.OFFSCREEN_BACKENDS == BACKENDS


_RENDER_WITHOUT_DISPLAY = """
import os
from auv_mujoco import suite
env = suite.load("track_circle", {"random": 0, "time_limit": 0.1})
env.reset()
frame = env.physics.render(48, 64, camera_id="overview")
print(os.environ["MUJOCO_GL"], frame.shape, float(frame.std()) > 1.0)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux display variables")
def test_headless_suite_import_picks_an_offscreen_backend_without_a_warning():
    backend = glenv.choose_backend(_headless_env())
    if backend is None:
        pytest.skip("neither EGL nor OSMesa can be loaded here")
    proc = subprocess.run([sys.executable, "-W", "default", "-c", _RENDER_WITHOUT_DISPLAY],
                          env=_headless_env(), capture_output=True, text=True, timeout=120,
                          check=False, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == [backend, "(48,", "64,", "3)", "True"]
    assert proc.stderr == ""  # no GLFW "DISPLAY missing" warning, nothing else


_PLAIN_SCRIPT = """
from pathlib import Path

from auv_mujoco import simulate
from auv_mujoco.render import RenderSettings, render_video

with open("runs.txt", "a") as log:  # one line each time this script's body runs
    log.write("run\\n")
result = simulate("hybrid", "analytic", duration=0.5)
path = render_video([result], Path("videos") / "plain.mp4",
                    RenderSettings(width=48, height=32, fps=10, speed=1.0, workers=1))
print("wrote", path)
"""


def test_render_video_from_a_plain_script_without_a_main_guard(tmp_path):
    """The render workers do not re-import the script: it runs once and the video is
    written (spawn would otherwise run it again in every worker and break the pool)."""
    script = tmp_path / "plain.py"
    script.write_text(textwrap.dedent(_PLAIN_SCRIPT))
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=180, check=False)
    if proc.returncode != 0 and "no off-screen OpenGL backend works" in proc.stderr:
        pytest.skip(proc.stderr.strip().splitlines()[-1])
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "runs.txt").read_text() == "run\n"
    video = tmp_path / "videos" / "plain.mp4"
    assert proc.stdout.strip() == f"wrote {Path('videos') / 'plain.mp4'}"
    assert video.stat().st_size > 500 and video.read_bytes()[4:8] == b"ftyp"


def test_suite_example_writes_under_runs():
    spec = importlib.util.spec_from_file_location("suite_episode",
                                                  ROOT / "examples" / "suite_episode.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    assert example._parser().parse_args([]).out.parts[0] == "runs"


def _example(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_examples_show_progress_per_step_unless_quiet(capsys):
    gym_example = _example("gym_episode")
    assert gym_example.main(["--seconds", "0.3", "--no-render", "--task", "StationKeep"]) == 0
    err = capsys.readouterr().err
    for label in ("random", "hybrid"):  # one bar per policy, on stderr, counting steps
        assert f"StationKeep / {label}: 100%" in err and "30/30" in err
    assert gym_example.main(["--seconds", "0.3", "--no-render", "--task", "StationKeep",
                             "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    suite_example = _example("suite_episode")
    args = suite_example._parser().parse_args(["--quiet"])
    assert args.quiet and not suite_example._parser().parse_args([]).quiet


def test_the_examples_refuse_what_they_would_clip_or_ignore(capsys):
    gym_example, suite_example = _example("gym_episode"), _example("suite_episode")
    assert "pid" not in gym_example.PLANE_CONTROLLERS  # a law for paths in depth only
    assert gym_example.PLANE_CONTROLLERS == suite_example.PLANE_CONTROLLERS
    for parser, argv in ((gym_example._parser(), ["--frames", "0"]),
                         (gym_example._parser(), ["--seconds", "nan"]),
                         (gym_example._parser(), ["--controller", "pid"]),
                         (suite_example._parser(), ["--strip", "0"]),
                         (suite_example._parser(), ["--seconds", "-1"])):
        with pytest.raises(SystemExit) as info:
            parser.parse_args(argv)
        assert info.value.code == 2
    capsys.readouterr()
    assert suite_example.main(["--strip", "3", "--out", "runs/x.mp4"]) == 2
    assert capsys.readouterr().err == ("error: --strip is for a .png --out (a video has every "
                                       "frame)\n")
