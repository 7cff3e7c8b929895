"""Compiled closed forms of the extra harmonics (shear harmonics, a varying normal load).

The constants are those of :mod:`.harm_constants` (its docstring states the
equations); each regime row of the table carries one block per distinct harmonic
number ``j`` (``RC[r, RC_NH]`` of them), each segment record one block with the
harmonic's amplitudes at the segment start.  With ``nu = j omega``,
``K_j = c_j e^{i nu t_s}`` and ``X_j`` likewise, in segment-local time ``sig``:

    y(sig) = [single-harmonic closed form] + hh0 Phi0 + hh1 Phi1
             + sum_j Im(K_j G_j(sig)),

where ``G_j = (e^{i nu sig} - Phi0 - i nu Phi1) / Z_j`` (written as
``Im(W_j e^{i nu sig})`` with ``W_j = K_j / Z_j``, its homogeneous part summed into
``hh0 = -sum Im W_j``, ``hh1 = -sum nu Re W_j``), or near resonance the
divided-difference form of :mod:`._core` with ``omega -> nu`` (each harmonic on its
own; at exact undamped resonance its secular growth comes out of the same formula).
In slip the extra angular acceleration ``sum_j Im(X_j e^{i nu sig})`` is integrated
twice in closed form: ``theta' += sum Im(X_j (e^{i nu sig} - 1) / (i nu))``,
``theta += sum Im(X_j (e^{i nu sig} - 1 - i nu sig) / (i nu)^2)``; rolling, ``X_j``
is the friction limit's harmonic part, ``mu_s N(t) = mu_s N_mean + sum_j Im(X_j
e^{i nu sig})``.

Phases: ``e^{i nu t_s}`` and ``e^{i nu sig}`` are the ``j``-th powers of the
single harmonic's ``e^{i omega t_s}`` (reduced modulo ``2 pi`` with the compensated
product, :mod:`.phases`) and ``e^{i omega sig}`` (compensated above
``PHASE_EXACT_ABOVE``): ``j`` complex products, an error of about ``j`` ulps of the
reduced angle whatever ``t`` (no ``fl(j omega t)`` at large ``t``), and no extra
sine or cosine per harmonic.  Every exponential has the segment-local time in it.

The single-harmonic model never reaches this module's sums: every function here
calls the plain one of :mod:`._core` when ``RC[r, RC_NH] == 0``, so its results are
bit for bit those of the kernel without harmonics.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.jit import kernel
from ._inline import inline_kernel
from ._core import (cf_init, core_parts, derivatives, evaluate as _evaluate_plain, exit3, state,
                    state_rate)
from .phases import PHASE_EXACT_ABOVE, product_error
from .layout import (CB_KI, CB_KR, CB_N, CB_WI, CB_WR, CB_XI, CB_XR, CF_CPHI, CF_HARM, CF_HH0,
                     CF_HH1, CF_SPHI, CF_TH0, CF_THD0, CF_V0, CF_VC0, CF_Y0, HB_A1I, HB_A1R,
                     HB_A2I, HB_A2R, HB_DD, HB_INU, HB_INVDI, HB_INVDR, HB_IZI, HB_IZR, HB_J, HB_KI,
                     HB_KR, HB_N, HB_NU, HB_XI, HB_XR, HB_OMM, N_CF, N_LBIN, N_RC,
                     RC_A, RC_C, RC_DD, RC_HDD, RC_HP, RC_INVR,
                     RC_KEXIT, RC_L, RC_NH, RC_P, RC_Q, RC_R, RC_S, RC_TACC, RC_TAR, RC_W, RC_WH,
                     RC_WL)

__all__ = ["harm_init", "cf_init_x", "limit_at", "limit_skip", "limit_least", "core_x", "start_x", "full_x", "higher_x", "theta_x",
           "state_x", "state_rate_x", "exit3_x", "exit_level", "derivatives_x", "evaluate_x"]


@kernel
def harm_init(rc: np.ndarray, cf: np.ndarray) -> None:
    """The harmonic blocks of the segment record ``cf`` (its plain part filled by
    ``cf_init``): ``K_j``, ``X_j`` at the start phase, ``W_j = K_j / Z_j`` and the
    homogeneous coefficients ``hh0``, ``hh1``."""
    n = int(rc[RC_NH])
    cphi, sphi = cf[CF_CPHI], cf[CF_SPHI]
    zr, zi = 1.0, 0.0
    jp = 0
    hh0 = hh1 = 0.0
    for b in range(n):
        o = N_RC + HB_N * b
        c = CF_HARM + CB_N * b
        j = int(rc[o + HB_J])
        while jp < j:                       # e^{i j omega t_s} = (e^{i omega t_s})^j
            zr, zi = zr * cphi - zi * sphi, zr * sphi + zi * cphi
            jp += 1
        kr, ki = rc[o + HB_KR], rc[o + HB_KI]
        Kr, Ki = kr * zr - ki * zi, kr * zi + ki * zr
        xr, xi = rc[o + HB_XR], rc[o + HB_XI]
        cf[c + CB_KR], cf[c + CB_KI] = Kr, Ki
        cf[c + CB_XR], cf[c + CB_XI] = xr * zr - xi * zi, xr * zi + xi * zr
        Wr = Wi = 0.0
        if rc[o + HB_DD] == 0.0:
            izr, izi = rc[o + HB_IZR], rc[o + HB_IZI]
            Wr, Wi = Kr * izr - Ki * izi, Kr * izi + Ki * izr
            hh0 -= Wi
            hh1 -= rc[o + HB_NU] * Wr
        cf[c + CB_WR], cf[c + CB_WI] = Wr, Wi
    cf[CF_HH0], cf[CF_HH1] = hh0, hh1


@kernel
def cf_init_x(P: np.ndarray, RC: np.ndarray, r: int, t_start: float, x0: float, v0: float,
              th0: float, thd0: float, vc_start: float, use_vc: bool, cf: np.ndarray) -> None:
    """``_core.cf_init`` and, with extra harmonics, their blocks (:func:`harm_init`)."""
    cf_init(P, RC, r, t_start, x0, v0, th0, thd0, vc_start, use_vc, cf)
    if RC[r, RC_NH] != 0.0:
        harm_init(RC[r], cf)


@inline_kernel
def _sums(rc: np.ndarray, cf: np.ndarray, sig: float, zr1: float, zi1: float
          ) -> tuple[float, float, float, float, float, float, float, float, float, float]:
    """``(g0..g3, a0..a3, am1, am2)`` at local time ``sig`` from ``e^{i omega sig} =
    (zr1, zi1)``: the extra forcing ``sum Im(K_j (i nu)^k e^{i nu sig})`` (k = 0..3),
    the auxiliary sums ``sum Im(X_j (i nu)^k e^{i nu sig})`` and their first two
    integrals from 0 (``am1``, ``am2``)."""
    n = int(rc[RC_NH])
    g0 = g1 = g2 = g3 = a0 = a1 = a2 = a3 = am1 = am2 = 0.0
    zr, zi = 1.0, 0.0
    jp = 0
    for b in range(n):
        o = N_RC + HB_N * b
        c = CF_HARM + CB_N * b
        j = int(rc[o + HB_J])
        while jp < j:
            zr, zi = zr * zr1 - zi * zi1, zr * zi1 + zi * zr1
            jp += 1
        nu = rc[o + HB_NU]
        nu2 = nu * nu
        Kr, Ki = cf[c + CB_KR], cf[c + CB_KI]
        if Kr != 0.0 or Ki != 0.0:
            ur, ui = Kr * zr - Ki * zi, Kr * zi + Ki * zr
            g0 += ui
            g1 += nu * ur
            g2 -= nu2 * ui
            g3 -= nu2 * nu * ur
        Xr, Xi = cf[c + CB_XR], cf[c + CB_XI]
        if Xr != 0.0 or Xi != 0.0:
            vr, vi = Xr * zr - Xi * zi, Xr * zi + Xi * zr
            a0 += vi
            a1 += nu * vr
            a2 -= nu2 * vi
            a3 -= nu2 * nu * vr
            inu = rc[o + HB_INU]
            am1 -= (vr - Xr) * inu
            am2 -= (vi - Xi - (nu * sig) * Xr) * (inu * inu)
    return g0, g1, g2, g3, a0, a1, a2, a3, am1, am2


@inline_kernel
def _terms(rc: np.ndarray, cf: np.ndarray, sig: float, zr1: float, zi1: float, phi0: float,
           phi1: float, E: float, cO: float, sO: float, em1: float
           ) -> tuple[float, float, float, float, float, float, float, float, float, float,
                      float, float]:
    """The harmonics' part of ``(y, y')`` at local time ``sig`` (module docstring) and the
    sums of :func:`_sums`, in one pass over the harmonics: ``(hy, hyd, g0..g3, a0..a3,
    am1, am2)``."""
    q, p = rc[RC_Q], rc[RC_P]
    hh0, hh1 = cf[CF_HH0], cf[CF_HH1]
    y = hh0 * phi0 + hh1 * phi1
    yd = -q * hh0 * phi1 + hh1 * (phi0 - p * phi1)
    Eh = E
    if rc[RC_HDD] != 0.0:
        if rc[RC_DD] == 0.0:                # the plain core did not compute it
            em1 = math.expm1(-rc[RC_HP] * sig)
        Eh = em1 + 1.0
    g0 = g1 = g2 = g3 = a0 = a1 = a2 = a3 = am1 = am2 = 0.0
    zr, zi = 1.0, 0.0
    jp = 0
    for b in range(int(rc[RC_NH])):
        o = N_RC + HB_N * b
        c = CF_HARM + CB_N * b
        j = int(rc[o + HB_J])
        while jp < j:                       # e^{i j omega sig} = (e^{i omega sig})^j
            zr, zi = zr * zr1 - zi * zi1, zr * zi1 + zi * zr1
            jp += 1
        nu = rc[o + HB_NU]
        nu2 = nu * nu
        Xr, Xi = cf[c + CB_XR], cf[c + CB_XI]
        if Xr != 0.0 or Xi != 0.0:
            vr, vi = Xr * zr - Xi * zi, Xr * zi + Xi * zr
            inu = rc[o + HB_INU]
            a0 += vi
            a1 += nu * vr
            a2 -= nu2 * vi
            a3 -= nu2 * nu * vr
            am1 -= (vr - Xr) * inu
            am2 -= (vi - Xi - (nu * sig) * Xr) * (inu * inu)
        Kr, Ki = cf[c + CB_KR], cf[c + CB_KI]
        if Kr == 0.0 and Ki == 0.0:
            continue                        # no forcing at this j in this regime (all terms 0)
        ur, ui = Kr * zr - Ki * zi, Kr * zi + Ki * zr
        g0 += ui
        g1 += nu * ur
        g2 -= nu2 * ui
        g3 -= nu2 * nu * ur
        if rc[o + HB_DD] == 0.0:
            Wr, Wi = cf[c + CB_WR], cf[c + CB_WI]
            y += Wr * zi + Wi * zr
            yd += nu * (Wr * zr - Wi * zi)
            continue
        # divided-difference form (as _core.core for the single harmonic)
        ym = -rc[o + HB_OMM] * sig
        cy, sy, s2 = math.cos(ym), math.sin(ym), math.sin(0.5 * ym)
        ex1 = complex(em1 * cy - 2.0 * s2 * s2, Eh * sy)          # expm1(-a1 sig)
        a1r, a1i = rc[o + HB_A1R], rc[o + HB_A1I]
        if a1r == 0.0 and a1i == 0.0:
            f1 = complex(sig, 0.0)
        else:
            f1 = -ex1 / complex(a1r, a1i)
        cpl = zr * cO - zi * sO
        spl = zi * cO + zr * sO
        f2 = (1.0 - Eh * complex(cpl, -spl)) / complex(rc[o + HB_A2R], rc[o + HB_A2I])
        KG = (complex(Kr, Ki) * complex(zr, zi) * (f1 - f2)
              * complex(rc[o + HB_INVDR], rc[o + HB_INVDI]))
        y += KG.imag
        yd += nu * KG.real + Ki * phi1
    return y, yd, g0, g1, g2, g3, a0, a1, a2, a3, am1, am2


@inline_kernel
def limit_at(rc: np.ndarray, cf: np.ndarray, sig: float) -> tuple[float, float]:
    """The rolling friction limit's harmonic part ``mu_s N(t) - mu_s N_mean`` and its rate
    at local time ``sig`` (``sum Im(X_j e^{i nu sig})``, the phase compensated as in
    ``core``)."""
    w = rc[RC_W]
    xw = w * sig
    cw, sw = math.cos(xw), math.sin(xw)
    if abs(xw) > PHASE_EXACT_ABOVE:
        lo = product_error(w, rc[RC_WH], rc[RC_WL], sig)
        cw, sw = cw - lo * sw, sw + lo * cw
    tot = rate = 0.0
    zr, zi = 1.0, 0.0
    jp = 0
    for b in range(int(rc[RC_NH])):
        o = N_RC + HB_N * b
        c = CF_HARM + CB_N * b
        j = int(rc[o + HB_J])
        while jp < j:
            zr, zi = zr * cw - zi * sw, zr * sw + zi * cw
            jp += 1
        tot += cf[c + CB_XR] * zi + cf[c + CB_XI] * zr
        rate += rc[o + HB_NU] * (cf[c + CB_XR] * zr - cf[c + CB_XI] * zi)
    return tot, rate


#: Largest forcing phase ``|omega t|`` [rad] at which :func:`limit_skip` reads the bin
#: table: its rounding (about ``|omega t| 1e-16``) stays far inside the bins' widening
#: (``LBIN_WIDEN 2 pi / N_LBIN``, 1e-7 rad).
LBIN_PHASE_MAX = 1e6
_LBIN_WIDTH = 2.0 * math.pi / N_LBIN
_LBIN_PER_RAD = N_LBIN / (2.0 * math.pi)
#: Most periods one walk of :func:`limit_skip` extends its skip by (beyond any horizon).
_LBIN_MAX_PERIODS = 1e12


@kernel
def limit_skip(rc: np.ndarray, phase: float, sig: float, amp: float, lip: float,
               level: float, margin: float, rem: float) -> float:
    """How far past local time ``sig`` a bound ``amp + lip d`` (``lip >= 0``) stays below
    ``margin (level + h)``, ``h`` the friction limit's harmonic part, for every ``d`` in
    ``[0, w)``: ``w``, found by walking the bin table (:data:`.layout.N_LBIN`) from the
    bin of the phase ``phase + omega sig`` (``phase``: the segment start's, reduced) to
    ``rem`` ahead or for a forcing period and a bin, then, the table repeating each period
    while the bound rises by ``lip T``, by as many periods as the room left at the walk's
    bins allows; ``0`` where it does not hold at ``sig``;
    ``-1`` where the phase is beyond :data:`LBIN_PHASE_MAX` (the caller bounds the limit
    otherwise).  Each bin is a lower bound of ``h`` over its (widened) phase interval, so
    the bound is proven on every bin it crosses."""
    w = rc[RC_W]
    theta = phase + w * sig
    if not abs(theta) < LBIN_PHASE_MAX:
        return -1.0
    off = N_RC + HB_N * int(rc[RC_NH])
    kf = math.floor(theta * _LBIN_PER_RAD)
    k = int(kf) % N_LBIN
    step = _LBIN_WIDTH / w
    d_end = ((kf + 1.0) * _LBIN_WIDTH - theta) / w     # where the phase leaves bin k
    d = 0.0
    slack = math.inf
    for _ in range(N_LBIN + 1):
        lim = margin * (level + rc[off + k])
        if not amp + lip * d < lim:
            return d
        top = amp + lip * d_end
        if top < lim:
            slack = min(slack, lim - top)
            d = d_end
            if d >= rem:
                return d
            d_end += step
            k = k + 1 if k + 1 < N_LBIN else 0
        else:
            return min(d_end, (lim - amp) / lip)
    # every bin crossed: in the periods after the walk the bins come back in the same
    # order while the bound rises by lip T a period, so n more periods hold while
    # n lip T < slack, the least room the walk left at a bin's far end
    if lip == 0.0:
        return math.inf
    per = 2.0 * math.pi / w
    n = math.floor(min(slack / (lip * per), _LBIN_MAX_PERIODS))
    if not n * lip * per < slack:
        n -= 1
    return d + max(n, 0) * per


@kernel
def limit_least(rc: np.ndarray) -> float:
    """The least entry of the bin table: a lower bound of the friction limit's harmonic
    part at every phase (the skip's bound where the phase is beyond the table's reach)."""
    off = N_RC + HB_N * int(rc[RC_NH])
    low = rc[off]
    for k in range(1, N_LBIN):
        low = min(low, rc[off + k])
    return low


@inline_kernel
def core_x(rc: np.ndarray, cf: np.ndarray, sig: float, fix_always: bool
           ) -> tuple[float, float, float, float, float, float, float, float, float, float,
                      float, float, float, float, float]:
    """``(y, y', sin(omega t), cos(omega t), E, g0, g1, g2, g3, a0, a1, a2, a3, am1,
    am2)`` at local time ``sig``: :func:`._core.core` with the extra harmonics, and the
    sums of :func:`_sums` (the extra forcing and auxiliary terms)."""
    y, yd, sa, ca, E, cw, sw, phi0, phi1, cO, sO, em1 = core_parts(rc, cf, sig, fix_always)
    hy, hyd, g0, g1, g2, g3, a0, a1, a2, a3, am1, am2 = _terms(rc, cf, sig, cw, sw, phi0,
                                                              phi1, E, cO, sO, em1)
    return y + hy, yd + hyd, sa, ca, E, g0, g1, g2, g3, a0, a1, a2, a3, am1, am2


@inline_kernel
def start_x(rc: np.ndarray, cf: np.ndarray
            ) -> tuple[float, float, float, float, float, float, float, float, float,
                       float, float, float, float, float, float]:
    """:func:`core_x` at ``sig = 0`` from the record's start values, exactly."""
    g0, g1, g2, g3, a0, a1, a2, a3, am1, am2 = _sums(rc, cf, 0.0, 1.0, 0.0)
    return (cf[CF_Y0], cf[CF_V0], cf[CF_SPHI], cf[CF_CPHI], 1.0, g0, g1, g2, g3, a0, a1, a2,
            a3, 0.0, 0.0)


@kernel
def full_x(rc: np.ndarray, cf: np.ndarray, sig: float
           ) -> tuple[float, float, float, float, float, float, float, float, float, float,
                      float, float, float, float, float]:
    """:func:`start_x` at ``sig = 0``, :func:`core_x` elsewhere, as a called function (for
    the rare paths, so that the inlined bodies are not compiled into them again)."""
    if sig == 0.0:
        return start_x(rc, cf)
    return core_x(rc, cf, sig, False)


@inline_kernel
def higher_x(rc: np.ndarray, y: float, yd: float, s_abs: float, c_abs: float, g0: float,
             g1: float, g2: float) -> tuple[float, float, float]:
    """:func:`._core.higher` with the extra forcing ``g0, g1, g2`` (its value and rates)."""
    A, p, q, w = rc[RC_A], rc[RC_P], rc[RC_Q], rc[RC_W]
    ydd = A * s_abs - p * yd - q * y + rc[RC_C] + g0
    yddd = A * w * c_abs - p * ydd - q * yd + g1
    return ydd, yddd, -A * w * w * s_abs - p * yddd - q * ydd + g2


@kernel
def theta_x(rc: np.ndarray, cf: np.ndarray, sig: float, y: float, yd: float, am1: float,
            am2: float) -> tuple[float, float]:
    """``(theta, theta')`` with the slip's extra angular acceleration integrated
    (``am1``, ``am2`` of :func:`_sums`); rolling as ``_core.theta_of``."""
    if rc[RC_S] == 0.0:
        inv_R = rc[RC_INVR]
        return cf[CF_TH0] + (y - cf[CF_Y0]) * inv_R, yd * inv_R
    ta = rc[RC_TACC]
    return (cf[CF_TH0] + sig * (cf[CF_THD0] + 0.5 * ta * sig) + am2,
            cf[CF_THD0] + ta * sig + am1)


@kernel
def state_x(rc: np.ndarray, cf: np.ndarray, sig: float) -> tuple[float, float, float, float]:
    """``_core.state`` with the extra harmonics."""
    if rc[RC_NH] == 0.0:
        return state(rc, cf, sig)
    y, yd, _, _, _, _, _, _, _, _, _, _, _, am1, am2 = core_x(rc, cf, sig, False)
    th, thd = theta_x(rc, cf, sig, y, yd, am1, am2)
    return y + rc[RC_L], yd, th, thd


@inline_kernel
def _exit_parts(rc: np.ndarray, cf: np.ndarray, sig: float, y: float, yd: float, sa: float,
                ca: float, g0: float, g1: float, g2: float, a0: float, a1: float, a2: float,
                am1: float) -> tuple[float, float, float, float, float, float]:
    """:func:`exit_level` from the values of :func:`core_x` at local time ``sig``."""
    ydd, yddd, y4 = higher_x(rc, y, yd, sa, ca, g0, g1, g2)
    s = rc[RC_S]
    if s == 0.0:
        k = rc[RC_KEXIT]
        return k * ydd, k * yddd, k * y4, a0, a1, a2
    R = rc[RC_R]
    vc = cf[CF_VC0] + (yd - cf[CF_V0]) - rc[RC_TAR] * sig - R * am1
    return s * vc, s * (ydd - rc[RC_TAR] - R * a0), s * (yddd - R * a1), 0.0, 0.0, 0.0


@inline_kernel
def exit_level(rc: np.ndarray, cf: np.ndarray, sig: float
               ) -> tuple[float, float, float, float, float, float]:
    """The exit quantity and its first two rates (as ``_core.exit3``) and, rolling, the
    friction limit's harmonic part and its first two rates (``mu_s N(t) - mu_s N_mean``;
    zeros in slip and for a constant normal load)."""
    if rc[RC_NH] == 0.0:
        v, v1, v2 = exit3(rc, cf, sig)
        return v, v1, v2, 0.0, 0.0, 0.0
    y, yd, sa, ca, _, g0, g1, g2, _, a0, a1, a2, _, am1, _ = core_x(rc, cf, sig, False)
    return _exit_parts(rc, cf, sig, y, yd, sa, ca, g0, g1, g2, a0, a1, a2, am1)


@kernel
def state_rate_x(rc: np.ndarray, cf: np.ndarray, sig: float
                 ) -> tuple[float, float, float, float, float]:
    """``_core.state_rate`` with the extra harmonics: :func:`state_x` and the exit
    quantity's rate (:func:`exit3_x`'s second value), from one evaluation."""
    if rc[RC_NH] == 0.0:
        return state_rate(rc, cf, sig)
    y, yd, sa, ca, _, g0, g1, g2, _, a0, a1, a2, _, am1, am2 = core_x(rc, cf, sig, False)
    th, thd = theta_x(rc, cf, sig, y, yd, am1, am2)
    v1 = _exit_parts(rc, cf, sig, y, yd, sa, ca, g0, g1, g2, a0, a1, a2, am1)[1]
    return y + rc[RC_L], yd, th, thd, v1


@kernel
def exit3_x(rc: np.ndarray, cf: np.ndarray, sig: float) -> tuple[float, float, float]:
    """``_core.exit3`` with the extra harmonics (rolling: ``P_r`` alone, the moving limit
    is :func:`exit_level`'s)."""
    if rc[RC_NH] == 0.0:
        return exit3(rc, cf, sig)
    v, v1, v2, _, _, _ = exit_level(rc, cf, sig)
    return v, v1, v2


@kernel
def derivatives_x(rc: np.ndarray, cf: np.ndarray, sig: float
                  ) -> tuple[float, float, float, float, float]:
    """``_core.derivatives`` with the extra harmonics."""
    if rc[RC_NH] == 0.0:
        return derivatives(rc, cf, sig)
    y, yd, sa, ca, _, g0, g1, g2, _, _, _, _, _, _, _ = core_x(rc, cf, sig, False)
    ydd, yddd, y4 = higher_x(rc, y, yd, sa, ca, g0, g1, g2)
    return y, yd, ydd, yddd, y4


@kernel(allocates=True)
def evaluate_x(P: np.ndarray, RC: np.ndarray, regime: np.ndarray, t_start: np.ndarray,
               y_start: np.ndarray, coef: np.ndarray, idx: np.ndarray, t: np.ndarray,
               out: np.ndarray) -> None:
    """``_core.evaluate`` with the extra harmonics (the plain one when there are none)."""
    if RC[0, RC_NH] == 0.0:
        _evaluate_plain(P, RC, regime, t_start, y_start, coef, idx, t, out)
        return
    cf = np.empty(N_CF)
    last = -1
    for j in range(t.size):
        i = idx[j]
        if i != last:
            cf_init_x(P, RC, regime[i], t_start[i], y_start[i, 0], y_start[i, 1],
                      y_start[i, 2], y_start[i, 3], coef[i, 0], True, cf)
            last = i
        rc = RC[regime[i]]
        sig = t[j] - t_start[i]
        y, yd, _, _, _, _, _, _, _, _, _, _, _, am1, am2 = core_x(rc, cf, sig, True)
        th, thd = theta_x(rc, cf, sig, y, yd, am1, am2)
        out[0, j] = y + rc[RC_L]
        out[1, j] = yd
        out[2, j] = th
        out[3, j] = thd
