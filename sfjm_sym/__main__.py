"""``python -m sfjm_sym`` runs the ``sfjm`` CLI."""

import sys

from sfjm_sym.cli import main

sys.exit(main())
