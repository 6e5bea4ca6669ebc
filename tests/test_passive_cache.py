"""The compiled MuJoCo passive callback is cached on disk like the compiled loops: a
second process loads it (and steps MuJoCo with it), an edit of a law recompiles it."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("numba", reason="the compiled callback needs numba")

import auv_mujoco  # noqa: E402
from auv_mujoco import simulate  # noqa: E402
from auv_mujoco.mujoco.model import _models_dir  # noqa: E402

PACKAGE = Path(auv_mujoco.__file__).parent

_PROBE = """
import sys
from auv_mujoco.mujoco import capi
print(capi._compiled()[0].cache_hits)
if sys.argv[1] == "step":
    from auv_mujoco import simulate
    print(repr(simulate("hybrid", "mujoco", duration=0.01, compiled=False).eta[-1].tolist()))
"""


def test_passive_callback_loads_from_the_cache_and_an_edit_recompiles_it(tmp_path):
    shutil.copytree(PACKAGE, tmp_path / "auv_mujoco",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "NUMBA_CACHE_DIR": str(tmp_path / "c"),
           "AUV_MUJOCO_MODELS": str(_models_dir())}

    def probe(step=""):
        return subprocess.run([sys.executable, "-c", _PROBE, step], env=env, check=True,
                              cwd=tmp_path, capture_output=True, text=True).stdout.split("\n")

    assert probe() == ["0", ""]  # compiled
    expected = repr(simulate("hybrid", "mujoco", duration=0.01, compiled=False).eta[-1].tolist())
    assert probe("step") == ["1", expected, ""]  # loaded, and MuJoCo steps alike with it
    hydro = tmp_path / "auv_mujoco" / "laws" / "hydro.py"
    hydro.write_text(hydro.read_text() + "\n# edited\n")
    assert probe() == ["0", ""]  # recompiled
