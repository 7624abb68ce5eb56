"""``python -m robopose`` runs the command line."""

import sys

from robopose.cli.main import main

sys.exit(main())
