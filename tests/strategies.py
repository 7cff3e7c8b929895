"""Hypothesis strategies of the property suite.

The one copy lives in :mod:`rollslip_analytic.check.properties.strategies` (so that
``rollslip verify`` draws the same examples); this module re-exports it for the tests.
"""

from rollslip_analytic.check.properties.cases import Case  # noqa: F401
from rollslip_analytic.check.properties.strategies import (  # noqa: F401
    cases,
    disk_params,
    initial_states,
    numeric_cases,
)

__all__ = ["Case", "cases", "disk_params", "initial_states", "numeric_cases"]
