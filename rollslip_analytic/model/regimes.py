"""The three regimes of motion and the algebra shared by every solver.

A regime is one of rolling (contact velocity ``vc = 0``), positive slip
(``vc > 0``) and negative slip (``vc < 0``).  Inside a regime the motion of
the centre, ``y = x - L``, obeys a linear ODE with constant coefficients::

    y'' + p y' + q y = A sin(omega t) + C

rolling:  ``(p, q, A, C) = (c, k, F, 0) / m_eff``
slip s:   ``(p, q, A, C) = (c/m, k/m, F/m, -s mu_k g)``

(``docs/model.md`` section 3 for the equations, section 5 for their closed
forms).  A preload ``F_mean`` adds ``F_mean / m_eff`` (rolling), ``F_mean / m``
(slip) to ``C``; a constant normal load ``N_mean`` makes the slip's ``-s mu_k g``
read ``-s mu_k N_mean / m`` (and ``theta'' = s mu_k N_mean R / I``).  Further
harmonics and a varying normal load add sinusoids of ``j omega`` to the right-hand
side; they are not constant coefficients and are not held here.  This module only
holds these coefficients and the force formulas that
follow from the model; it knows nothing about how a solution is computed.
"""

from __future__ import annotations

import enum
from typing import Any, NamedTuple, cast

import numpy as np

from .forces import contact_velocity_array, kinetic_friction, rolling_force_array
from .params import DiskParams

__all__ = ["Regime", "REGIME_BY_CODE", "REGIME_CODE", "LinearCoefficients", "linear_coefficients", "rolling_force",
           "contact_velocity", "contact_force"]


class Regime(str, enum.Enum):
    """Regime of motion (``docs/model.md`` sections 3 and 6).

    A ``str`` enum, so ``Regime("slip+") is Regime.SLIP_POS`` and a regime
    compares equal to its value; ``str(regime)`` is the value.

    Attributes
    ----------
    ROLL : "roll"
        Rolling without slip: ``vc = x' - R theta' = 0``, the contact force is
        the rolling force ``P_r`` with ``|P_r| <= mu_s m g``.
    SLIP_POS : "slip+"
        Slipping with ``vc > 0``; the contact force is ``+mu_k m g``.
    SLIP_NEG : "slip-"
        Slipping with ``vc < 0``; the contact force is ``-mu_k m g``.
    """

    ROLL = "roll"
    SLIP_POS = "slip+"
    SLIP_NEG = "slip-"

    @property
    def sign(self) -> int:
        """``0`` for rolling, ``+1``/``-1`` for the slip direction ``sign(vc)``."""
        return _SIGN[self]

    @property
    def is_slip(self) -> bool:
        """Whether this is one of the two slip regimes."""
        return self is not Regime.ROLL

    @classmethod
    def slip(cls, s: int) -> "Regime":
        """The slip regime of direction ``s``.

        Parameters
        ----------
        s : int
            ``+1`` or ``-1`` (any positive or negative number).

        Returns
        -------
        Regime
            :attr:`SLIP_POS` or :attr:`SLIP_NEG`.

        Raises
        ------
        ValueError
            For ``s == 0``.
        """
        if s > 0:
            return cls.SLIP_POS
        if s < 0:
            return cls.SLIP_NEG
        raise ValueError(f"slip direction s must be +1 or -1, got {s!r}")

    def __str__(self) -> str:  # "roll" rather than "Regime.ROLL"
        return self.value


_SIGN = {Regime.ROLL: 0, Regime.SLIP_POS: 1, Regime.SLIP_NEG: -1}

#: The integer code of each regime in array storage (``int8`` columns of a
#: segment table): ``0`` roll, ``1`` slip+, ``2`` slip-.  The one place these
#: codes are defined; :data:`REGIME_BY_CODE` is the inverse.
REGIME_CODE = {Regime.ROLL: 0, Regime.SLIP_POS: 1, Regime.SLIP_NEG: 2}
#: The regime of each code of :data:`REGIME_CODE` (a tuple indexed by code).
REGIME_BY_CODE = (Regime.ROLL, Regime.SLIP_POS, Regime.SLIP_NEG)


class LinearCoefficients(NamedTuple):
    """``y'' + p y' + q y = A sin(omega t) + C`` and ``theta'' = theta_acc`` (slip only).

    ``p`` [1/s], ``q`` [1/s^2], ``A`` and ``C`` [m/s^2], ``omega`` [rad/s],
    ``theta_acc`` [rad/s^2] (0 while rolling, where ``R theta' = x'`` gives theta).
    """

    p: float
    q: float
    A: float
    C: float
    omega: float
    theta_acc: float


def linear_coefficients(params: DiskParams, regime: Regime | str) -> LinearCoefficients:
    """Coefficients of the regime's linear ODE in ``y = x - L`` (SI units, time in s).

    Parameters
    ----------
    params : DiskParams
    regime : Regime or str

    Returns
    -------
    LinearCoefficients
        ``(p, q, A, C, omega, theta_acc)`` of the module docstring; all finite,
        since :class:`DiskParams` refuses parameters whose scales overflow.
    """
    regime = Regime(regime)
    if regime is Regime.ROLL:
        me = params.m_eff
        return LinearCoefficients(params.c / me, params.k / me, params.F / me,
                                  params.F_mean / me if params.F_mean != 0.0 else 0.0,
                                  params.omega, 0.0)
    s = regime.sign
    m = params.m
    if params.N_mean is None:         # the normal force m g, as always computed
        C = -s * params.mu_k * params.g
        theta_acc = s * params.mu_k * m * params.g * params.R / cast(float, params.I)
    else:
        C = -s * params.kinetic_force / m
        theta_acc = s * params.kinetic_force * params.R / cast(float, params.I)
    if params.F_mean != 0.0:
        C = C + params.F_mean / m
    return LinearCoefficients(params.c / m, params.k / m, params.F / m, C, params.omega,
                              theta_acc)


#: Elementwise aliases kept for the modules that still import them from here
#: (the definitions live in :mod:`.forces`).
rolling_force = rolling_force_array
contact_velocity = contact_velocity_array


def contact_force(params: DiskParams, regime: Regime | str, t: Any, x: Any,
                  x_dot: Any) -> np.ndarray:
    """The actual contact force ``P`` [N]: ``P_r`` while rolling, ``s mu_k N(t)`` while slipping.

    Parameters
    ----------
    params : DiskParams
    regime : Regime or str
    t, x, x_dot : array_like
        Times [s], positions [m] and velocities [m/s], broadcast together
        (``x`` and ``x_dot`` are unused while slipping).

    Returns
    -------
    numpy.ndarray
        Of the shape of ``t`` when slipping, of the broadcast shape when rolling.
    """
    regime = Regime(regime)
    if regime is Regime.ROLL:
        return rolling_force(params, t, x, x_dot)
    tt = np.asarray(t, dtype=float)
    if not params.varying_load:
        return np.full(np.shape(tt), regime.sign * params.kinetic_force)
    return regime.sign * np.asarray(kinetic_friction(params, tt, np), dtype=float)
