"""``python -m marsnet ...``: the ``marsnet`` command."""

from ._cli import main

main()
