"""Compiled event location: the proven scan and the bracket refinement.

The algorithm and its guarantee are stated in :mod:`rollslip_analytic.exact.events`
(and ``docs/model.md``, section 7); this module is their one implementation,
over the plain arrays of :mod:`.layout`.  Instead of raising, each function
returns a status code (:data:`NONE`, :data:`EVENT`, or one of the ``E_*``
faults) and leaves the numbers the error message needs in ``err``; the
interpreter-side wrappers turn a fault into the documented exception.
``stats`` counts closed-form evaluations, envelope skips and refinement
evaluations.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.jit import kernel
from ..model.rules import EPS
from ._bounds import PLAIN as BOUNDS_PLAIN, envelope, global_exit_bound, probe
from ._bounds import probe_x
from ._core import exit3
from ._harm import exit_level, limit_at, limit_least, limit_skip
from ._start import PLAIN as START_PLAIN, high_order_start, start_noise, taylor_start
from .layout import (CF_EA1I, CF_EA1R, CF_EAI, CF_EAR, CF_EBI, CF_EBR, CF_PHI, CF_T0, CF_V0,
                     CF_VC0,
                     CF_Y0, RC_CAP, RC_ENVX, RC_FTERMS, RC_HP, RC_NH, RC_P, RC_Q, RC_S,
                     RC_SFACT, RC_THRMIN, RC_XM2)
from ._variants import plain_instances
from .taylor import SAFE, first_root, start_step, steps

__all__ = ["find_exit", "find_exit_plain", "NONE", "EVENT", "SCALE_LIMIT", "NEWTON", "BRENT"]

HARM = True     # the extra harmonics' branches compiled in (False: plain, :mod:`._variants`)

# statuses (CONTINUE only between the functions of this module)
NONE, EVENT, CONTINUE = 0, 1, 2
E_SCALE, E_STALL, E_STALL_NAN, E_TIME_NAN, E_MAX_ITER, E_REFINE_NAN, E_REFINE = range(10, 17)
#: Refinement methods.
NEWTON, BRENT = 0, 1

_ENV_MARGIN = 1.0 - 1e-9  # envelope must stay this far below the threshold
#: Under a moving friction limit, envelope skips longer than this fraction of the step
#: cap are taken too (tuned on the 3 + 3 harmonics benchmark case).
_MOVING_SKIP = 0.25
_MAX_ITER = 200_000       # scan points per segment before giving up
_MAX_REFINE = 100         # refinement iterations (bisection at worst halves the bracket)
#: Halley iterations before the refinement bisects only (a double root whose sign
#: is at rounding level makes Halley wander inside a bracket it no longer shrinks).
_HALLEY_MAX = 16
#: Largest scale of a segment's exit function: the scan squares slopes and
#: multiplies bounds by values, so products of two such numbers must stay finite
#: (below ``sqrt(float max) ~ 1.3e154``, a factor ~10 left for the sums).
SCALE_LIMIT = 1e153


@kernel
def scale(rc: np.ndarray, cf: np.ndarray) -> float:
    """Size of the numbers the scan of a segment computes with: the force terms of its
    ODE per unit mass and its start velocities, times ``max(1, I/R^2)`` and the cube of
    ``max(1, omega, sqrt q, p)`` (the bounds hold up to the third derivative)."""
    v0 = cf[CF_V0]
    return ((rc[RC_FTERMS] + abs(rc[RC_P] * v0) + abs(rc[RC_Q] * cf[CF_Y0]) + abs(v0)
             + abs(cf[CF_VC0])) * rc[RC_SFACT])


@kernel
def _fun(rc: np.ndarray, cf: np.ndarray, side: float, level: float, x: float
         ) -> tuple[float, float, float]:
    """``side * v - level`` and its first two rates at local time ``x``, ``v`` the exit
    quantity; with extra harmonics ``level`` is the mean of the moving friction limit
    (rolling) and its harmonic part is added here."""
    if HARM and rc[RC_NH] != 0.0:
        a, b, c, l0, l1, l2 = exit_level(rc, cf, x)
        return side * a - (level + l0), side * b - l1, side * c - l2
    a, b, c = exit3(rc, cf, x)
    return side * a - level, side * b, side * c


@kernel
def _stall(err: np.ndarray, what: int, sig: float, step: float, f: float, d1: float,
           M2: float, M3: float) -> tuple[int, float]:
    """A scan step that is not positive: ``E_STALL`` when everything is finite (the
    step underflowed), ``E_STALL_NAN`` otherwise."""
    err[0], err[1], err[2], err[3], err[4], err[5], err[6] = what, sig, step, f, d1, M2, M3
    for v in (step, f, d1, M2, M3):
        if not math.isfinite(v):
            return E_STALL_NAN, sig
    return E_STALL, sig


@kernel
def _brent(rc: np.ndarray, cf: np.ndarray, side: float, level: float, lo: float, hi: float,
           flo: float, fhi: float, tol: float, stats: np.ndarray, err: np.ndarray
           ) -> tuple[int, float]:
    """Brent's method (inverse quadratic interpolation, secant and bisection) on the
    bracket ``[lo, hi]`` with ``f(lo) < 0 <= f(hi)``, to the width ``tol``."""
    a, b, fa, fb = lo, hi, flo, fhi
    c, fc = a, fa
    d = e = b - a
    for _ in range(_MAX_REFINE):
        if (fb > 0.0 and fc > 0.0) or (fb < 0.0 and fc < 0.0):
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol1 = 2.0 * EPS * abs(b) + 0.5 * tol
        xm = 0.5 * (c - b)
        if abs(xm) <= tol1 or fb == 0.0:
            return EVENT, b
        if abs(e) >= tol1 and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p = 2.0 * xm * s
                q = 1.0 - s
            else:
                q = fa / fc
                r = fb / fc
                p = s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            p = abs(p)
            if 2.0 * p < min(3.0 * xm * q - abs(tol1 * q), abs(e * q)):
                e = d
                d = p / q
            else:
                d = xm
                e = d
        else:
            d = xm
            e = d
        a, fa = b, fb
        b += d if abs(d) > tol1 else (tol1 if xm > 0.0 else -tol1)
        fb = _fun(rc, cf, side, level, b)[0]
        stats[2] += 1
        if fb != fb:
            err[0], err[1] = b, fb
            return E_REFINE_NAN, b
    err[0], err[1], err[2] = min(b, c), max(b, c), tol
    return E_REFINE, b


@kernel
def _refine(rc: np.ndarray, cf: np.ndarray, side: float, level: float, x: float, f: float,
            d1: float, d2: float, lo: float, hi: float, M2: float, M3: float, method: int,
            stats: np.ndarray, err: np.ndarray) -> tuple[int, float]:
    """Root of ``side * v - level`` in the proven bracket ``[lo, hi]`` (the first
    crossing): Halley steps from the root of the Taylor quadratic at the scan point
    ``x``, kept inside the shrinking bracket, to the width ``tol = 4 eps |t|`` (or
    until Halley's error bound ``((M2/f')^2 + M3/f') e^3`` is below it); bisection
    only after :data:`_HALLEY_MAX` iterations.  ``BRENT``: Brent's method instead,
    when the bracket's signs are unambiguous."""
    t_start = cf[CF_T0]
    tol = 4.0 * EPS * max(abs(t_start + hi), abs(hi), 1e-300)
    if method == BRENT:
        flo = _fun(rc, cf, side, level, lo)[0]
        fhi = _fun(rc, cf, side, level, hi)[0]
        stats[2] += 2
        if flo < 0.0 <= fhi:
            if fhi == 0.0:
                return EVENT, hi
            return _brent(rc, cf, side, level, lo, hi, flo, fhi, tol, stats, err)
        # rounding made the bracket ambiguous: the iteration below copes with it
    a, b = lo, hi
    h = first_root(f, d1, 0.5 * d2)
    xn = x + h
    if not (a <= xn <= b):
        xn = 0.5 * (a + b)
    for it in range(_MAX_REFINE):
        x = xn
        f, d1, d2 = _fun(rc, cf, side, level, x)
        stats[2] += 1
        if f == 0.0:
            return EVENT, x
        if f > 0.0:
            b = x
        elif f < 0.0:
            a = x
        else:
            err[0], err[1] = x, f
            return E_REFINE_NAN, x
        if b - a <= tol:
            return EVENT, b
        if it >= _HALLEY_MAX:
            xn = 0.5 * (a + b)
            continue
        den = 2.0 * d1 * d1 - f * d2
        step = -2.0 * f * d1 / den if den != 0.0 else math.inf
        xn = x + step
        if not (a <= xn <= b):
            xn = 0.5 * (a + b)
            continue
        ad = abs(d1)
        e = abs(step)
        if e <= tol:
            return EVENT, xn
        if ad > 0.0:
            r = M2 / ad
            if (r * r + M3 / ad) * e * e * e <= tol:
                return EVENT, xn
    err[0], err[1], err[2] = a, b, tol
    return E_REFINE, b


@kernel
def _both_sides(rc: np.ndarray, cf: np.ndarray, sig: float, v: float, v1: float, v2: float,
                M2: float, M3: float, H: float, thr: float, smax: float, method: int,
                stats: np.ndarray, err: np.ndarray, sig0: float, l0: float, l1: float,
                l2: float) -> tuple[int, float]:
    """One rolling scan step analysing both exit functions ``+-P_r - thr`` (when ``|P_r|``
    can swing across its whole range within the window): ``(EVENT or NONE or a fault,
    time)`` when the scan is over, ``(CONTINUE, next time)`` otherwise.  ``l0, l1, l2``:
    the moving friction limit's harmonic part and its rates at ``sig`` (zeros for a
    constant normal load)."""
    best_safe = H
    have = False
    c_safe = c_sure = c_side = c_f = c_d1 = c_d2 = 0.0
    for k in range(2):
        side = 1.0 if k == 0 else -1.0
        f, d1, d2 = side * v - (thr + l0), side * v1 - l1, side * v2 - l2
        if f >= 0.0:
            if sig != sig0:
                return EVENT, sig
            h0 = start_step(d1, d2, M2, M3, H, start_noise(rc, cf, H))
            if h0 <= 0.0:
                return EVENT, sig
            best_safe = min(best_safe, h0)
            continue
        safe, sure = steps(f, d1, d2, M2, M3, H)
        if safe < best_safe:
            best_safe = safe
        if sure != math.inf and (not have or sure < c_sure):
            have = True
            c_safe, c_sure, c_side, c_f, c_d1, c_d2 = safe, sure, side, f, d1, d2
    if have and c_safe <= best_safe:
        lo, hi = sig + c_safe * SAFE, sig + c_sure
        if hi > smax:
            stats[0] += 1
            if _fun(rc, cf, c_side, thr, smax)[0] < 0.0:
                return CONTINUE, lo
            hi = smax
        return _refine(rc, cf, c_side, thr, sig, c_f, c_d1, c_d2, lo, hi, M2, M3, method,
                       stats, err)
    if best_safe >= H:
        if sig + H >= smax:
            return NONE, sig
        return CONTINUE, sig + H
    if not best_safe > 0.0:
        return _stall(err, 1, sig, best_safe, v, v1, M2, M3)
    return CONTINUE, sig + best_safe * SAFE


@kernel
def find_exit(rc: np.ndarray, cf: np.ndarray, smax: float, thr: float, method: int,
              sig0: float, stats: np.ndarray, err: np.ndarray) -> tuple[int, float]:
    """First exit time of the segment ``cf`` in local time ``(sig0, smax]``:
    ``(EVENT, time)``, ``(NONE, _)`` when the segment reaches ``smax`` without one,
    or a fault.  Rolling: ``|P_r|`` reaching the friction limit, ``thr = mu_s N_mean``
    (``mu_s m g`` by default) plus, with a varying normal load, its harmonic part: the
    exit functions ``+-P_r - mu_s N(t)`` are scanned as they are, with bounds of their own
    derivatives (``_bounds.probe_x``), so a crossing is found wherever ``|P_r| - mu_s
    N(t)`` has its worst margin, also while ``|P_r|`` falls; slip: ``s vc`` reaching 0 (a
    slip started at a switch, or resumed at ``sig0 > 0``, starts on the boundary)."""
    sc = scale(rc, cf)
    if not sc < SCALE_LIMIT:
        err[0] = sc
        return E_SCALE, 0.0
    rolling = rc[RC_S] == 0.0
    on_boundary = (not rolling) and (cf[CF_VC0] == 0.0 or sig0 > 0.0)
    cap = rc[RC_CAP]
    env = envelope(rc, cf) if rolling else False
    env_thr = thr * _ENV_MARGIN
    env_x = env_lipx = l0 = l1 = l2 = e_l0 = e_l1 = 0.0
    moving = False
    harm = HARM and rc[RC_NH] != 0.0
    if harm:
        # the lowest friction limit (for the global check), how far |P_r| can exceed
        # the envelope, and how fast a moving limit can turn
        env_thr = rc[RC_THRMIN] * _ENV_MARGIN
        env_x = rc[RC_ENVX]
        env_lipx = rc[RC_XM2] * (1.0 + 1e-9)     # the limit's second-rate bound (rolling)
        moving = rolling and env_lipx > 0.0
    ea = eb = complex(0.0, 0.0)
    abs_b = abs_a1 = hp = beat = 0.0
    if env:
        ea = complex(cf[CF_EAR], cf[CF_EAI])
        eb = complex(cf[CF_EBR], cf[CF_EBI])
        ea1 = complex(cf[CF_EA1R], cf[CF_EA1I])
        abs_b, abs_a1, hp = abs(eb), abs(ea1), rc[RC_HP]
        beat = ea1.imag
        if abs(ea) + abs_b > 1e6 * thr:      # bounds too loose to help (rounding)
            env = False
    global_check = rolling and not env
    sig = sig0
    next_global = 0
    next_env = 0.0
    for it in range(_MAX_ITER):
        rem = smax - sig
        if not rem > 0.0:
            if rem <= 0.0:
                return NONE, sig
            err[0] = sig
            return E_TIME_NAN, sig
        if env and sig >= next_env:
            next_env = sig + cap
            # slowly varying amplitude of P_r: skip stretches where it stays below mu_s m g
            dec = math.exp(-hp * sig)
            z = ea + eb * complex(math.cos(beat * sig), -math.sin(beat * sig)) * dec
            amp = abs(z) + env_x
            lip = abs_b * abs_a1 * dec        # the rate bound of amp
            if HARM and moving:
                # a moving limit: |P_r| - mu_s N(t) stays below 0 while amp + lip d stays
                # below margin mu_s N(t), whose harmonic part the bin table bounds from
                # below bin by bin
                w = limit_skip(rc, cf[CF_PHI], sig, amp, lip, thr, _ENV_MARGIN, rem)
                if w < 0.0:
                    # a phase beyond the table's: mu_s N(sig + d) >= l0 + l1 d - M2t d^2 / 2
                    # (its value, rate and second-rate bound)
                    e_l0, e_l1 = limit_at(rc, cf, sig)
                    lim = (thr + e_l0) * _ENV_MARGIN
                    w = 0.0
                    if amp < lim:
                        w = first_root(amp - lim, lip - _ENV_MARGIN * e_l1,
                                       0.5 * _ENV_MARGIN * env_lipx)
                    # or from the table's least bin, a bound at every phase
                    low = (thr + limit_least(rc)) * _ENV_MARGIN
                    if amp < low:
                        w = max(w, math.inf if lip == 0.0 else (low - amp) / lip)
            elif amp < env_thr:
                w = math.inf if lip == 0.0 else (env_thr - amp) / lip
            else:
                w = 0.0
            if w >= rem:
                return NONE, sig
            if w > cap:
                stats[1] += 1
                sig += w
                continue
            if moving and w > _MOVING_SKIP * cap:
                # shorter skips pay off under a moving limit; look again from there
                stats[1] += 1
                sig += w
                next_env = sig
                continue
        if global_check and it >= next_global:
            if global_exit_bound(rc, cf, sig) < env_thr:
                return NONE, sig
            next_global = it + 64
        H = cap if cap < rem else rem
        if harm:
            v, v1, v2, M2, M3, l0, l1, l2 = probe_x(rc, cf, sig, H)
        else:
            v, v1, v2, M2, M3 = probe(rc, cf, sig, H)
        stats[0] += 1
        if not (v - v == 0.0 and v1 - v1 == 0.0 and M2 - M2 == 0.0 and M3 - M3 == 0.0):
            # a NaN or infinite value or bound: no step can be proven (never step by NaN)
            return _stall(err, 0, sig, math.nan, v, v1, M2, M3)
        lev = thr
        if rolling:
            # the side |P_r| is on first; the far side (-|P_r| - thr <= -thr) is
            # analysed fully only if its quadratic bound does not clear the step
            # (l0, l1, l2: the moving limit's harmonic part, zeros for a constant load)
            lev = lev + l0
            if v >= 0.0:
                side, f, d1, d2 = 1.0, v - lev, v1 - l1, v2 - l2
            else:
                side, f, d1, d2 = -1.0, -v - lev, -v1 - l1, -v2 - l2
            level = thr
        else:
            side, level, f, d1, d2 = -1.0, 0.0, -v, -v1, -v2
        if f >= 0.0 or (on_boundary and sig == sig0):
            if sig != sig0:
                return EVENT, sig
            # start on the boundary: prove a first interval, or exit at once
            noise = start_noise(rc, cf, H)
            h0 = start_step(d1, d2, M2, M3, H, noise)
            if h0 <= 0.0 and not rolling:
                h0 = high_order_start(rc, cf, sig, H, noise)
            elif not rolling and -d1 * h0 <= noise:
                # the proven interval ends inside the rounding of vc (the next point could
                # read a rounding-level zero): a longer one from the Taylor polynomial
                h0 = max(h0, taylor_start(rc, cf, sig, H))
            if h0 <= 0.0:
                return EVENT, sig
            if rolling:
                h0 = min(h0, first_root(-side * v - lev, -side * v1 - l1, 0.5 * M2) * SAFE)
            if h0 >= rem:
                return NONE, sig
            sig += h0
            continue
        safe, sure = steps(f, d1, d2, M2, M3, H)
        if rolling and first_root(-side * v - lev, -side * v1 - l1, 0.5 * M2) < safe:
            st, val = _both_sides(rc, cf, sig, v, v1, v2, M2, M3, H, thr, smax, method,
                                  stats, err, sig0, l0, l1, l2)
            if st != CONTINUE:
                return st, val
            sig = val
            continue
        if sure != math.inf:
            lo, hi = sig + safe * SAFE, sig + sure
            if hi > smax:
                stats[0] += 1
                if _fun(rc, cf, side, level, smax)[0] < 0.0:
                    # the proven crossing may lie beyond the span: keep scanning
                    sig = lo
                    continue
                hi = smax
            return _refine(rc, cf, side, level, sig, f, d1, d2, lo, hi, M2, M3, method,
                           stats, err)
        if safe >= H:
            if H >= rem:
                return NONE, sig
            sig += H
        elif safe > 0.0:
            sig += safe * SAFE
        else:
            return _stall(err, 0, sig, safe, f, d1, M2, M3)
    err[0], err[1] = sig, smax - sig
    return E_MAX_ITER, sig


#: The plain instances (no extra harmonics compiled in, :mod:`._variants`).
PLAIN = plain_instances(globals(), ("_fun", "_brent", "_refine", "_both_sides", "find_exit"),
                        **BOUNDS_PLAIN, **START_PLAIN)
find_exit_plain = PLAIN["find_exit"]
