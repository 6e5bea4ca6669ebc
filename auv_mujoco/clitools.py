"""What every command line of the package shares: one-line usage errors, values echoed
shortened, ``--version``."""

from __future__ import annotations

import argparse
import re

from auv_mujoco.versions import package_version

__all__ = ["CommandParser"]

_LONG_QUOTED = re.compile(r"'([^'\n]{60})[^'\n]{20,}'")


class CommandParser(argparse.ArgumentParser):
    """argparse with a usage error as one line on stderr (exit status 2, no usage
    block), a long value echoed shortened, raw description formatting and
    ``--version``."""

    def __init__(self, prog: str, description: str, epilog: str | None = None):
        super().__init__(prog=prog, description=description, epilog=epilog,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
        self.add_argument("--version", action="version",
                          version=f"auv_mujoco {package_version()}")

    def error(self, message: str):
        message = _LONG_QUOTED.sub(lambda m: f"'{m.group(1)}...'", " ".join(message.split()))
        self.exit(2, f"error: {message}\n")
