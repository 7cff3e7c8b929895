"""The three regimes of motion and the algebra shared by every solver.

A regime is one of rolling (contact velocity ``vc = 0``), positive slip
(``vc > 0``) and negative slip (``vc < 0``).  Inside a regime the motion of
the centre, ``y = x - L``, obeys a linear ODE with constant coefficients::

    y'' + p y' + q y = A sin(omega t) + C

rolling:  ``(p, q, A, C) = (c, k, F, 0) / m_eff``
slip s:   ``(p, q, A, C) = (c/m, k/m, F/m, -s mu_k g)``

This module only holds these coefficients and the force formulas that follow
from MODEL.md section 3; it knows nothing about how a solution is computed.
"""

from __future__ import annotations

import enum
from typing import NamedTuple

import numpy as np

from .params import DiskParams

__all__ = ["TIE_BAND", "Regime", "LinearCoefficients", "linear_coefficients", "rolling_force",
           "contact_velocity", "contact_force"]


#: Relative width of the boundary tie band of the switching rule (MODEL.md section 6):
#: at ``vc = 0`` a rolling force with ``| |P_r| - mu_s m g | <= TIE_BAND * mu_s m g``
#: is "on the boundary", and the direction in which ``|P_r|`` is moving decides:
#: outward -> slip in direction ``sign(P_r)``, inward (or stationary) -> roll.
#: Both solvers of the package use this value; it is far wider than the float64
#: error of an analytic event (~1e-15 relative) and narrower than any physical margin.
TIE_BAND = 1e-9


class Regime(str, enum.Enum):
    """Regime of motion.  ``Regime("roll")``, ``Regime("slip+")``, ``Regime("slip-")``."""

    ROLL = "roll"
    SLIP_POS = "slip+"
    SLIP_NEG = "slip-"

    @property
    def sign(self) -> int:
        """``0`` for rolling, ``+1``/``-1`` for the slip direction ``sign(vc)``."""
        return _SIGN[self]

    @property
    def is_slip(self) -> bool:
        return self is not Regime.ROLL

    @classmethod
    def slip(cls, s: int) -> "Regime":
        """The slip regime of direction ``s`` (``+1`` or ``-1``)."""
        if s > 0:
            return cls.SLIP_POS
        if s < 0:
            return cls.SLIP_NEG
        raise ValueError(f"slip direction s must be +1 or -1, got {s!r}")

    def __str__(self) -> str:  # "roll" rather than "Regime.ROLL"
        return self.value


_SIGN = {Regime.ROLL: 0, Regime.SLIP_POS: 1, Regime.SLIP_NEG: -1}


class LinearCoefficients(NamedTuple):
    """``y'' + p y' + q y = A sin(omega t) + C`` and ``theta'' = theta_acc`` (slip only)."""

    p: float
    q: float
    A: float
    C: float
    omega: float
    theta_acc: float


def linear_coefficients(params: DiskParams, regime: Regime) -> LinearCoefficients:
    """Coefficients of the regime's linear ODE in ``y = x - L`` (SI units, time in s)."""
    regime = Regime(regime)
    if regime is Regime.ROLL:
        me = params.m_eff
        return LinearCoefficients(params.c / me, params.k / me, params.F / me, 0.0,
                                  params.omega, 0.0)
    s = regime.sign
    m = params.m
    return LinearCoefficients(params.c / m, params.k / m, params.F / m,
                              -s * params.mu_k * params.g, params.omega,
                              s * params.mu_k * m * params.g * params.R / params.I)


def rolling_force(params: DiskParams, t, x, x_dot):
    """Contact force rolling would need at this state, ``P_r = (1-gamma) Q``, with
    ``Q = F sin(omega t) - c x' - k (x - L)``; positive when it points in -x.
    Works elementwise on arrays."""
    q_applied = params.F * np.sin(params.omega * np.asarray(t, dtype=float)) \
        - params.c * np.asarray(x_dot, dtype=float) - params.k * (np.asarray(x, dtype=float) - params.L)
    return params.one_minus_gamma * q_applied


def contact_velocity(params: DiskParams, x_dot, theta_dot):
    """``vc = x' - R theta'``."""
    return np.asarray(x_dot, dtype=float) - params.R * np.asarray(theta_dot, dtype=float)


def contact_force(params: DiskParams, regime: Regime, t, x, x_dot):
    """The actual contact force ``P``: ``P_r`` while rolling, ``s mu_k m g`` while slipping."""
    regime = Regime(regime)
    if regime is Regime.ROLL:
        return rolling_force(params, t, x, x_dot)
    return np.full(np.shape(np.asarray(t, dtype=float)), regime.sign * params.kinetic_force)
