"""The ``marsnet`` command installed by the wheel: the same program as the Rust binary."""

import sys

from . import _native


def main() -> None:
    """Run ``marsnet`` with this process's arguments and exit with its code."""
    sys.exit(_native.cli(["marsnet", *sys.argv[1:]]))


if __name__ == "__main__":
    main()
