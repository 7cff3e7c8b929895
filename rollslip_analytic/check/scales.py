"""Scales of the relative errors of the cross-check: the time scale ``T_c`` and the
component scales of a state (``docs/model.md``, section 4 for the natural scales).

Used by the mpmath twin (:mod:`.highprec`) and the property suite
(:mod:`.properties`), so that every relative error of ``check/`` has one unit.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..model.params import DiskParams

__all__ = ["time_scale", "state_scales", "forcing_size", "friction_size", "fastest_rate"]


def forcing_size(params: DiskParams) -> float:
    """A bound on the shear forcing, ``|F(t)| <= |F| + |F_mean| + sum_j |A_j|`` [N]
    (``|F|`` itself for the single-harmonic model, bit for bit).

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    float
    """
    p = params
    if not p.harmonics and p.F_mean == 0.0:
        return abs(p.F)
    return abs(p.F) + abs(p.F_mean) + math.fsum(abs(a) for _, a, _ in p.harmonics)


def friction_size(params: DiskParams) -> float:
    """A bound on the kinetic friction, ``mu_k N(t) <= mu_k (N_mean + sum_j |B_j|)`` [N]
    (``mu_k m g``, :attr:`~rollslip_analytic.model.params.DiskParams.kinetic_force`, for
    a constant normal load, bit for bit).

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    float
    """
    p = params
    if not p.normal_harmonics:
        return p.kinetic_force
    return p.mu_k * (p.normal_load + math.fsum(abs(b) for _, b, _ in p.normal_harmonics))


def fastest_rate(params: DiskParams, natural: float) -> float:
    """``max(j_max omega, natural)`` [rad/s]: the fastest forcing frequency (``j_max`` the
    highest harmonic of the shear forcing and of the normal load, 1 for the
    single-harmonic model, so the value is ``max(omega, natural)`` bit for bit) or
    the natural frequency ``natural`` the caller names.

    Parameters
    ----------
    params : DiskParams
    natural : float
        A natural frequency of the model (``w_n`` or ``w_roll``).

    Returns
    -------
    float
    """
    p = params
    j_max = max([1] + [j for j, _, _ in p.harmonics] + [j for j, _, _ in p.normal_harmonics])
    return max(p.omega * j_max, natural)


def time_scale(params: DiskParams) -> float:
    """``2 pi / max(omega, sqrt(k/m_eff))`` [s]: the shortest forcing/natural period
    of rolling (the time unit of every relative time error in this package).

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    float
    """
    return 2.0 * math.pi / max(params.omega, params.w_roll)


def state_scales(params: DiskParams, states: ArrayLike) -> np.ndarray:
    """Component scales ``(S_x, S_v, S_theta, S_omega)`` for relative state errors.

    Parameters
    ----------
    params : DiskParams
    states : array_like, shape (4, n) or (4,)
        States (rows ``x, x_dot, theta, theta_dot``) sampled over the stretch of
        motion being compared (e.g. a segment's ends and interior points).

    Returns
    -------
    ndarray, shape (4,)
        With the motion amplitude ``Y = max(max|x - L|, |F|/k, mu_k m g/k)``
        (``|F|`` and ``mu_k m g`` read as the bounds :func:`forcing_size` and
        :func:`friction_size` of a general loading)
        (positions measured from the spring's rest length, so a large ``L`` does
        not dilute the error) and ``w = max(omega, sqrt(k/m_eff))``:
        ``S_x = max(Y, 1e-4 max(max|x|, L))`` -- never less than 1e-4 of ``|x|``
        itself, since no float64 computation of ``x`` (stored as a number near
        ``L``) is more accurate than its ulps and an ODE integrator controls the
        error of ``x`` relative to ``|x|``; ``S_v = max(max|x'|, R max|theta'|, w S_x)``
        -- the velocity scale that goes with ``S_x`` (an integrator whose position
        error is a fraction of ``S_x`` makes velocity errors of that fraction of
        ``w S_x``; with ``w Y`` alone a motion decayed to ``|x - L| ~ 1e-9 L``, as in
        an unforced frictionless run, was held to 1e-25 m/s);
        ``S_theta = max(max|theta|, Y/R)``; ``S_omega = S_v / R``.
    """
    Y = np.asarray(states, dtype=float).reshape(4, -1)
    p = params
    w = max(p.omega, p.w_roll)
    amp = max(float(np.max(np.abs(Y[0] - p.L))), forcing_size(p) / p.k,
              friction_size(p) / p.k)
    if amp == 0.0:
        amp = 1e-9 * p.L
    sx = max(amp, 1e-4 * max(float(np.max(np.abs(Y[0]))), p.L))
    sv = max(float(np.max(np.abs(Y[1]))), p.R * float(np.max(np.abs(Y[3]))), w * sx)
    sth = max(float(np.max(np.abs(Y[2]))), amp / p.R)
    return np.array([sx, sv, sth, sv / p.R])
