"""``python -m reasoner.cli``: the ``tacnav`` command (the console entry point is :func:`reasoner.cli.main`)."""

import sys

from reasoner.cli import main

if __name__ == "__main__":
    sys.exit(main())
