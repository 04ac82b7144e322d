"""``python -m hexapod_cosim``: see :mod:`hexapod_cosim.cli`."""

import sys

from .cli import main

sys.exit(main())
