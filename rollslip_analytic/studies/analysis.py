"""Transitional alias (issue 9): ``bench/core.py`` still imports
``steady_state_metrics`` from here.  The metrics live in
:mod:`rollslip_analytic.studies.metrics` and the sweeps in
:mod:`rollslip_analytic.studies.sweep`; delete this module once the benchmark
imports from ``studies.metrics``.
"""

from .metrics import steady_state_metrics

__all__ = ["steady_state_metrics"]
