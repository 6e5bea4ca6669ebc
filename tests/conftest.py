"""What every test file shares.

Hypothesis's per-example deadline is a timing assertion (the first example of a file run
alone includes numba's compilation of the law it calls), and timings belong in
``benchmarks/``, not in tests: the profile below turns it off for every file, so each
file passes run alone as in the full run.
"""

from hypothesis import settings

settings.register_profile("auv_mujoco", deadline=None)
settings.load_profile("auv_mujoco")
