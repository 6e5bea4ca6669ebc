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
"""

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
