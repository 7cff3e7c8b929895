"""rollslip_analytic: exact piecewise solution of the forced roll-slip disk oscillator."""

from .params import DiskParams
from .regimes import Regime
from .solution import EndReason, Segment, Solution

__all__ = ["DiskParams", "Regime", "EndReason", "Segment", "Solution"]

__version__ = "0.1.0"
