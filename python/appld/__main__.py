"""`python -m appld`: the command line."""

import sys

from appld.cli import main

sys.exit(main())
