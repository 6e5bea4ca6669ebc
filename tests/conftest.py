"""What every test file shares.

Hypothesis's per-example deadline is a timing assertion (the first example of a file run
alone includes numba's compilation of the law it calls), and timings belong in
``benchmarks/``, not in tests: the profile below turns it off for every file, so each
file passes run alone as in the full run.

The default run is spread over two processes by pytest-xdist (``-n 2 --dist loadfile``
in pyproject.toml: a file's tests, and so its module fixtures, stay in one process).
A worker's temporary directories would sit one level deeper than a serial run's
(``.../pytest-N/popen-gw0/...``), and messages that echo a path are cut at a fixed
length: each worker takes its own ``.../pytest-N`` instead, as a serial run does.

Before the two processes start, two warm-up processes compile the four closed loops
(analytic and MuJoCo, planar and free) into numba's on-disk cache, the same binaries
the tests and their subprocesses then load. Without it a clean clone compiled the same
loop in several processes at once (a test process, the CLI jobs it starts and their
pool workers each found the cache empty), ~30 s of one core per loop each time. With a
warm cache the warm-up only loads it (a few seconds). A failed warm-up is not an
error here: the tests that use a loop compile it themselves and report what fails.
"""

import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import settings

settings.register_profile("auv_mujoco", deadline=None)
settings.load_profile("auv_mujoco")


@pytest.hookimpl(tryfirst=True)
def pytest_configure(config):
    given = getattr(config, "workerinput", None) and config.option.basetemp
    if given and Path(given).parent.parent.name.startswith("pytest-of-"):
        config.option.basetemp = None  # xdist's default, not a --basetemp of the user's
    if (not hasattr(config, "workerinput") and not config.option.collectonly
            and (getattr(config.option, "numprocesses", 0) or 0) > 1):
        _warm_up_the_compiled_loops(config.rootpath)


# One process per engine, each compiling its planar and its free loop (one signature
# each: every closed loop of the package passes the same types). They run side by side,
# one per core, while nothing else runs.
_WARM_UP = """
import sys
from auv_mujoco import simulate
simulate("hybrid", sys.argv[1], duration=0.01)
simulate("hybrid", sys.argv[1], duration=0.01, dof=6)
"""


def _warm_up_the_compiled_loops(root: Path, timeout: float = 900.0) -> None:
    procs = [subprocess.Popen([sys.executable, "-c", _WARM_UP, engine], cwd=root,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
             for engine in ("analytic", "mujoco")]
    for proc in procs:
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


# The files that take longest (a cold run on 2 cores, longest first): they start first,
# so the two processes finish together instead of one running the last long file alone.
# The other files follow in their usual order.
LONGEST_FIRST = ("test_six_dof.py", "test_workers.py", "test_docs.py", "test_first_run.py",
                 "test_tune.py", "test_six_dof_study.py", "test_faults.py", "test_run_cli.py",
                 "test_figures.py", "test_compiled_mujoco.py", "test_run_checks.py",
                 "test_fuzz.py", "test_result_integrity.py", "test_tune_integrity.py",
                 "test_mujoco_engine.py")


def pytest_collection_modifyitems(items):
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable


@pytest.fixture(scope="module")
def render_process():
    """One render process started like VideoRenderer's (spawned with the GL backend);
    the test is skipped where no off-screen backend works."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from auv_mujoco.errors import RenderError
    from auv_mujoco.render.backend import backend_environment, select_backend
    from auv_mujoco.render.worker import ping

    try:
        backend = select_backend()
    except RenderError as exc:
        pytest.skip(f"no off-screen OpenGL backend: {exc}")
    pool = ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"))
    try:
        with backend_environment(backend):
            pool.submit(ping).result()
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
