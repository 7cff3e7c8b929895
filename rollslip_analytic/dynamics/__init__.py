"""Nonlinear dynamics of the roll-slip disk, exactly: the stroboscopic map with its
exact Jacobian (segment transition and saltation matrices) and the Lyapunov spectrum
from the exact tangent dynamics.

A layer on top of :mod:`rollslip_analytic.exact` (``docs/model.md`` sections 3, 5, 6).
"""

from .continuation import Branch, continue_orbit
from .branching import switch_branch
from .lyapunov import LyapunovResult, lyapunov_exponents
from .poincare import MapJacobian, PoincareMap, full_state, poincare_map, reduce_state
from .orbits import PeriodicOrbit, ShootingError, find_periodic_orbit
from .periodicity import detect_period, mirror_state
from .spectrum import FourierCoefficients, Spectrum, fourier_coefficients, response_spectrum

__all__ = ["poincare_map", "PoincareMap", "MapJacobian", "reduce_state", "full_state",
           "lyapunov_exponents", "LyapunovResult", "find_periodic_orbit", "PeriodicOrbit",
           "ShootingError", "detect_period", "mirror_state", "fourier_coefficients",
           "FourierCoefficients", "response_spectrum", "Spectrum", "continue_orbit", "Branch", "switch_branch"]
