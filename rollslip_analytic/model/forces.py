"""The forces and rates of the model, written once.

Every solver, check and study of the package computes the applied force, the
rolling force, its rate, the contact velocity, the contact force and the
contact power through these functions (scalar ``math`` versions for the hot
paths, elementwise NumPy versions for arrays), so the physics is stated in one
place.  Conventions (see ``docs/model.md``): ``x`` is the centre's position,
``L`` the unstretched spring length, ``theta`` the rotation (rolling means
``x' = R theta'``), forcing ``F sin(omega t)`` in absolute time, and the contact
force ``P`` is positive when it points toward ``-x``.

* applied force ``Q = F sin(omega t) - c x' - k (x - L)``;
* rolling force ``P_r = (1 - gamma) Q``, the contact force that rolling needs,
  with ``1 - gamma = I / (I + m R^2)`` (``params.one_minus_gamma``);
* its rate under the rolling dynamics, ``dP_r/dt = (1 - gamma) (F omega
  cos(omega t) - c x''_roll - k x')`` with ``x''_roll = Q / m_eff``;
* contact velocity ``vc = x' - R theta'``;
* contact force ``P``: ``P_r`` while rolling, ``s mu_k m g`` while slipping in
  direction ``s = sign(vc)``; contact power ``P vc``;
* mechanical energy ``m x'^2/2 + I theta'^2/2 + k (x - L)^2/2``.

The scalar functions take the number system as ``lib`` (any module with
``sin`` and ``cos``: :mod:`math` by default, :mod:`numpy` for arrays, or
:mod:`mpmath` for the high-precision twin, whose arguments are then ``mpf``),
so the same formula serves float64, arrays and arbitrary precision.
"""

from __future__ import annotations

import math
from types import ModuleType
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from .params import DiskParams

#: A value of the scalar functions: a ``float`` (``lib=math``), an ``ndarray``
#: (``lib=numpy``) or an ``mpmath.mpf`` (``lib=mpmath``).  ``Any`` because the
#: three share no static protocol for their arithmetic.
Real = Any

__all__ = ["applied_from", "applied_rate_from", "applied_accel_from",
           "applied_force", "rolling_force", "rolling_force_and_rate", "rolling_force_rates",
           "rolling_force_rate",
           "contact_velocity", "contact_force", "slip_velocity_rate", "mechanical_energy",
           "applied_force_array", "rolling_force_array", "rolling_force_rate_array",
           "contact_velocity_array", "slip_velocity_rate_array", "mechanical_energy_array"]


# ------------------------------------------------------------------ the formulas, once
# Plain arithmetic of numbers (no ``lib``): the interpreter runs them on floats,
# arrays and ``mpf``; the compiled rulebook (:mod:`.rules`) runs the same source
# through numba.
def applied_from(fs: Real, c: float, k: float, L: float, x: Real, x_dot: Real) -> Real:
    """``Q = F sin(omega t) - c x' - k (x - L)`` from ``fs = F sin(omega t)``: the one
    place ``Q`` is written."""
    return fs - c * x_dot - k * (x - L)


def applied_rate_from(F: float, w: float, cw: Real, c: float, k: float, m_eff: float,
                      Q: Real, x_dot: Real) -> Real:
    """``Q' = F omega cos(omega t) - c Q/m_eff - k x'`` under the rolling dynamics
    (``m_eff x'' = Q``), from ``cw = cos(omega t)``."""
    return F * w * cw - c * (Q / m_eff) - k * x_dot


def applied_accel_from(fs: Real, w: float, c: float, k: float, m_eff: float, Q: Real,
                       Qd: Real) -> Real:
    """``Q'' = -F omega^2 sin(omega t) - (c Q' + k Q) / m_eff`` under the rolling dynamics."""
    return -fs * (w * w) - c * (Qd / m_eff) - k * (Q / m_eff)


# ------------------------------------------------------------------ scalars (float in, float out)
def _forcing_and_applied(params: DiskParams, wt: Real, x: Real, x_dot: Real,
                         lib: ModuleType) -> tuple[Real, Real]:
    """``(F sin(omega t), Q)`` at phase ``wt = omega t``."""
    fs = params.F * lib.sin(wt)
    return fs, applied_from(fs, params.c, params.k, params.L, x, x_dot)


def applied_force(params: DiskParams, t: Real, x: Real, x_dot: Real,
                  lib: ModuleType = math) -> Real:
    """``Q = F sin(omega t) - c x' - k (x - L)`` [N] at one instant."""
    return _forcing_and_applied(params, params.omega * t, x, x_dot, lib)[1]


def rolling_force(params: DiskParams, t: Real, x: Real, x_dot: Real,
                  lib: ModuleType = math) -> Real:
    """``P_r = (1 - gamma) Q`` [N]: the contact force rolling would need."""
    return params.one_minus_gamma * applied_force(params, t, x, x_dot, lib)


def rolling_force_and_rate(params: DiskParams, t: Real, x: Real, x_dot: Real,
                           lib: ModuleType = math) -> tuple[Real, Real]:
    """``(P_r, dP_r/dt)`` at one instant, the rate under the rolling dynamics,
    ``dP_r/dt = (1 - gamma) (F omega cos(omega t) - c Q/m_eff - k x')``."""
    p = params
    wt = p.omega * t
    Q = _forcing_and_applied(p, wt, x, x_dot, lib)[1]
    Qd = applied_rate_from(p.F, p.omega, lib.cos(wt), p.c, p.k, p.m_eff, Q, x_dot)
    omg = p.one_minus_gamma
    return omg * Q, omg * Qd


def rolling_force_rates(params: DiskParams, t: Real, x: Real, x_dot: Real,
                        lib: ModuleType = math) -> tuple[Real, Real, Real]:
    """``(P_r, dP_r/dt, d2P_r/dt2)`` at one instant under the rolling dynamics,
    with ``Q'' = -F omega^2 sin(omega t) - (c Q' + k Q) / m_eff`` (rolling has
    ``m_eff x'' = Q``, hence ``m_eff x''' = Q'``)."""
    p = params
    wt = p.omega * t
    fs, Q = _forcing_and_applied(p, wt, x, x_dot, lib)
    me = p.m_eff
    Qd = applied_rate_from(p.F, p.omega, lib.cos(wt), p.c, p.k, me, Q, x_dot)
    Qdd = applied_accel_from(fs, p.omega, p.c, p.k, me, Q, Qd)
    omg = p.one_minus_gamma
    return omg * Q, omg * Qd, omg * Qdd


def rolling_force_rate(params: DiskParams, t: Real, x: Real, x_dot: Real,
                       lib: ModuleType = math) -> Real:
    """``dP_r/dt`` [N/s] under the rolling dynamics at one instant."""
    return rolling_force_and_rate(params, t, x, x_dot, lib)[1]


def contact_velocity(params: DiskParams, x_dot: Real, theta_dot: Real) -> Real:
    """``vc = x' - R theta'`` [m/s]."""
    return x_dot - params.R * theta_dot


def contact_force(params: DiskParams, slip_sign: int, t: float, x: float, x_dot: float) -> float:
    """Contact force ``P`` [N]: ``P_r`` for ``slip_sign == 0`` (rolling), else
    ``slip_sign * mu_k m g``."""
    if slip_sign == 0:
        return rolling_force(params, t, x, x_dot)
    return slip_sign * params.kinetic_force


def slip_velocity_rate(params: DiskParams, s: int, t: Real, x: Real, x_dot: Real,
                       lib: ModuleType = math) -> Real:
    """``vc' = x'' - R theta''`` [m/s^2] while slipping in direction ``s``, with
    ``m x'' = Q - s mu_k m g`` and ``I theta'' = s mu_k m g R``."""
    fk = params.kinetic_force
    return (applied_force(params, t, x, x_dot, lib) - s * fk) / params.m \
        - s * fk * params.R ** 2 / cast(float, params.I)


def mechanical_energy(params: DiskParams, x: Real, x_dot: Real, theta_dot: Real) -> Real:
    """``m x'^2/2 + I theta'^2/2 + k (x - L)^2/2`` [J]."""
    return 0.5 * (params.m * x_dot ** 2 + cast(float, params.I) * theta_dot ** 2
                  + params.k * (x - params.L) ** 2)


# ------------------------------------------------------------------ arrays (elementwise)
def _arr(v: ArrayLike) -> np.ndarray:
    return np.asarray(v, dtype=float)


def applied_force_array(params: DiskParams,
                        t: ArrayLike, x: ArrayLike, x_dot: ArrayLike) -> np.ndarray:
    """Elementwise :func:`applied_force`."""
    return applied_force(params, _arr(t), _arr(x), _arr(x_dot), np)


def rolling_force_array(params: DiskParams,
                        t: ArrayLike, x: ArrayLike, x_dot: ArrayLike) -> np.ndarray:
    """Elementwise :func:`rolling_force`."""
    return rolling_force(params, _arr(t), _arr(x), _arr(x_dot), np)


def rolling_force_rate_array(params: DiskParams,
                             t: ArrayLike, x: ArrayLike, x_dot: ArrayLike) -> np.ndarray:
    """Elementwise :func:`rolling_force_rate`."""
    return rolling_force_rate(params, _arr(t), _arr(x), _arr(x_dot), np)


def contact_velocity_array(params: DiskParams,
                           x_dot: ArrayLike, theta_dot: ArrayLike) -> np.ndarray:
    """Elementwise :func:`contact_velocity`."""
    return contact_velocity(params, _arr(x_dot), _arr(theta_dot))


def slip_velocity_rate_array(params: DiskParams, s: int,
                             t: ArrayLike, x: ArrayLike, x_dot: ArrayLike) -> np.ndarray:
    """Elementwise :func:`slip_velocity_rate`."""
    return slip_velocity_rate(params, s, _arr(t), _arr(x), _arr(x_dot), np)


def mechanical_energy_array(params: DiskParams,
                            x: ArrayLike, x_dot: ArrayLike, theta_dot: ArrayLike) -> np.ndarray:
    """Elementwise :func:`mechanical_energy`."""
    return mechanical_energy(params, _arr(x), _arr(x_dot), _arr(theta_dot))
