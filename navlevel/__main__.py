"""``python -m navlevel``: see :mod:`navlevel.demo`."""

import sys

from .demo import main

sys.exit(main())
