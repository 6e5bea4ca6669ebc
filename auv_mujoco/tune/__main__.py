"""``python -m auv_mujoco.tune`` (see :mod:`auv_mujoco.tune.cli`)."""

import sys

from auv_mujoco.tune.cli import main

if __name__ == "__main__":
    sys.exit(main())
