"""Compiled closed forms: a segment's coefficients and its state at any local time.

The formulas are those of :mod:`rollslip_analytic.exact.closed_form` (its
docstring states them and their accuracy); this module is their one
implementation, over the plain arrays of :mod:`.layout`: ``P`` the parameter
vector, ``rc`` a row of the regime table, ``cf`` a segment record.  Every
exponential has the segment-local time ``sig = t - t_start >= 0`` in it.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.jit import kernel
from ._inline import inline_kernel
from ..model.packed import L as P_L, R as P_R
from .layout import (CF_AL0, CF_AL1, CF_BKIND, CF_CPHI, CF_ENV, CF_PHI, CF_REG, CF_SPHI, CF_T0,
                     CF_TH0, CF_THD0, CF_U0, CF_U1, CF_V0, CF_VC0, CF_WI, CF_WR, CF_X0, CF_Y0,
                     KIND_CRITICAL, KIND_UNDER, N_CF, RC_A, RC_A1I, RC_A1R, RC_A2I, RC_A2R,
                     RC_C, RC_DD, RC_HP, RC_INVDI, RC_INVDR, RC_INVR, RC_IZI, RC_IZR, RC_KAPPA,
                     RC_KEXIT, RC_KIND, RC_L, RC_LFAST, RC_LSLOW, RC_OM, RC_OMH, RC_OML, RC_OMM,
                     RC_P, RC_Q, RC_S, RC_TACC, RC_TAR, RC_W, RC_WH, RC_WL, RC_YC)
from .phases import PHASE_EXACT_ABOVE, product_error, reduced_phase_parts

__all__ = ["cf_init", "homogeneous", "core_parts", "core", "higher", "theta_of", "state",
           "exit_rates", "exit3", "state_rate", "derivatives", "evaluate"]

_product_error = product_error          # (compiled: exact.phases is part of the kernel)
_reduced_phase = reduced_phase_parts


@kernel
def cf_init(P: np.ndarray, RC: np.ndarray, r: int, t_start: float, x0: float, v0: float,
            th0: float, thd0: float, vc_start: float, use_vc: bool, cf: np.ndarray) -> None:
    """Fill the segment record ``cf`` for regime ``r`` from ``(t_start, y_start)``; the
    slip's start contact velocity is ``vc_start`` if ``use_vc``, else ``x' - R theta'``."""
    rc = RC[r]
    cf[CF_REG] = r
    cf[CF_T0] = t_start
    cf[CF_X0] = x0
    cf[CF_V0] = v0
    cf[CF_TH0] = th0
    cf[CF_THD0] = thd0
    if rc[RC_S] == 0.0:
        vc0 = 0.0
    elif use_vc:
        vc0 = vc_start
    else:
        vc0 = v0 - P[P_R] * thd0
    cf[CF_VC0] = vc0
    A, w = rc[RC_A], rc[RC_W]
    phi = _reduced_phase(w, rc[RC_WH], rc[RC_WL], t_start)
    sphi, cphi = math.sin(phi), math.cos(phi)
    cf[CF_SPHI] = sphi
    cf[CF_CPHI] = cphi
    cf[CF_PHI] = phi
    y0 = x0 - P[P_L]
    u0 = y0 - rc[RC_YC]
    cf[CF_Y0] = y0
    cf[CF_U0] = u0
    cf[CF_U1] = v0
    if rc[RC_DD] != 0.0:
        cf[CF_WR] = 0.0
        cf[CF_WI] = 0.0
        cf[CF_AL0] = u0
        cf[CF_AL1] = v0
    else:
        zr, zi = rc[RC_IZR], rc[RC_IZI]            # W = e^{i phi} / Z
        Wr = cphi * zr - sphi * zi
        Wi = cphi * zi + sphi * zr
        cf[CF_WR] = Wr
        cf[CF_WI] = Wi
        cf[CF_AL0] = u0 - A * Wi
        cf[CF_AL1] = v0 - A * w * Wr
    cf[CF_BKIND] = 0.0
    cf[CF_ENV] = 0.0


@kernel
def homogeneous(rc: np.ndarray, sig: float, fix_always: bool
                ) -> tuple[float, float, float, float, float, float]:
    """The homogeneous solutions at local time ``sig``: ``(Phi0, Phi1, E, cos W sig,
    sin W sig, expm1(-p sig/2))`` (the last three only where they are used: underdamped,
    resp. its divided-difference form).  ``(Phi0, Phi1)`` start at ``(1, 0)``, ``(0, 1)``
    with their derivatives ``(Phi0', Phi1') = (-q Phi1, Phi0 - p Phi1)``: the segment's
    state-transition matrix in ``(y, y')``."""
    hp = rc[RC_HP]
    kind = rc[RC_KIND]
    em1 = 0.0
    cO = sO = 0.0
    if kind == KIND_UNDER:
        if rc[RC_DD] != 0.0:
            em1 = math.expm1(-hp * sig)
            E = em1 + 1.0
        else:
            E = math.exp(-hp * sig)
        Om = rc[RC_OM]
        x = Om * sig
        cO, sO = math.cos(x), math.sin(x)
        if fix_always or abs(x) > PHASE_EXACT_ABOVE:
            lo = _product_error(Om, rc[RC_OMH], rc[RC_OML], sig)
            cO, sO = cO - lo * sO, sO + lo * cO
        phi1 = E * (sO / Om)
        phi0 = E * cO + hp * phi1
    elif kind == KIND_CRITICAL:
        E = math.exp(-hp * sig)
        phi1 = E * sig
        phi0 = E + hp * phi1
    else:
        kappa = rc[RC_KAPPA]
        e1 = math.exp(-rc[RC_LSLOW] * sig)
        phi1 = e1 * (-math.expm1(-2.0 * kappa * sig)) / (2.0 * kappa)
        e2 = math.exp(-rc[RC_LFAST] * sig)
        phi0 = 0.5 * (e1 + e2) + hp * phi1
        E = e1
    return phi0, phi1, E, cO, sO, em1


@inline_kernel
def core_parts(rc: np.ndarray, cf: np.ndarray, sig: float, fix_always: bool
               ) -> tuple[float, float, float, float, float, float, float, float, float,
                          float, float, float]:
    """:func:`core` and the parts it is built from, ``(y, y', sin(omega t),
    cos(omega t), E, cos(omega sig), sin(omega sig), Phi0, Phi1, cos W sig,
    sin W sig, expm1(-p sig/2))``: the extra harmonics (:mod:`._harm`) are built from
    the same parts."""
    q, w, p, A, yc = rc[RC_Q], rc[RC_W], rc[RC_P], rc[RC_A], rc[RC_YC]
    dd = rc[RC_DD] != 0.0
    phi0, phi1, E, cO, sO, em1 = homogeneous(rc, sig, fix_always)
    xw = w * sig
    cw, sw = math.cos(xw), math.sin(xw)
    if fix_always or abs(xw) > PHASE_EXACT_ABOVE:
        lo = _product_error(w, rc[RC_WH], rc[RC_WL], sig)
        cw, sw = cw - lo * sw, sw + lo * cw
    sphi, cphi = cf[CF_SPHI], cf[CF_CPHI]
    s_abs = sphi * cw + cphi * sw          # sin(omega t)
    c_abs = cphi * cw - sphi * sw          # cos(omega t)
    if dd:
        # divided-difference form of the forced response (near resonance)
        ym = -rc[RC_OMM] * sig
        cy, sy, s2 = math.cos(ym), math.sin(ym), math.sin(0.5 * ym)
        ex1 = complex(em1 * cy - 2.0 * s2 * s2, E * sy)         # expm1(-a1 sigma)
        a1 = complex(rc[RC_A1R], rc[RC_A1I])
        if rc[RC_A1R] == 0.0 and rc[RC_A1I] == 0.0:
            f1 = complex(sig, 0.0)
        else:
            f1 = -ex1 / a1
        cpl = cw * cO - sw * sO
        spl = sw * cO + cw * sO
        f2 = (1.0 - E * complex(cpl, -spl)) / complex(rc[RC_A2R], rc[RC_A2I])
        eG = complex(c_abs, s_abs) * (f1 - f2) * complex(rc[RC_INVDR], rc[RC_INVDI])
        u0, u1 = cf[CF_U0], cf[CF_U1]
        y = yc + u0 * phi0 + u1 * phi1 + A * eG.imag
        yd = -q * u0 * phi1 + u1 * (phi0 - p * phi1) + A * (w * eG.real + sphi * phi1)
    else:
        Wr, Wi = cf[CF_WR], cf[CF_WI]
        al0, al1 = cf[CF_AL0], cf[CF_AL1]
        y = yc + al0 * phi0 + al1 * phi1 + A * (Wr * sw + Wi * cw)
        yd = -q * al0 * phi1 + al1 * (phi0 - p * phi1) + A * w * (Wr * cw - Wi * sw)
    return y, yd, s_abs, c_abs, E, cw, sw, phi0, phi1, cO, sO, em1


@kernel
def core(rc: np.ndarray, cf: np.ndarray, sig: float, fix_always: bool
         ) -> tuple[float, float, float, float, float]:
    """``(y, y', sin(omega t), cos(omega t), E)`` at local time ``sig``; ``E`` is the
    slowest homogeneous decay factor there.  The rounding of the phases ``W sig``
    and ``omega sig`` is compensated above :data:`PHASE_EXACT_ABOVE` (always, with
    ``fix_always``: the dense output's convention).  The single-harmonic forcing only
    (``A sin(omega t) + C``); :func:`._harm.core_x` adds the extra harmonics.

    The same statements as :func:`core_parts` (which returns the parts too): written
    out again because a call through it costs ~10 % of a single-harmonic run;
    ``tests/exact/test_harmonic_kernel.py`` checks that the two agree bit for bit."""
    q, w, p, A, yc = rc[RC_Q], rc[RC_W], rc[RC_P], rc[RC_A], rc[RC_YC]
    dd = rc[RC_DD] != 0.0
    phi0, phi1, E, cO, sO, em1 = homogeneous(rc, sig, fix_always)
    xw = w * sig
    cw, sw = math.cos(xw), math.sin(xw)
    if fix_always or abs(xw) > PHASE_EXACT_ABOVE:
        lo = _product_error(w, rc[RC_WH], rc[RC_WL], sig)
        cw, sw = cw - lo * sw, sw + lo * cw
    sphi, cphi = cf[CF_SPHI], cf[CF_CPHI]
    s_abs = sphi * cw + cphi * sw          # sin(omega t)
    c_abs = cphi * cw - sphi * sw          # cos(omega t)
    if dd:
        # divided-difference form of the forced response (near resonance)
        ym = -rc[RC_OMM] * sig
        cy, sy, s2 = math.cos(ym), math.sin(ym), math.sin(0.5 * ym)
        ex1 = complex(em1 * cy - 2.0 * s2 * s2, E * sy)         # expm1(-a1 sigma)
        a1 = complex(rc[RC_A1R], rc[RC_A1I])
        if rc[RC_A1R] == 0.0 and rc[RC_A1I] == 0.0:
            f1 = complex(sig, 0.0)
        else:
            f1 = -ex1 / a1
        cpl = cw * cO - sw * sO
        spl = sw * cO + cw * sO
        f2 = (1.0 - E * complex(cpl, -spl)) / complex(rc[RC_A2R], rc[RC_A2I])
        eG = complex(c_abs, s_abs) * (f1 - f2) * complex(rc[RC_INVDR], rc[RC_INVDI])
        u0, u1 = cf[CF_U0], cf[CF_U1]
        y = yc + u0 * phi0 + u1 * phi1 + A * eG.imag
        yd = -q * u0 * phi1 + u1 * (phi0 - p * phi1) + A * (w * eG.real + sphi * phi1)
    else:
        Wr, Wi = cf[CF_WR], cf[CF_WI]
        al0, al1 = cf[CF_AL0], cf[CF_AL1]
        y = yc + al0 * phi0 + al1 * phi1 + A * (Wr * sw + Wi * cw)
        yd = -q * al0 * phi1 + al1 * (phi0 - p * phi1) + A * w * (Wr * cw - Wi * sw)
    return y, yd, s_abs, c_abs, E


@kernel
def theta_of(rc: np.ndarray, cf: np.ndarray, sig: float, y: float, yd: float
             ) -> tuple[float, float]:
    """``(theta, theta')`` at local time ``sig`` from ``y = x - L`` and ``y'`` there."""
    if rc[RC_S] == 0.0:
        inv_R = rc[RC_INVR]
        return cf[CF_TH0] + (y - cf[CF_Y0]) * inv_R, yd * inv_R
    ta = rc[RC_TACC]
    return cf[CF_TH0] + sig * (cf[CF_THD0] + 0.5 * ta * sig), cf[CF_THD0] + ta * sig


@kernel
def state(rc: np.ndarray, cf: np.ndarray, sig: float) -> tuple[float, float, float, float]:
    """The state ``(x, x', theta, theta')`` at local time ``sig`` (scalar convention)."""
    y, yd, _, _, _ = core(rc, cf, sig, False)
    th, thd = theta_of(rc, cf, sig, y, yd)
    return y + rc[RC_L], yd, th, thd


@kernel
def higher(rc: np.ndarray, y: float, yd: float, s_abs: float, c_abs: float
           ) -> tuple[float, float, float]:
    """The second, third and fourth derivatives of ``y = x - L`` from ``y``, its rate and
    ``sin``, ``cos`` of ``omega t`` at one instant: the regime's ODE
    ``y2 = A sin(omega t) - p y1 - q y + C`` and its derivatives (written once here)."""
    A, p, q, w = rc[RC_A], rc[RC_P], rc[RC_Q], rc[RC_W]
    ydd = A * s_abs - p * yd - q * y + rc[RC_C]
    yddd = A * w * c_abs - p * ydd - q * yd
    return ydd, yddd, -A * w * w * s_abs - p * yddd - q * ydd


@inline_kernel
def exit_rates(rc: np.ndarray, cf: np.ndarray, sig: float, y: float, yd: float, s_abs: float,
               c_abs: float) -> tuple[float, float, float]:
    """The exit quantity and its first two time derivatives at local time ``sig`` from
    ``y``, ``y'`` and ``sin``, ``cos`` of ``omega t`` there (:func:`exit3`'s statements)."""
    ydd, yddd, y4 = higher(rc, y, yd, s_abs, c_abs)
    s = rc[RC_S]
    if s == 0.0:
        k = rc[RC_KEXIT]
        return k * ydd, k * yddd, k * y4
    taR = rc[RC_TAR]
    vc = cf[CF_VC0] + (yd - cf[CF_V0]) - taR * sig
    return s * vc, s * (ydd - taR), s * yddd


@kernel
def exit3(rc: np.ndarray, cf: np.ndarray, sig: float) -> tuple[float, float, float]:
    """The exit quantity and its first two time derivatives at local time ``sig``:
    rolling ``P_r`` (from ``y''``), slip ``s`` ``s vc`` (carried from its start value,
    so a slip started at a switch has exactly ``vc = 0`` at ``sig = 0``)."""
    y, yd, s_abs, c_abs, _ = core(rc, cf, sig, False)
    return exit_rates(rc, cf, sig, y, yd, s_abs, c_abs)


@kernel
def state_rate(rc: np.ndarray, cf: np.ndarray, sig: float
               ) -> tuple[float, float, float, float, float]:
    """:func:`state` and the exit quantity's rate (:func:`exit3`'s second value) at local
    time ``sig``, from one evaluation (the segment end: its state, and whether a located
    slip end is one)."""
    y, yd, s_abs, c_abs, _ = core(rc, cf, sig, False)
    th, thd = theta_of(rc, cf, sig, y, yd)
    v1 = exit_rates(rc, cf, sig, y, yd, s_abs, c_abs)[1]
    return y + rc[RC_L], yd, th, thd, v1


@kernel
def derivatives(rc: np.ndarray, cf: np.ndarray, sig: float
                ) -> tuple[float, float, float, float, float]:
    """``y = x - L`` and its first four derivatives at local time ``sig``."""
    y, yd, s_abs, c_abs, _ = core(rc, cf, sig, False)
    ydd, yddd, y4 = higher(rc, y, yd, s_abs, c_abs)
    return y, yd, ydd, yddd, y4


@kernel(allocates=True)
def evaluate(P: np.ndarray, RC: np.ndarray, regime: np.ndarray, t_start: np.ndarray,
             y_start: np.ndarray, coef: np.ndarray, idx: np.ndarray, t: np.ndarray,
             out: np.ndarray) -> None:
    """The states at times ``t[j]`` in segments ``idx[j]`` into ``out[:, j]``; ``coef[:, 0]``
    is each segment's ``vc_start`` (the records are rebuilt from the starts, once per
    run of equal ``idx``: bit for bit the solver's own)."""
    cf = np.empty(N_CF)
    last = -1
    for j in range(t.size):
        i = idx[j]
        if i != last:
            cf_init(P, RC, regime[i], t_start[i], y_start[i, 0], y_start[i, 1], y_start[i, 2],
                    y_start[i, 3], coef[i, 0], True, cf)
            last = i
        rc = RC[regime[i]]
        sig = t[j] - t_start[i]
        y, yd, _, _, _ = core(rc, cf, sig, True)
        th, thd = theta_of(rc, cf, sig, y, yd)
        out[0, j] = y + rc[RC_L]
        out[1, j] = yd
        out[2, j] = th
        out[3, j] = thd
