"""``python -m fricjam``: the command line (see :mod:`fricjam.cli`)."""
import sys

from fricjam.cli import main

sys.exit(main())
