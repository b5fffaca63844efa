"""``python -m reasoner.cli``: the ``tacnav`` command (the console entry point is :func:`reasoner.cli.main`)."""

import sys

from reasoner.cli import main

sys.exit(main())
