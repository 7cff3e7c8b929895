"""``python -m rollslip_analytic``: the ``rollslip`` command line."""

import sys

from .cli import main

sys.exit(main())
