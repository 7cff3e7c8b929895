"""``python -m rollslip_analytic``: the ``rollslip`` command line."""

import sys

from .cli.main import main

sys.exit(main())
