"""rollslip_analytic: exact piecewise solution of the forced roll-slip disk oscillator."""

from ._version import __version__
from .model.params import DiskParams
from .model.regimes import Regime
from .model.waveforms import (GaitLoading, HarmonicFit, fit_harmonics, gait_like_curves,
                              loading_from_waveforms)
from .solution import EndReason, Segment, Solution
from .exact.closed_form import ClosedForm
from .model.errors import EventSearchError, SegmentLimitError
from .exact.solver import solve
from .studies.metrics import SteadyStateMetrics, steady_state_metrics
from .studies.result import SweepResult
from .studies.sweep import sweep
from .studies.steady import SteadyState, steady_state
from .studies.bifurcation import BifurcationDiagram, bifurcation_diagram
from .studies.attractor import AttractorMap, attractor_map
from .studies.field_sweep import FieldSweepResult, sweep_fields
from .studies.store import StoreError, SweepStore
from .studies.study_store import StudyStore
from .dynamics import (Branch, FourierCoefficients, LyapunovResult, MapJacobian, PeriodicOrbit,
                       PoincareMap, ShootingError, Spectrum, continue_orbit, find_periodic_orbit,
                       fourier_coefficients, lyapunov_exponents, poincare_map,
                       response_spectrum, switch_branch)

__all__ = ["DiskParams", "Regime", "EndReason", "Segment", "Solution", "ClosedForm", "solve",
           "solve_ode", "EventSearchError", "SegmentLimitError",
           "steady_state_metrics", "SteadyStateMetrics", "sweep", "SweepResult", "SweepStore",
           "StudyStore", "StoreError",
           "poincare_map", "PoincareMap", "MapJacobian", "find_periodic_orbit", "PeriodicOrbit",
           "ShootingError", "lyapunov_exponents", "LyapunovResult", "steady_state", "SteadyState",
           "bifurcation_diagram", "BifurcationDiagram", "attractor_map", "AttractorMap",
           "sweep_fields", "FieldSweepResult", "fourier_coefficients", "FourierCoefficients",
           "response_spectrum", "Spectrum", "continue_orbit", "Branch", "switch_branch",
           "fit_harmonics", "HarmonicFit", "loading_from_waveforms", "GaitLoading",
           "gait_like_curves"]


def __getattr__(name: str) -> object:
    # solve_ode (the numerical cross-check) imports scipy.integrate, the larger part of
    # the package's import time: loaded on first use
    if name == "solve_ode":
        from .check.numeric import solve_ode
        return solve_ode
    raise AttributeError(f"module 'rollslip_analytic' has no attribute {name!r}")
