"""Event location with a proof: no crossing of the exit threshold is ever skipped.

Exit functions (``docs/model.md``, section 6)
-----------------------------------
* Rolling ends when ``|P_r|`` reaches ``mu_s m g``.  Two smooth functions are
  watched, ``f+ = P_r - mu_s m g`` and ``f- = -P_r - mu_s m g``; the event is
  the first time either reaches 0 from below.
* Slip ``s`` ends when ``s vc`` decreases through 0; we watch ``g = -s vc``,
  which is ``<= 0`` at the start, and the event is the first time ``g`` reaches
  0 from below after the start.

The scan and its guarantee
--------------------------
From a point ``sigma_i`` where an exit function has value ``f < 0`` and slope
``f'``, and with a rigorous bound ``M2 >= |f''|`` on ``[sigma_i, sigma_i + H]``
(from :meth:`ClosedForm.derivative_bound`, built from the closed form's own
coefficients), Taylor's theorem gives::

    f(sigma_i + d) <= f + f' d + M2 d^2 / 2 < 0   for 0 <= d < d* ,
    d* = 2|f| / (f' + sqrt(f'^2 + 2 M2 |f|)).

The scan advances by ``min(d*, H)``, so every step is *proven* free of
crossings, however thin the overshoot that follows it (the near-grazing slip
onsets of ``docs/model.md``, section 7).  Steps shrink only next to the threshold and
grow again after an extremum is passed.  The lower Taylor bound
``f + f' d - M2 d^2/2`` proves a crossing once it reaches 0 at some
``d_lo <= H``; ``[sigma_i + d*, sigma_i + d_lo]`` is then a bracket whose left
end is proven crossing-free, so the root found in it is the *first* crossing.

During rolling the response is ``Re(e^{i omega s}(a + b e^{-a1 s}))``, whose
slowly varying amplitude ``|a + b e^{-a1 s}|`` changes at most
``|b||a1| e^{-p s/2}`` per second: whole stretches of periods where that
amplitude stays below ``mu_s m g`` are skipped without evaluating the state,
and a decayed transient (a global bound below the threshold) ends the scan.

**Guarantee.**  In exact arithmetic no crossing is missed.  In float64 the exit
function is evaluated with an absolute error of a few ulps of the largest term
in it (about ``1e-16`` relative to ``mu_s m g``); every crossing whose
overshoot exceeds that error is found, and an overshoot smaller than it is a
tie whichever way it is decided.  Bounds carry a relative safety factor
``1 + 1e-9``.  Tests check overshoots down to ``1e-10`` of the threshold.

Starting on the boundary
------------------------
A slip starts with ``vc = 0`` (and, for ``mu_s == mu_k``, ``vc' = 0``: ``vc``
grows quadratically).  Its first interval is proven by the Taylor bound at the
start (:func:`_start_step`); a slope of rounding size pointing outward is passed
over only if the excursion it allows is below the exit function's evaluation
error, and a real outward slope ends the segment at once.  Next to such a start
``vc`` is itself at rounding level, and its sign can flip on noise; the solver
therefore checks every located slip end with the exact derivative (the event is
directional: ``s vc`` must be decreasing) and resumes the scan from a point
where it is rising (``sigma_from``).

Refinement
----------
The bracket is refined by a safeguarded Newton iteration (bisection whenever
Newton leaves the bracket), using the exact derivative of the exit function,
to a width of ``4 eps |t|`` (``t`` the absolute time), or with
``scipy.optimize.brentq`` at the same ``xtol`` when ``refine="brentq"``.
The returned time is the bracket's right end, where the exit function is
``>= 0``: the new regime starts on the correct side of the threshold.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from .closed_form import ClosedForm
from ..model.errors import EventSearchError
from ..model.switching import EPS

__all__ = ["find_exit", "EventSearchError", "ScanStats"]

_SAFE = 1.0 - 1e-9        # shrink proven steps by this factor (rounding of d* itself)
_ENV_MARGIN = 1.0 - 1e-9  # envelope must stay this far below the threshold
_MAX_ITER = 200_000       # scan points per segment before giving up


class ScanStats:
    """Counters for one call of :func:`find_exit` (evaluations, skips, iterations)."""

    __slots__ = ("n_eval", "n_skip", "n_refine")

    def __init__(self) -> None:
        self.n_eval = 0
        self.n_skip = 0
        self.n_refine = 0


def _first_root(f: float, d1: float, c2: float) -> float:
    """First ``h > 0`` where ``f + d1 h + c2 h^2`` reaches 0 (``f < 0``), or inf."""
    af = -f
    if c2 == 0.0:
        return af / d1 if d1 > 0.0 else math.inf
    disc = d1 * d1 + 4.0 * c2 * af
    if disc < 0.0:
        return math.inf            # c2 < 0 and the parabola stays below 0
    root = math.sqrt(disc)
    if d1 > 0.0:
        return 2.0 * af / (d1 + root)
    if c2 < 0.0:
        return math.inf            # decreasing at 0 and concave: never reaches 0
    return (root - d1) / (2.0 * c2)


def _steps(f: float, d1: float, d2: float, M2: float, M3: float, H: float):
    """Proven step and proven-crossing distance for ``f < 0`` on a window ``H``.

    Returns ``(h_safe, h_sure)``: ``f < 0`` on ``[0, h_safe)``, and ``f`` has
    reached 0 somewhere in ``(0, h_sure]`` (``h_sure = inf`` if not proven).
    The Taylor bounds used are rigorous for ``h <= w <= H``:
    ``f + d1 h +/- M2 h^2/2`` and ``f + d1 h + (d2/2 +/- M3 w/6) h^2``; the
    first root of an upper bound below ``w`` is a proven step.
    """
    # first root of f + d1 h + (M2/2) h^2 (inlined _first_root: this is the hot path)
    af = -f
    if M2 > 0.0:
        root = math.sqrt(d1 * d1 + 2.0 * M2 * af)
        safe = 2.0 * af / (d1 + root) if d1 > 0.0 else (root - d1) / M2
    else:
        safe = af / d1 if d1 > 0.0 else math.inf
    if safe >= H:
        return H, math.inf            # proven free on the whole window: no crossing in it
    c3 = M3 * H / 6.0
    r = _first_root(f, d1, 0.5 * d2 + c3)
    if r >= H:
        return H, math.inf
    if r > safe:
        safe = r
    w = 2.0 * safe
    if w < H and _first_root(f, d1, 0.5 * d2 + M3 * w / 6.0) >= w:
        safe = w
    if d1 <= 0.0:
        return safe, math.inf         # not rising: the lower bounds cannot reach 0 first
    sure = _first_root(f, d1, -0.5 * M2)
    rl = _first_root(f, d1, 0.5 * d2 - c3)
    if rl < sure:
        sure = rl
    return safe, (sure if sure <= H else math.inf)


def _step_cap(cf: ClosedForm) -> float:
    """Largest scan step: 0.15 of the shortest period in the problem (the
    bounds are taken over windows of this length)."""
    return cf._rc.step_cap


def _start_step(d1: float, d2: float, M2: float, M3: float, H: float, noise: float) -> float:
    """Length of a first interval ``(0, h]`` on which an exit function that is 0
    at the start (a segment starting on the boundary) is proven negative; 0 if
    none is proven.

    Two bounds, the better one is used: ``f(h) <= d1 h + M2 h^2/2`` (needs
    ``d1 < 0``) and ``f(h) <= h (d1 + d2 h/2 + M3 h^2/6)`` (needs ``d2 < 0``).
    The second also admits a slope ``d1 > 0`` of rounding size, as at a slip
    onset with ``mu_s == mu_k`` (where ``f'`` vanishes): it then leaves a first
    stretch ``(0, r]`` unproven, which is accepted only if the bound's largest
    value on it, at most ``d1 r``, does not exceed ``noise`` (the evaluation
    error of the exit function: a crossing that small is a tie).  A larger
    positive slope means the regime exits at once (returns 0).
    """
    h1 = 0.0
    if d1 < 0.0:
        h1 = H if M2 <= 0.0 else min(H, 2.0 * (-d1) / M2 * _SAFE)
    h2 = 0.0
    if d2 < 0.0:
        c2, c1, c0 = M3 / 6.0, 0.5 * d2, max(d1, 0.0)
        if c2 <= 0.0:
            # the bound is c0 + c1 h: negative beyond -c0/c1
            if c0 * (c0 / -c1) <= noise:
                h2 = H
        else:
            disc = c1 * c1 - 4.0 * c2 * c0
            if disc > 0.0:
                root = math.sqrt(disc)
                small = 2.0 * c0 / (-c1 + root)      # first root: the unproven stretch
                if c0 * small <= noise:
                    h2 = min(H, (-c1 + root) / (2.0 * c2) * _SAFE)
    return max(h1, h2)


def _refine(fun, x: float, f: float, d1: float, d2: float, lo: float, hi: float,
            M2: float, M3: float, t_start: float, method: str, stats: ScanStats) -> float:
    """Root of ``fun`` in the proven bracket ``[lo, hi]`` (the first crossing).

    ``fun(z)`` returns the exit function with its first two derivatives.  The
    start is the root of the second-order Taylor polynomial at the scan point
    ``x`` (where the value is ``f < 0``); then Halley steps, kept inside the
    bracket (bisection when a step leaves it), which shrinks with every
    evaluation.  Halley's error obeys ``e_next <= K e^3`` with
    ``K = (M2/f')^2 + M3/f'`` (from the bounds of the scan window), and the
    iteration stops when that predicts an error below ``tol = 4 eps |t|``.
    """
    tol = 4.0 * EPS * max(abs(t_start + hi), abs(hi), 1e-300)
    if method == "brentq":
        flo = fun(lo)[0]
        fhi = fun(hi)[0]
        stats.n_refine += 2
        if flo < 0.0 <= fhi:
            if fhi == 0.0:
                return hi

            def g(z):
                stats.n_refine += 1
                return fun(z)[0]
            return brentq(g, lo, hi, xtol=tol, rtol=4 * EPS)
        # rounding made the bracket ambiguous: the iteration below copes with it
    a, b = lo, hi
    h = _first_root(f, d1, 0.5 * d2)
    xn = x + h
    if not (a <= xn <= b):
        xn = 0.5 * (a + b)
    for _ in range(100):
        x = xn
        f, d1, d2 = fun(x)
        stats.n_refine += 1
        if f == 0.0:
            return x
        if f > 0.0:
            b = x
        else:
            a = x
        if b - a <= tol:
            return b
        den = 2.0 * d1 * d1 - f * d2
        step = -2.0 * f * d1 / den if den != 0.0 else math.inf
        xn = x + step
        if not (a <= xn <= b):
            xn = 0.5 * (a + b)
            continue
        ad = abs(d1)
        e = abs(step)
        if e <= tol or (ad > 0.0 and ((M2 / ad) ** 2 + M3 / ad) * e * e * e <= tol):
            return xn
    return b


def find_exit(cf: ClosedForm, sigma_max: float, threshold: float, *, refine: str = "newton",
              stats: ScanStats | None = None, sigma_from: float = 0.0):
    """First exit time of the segment ``cf`` in local time ``(0, sigma_max]``.

    Parameters
    ----------
    cf : ClosedForm
        The segment's exact solution.
    sigma_max : float
        Length of the time span left [s].
    threshold : float
        ``mu_s m g`` [N] (used by rolling segments).
    refine : {"newton", "brentq"}
        Bracket refinement (see the module docstring).
    sigma_from : float
        Local time to scan from (default the start).  A slip scan resumed at an
        earlier event that was no slip end (a rounding-level zero of ``vc`` where
        ``s vc`` is rising, or a tie pointing back into the slip) treats that point
        as its start on the boundary.

    Returns
    -------
    float or None
        Local time of the event, or ``None`` if the segment reaches
        ``sigma_max`` without one.
    """
    if stats is None:
        stats = ScanStats()
    if cf._rc.s == 0:
        return _scan(cf, sigma_max, threshold, ((1.0, threshold), (-1.0, threshold)), refine,
                     stats, False, sigma_from)
    # slip: g = -(s vc) must reach 0 from below; a slip started at a switch has vc = 0
    return _scan(cf, sigma_max, threshold, ((-1.0, 0.0),), refine, stats,
                 cf.vc_start == 0.0 or sigma_from > 0.0, sigma_from)


def _start_noise(cf: ClosedForm, H: float) -> float:
    """Evaluation error of the exit function next to the segment start (a few ulps
    of the largest term in it), the size below which a crossing is a tie."""
    rc = cf._rc
    if rc.s == 0:
        return 16.0 * EPS * abs(rc.k_exit) * (abs(rc.A) + abs(rc.p * cf.v0) + abs(rc.q * cf.y0)
                                             + abs(rc.C))
    return 16.0 * EPS * (abs(cf.v0) + abs(cf.vc_start) + (abs(rc.A) + abs(rc.taR)) * H)


def _scan(cf: ClosedForm, smax: float, thr: float, sides, refine: str, stats: ScanStats,
          on_boundary: bool, sig0: float = 0.0):
    """The proven scan (see the module docstring) for one or two exit functions
    ``side * v - level`` of the exit quantity ``v``: ``sides`` is
    ``((+1, thr), (-1, thr))`` for rolling (``|P_r|`` reaching ``thr``) and
    ``((-1, 0),)`` for a slip (``s vc`` reaching 0)."""
    cap = _step_cap(cf)
    probe = cf.probe
    rolling = len(sides) == 2
    env = cf.rolling_envelope() if rolling else None
    env_thr = thr * _ENV_MARGIN
    if env is not None:
        ea, eb, ea1 = env
        abs_b, abs_a1, hp = abs(eb), abs(ea1), cf._rc.hp
        beat = ea1.imag
        if abs(ea) + abs_b > 1e6 * thr:      # bounds too loose to help (rounding)
            env = None
    global_check = rolling and env is None
    sig = sig0
    next_global = 0
    next_env = 0.0
    n_eval = 0
    inf = math.inf
    try:
        for it in range(_MAX_ITER):
            rem = smax - sig
            if rem <= 0.0:
                return None
            if env is not None and sig >= next_env:
                next_env = sig + cap
                # slowly varying amplitude of P_r: skip stretches where it stays below mu_s m g
                dec = math.exp(-hp * sig)
                z = ea + eb * complex(math.cos(beat * sig), -math.sin(beat * sig)) * dec
                amp = abs(z)
                if amp < env_thr:
                    lip = abs_b * abs_a1 * dec
                    w = inf if lip == 0.0 else (env_thr - amp) / lip
                    if w >= rem:
                        return None
                    if w > cap:
                        stats.n_skip += 1
                        sig += w
                        continue
            if global_check and it >= next_global:
                if cf.global_exit_bound(sig) < env_thr:
                    return None
                next_global = it + 64
            H = cap if cap < rem else rem
            v, v1, v2, M2, M3 = probe(sig, H)
            n_eval += 1
            if rolling:
                # the side |P_r| is on first; the far side (-|P_r| - thr <= -thr) is
                # analysed fully only if its quadratic bound does not clear the step
                if v >= 0.0:
                    side, f, d1, d2 = 1.0, v - thr, v1, v2
                else:
                    side, f, d1, d2 = -1.0, -v - thr, -v1, -v2
                level = thr
            else:
                side, level, f, d1, d2 = -1.0, 0.0, -v, -v1, -v2
            if f >= 0.0 or (on_boundary and sig == sig0):
                if sig != sig0:
                    return sig
                # start on the boundary: prove a first interval, or exit at once
                h0 = _start_step(d1, d2, M2, M3, H, _start_noise(cf, H))
                if h0 <= 0.0:
                    return sig
                if rolling:
                    h0 = min(h0, _first_root(-side * v - thr, -d1, 0.5 * M2) * _SAFE)
                if h0 >= rem:
                    return None
                sig += h0
                continue
            safe, sure = _steps(f, d1, d2, M2, M3, H)
            if rolling and _first_root(-side * v - thr, -d1, 0.5 * M2) < safe:
                # the far side is not cleared for this step by its quadratic bound
                out = _both_sides(cf, sig, v, v1, v2, M2, M3, H, thr, smax, refine, stats, sig0)
                if out[0]:
                    return out[1]
                sig = out[1]
                continue
            if sure != inf:
                lo, hi = sig + safe * _SAFE, sig + sure

                def fun(x, side=side, level=level):
                    a, b, c = cf.exit3(x)
                    return side * a - level, side * b, side * c
                if hi > smax:
                    n_eval += 1
                    if fun(smax)[0] < 0.0:
                        # the proven crossing may lie beyond the span: keep scanning
                        sig = lo
                        continue
                    hi = smax
                return _refine(fun, sig, f, d1, d2, lo, hi, M2, M3, cf.t_start, refine, stats)
            if safe >= H:
                if H >= rem:
                    return None
                sig += H
            else:
                sig += safe * _SAFE
    finally:
        stats.n_eval += n_eval
    raise EventSearchError(
        f"{cf.regime.value} event scan made no progress after {_MAX_ITER} points at "
        f"t={cf.t_start + sig!r} (segment start {cf.t_start!r}, state {cf.y_start!r})")


def _both_sides(cf, sig, v, v1, v2, M2, M3, H, thr, smax, refine, stats, sig0):
    """One rolling scan step analysing both exit functions ``+-P_r - thr`` (when
    ``|P_r|`` can swing across its whole range within the window).  Returns
    ``(True, event_or_None)`` when the scan is over, else ``(False, next_sig)``."""
    best_safe = H
    cross = None
    for side in (1.0, -1.0):
        f, d1, d2 = side * v - thr, side * v1, side * v2
        if f >= 0.0:
            if sig != sig0:
                return True, sig
            h0 = _start_step(d1, d2, M2, M3, H, _start_noise(cf, H))
            if h0 <= 0.0:
                return True, sig
            best_safe = min(best_safe, h0)
            continue
        safe, sure = _steps(f, d1, d2, M2, M3, H)
        if safe < best_safe:
            best_safe = safe
        if sure != math.inf and (cross is None or sure < cross[1]):
            cross = (safe, sure, side, f, d1, d2)
    if cross is not None and cross[0] <= best_safe:
        safe, sure, side, f, d1, d2 = cross
        lo, hi = sig + safe * _SAFE, sig + sure

        def fun(x, side=side):
            a, b, c = cf.exit3(x)
            return side * a - thr, side * b, side * c
        if hi > smax:
            stats.n_eval += 1
            if fun(smax)[0] < 0.0:
                return False, lo
            hi = smax
        return True, _refine(fun, sig, f, d1, d2, lo, hi, M2, M3, cf.t_start, refine, stats)
    if best_safe >= H:
        if sig + H >= smax:
            return True, None
        return False, sig + H
    return False, sig + best_safe * _SAFE
