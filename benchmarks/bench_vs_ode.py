"""The exact solver against scipy's ODE integrators: work-precision, events, scaling.

Usage::

    python benchmarks/bench_vs_ode.py [--full] [--repeats N] [--out DIR] [--no-plot]

The same as ``rollslip bench``; the command line lives in
:mod:`rollslip_analytic.cli.bench` and the benchmark in :mod:`rollslip_analytic.bench`
(its package docstring explains the scenarios, competitors, reference and
measures).  Writes ``bench_vs_ode.json``, ``bench_vs_ode.md`` and
``work_precision.png`` to ``benchmarks/out/`` by default (created if missing;
its parent must exist), each stating the commit and this command.
"""

import os
import sys

try:
    from rollslip_analytic.cli.bench import main
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from rollslip_analytic.cli.bench import main

if __name__ == "__main__":
    sys.exit(main())
