"""The laws package: one source for both paths, and an on-disk cache that never goes
stale (numba itself only watches the file defining a function)."""

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba", reason="the compiled laws need numba")

import auv_mujoco  # noqa: E402
from auv_mujoco import simulate  # noqa: E402
from auv_mujoco.compiled import analytic_loop as loop  # noqa: E402
from auv_mujoco.laws import jit  # noqa: E402

PACKAGE = Path(auv_mujoco.__file__).parent


def test_the_key_covers_every_law_file():
    assert {p.name for p in jit.law_files()} == {p.name for p in (PACKAGE / "laws").glob("*.py")}
    digest = hashlib.sha256()
    for path in sorted((PACKAGE / "laws").glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    assert jit.source_key() == digest.hexdigest()
    kernel = loop.run_planar_steps
    assert kernel._cache._index_key((), kernel.targetctx.codegen())[-1] == jit.source_key()


_PROBE = """
import numpy as np
from auv_mujoco.laws.control import sliding_force
from auv_mujoco.laws.records import LawParams, Vehicle
p = Vehicle(215.0, 265.0, 80.0, 70.0, 100.0, 50.0, 100.0, 200.0, 100.0)
law = LawParams(*([1.0] * 19), *([0] * 7), *([1.0] * 6))
x = np.array([0.0, 0.0, 0.3, 1.0, 0.5, 0.2])
print(repr(sliding_force(x, p, law, 1.0, 2.0, 0.1, 0.2, 0.5, -0.5, 0.3, 0.4)),
      sum(sliding_force.stats.cache_hits.values()))
"""


def test_an_edit_of_an_inlined_law_recompiles_its_cached_callers(tmp_path):
    """sliding_force (control.py) inlines earth_a0 (planar.py) and is cached on disk;
    an edit of planar.py alone must recompile it, not reuse the stale binary."""
    shutil.copytree(PACKAGE, tmp_path / "auv_mujoco",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "NUMBA_CACHE_DIR": str(tmp_path / "c")}

    def probe():
        out = subprocess.run([sys.executable, "-c", _PROBE], env=env, check=True, cwd=tmp_path,
                             capture_output=True, text=True).stdout
        value, hits = out.rsplit(maxsplit=1)
        return value, int(hits)

    first = probe()
    assert probe() == (first[0], 1)  # the second process loads the cached binary
    plant = tmp_path / "auv_mujoco" / "laws" / "planar.py"
    law = "d_u = p.lin_u + p.quad_u * abs(u)"
    plant.write_text(plant.read_text().replace(law, "d_u = 2.0 * p.lin_u + p.quad_u * abs(u)"))
    edited = probe()
    assert edited[1] == 0 and edited[0] != first[0]  # recompiled, with the edited law


def test_readable_path_without_jit_is_bit_identical():
    """NUMBA_DISABLE_JIT=1 runs the laws as plain Python: the same trajectory bits."""
    code = ("import hashlib, numpy as np\nfrom auv_mujoco import simulate\n"
            "r = simulate('{c}', duration=0.3, compiled=False{kw})\n"
            "print(hashlib.sha256(np.concatenate([r.eta, r.nu, r.tau], 1).tobytes())"
            ".hexdigest())")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1",
           "PYTHONPATH": str(PACKAGE.parent)}
    for controller, kw in (("hybrid", ", surface='caputo', yaw='hold'"),
                           ("fsmc", ", equivalent='paper'"), ("pd", "")):
        out = subprocess.run([sys.executable, "-c", code.format(c=controller, kw=kw)],
                             env=env, check=True, capture_output=True, text=True).stdout
        r = simulate(controller, duration=0.3, **eval(f"dict({kw.lstrip(', ')})"))
        expected = hashlib.sha256(np.concatenate([r.eta, r.nu, r.tau], 1).tobytes())
        assert out.strip() == expected.hexdigest(), controller
