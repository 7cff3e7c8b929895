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
start (:func:`~rollslip_analytic.exact.taylor.start_step`); a slope of rounding size pointing outward is passed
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

Faults
------
A segment whose state/force scale would overflow float64 in the scan's
arithmetic (:data:`SCALE_LIMIT`), a scan that cannot advance, and a refinement
that does not converge raise :class:`EventSearchError`; a NaN exit function
raises :class:`FloatingPointError`.  Each message names the segment's regime,
start time and start state, and why.
"""

from __future__ import annotations

import math
from typing import Callable, Literal, Sequence

from scipy.optimize import brentq

from .closed_form import ClosedForm
from ..model.errors import EventSearchError
from ..model.switching import EPS
from .taylor import SAFE as _SAFE, first_root as _first_root, start_step as _start_step, \
    steps as _steps

__all__ = ["find_exit", "EventSearchError", "ScanStats"]

#: An exit function: ``z -> (value, first derivative, second derivative)``.
ExitFunction = Callable[[float], tuple[float, float, float]]
#: What :func:`_both_sides` returns: ``(True, event or None)`` or ``(False, next local time)``.
BothSides = tuple[Literal[True], float | None] | tuple[Literal[False], float]

_ENV_MARGIN = 1.0 - 1e-9  # envelope must stay this far below the threshold
_MAX_ITER = 200_000       # scan points per segment before giving up
_MAX_REFINE = 100         # refinement iterations (bisection at worst halves the bracket)
#: Halley iterations before the refinement bisects only: a regular root takes 2 or 3
#: evaluations; a double root whose sign is at rounding level (a tangential touch
#: seen as a crossing, e.g. x - L carrying the rounding of a large x) makes Halley
#: wander inside a bracket it no longer shrinks.
_HALLEY_MAX = 16
#: Largest scale of a segment's exit function (see :func:`_scale`): the scan squares
#: slopes and multiplies bounds by values (``d1^2 + 2 M2 |f|``), so products of two
#: such numbers must stay finite, below ``sqrt(float max) ~ 1.3e154``; a factor ~10 is
#: left for the sums.  (The thesis case with ``F = 1e152`` N still runs; from
#: ``F = 1e155`` N the scan's squares overflowed to inf/NaN and it stalled.)
SCALE_LIMIT = 1e153


class ScanStats:
    """Counters of the event scan (``docs/model.md``, section 7), accumulated over
    the calls of :func:`find_exit` that share it: ``n_eval`` closed-form
    evaluations, ``n_skip`` envelope skips, ``n_refine`` refinement evaluations."""

    __slots__ = ("n_eval", "n_skip", "n_refine")

    def __init__(self) -> None:
        self.n_eval = 0
        self.n_skip = 0
        self.n_refine = 0


def _step_cap(cf: ClosedForm) -> float:
    """Largest scan step: 0.15 of the shortest period in the problem (the
    bounds are taken over windows of this length)."""
    return cf._rc.step_cap


def _where(cf: ClosedForm) -> str:
    """Where a failure happened: the segment's regime, start time and start state."""
    return (f"in a {cf.regime.value} segment that started at t={cf.t_start!r} from state "
            f"{cf.y_start!r}")


def _stalled(cf: ClosedForm, sig: float, what: str, step: float,
             values: tuple[float, ...]) -> Exception:
    """The error for a scan step that is not positive: FloatingPointError when the
    exit function, its slope or its bounds ``values`` (or the step) are not finite,
    EventSearchError when they are (the step underflowed: the scan cannot advance)."""
    f, d1, M2, M3 = values
    detail = f"(exit function {f!r}, slope {d1!r}, bounds M2={M2!r}, M3={M3!r})"
    if all(math.isfinite(x) for x in (step, f, d1, M2, M3)):
        return EventSearchError(f"the event scan cannot advance: the {what} is {step!r} at "
                                f"t={cf.t_start + sig!r} {detail} {_where(cf)}")
    return FloatingPointError(f"the event scan met a non-finite value: the {what} is {step!r} "
                              f"at t={cf.t_start + sig!r} {detail} {_where(cf)}")


def _scale(cf: ClosedForm) -> float:
    """Size of the numbers the scan of segment ``cf`` computes with: the force terms
    of its ODE per unit mass (``|A| + |C| + |p x'| + |q (x - L)| + R |theta''|``
    [m/s^2]) and its start velocities [m/s], times ``max(1, I/R^2)`` and the cube of
    ``max(1, omega, sqrt q, p)`` [1/s] (the bounds hold up to the third derivative)."""
    rc = cf._rc
    v0 = cf.v0
    return ((rc.force_terms + abs(rc.p * v0) + abs(rc.q * cf.y0) + abs(v0) + abs(cf.vc_start))
            * rc.scan_factor)


def _refine(fun: ExitFunction, x: float, f: float, d1: float, d2: float, lo: float, hi: float,
            M2: float, M3: float, cf: ClosedForm, method: str, stats: ScanStats) -> float:
    """Root of ``fun`` in the proven bracket ``[lo, hi]`` (the first crossing).

    ``fun(z)`` returns the exit function with its first two derivatives.  The
    start is the root of the second-order Taylor polynomial at the scan point
    ``x`` (where the value is ``f < 0``); then Halley steps, kept inside the
    bracket (bisection when a step leaves it), which shrinks with every
    evaluation.  Halley's error obeys ``e_next <= K e^3`` with
    ``K = (M2/f')^2 + M3/f'`` (from the bounds of the scan window), and the
    iteration stops when that predicts an error below ``tol = 4 eps |t|``.  After
    :data:`_HALLEY_MAX` iterations it bisects only (a double root at rounding level).

    Raises
    ------
    FloatingPointError
        If the exit function is NaN in the bracket.
    EventSearchError
        If the bracket has not shrunk to ``tol`` after ``_MAX_REFINE`` iterations
        (or brentq does not converge).
    """
    t_start = cf.t_start
    tol = 4.0 * EPS * max(abs(t_start + hi), abs(hi), 1e-300)
    if method == "brentq":
        flo = fun(lo)[0]
        fhi = fun(hi)[0]
        stats.n_refine += 2
        if flo < 0.0 <= fhi:
            if fhi == 0.0:
                return hi

            def g(z: float) -> float:
                stats.n_refine += 1
                return fun(z)[0]
            try:
                return brentq(g, lo, hi, xtol=tol, rtol=4 * EPS, maxiter=_MAX_REFINE)
            except RuntimeError as exc:
                raise EventSearchError(
                    f"brentq did not converge on the event bracket [t={t_start + lo!r}, "
                    f"t={t_start + hi!r}] {_where(cf)}: {exc}") from exc
        # rounding made the bracket ambiguous: the iteration below copes with it
    a, b = lo, hi
    h = _first_root(f, d1, 0.5 * d2)
    xn = x + h
    if not (a <= xn <= b):
        xn = 0.5 * (a + b)
    for it in range(_MAX_REFINE):
        x = xn
        f, d1, d2 = fun(x)
        stats.n_refine += 1
        if f == 0.0:
            return x
        if f > 0.0:
            b = x
        elif f < 0.0:
            a = x
        else:
            raise FloatingPointError(
                f"the exit function is {f!r} at t={t_start + x!r} during the event "
                f"refinement {_where(cf)}")
        if b - a <= tol:
            return b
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
        if e <= tol or (ad > 0.0 and ((M2 / ad) ** 2 + M3 / ad) * e * e * e <= tol):
            return xn
    raise EventSearchError(
        f"the event refinement did not converge in {_MAX_REFINE} iterations: bracket "
        f"[t={t_start + a!r}, t={t_start + b!r}] still wider than {tol!r} s {_where(cf)}")


def find_exit(cf: ClosedForm, sigma_max: float, threshold: float, *, refine: str = "newton",
              stats: ScanStats | None = None, sigma_from: float = 0.0) -> float | None:
    """First exit time of the segment ``cf`` in local time ``(0, sigma_max]``, located
    with the guarantee of the module docstring (``docs/model.md``, sections 6 and 7).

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

    Raises
    ------
    EventSearchError
        When the segment's state/force scale (:func:`_scale`) is beyond
        :data:`SCALE_LIMIT` (its squares would overflow float64), when the scan
        cannot advance or the refinement does not converge.  The message names
        the segment's regime, start time and start state, and why.
    FloatingPointError
        When the exit function or its bounds turn out NaN.
    """
    if stats is None:
        stats = ScanStats()
    scale = _scale(cf)
    if not scale < SCALE_LIMIT:
        raise EventSearchError(
            f"the state/force scale {scale:.3g} of this segment overflows float64 in the "
            f"event scan (it must stay below {SCALE_LIMIT:.0e}; the scan squares slopes of "
            f"this size) {_where(cf)}")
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


def _scan(cf: ClosedForm, smax: float, thr: float, sides: Sequence[tuple[float, float]],
          refine: str, stats: ScanStats, on_boundary: bool, sig0: float = 0.0) -> float | None:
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
            if not rem > 0.0:
                if rem <= 0.0:
                    return None
                raise FloatingPointError(
                    f"the event scan reached a non-finite local time {sig!r} (a NaN exit "
                    f"function or bound) {_where(cf)}")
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

                def fun(x: float, side: float = side,
                        level: float = level) -> tuple[float, float, float]:
                    a, b, c = cf.exit3(x)
                    return side * a - level, side * b, side * c
                if hi > smax:
                    n_eval += 1
                    if fun(smax)[0] < 0.0:
                        # the proven crossing may lie beyond the span: keep scanning
                        sig = lo
                        continue
                    hi = smax
                return _refine(fun, sig, f, d1, d2, lo, hi, M2, M3, cf, refine, stats)
            if safe >= H:
                if H >= rem:
                    return None
                sig += H
            elif safe > 0.0:
                sig += safe * _SAFE
            else:
                raise _stalled(cf, sig, "proven step", safe, (f, d1, M2, M3))
    finally:
        stats.n_eval += n_eval
    raise EventSearchError(
        f"the event scan made no progress after {_MAX_ITER} points: at t={cf.t_start + sig!r}, "
        f"{smax - sig!r} s before the end of the span, {_where(cf)}")


def _both_sides(cf: ClosedForm, sig: float, v: float, v1: float, v2: float, M2: float,
                M3: float, H: float, thr: float, smax: float, refine: str, stats: ScanStats,
                sig0: float) -> BothSides:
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

        def fun(x: float, side: float = side) -> tuple[float, float, float]:
            a, b, c = cf.exit3(x)
            return side * a - thr, side * b, side * c
        if hi > smax:
            stats.n_eval += 1
            if fun(smax)[0] < 0.0:
                return False, lo
            hi = smax
        return True, _refine(fun, sig, f, d1, d2, lo, hi, M2, M3, cf, refine, stats)
    if best_safe >= H:
        if sig + H >= smax:
            return True, None
        return False, sig + H
    if not best_safe > 0.0:
        raise _stalled(cf, sig, "proven step of the two-sided rolling scan", best_safe,
                       (v, v1, M2, M3))
    return False, sig + best_safe * _SAFE
