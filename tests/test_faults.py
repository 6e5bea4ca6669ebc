"""Faults provoked for real: each ends in one line, a non-zero exit code, no
half-written output, and keeps finished results."""

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from auv_mujoco import Result, simulate

ROOT = Path(__file__).resolve().parents[1]
QUICK = ["--controller", "hybrid", "--engine", "analytic", "--noise-run", "0", "--no-sat",
         "--fluid", "none", "--quiet", "--no-figures"]


def _cli(args, *, env=None, timeout=240):
    full_env = {**os.environ, **(env or {})}
    return subprocess.run([sys.executable, "-m", "auv_mujoco.run", *args], cwd=ROOT,
                          env=full_env, capture_output=True, text=True, timeout=timeout)


def _one_error_line(proc) -> str:
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    return lines[0]


def _leftovers(directory: Path) -> list[Path]:
    return [p for p in directory.rglob("*") if p.is_file() and p.name.endswith(".tmp")]


def _assert_complete(directory: Path, rows: int) -> None:
    for p in directory.rglob("*"):
        if p.suffix == ".json":
            json.loads(p.read_text())
        elif p.name == "trajectory.parquet":
            assert Result.load(p.parent).table().shape == (rows, 13)


@contextlib.contextmanager
def _tmpfs(path: Path, options: str):
    path.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(path)],
                             capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({mounted.stderr.strip()})")
    try:
        yield path
    finally:
        subprocess.run(["umount", str(path)], capture_output=True)


def test_no_gl_backend(tmp_path):
    # libglvnd finds no EGL vendor; OSMesa is absent or broken the same way
    env = {"__EGL_VENDOR_LIBRARY_DIRS": str(tmp_path / "none"), "MUJOCO_GL": "egl",
           "PYOPENGL_OSMESA_LIBRARY": str(tmp_path / "none" / "libOSMesa.so")}
    proc = _cli([*QUICK, "--duration", "1", "--out", str(tmp_path / "out")], env=env)
    if proc.returncode == 0:
        pytest.skip("OSMesa still works here: the environment has a GL backend")
    assert proc.returncode == 2
    line = _one_error_line(proc)
    assert "egl" in line.lower() and "osmesa" in line.lower() and "--no-video" in line
    assert not list((tmp_path / "out").rglob("trajectory.parquet"))  # failed before any run


def test_no_ffmpeg_binary(tmp_path):
    proc = _cli([*QUICK, "--duration", "1", "--out", str(tmp_path / "out")],
                env={"IMAGEIO_FFMPEG_EXE": str(tmp_path / "missing" / "ffmpeg")})
    assert proc.returncode == 2
    line = _one_error_line(proc)
    assert line.startswith("error: no usable ffmpeg binary at") and "--no-video" in line
    assert not list((tmp_path / "out").rglob("trajectory.parquet"))


def test_read_only_output_directory(tmp_path):
    if os.geteuid() != 0:
        target = tmp_path / "ro"
        target.mkdir()
        target.chmod(0o555)
        ctx = contextlib.nullcontext(target)
    else:  # root writes through permission bits: make the file system itself read-only
        ctx = _tmpfs(tmp_path / "ro", "ro,size=1m")
    with ctx as target:
        proc = _cli([*QUICK, "--no-video", "--duration", "1", "--out", str(target / "out")])
    assert proc.returncode == 2
    line = _one_error_line(proc)
    assert line.startswith("error: --out=") and "a directory this user can write" in line


def test_full_output_directory(tmp_path):
    with _tmpfs(tmp_path / "small", "size=256k") as target:
        out = target / "out"
        proc = _cli([*QUICK, "--no-video", "--duration", "20", "--out", str(out)])
        assert proc.returncode == 1
        line = _one_error_line(proc)
        assert line.startswith("error:") and "No space left on device" in line
        assert not _leftovers(target)
        _assert_complete(out, 20001)


def test_mujoco_warning_during_a_run(tmp_path):
    config = tmp_path / "bad.toml"
    config.write_text("[scenario]\nnu0 = [1e160, 0.0, 0.0]\n"
                      "velocity_limit = 1e300\nposition_limit = 1e300\n")
    proc = _cli(["--controller", "pd", "--engine", "mujoco", "--noise-run", "0", "--no-sat",
                 "--fluid", "none", "--quiet", "--no-video", "--duration", "1",
                 "--config", str(config), "--out", str(tmp_path / "out")])
    assert proc.returncode == 1
    line = _one_error_line(proc)
    assert "diverged at t=0 s (step 0): BADQVEL" in line and "MuJoCo warning" in line
    assert not _leftovers(tmp_path)


def _default_sigint():
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_sigint_during_a_render(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "auv_mujoco.run", "--controller", "fsmc,hybrid", "--engine",
         "analytic", "--noise-run", "0", "--no-sat", "--fluid", "none", "--quiet",
         "--no-figures", "--duration", "60", "--speed", "1", "--width", "160",
         "--height", "120", "--out", str(out)],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True, preexec_fn=_default_sigint)
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and not _leftovers(out / "videos" if
                                                           (out / "videos").exists() else out):
        time.sleep(0.05)
    assert _leftovers(out), "the render never started"
    time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1].startswith("interrupted")
    assert "Traceback" not in err
    assert not _leftovers(out)
    assert not list(out.rglob("*.mp4"))  # the video was not finished: nothing half-written
    _assert_complete(out, 60_001)  # the finished simulations are kept, whole
    assert len(list(out.rglob("trajectory.parquet"))) == 2


@pytest.mark.parametrize("engine", ["analytic", "mujoco"])
def test_byte_identical_trajectories_and_metadata(engine, tmp_path):
    kwargs = dict(duration=1.0, seed=5, noise_std=2.0)
    for name in ("a", "b"):
        result = simulate("hybrid", engine, **kwargs)
        result.save(tmp_path / name)
        result.save(tmp_path / name / "csv", format="csv")
    for file in ("trajectory.parquet", "csv/trajectory.csv"):
        first, second = ((tmp_path / n / file).read_bytes() for n in ("a", "b"))
        assert first == second, file
    meta = json.loads((tmp_path / "a" / "metadata.json").read_text())
    assert meta["seed"] == 5 and len(meta["config_hash"]) == 16
    assert {"auv_mujoco", "mujoco", "numpy", "python"} <= set(meta["versions"])
    other = simulate("hybrid", engine, duration=1.0, seed=6, noise_std=2.0)
    assert other.metadata["config_hash"] != meta["config_hash"]
