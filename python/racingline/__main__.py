"""``python -m racingline``: the command line (same as the ``racingline`` script)."""

import sys

from .cli import main

sys.exit(main())
