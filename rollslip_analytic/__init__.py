"""rollslip_analytic: exact piecewise solution of the forced roll-slip disk oscillator."""

from .params import DiskParams
from .regimes import Regime
from .solution import EndReason, Segment, Solution
from .closed_form import ClosedForm
from .events import EventSearchError
from .solver import SegmentLimitError, solve
from .numeric import solve_ode
from .analysis import SteadyStateMetrics, SweepResult, steady_state_metrics, sweep
from .store import SweepStore

__all__ = ["DiskParams", "Regime", "EndReason", "Segment", "Solution", "ClosedForm", "solve",
           "solve_ode", "EventSearchError", "SegmentLimitError",
           "steady_state_metrics", "SteadyStateMetrics", "sweep", "SweepResult", "SweepStore"]

__version__ = "0.1.0"
