"""The forces and rates of the model, written once.

Every solver, check and study of the package computes the applied force, the
rolling force, its rate, the contact velocity, the contact force and the
contact power through these functions (scalar ``math`` versions for the hot
paths, elementwise NumPy versions for arrays), so the physics is stated in one
place.  Conventions (see ``docs/model.md``): ``x`` is the centre's position,
``L`` the unstretched spring length, ``theta`` the rotation (rolling means
``x' = R theta'``), forcing ``F sin(omega t)`` in absolute time, and the contact
force ``P`` is positive when it points toward ``-x``.

* shear forcing ``F(t) = F sin(omega t)``, or in general ``F_mean + F sin(omega t) +
  sum_j A_j sin(j omega t + phi_j)`` (:func:`shear_forcing`), and normal load
  ``N(t) = m g``, or ``N_mean + sum_j B_j sin(j omega t + psi_j)`` (:func:`normal_load`);
* applied force ``Q = F(t) - c x' - k (x - L)``;
* rolling force ``P_r = (1 - gamma) Q``, the contact force that rolling needs,
  with ``1 - gamma = I / (I + m R^2)`` (``params.one_minus_gamma``);
* its rate under the rolling dynamics, ``dP_r/dt = (1 - gamma) (F omega
  cos(omega t) - c x''_roll - k x')`` with ``x''_roll = Q / m_eff``;
* contact velocity ``vc = x' - R theta'``;
* contact force ``P``: ``P_r`` while rolling, ``s mu_k N(t)`` while slipping in
  direction ``s = sign(vc)``; contact power ``P vc``; the static limit is
  ``mu_s N(t)``;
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

__all__ = ["harmonic_from", "phase_step", "shifted_from", "shear_forcing", "normal_load", "kinetic_friction",
           "applied_from", "applied_rate_from", "applied_accel_from",
           "applied_force", "rolling_force", "rolling_force_and_rate", "rolling_force_rates",
           "rolling_force_rate",
           "contact_velocity", "contact_force", "slip_velocity_rate", "mechanical_energy",
           "applied_force_array", "rolling_force_array", "rolling_force_rate_array",
           "contact_velocity_array", "slip_velocity_rate_array", "mechanical_energy_array"]


# ------------------------------------------------------------------ the formulas, once
# Plain arithmetic of numbers (no ``lib``): the interpreter runs them on floats,
# arrays and ``mpf``; the compiled rulebook (:mod:`.rules`) runs the same source
# through numba.
def harmonic_from(amp: float, jw: float, sn: Real, cs: Real
                  ) -> tuple[Real, Real, Real, Real]:
    """One harmonic ``a(t) = amp sin(jw t + phase)`` and its first three time derivatives,
    from ``sn``, ``cs``, the sine and cosine of ``jw t + phase``: the one place a
    harmonic term and its rates are written (the thesis's ``F sin(omega t)`` is the
    harmonic ``amp = F``, ``jw = omega``, phase 0)."""
    v = amp * sn
    d1 = amp * jw * cs
    jw2 = jw * jw
    return v, d1, -v * jw2, -d1 * jw2


def phase_step(zr: Real, zi: Real, c1: Real, s1: Real) -> tuple[Real, Real]:
    """The next power of the phase factor: ``(zr + i zi) (c1 + i s1)``.  The
    harmonic ``j`` of the loading is read from ``e^{i j omega t}``, the ``j``-th power of
    ``e^{i omega t} = (cos, sin)(omega t)`` taken by ``j - 1`` such steps from it (one
    sine and cosine for all harmonics; each step adds about two ulps, so harmonic ``j``
    carries about ``3 j`` ulps more than ``sin(j omega t + phi)`` would, which the
    rulebook's evaluation errors count, :func:`rollslip_analytic.model.rules.p_noise`)."""
    return zr * c1 - zi * s1, zr * s1 + zi * c1


def shifted_from(zr: Real, zi: Real, sp: float, cp: float) -> tuple[Real, Real]:
    """``(sin, cos)(j omega t + phi)`` from ``e^{i j omega t} = (zr, zi)`` and ``(sp, cp)
    = (sin, cos)(phi)``."""
    return zi * cp + zr * sp, zr * cp - zi * sp


def applied_from(fs: Real, c: float, k: float, L: float, x: Real, x_dot: Real) -> Real:
    """``Q = F(t) - c x' - k (x - L)`` from ``fs = F(t)`` (``F sin(omega t)`` for the
    single-harmonic model): the one place ``Q`` is written."""
    return fs - c * x_dot - k * (x - L)


def applied_rate_from(fd: Real, c: float, k: float, m_eff: float, Q: Real, x_dot: Real
                      ) -> Real:
    """``Q' = F'(t) - c Q/m_eff - k x'`` under the rolling dynamics (``m_eff x'' = Q``),
    from ``fd = F'(t)``."""
    return fd - c * (Q / m_eff) - k * x_dot


def applied_accel_from(fdd: Real, c: float, k: float, m_eff: float, Q: Real, Qd: Real) -> Real:
    """The second rate of ``Q`` under the rolling dynamics, ``F''(t) - (c Q' + k Q) /
    m_eff``, from ``fdd``, the forcing's second rate."""
    return fdd - c * (Qd / m_eff) - k * (Q / m_eff)


# ------------------------------------------------------------------ the loading
def shear_forcing(params: DiskParams, t: Real, lib: ModuleType = math
                  ) -> tuple[Real, Real, Real, Real]:
    """The shear forcing ``F(t) = F_mean + F sin(omega t) + sum_j A_j sin(j omega t +
    phi_j)`` [N] and its first three time derivatives (``docs/model.md`` section 1), as
    a tuple of four.  For the single-harmonic model these are exactly ``F sin(omega t)``
    and its rates, as always computed."""
    p = params
    w = p.omega
    wt = w * t
    s1, c1 = lib.sin(wt), lib.cos(wt)
    f, fd, fdd, f3 = harmonic_from(p.F, w, s1, c1)
    if p.harmonics or p.F_mean != 0.0:
        f = f + p.F_mean
        for j, amp, phase in p.harmonics:
            sn, cs = _harmonic_phase(j, phase, s1, c1, lib)
            a, a1, a2, a3 = harmonic_from(amp, j * w, sn, cs)
            f, fd, fdd, f3 = f + a, fd + a1, fdd + a2, f3 + a3
    return f, fd, fdd, f3


def _harmonic_phase(j: int, phase: float, s1: Real, c1: Real, lib: ModuleType
                    ) -> tuple[Real, Real]:
    """``(sin, cos)(j omega t + phase)`` from ``(s1, c1) = (sin, cos)(omega t)``: the
    ``j``-th power by :func:`phase_step`, turned by the phase (:func:`shifted_from`)."""
    zr, zi = c1, s1
    for _ in range(j - 1):
        zr, zi = phase_step(zr, zi, c1, s1)
    return shifted_from(zr, zi, lib.sin(phase), lib.cos(phase))


def normal_load(params: DiskParams, t: Real, lib: ModuleType = math
                ) -> tuple[Real, Real, Real]:
    """The normal load ``N(t) = N_mean + sum_j B_j sin(j omega t + psi_j)`` [N] and its
    first two time derivatives; ``(m g, 0, 0)`` by default (``N_mean`` resolved)."""
    p = params
    n = p.normal_load
    if not p.normal_harmonics:
        return n, 0.0, 0.0
    wt = p.omega * t
    s1, c1 = lib.sin(wt), lib.cos(wt)
    nd = ndd = 0.0
    for j, amp, phase in p.normal_harmonics:
        sn, cs = _harmonic_phase(j, phase, s1, c1, lib)
        a, a1, a2, _ = harmonic_from(amp, j * p.omega, sn, cs)
        n, nd, ndd = n + a, nd + a1, ndd + a2
    return n, nd, ndd


def kinetic_friction(params: DiskParams, t: Real, lib: ModuleType = math) -> Real:
    """``mu_k N(t)`` [N], the size of the friction force while slipping (``mu_k m g``
    by default, :attr:`DiskParams.kinetic_force`)."""
    if not params.normal_harmonics:
        return params.kinetic_force
    return params.mu_k * normal_load(params, t, lib)[0]


# ------------------------------------------------------------------ scalars (float in, float out)
def applied_force(params: DiskParams, t: Real, x: Real, x_dot: Real,
                  lib: ModuleType = math) -> Real:
    """``Q = F(t) - c x' - k (x - L)`` [N] at one instant."""
    p = params
    if p.single_harmonic:
        fs = p.F * lib.sin(p.omega * t)
    else:
        fs = shear_forcing(p, t, lib)[0]
    return applied_from(fs, p.c, p.k, p.L, x, x_dot)


def rolling_force(params: DiskParams, t: Real, x: Real, x_dot: Real,
                  lib: ModuleType = math) -> Real:
    """``P_r = (1 - gamma) Q`` [N]: the contact force rolling would need."""
    return params.one_minus_gamma * applied_force(params, t, x, x_dot, lib)


def rolling_force_and_rate(params: DiskParams, t: Real, x: Real, x_dot: Real,
                           lib: ModuleType = math) -> tuple[Real, Real]:
    """``(P_r, dP_r/dt)`` at one instant, the rate under the rolling dynamics,
    ``dP_r/dt = (1 - gamma) (F'(t) - c Q/m_eff - k x')``."""
    p = params
    fs, fd, _, _ = shear_forcing(p, t, lib)
    Q = applied_from(fs, p.c, p.k, p.L, x, x_dot)
    Qd = applied_rate_from(fd, p.c, p.k, p.m_eff, Q, x_dot)
    omg = p.one_minus_gamma
    return omg * Q, omg * Qd


def rolling_force_rates(params: DiskParams, t: Real, x: Real, x_dot: Real,
                        lib: ModuleType = math) -> tuple[Real, Real, Real]:
    """``P_r`` and its first two rates at one instant under the rolling dynamics, from
    :func:`applied_accel_from` (rolling has ``m_eff x'' = Q``, so ``m_eff`` times the
    third rate of ``x`` is ``Q'``)."""
    p = params
    fs, fd, fdd, _ = shear_forcing(p, t, lib)
    Q = applied_from(fs, p.c, p.k, p.L, x, x_dot)
    me = p.m_eff
    Qd = applied_rate_from(fd, p.c, p.k, me, Q, x_dot)
    Qdd = applied_accel_from(fdd, p.c, p.k, me, Q, Qd)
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
    ``slip_sign * mu_k N(t)``."""
    if slip_sign == 0:
        return rolling_force(params, t, x, x_dot)
    return slip_sign * kinetic_friction(params, t)


def slip_velocity_rate(params: DiskParams, s: int, t: Real, x: Real, x_dot: Real,
                       lib: ModuleType = math) -> Real:
    """The rate of ``vc = x' - R theta'`` [m/s^2] while slipping in direction ``s``, with
    ``m x'' = Q - s mu_k N(t)`` and ``I theta'' = s mu_k N(t) R``."""
    fk = kinetic_friction(params, t, lib)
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
