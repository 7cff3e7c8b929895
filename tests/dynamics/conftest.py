"""Test support for ``rollslip_analytic.dynamics``.

Until the stroboscopic map (``rollslip_analytic.dynamics.poincare``, with its exact
Jacobian) is in the tree, a stand-in with the same interface is installed here, for
the tests only: the map from :func:`rollslip_analytic.solve` and a Jacobian from central
finite differences on the manifold of the section point's regime (2-D on the rolling
manifold ``vc = 0``, coordinates ``(x, x')`` with ``theta' = x'/R``; 3-D otherwise).
Nothing of it ships; once the real module imports, it is used instead.
"""

from __future__ import annotations

import sys
import types
from typing import NamedTuple

import numpy as np

try:  # the real map, once it is in the tree
    import rollslip_analytic.dynamics.poincare  # noqa: F401
    STAND_IN = False
except ImportError:
    STAND_IN = True

if STAND_IN:
    from rollslip_analytic import Solution, solve
    from rollslip_analytic.model.regimes import Regime
    from rollslip_analytic.model.switching import initial_regime

    #: Finite-difference step, relative to the state scale: the stand-in is only
    #: used away from grazing, where the map is smooth; 1e-6 balances truncation
    #: (h^2 ~ 1e-12) against rounding (1e-16 / 1e-6 ~ 1e-10).
    _H = 1e-6

    def reduce_state(y) -> np.ndarray:
        y = np.asarray(y, dtype=float)
        return np.array([y[0], y[1], y[3]])

    def full_state(z, theta: float = 0.0) -> tuple:
        return (float(z[0]), float(z[1]), float(theta), float(z[2]))

    class MapJacobian(NamedTuple):
        z_next: np.ndarray
        J: np.ndarray
        manifold: str
        regimes: tuple
        solution: Solution

    class PoincareMap:
        def __init__(self, params, periods: int = 1, phase: float = 0.0) -> None:
            self.params, self.periods, self.phase = params, int(periods), float(phase)
            self.period = params.period

        def t_section(self, n: int = 0) -> float:
            return (n + self.phase) * self.period

        def _run(self, z, n: int) -> Solution:
            t0 = self.t_section(n)
            return solve(self.params, t0 + self.periods * self.period, full_state(z), t0)

        def __call__(self, z, n: int = 0) -> np.ndarray:
            return reduce_state(self._run(z, n).y_end)

        def jacobian(self, z, n: int = 0) -> MapJacobian:
            z = np.asarray(z, dtype=float)
            t0 = self.t_section(n)
            rolling = initial_regime(self.params, t0, full_state(z)) is Regime.ROLL
            R = self.params.R
            sol = self._run(z, n)
            z_next = reduce_state(sol.y_end)
            if rolling:
                u = z[:2]
                lift = lambda u: np.array([u[0], u[1], u[1] / R])  # noqa: E731
                scale = np.array([max(1.0, abs(u[0])), max(1.0, abs(u[1]))])
                J = np.empty((2, 2))
                for j in range(2):
                    h = _H * scale[j]
                    e = np.zeros(2)
                    e[j] = h
                    J[:, j] = (self(lift(u + e), n)[:2] - self(lift(u - e), n)[:2]) / (2 * h)
            else:
                scale = np.maximum(1.0, np.abs(z))
                J = np.empty((3, 3))
                for j in range(3):
                    h = _H * scale[j]
                    e = np.zeros(3)
                    e[j] = h
                    J[:, j] = (self(z + e, n) - self(z - e, n)) / (2 * h)
            regimes = tuple(r.value for r in sol.regimes)
            return MapJacobian(z_next, J, "roll" if rolling else "slip", regimes, sol)

    def poincare_map(params, periods: int = 1, phase: float = 0.0) -> PoincareMap:
        return PoincareMap(params, periods, phase)

    _mod = types.ModuleType("rollslip_analytic.dynamics.poincare")
    _mod.__doc__ = "Test stand-in for the stroboscopic map (tests/dynamics/conftest.py)."
    for _name in ("reduce_state", "full_state", "MapJacobian", "PoincareMap", "poincare_map"):
        setattr(_mod, _name, globals()[_name])
    sys.modules["rollslip_analytic.dynamics.poincare"] = _mod
