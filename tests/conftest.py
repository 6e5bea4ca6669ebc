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
