"""rollslip_analytic: exact piecewise solution of the forced roll-slip disk oscillator."""

from .params import DiskParams
from .regimes import Regime
from .solution import EndReason, Segment, Solution
from .closed_form import ClosedForm
from .events import EventSearchError
from .solver import SegmentLimitError, solve
from .numeric import solve_ode

__all__ = ["DiskParams", "Regime", "EndReason", "Segment", "Solution", "ClosedForm", "solve",
           "solve_ode", "EventSearchError", "SegmentLimitError"]

__version__ = "0.1.0"
