"""Compiled proofs of a first interval for a segment that starts on its boundary.

A slip that starts at ``vc = 0`` (every switch into slip, and a scan resumed past a
rounding-level zero of ``vc``) has its exit function ``g = -s vc`` at zero, or within
its rounding, at the start.  :func:`._scan.find_exit` proves a first interval on which
``g < 0`` before it evaluates ``g`` anywhere else; :func:`.taylor.start_step` does so
from ``g'``, ``g''`` and bounds of the next derivatives over the step.  The two proofs
here take over where that one cannot help:

* :func:`high_order_start`: ``vc`` vanishes to order 3 or 4 (its first two rates at
  rounding level: a frictionless start where the applied force and its first two
  derivatives vanish);
* :func:`taylor_start`: ``g'`` is significant, but the interval ``start_step`` proves
  ends while ``g`` is still inside its rounding (a loose bound of ``g''`` over the step
  against a tiny ``g'``: after a reversal of a frictionless slip whose ``vc`` grows
  like ``t^4``), so the scan's next point could read a rounding-level zero of ``vc``,
  and the next, more than ``MAX_RESUME`` times.  The Taylor polynomial of order 4 with
  a bound of the fifth rate proves an interval that reaches past the rounding.

Both bound the lower-order rates by their computed values plus their rounding
(:func:`_slip_rates`), and the remainder by :func:`._bounds.derivative_bound` (plus
the extra harmonics' :func:`._harm_bounds.aux_bound`) over the window.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.jit import kernel
from ..model.rules import EPS
from ._bounds import PLAIN as BOUNDS_PLAIN, derivative_bound
from ._core import core, higher
from ._harm import full_x, higher_x
from ._harm_bounds import aux_bound
from ._variants import plain_instances
from .layout import (CF_CPHI, CF_SPHI, CF_V0, CF_VC0, CF_Y0, RC_A, RC_C, RC_KEXIT, RC_L, RC_NH,
                     RC_NUMAX, RC_P, RC_Q, RC_R, RC_S, RC_TAR, RC_W, RC_XNOISE)
from .taylor import SAFE

__all__ = ["start_noise", "high_order_start", "taylor_start", "PLAIN"]

HARM = True     # the extra harmonics' branches compiled in (False: plain, :mod:`._variants`)

#: Bisection steps of :func:`taylor_start` (the interval to a relative 1e-18 of the window).
_BISECT = 60


@kernel
def start_noise(rc: np.ndarray, cf: np.ndarray, H: float) -> float:
    """Evaluation error of the exit function next to the segment start (a few ulps of
    the largest term in it), the size below which a crossing is a tie."""
    if rc[RC_NH] != 0.0:
        # with the extra harmonics' forcing (and the moving limit's, rolling) added
        if rc[RC_S] == 0.0:
            return 16.0 * EPS * (abs(rc[RC_KEXIT]) * (abs(rc[RC_A]) + abs(rc[RC_P] * cf[CF_V0])
                                                      + abs(rc[RC_Q] * cf[CF_Y0])
                                                      + abs(rc[RC_C])) + rc[RC_XNOISE])
        return 16.0 * EPS * (abs(cf[CF_V0]) + abs(cf[CF_VC0])
                             + (abs(rc[RC_A]) + abs(rc[RC_TAR]) + rc[RC_XNOISE]) * H)
    if rc[RC_S] == 0.0:
        return 16.0 * EPS * abs(rc[RC_KEXIT]) * (abs(rc[RC_A]) + abs(rc[RC_P] * cf[CF_V0])
                                                 + abs(rc[RC_Q] * cf[CF_Y0]) + abs(rc[RC_C]))
    return 16.0 * EPS * (abs(cf[CF_V0]) + abs(cf[CF_VC0]) + (abs(rc[RC_A]) + abs(rc[RC_TAR])) * H)


@kernel(allocates=True)
def _slip_rates(rc: np.ndarray, cf: np.ndarray, sig: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """``(g, n)``: the rates ``g[k] = d^k/dsig^k (-s vc)`` at local time ``sig`` for
    ``k = 1..4`` of a slip (``g[0]`` unused) and their rounding scales ``n[k]`` (16 ulps
    of the largest term in each)."""
    A, p, q, w, C = rc[RC_A], rc[RC_P], rc[RC_Q], rc[RC_W], rc[RC_C]
    harm = HARM and rc[RC_NH] != 0.0
    # the extra harmonics' forcing f, and R times theta's extra acceleration ra (k-th rates)
    f = np.zeros(4)
    ra = np.zeros(4)
    if harm:
        y, yd, sa, ca, _, f[0], f[1], f[2], f[3], ra[0], ra[1], ra[2], ra[3], _, _ = \
            full_x(rc, cf, sig)
        for i in range(4):
            ra[i] *= rc[RC_R]
    elif sig == 0.0:
        y, yd, sa, ca = cf[CF_Y0], cf[CF_V0], cf[CF_SPHI], cf[CF_CPHI]
    else:
        y, yd, sa, ca, _ = core(rc, cf, sig, False)
    # y^(0..5) from the regime's ODE, and the sizes of their terms (their rounding scale)
    d = np.empty(6)
    T = np.empty(6)
    aA = abs(A)
    d[0], d[1] = y, yd
    T[0], T[1] = abs(y) + abs(rc[RC_L]), abs(yd)
    wT = w
    if harm:
        d[2], d[3], d[4] = higher_x(rc, y, yd, sa, ca, f[0], f[1], f[2])
        aA += rc[RC_XNOISE]             # the harmonics' forcing sizes (nu <= nu_max)
        wT = max(w, rc[RC_NUMAX])
    else:
        d[2], d[3], d[4] = higher(rc, y, yd, sa, ca)
    T[2] = aA + abs(p * yd) + q * T[0] + abs(C)
    T[3] = aA * wT + p * T[2] + q * T[1]
    T[4] = aA * wT * wT + p * T[3] + q * T[2]
    d[5] = -A * w * w * w * ca - p * d[4] - q * d[3] + f[3]
    T[5] = aA * wT * wT * wT + p * T[4] + q * T[3]
    s, taR = rc[RC_S], rc[RC_TAR]
    g = np.zeros(5)
    n = np.zeros(5)
    g[1] = -s * (d[2] - taR - ra[0])
    n[1] = 16.0 * EPS * (T[2] + abs(taR))
    for k in range(2, 5):
        g[k] = -s * (d[k + 1] - ra[k - 1])
        n[k] = 16.0 * EPS * T[k + 1]
    return g, n


@kernel
def _remainder(rc: np.ndarray, cf: np.ndarray, k: int, sig: float, H: float) -> float:
    """A bound of ``|g^(k)|`` on ``[sig, sig + H]`` (``g = -s vc``, so ``y^(k+1)`` and, with
    extra harmonics, ``R theta``'s extra ``k``-th rate)."""
    M = derivative_bound(rc, cf, k + 1, sig, sig + H)
    if HARM and rc[RC_NH] != 0.0:
        M += aux_bound(rc, k - 1, True) * (1.0 + 1e-9)
    return M


@kernel(allocates=True)
def high_order_start(rc: np.ndarray, cf: np.ndarray, sig: float, H: float,
                     noise: float) -> float:
    """A first interval ``(sig, sig + h]`` proven inside a slip that starts on the boundary
    with ``vc`` vanishing to order 3 or 4 (its first two derivatives at rounding level:
    e.g. a frictionless start where the applied force and its first two derivatives
    vanish, ``vc ~ t^4``); 0 if none is proven.

    With ``g = -s vc`` and its first non-negligible derivative ``g^(k)`` (``k = 3, 4``)
    negative, ``g(sig + h) <= g^(k) h^k/k! + M h^(k+1)/(k+1)! < 0`` for
    ``h < (k+1) |g^(k)| / M``, ``M`` the bound of ``|g^(k+1)| = |y^(k+2)|`` on the window;
    the lower-order terms, each within its rounding, are accepted where together they stay
    below the exit function's evaluation error ``noise`` (a crossing that small is a tie,
    as in ``start_step``): ``h`` is shortened until they do."""
    g, n = _slip_rates(rc, cf, sig)
    for k in range(1, 5):
        if abs(g[k]) <= n[k]:
            continue
        if g[k] > 0.0 or k <= 2:
            return 0.0          # outward, or an order start_step has judged already
        M = _remainder(rc, cf, k + 1, sig, H)
        h = H if not M > 0.0 else min(H, (k + 1) * (-g[k]) / M * SAFE)
        # shorten h until each lower-order term is at most noise / (k - 1)
        fact = 1.0
        for j in range(1, k):
            fact *= j
            if n[j] > 0.0:
                h = min(h, math.pow(noise / (k - 1) * fact / n[j], 1.0 / j) * SAFE)
        return h
    return 0.0


@kernel(allocates=True)
def taylor_start(rc: np.ndarray, cf: np.ndarray, sig: float, H: float) -> float:
    """A first interval ``(sig, sig + h]`` proven inside a slip that starts on the boundary
    with ``g'`` significant and negative (``g = -s vc``), from the Taylor polynomial of
    order 4 and a bound ``M`` of ``|g^(5)|`` on the window; 0 if none is proven.

    With every rate replaced by its upper bound ``g^(k) + n_k`` and the positive ones
    kept only, ``g(sig + h) / h <= a + sum_k b_k h^(k-1) + M h^4 / 5! =: Q(h)``
    (``a = g' + n_1 < 0``, ``b_k = max(g^(k) + n_k, 0) / k!``): ``Q`` increases with
    ``h``, so ``Q(h) < 0`` proves ``g < 0`` on all of ``(0, h]``; the largest such ``h``
    is found by bisection and shortened by ``SAFE``.  The start value of ``g``, within
    its rounding, is a tie as in ``start_step``."""
    g, n = _slip_rates(rc, cf, sig)
    a = g[1] + n[1]
    if not a < 0.0:
        return 0.0
    b2 = max(g[2] + n[2], 0.0) / 2.0
    b3 = max(g[3] + n[3], 0.0) / 6.0
    b4 = max(g[4] + n[4], 0.0) / 24.0
    b5 = _remainder(rc, cf, 5, sig, H) / 120.0
    if not (b2 - b2 == 0.0 and b3 - b3 == 0.0 and b4 - b4 == 0.0 and b5 - b5 == 0.0):
        return 0.0              # a non-finite rate or bound proves nothing
    if a + H * (b2 + H * (b3 + H * (b4 + H * b5))) < 0.0:
        return H
    lo, hi = 0.0, H
    for _ in range(_BISECT):
        mid = 0.5 * (lo + hi)
        if a + mid * (b2 + mid * (b3 + mid * (b4 + mid * b5))) < 0.0:
            lo = mid
        else:
            hi = mid
    return lo * SAFE


#: The plain instances (no extra harmonics compiled in, :mod:`._variants`).
PLAIN = plain_instances(globals(), ("_slip_rates", "_remainder", "high_order_start",
                                     "taylor_start"), **BOUNDS_PLAIN)
