"""High-precision (mpmath) twin of the closed-form segments and of the event equations.

This module re-derives, independently of :mod:`rollslip_analytic.exact` (it
imports nothing of it), the exact solution of one regime from a start state
(``docs/model.md``, sections 3-6) and evaluates it in mpmath at
``DEFAULT_DPS = 40`` significant digits (never fewer than ``MIN_DPS = 30``).  It
is used to *confirm* float64 results of the exact solver segment by segment:
event times and end states, and the ODE residual of a segment's dense output.

Formulas
--------
Every regime is ``y'' + p y' + q y = A sin(omega t) + C`` with ``y = x - L``:
rolling ``(p, q, A, C) = (c, k, F, 0) / m_eff``; slip ``s``:
``(c/m, k/m, F/m, -s mu_k g)`` and ``theta'' = s mu_k m g R / I``.  All
coefficients are formed in mpmath from the float64 fields of
:class:`~rollslip_analytic.model.params.DiskParams` (taken as exact binary numbers),
so the only approximation is the working precision.

Under the general loading (``docs/model.md`` section 1) the right-hand side is
``C + sum_i a_i sin(w_i t + phi_i)`` (:func:`hp_forcing_terms`): ``C`` takes the
preload ``F_mean/mass`` and the slip's mean friction ``-s mu_k N_mean/m``; the terms
are ``F sin(omega t)``, the shear harmonics ``A_j/mass`` at ``j omega`` and, while
slipping, the friction's harmonics ``-s mu_k B_j/m`` at ``j omega``; ``theta''`` is
``s mu_k N(t) R / I``, integrated twice term by term.  Each term has the particular
part below with its own ``w_i`` and phase (secular at its own exact resonance), and
the working precision is raised for the worst of them.

* Particular part (textbook): ``y_p = a_s sin(omega t) + a_c cos(omega t) + C/q``
  with ``D = (q - omega^2)^2 + (p omega)^2``, ``a_s = A (q - omega^2)/D``,
  ``a_c = -A p omega / D``.  At exact undamped resonance (``p = 0`` and
  ``omega^2 = q`` in exact arithmetic of the binary inputs) ``D = 0`` and the
  secular particular ``-(A/(2 omega)) sigma cos(omega t) + C/q`` is used
  (``sigma = t - t_s``; ``sigma cos`` differs from ``t cos`` by a homogeneous
  solution).  Near resonance the particular and homogeneous parts are both of
  size ``A/sqrt(D)`` and cancel; the working precision is raised by the number
  of digits that cancellation can cost, ``log10(max(q, omega^2)/sqrt(D))`` plus
  10 guard digits, so the requested number of digits survives.
* Homogeneous part in segment-local time ``sigma``:
  ``h = exp(-p sigma/2) (h0 C(sigma) + B S(sigma))``, ``B = h0' + (p/2) h0``,
  ``Omega^2 = q - p^2/4``; ``(C, S) = (cos(W sigma), sin(W sigma)/W)``,
  ``(1, sigma)`` or ``(cosh(K sigma), sinh(K sigma)/K)`` for ``Omega^2 > 0``,
  ``= 0`` (exact critical damping) and ``< 0``.  mpmath's exponent range is
  unbounded, so nothing overflows, and ``sin(W s)/W`` is accurate however
  small ``W`` is (near-critical damping).
* Angle: rolling ``theta = theta_0 + (x - x_0)/R``, ``theta' = x'/R``; slip
  ``theta = theta_0 + theta'_0 sigma + theta'' sigma^2 / 2``.

Event equations
---------------
* Rolling, ending in a slip of direction ``s``: ``s P_r(t) - mu_s N(t) = 0`` (the gap
  to the moving limit; ``mu_s m g`` for a constant load).
* Slip ``s``: ``s vc(t) = 0``.

``P_r``, ``dP_r/dt``, ``vc`` and ``vc'`` are those of :mod:`rollslip_analytic.model.forces`
(``lib=mpmath``, the parameters as mpf numbers: :func:`mp_fields`).  Both are solved by Newton's method in mpmath (exact derivatives from the ODE),
started from the float64 event time, to ``10^-(dps - 5)`` relative.  If Newton
does not converge near the guess, or converges to a crossing in the wrong
direction, the event is *ill-conditioned* (a near-grazing double root): the
report then carries the exit function's value at the float64 time and its
extreme value nearby, so a caller can decide whether the event is a tie.

:func:`confirm_segment` starts the twin from a float64 segment's own ``(t_start,
y_start)`` (taken as exact), so only the segment's own computation is tested
(:class:`SegmentReport` lists what it reports).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence, cast

import mpmath
import numpy as np
from numpy.typing import ArrayLike

from ..model.params import DiskParams
from ..model.regimes import Regime
from ..solution import Segment
from ..model.switching import EPS
from .hp_segment import (DEFAULT_DPS, MIN_DPS, HPSegment, MPFields, MPNumber, hp_coefficients,
                         hp_forcing_terms, mp_fields, mpf)
from .scales import state_scales, time_scale

__all__ = ["DEFAULT_DPS", "MIN_DPS", "HPSegment", "MPFields", "mp_fields", "hp_coefficients",
           "hp_forcing_terms",
           "hp_event_time", "EventRoot", "SegmentReport", "confirm_segment", "state_scales",
           "time_scale"]


# ---------------------------------------------------------------------------- events
@dataclass
class EventRoot:
    """Result of :func:`hp_event_time`.

    Attributes
    ----------
    t : mpf or None
        The mpmath event time (``None`` if no upward crossing was found near
        the guess).
    converged : bool
        Newton converged to an upward crossing near the guess.
    f_at_guess, scale : mpf
        Exit function at the float64 guess and the size of its terms.
    f_extremum : mpf or None
        When not converged: the largest value of the exit function near the
        guess (its local maximum), i.e. the overshoot (negative: no crossing).
    iterations : int
    """

    t: MPNumber | None
    converged: bool
    f_at_guess: MPNumber
    scale: MPNumber
    f_extremum: MPNumber | None = None
    iterations: int = 0


def _newton(fun: Callable[[MPNumber], Sequence[MPNumber]], t: MPNumber, tol: MPNumber,
            max_iter: int = 60) -> tuple[MPNumber, bool, int]:
    """Newton on ``fun(t) -> (f, f')``; returns ``(t, ok, iterations)``."""
    for it in range(1, max_iter + 1):
        f, df = fun(t)
        if df == 0:
            return t, False, it
        step = f / df
        t = t - step
        if abs(step) <= tol * max(abs(t), 1):
            return t, True, it
    return t, False, max_iter


def hp_event_time(params: DiskParams, segment_or_regime: Segment | HPSegment | Regime | str,
                  t_start: MPNumber = None, y_start: Sequence[MPNumber] | None = None,
                  t_guess: MPNumber = None, direction: int = 0,
                  dps: int = DEFAULT_DPS) -> EventRoot:
    """Exit time of a regime in mpmath, by Newton from the float64 event time.

    Parameters
    ----------
    params : DiskParams
    segment_or_regime : Segment or Regime or str or HPSegment
        A float64 segment (its regime, ``t_start``, ``y_start`` and ``t_end``
        supply the remaining arguments) or a regime.
    t_start, y_start : float, sequence
        Start of the regime (ignored for a Segment or HPSegment).
    t_guess : float
        Starting point of Newton (default: the segment's ``t_end``).
    direction : int
        For rolling: the slip direction that follows (``+1``/``-1``; ``0``:
        ``sign(P_r)`` at the guess).  Ignored for slips.
    dps : int

    Returns
    -------
    EventRoot
        ``converged`` is true when Newton found a root within ``1e-6 T_c`` of the
        guess at which the exit function rises (an upward crossing).
    """
    if isinstance(segment_or_regime, HPSegment):
        hp = segment_or_regime
    elif hasattr(segment_or_regime, "y_start") and hasattr(segment_or_regime, "t_end"):
        seg = cast(Segment, segment_or_regime)
        if t_guess is None:
            t_guess = seg.t_end
        hp = HPSegment(params, seg.regime, seg.t_start, seg.y_start, dps)
    else:
        # a regime comes with its start (t_start, y_start), as documented
        hp = HPSegment(params, segment_or_regime, t_start, cast(Sequence[MPNumber], y_start), dps)
    if t_guess is None:
        raise ValueError("t_guess is required")
    Tc = time_scale(params)
    with mpmath.workdps(hp.work_dps):
        tg = mpf(t_guess)
        if hp.regime is Regime.ROLL and direction == 0:
            direction = 1 if hp.rolling_force(tg) >= 0 else -1
        f0, df0, scale = hp.exit_function(tg, direction)
        tol = mpf(10) ** (-(hp.dps - 5))
        t_root, ok, it = _newton(lambda t: hp.exit_function(t, direction)[:2], tg, tol)
        if ok:
            f_r, df_r, _ = hp.exit_function(t_root, direction)
            near = abs(t_root - tg) <= 1e-6 * Tc
            rising = df_r >= 0 or abs(df_r) * Tc <= 1e-20 * scale
            if near and rising and hp.sigma(t_root) > 0:
                return EventRoot(t_root, True, f0, scale, None, it)
        # ill-conditioned: locate the local extremum of f near the guess (root of f')
        def dfun(t: MPNumber) -> tuple[MPNumber, MPNumber]:
            eps = mpf(10) ** (-(hp.dps // 2)) * Tc
            d1 = hp.exit_function(t, direction)[1]
            d2 = (hp.exit_function(t + eps, direction)[1] - hp.exit_function(t - eps, direction)[1]) / (2 * eps)
            return d1, d2
        t_ext, ok2, it2 = _newton(dfun, tg, tol)
        f_ext = hp.exit_function(t_ext, direction)[0] if ok2 and abs(t_ext - tg) <= 1e-3 * Tc else None
        return EventRoot(None, False, f0, scale, f_ext, it + it2)


# ---------------------------------------------------------------------------- confirmation
@dataclass
class SegmentReport:
    """Float64 segment versus its mpmath twin started from the segment's own start.

    Attributes
    ----------
    regime, t_start, t_end : the float64 segment's
    event : EventRoot or None
        ``None`` for a segment that ends at the horizon (``T_END``).
    event_time_error : float
        ``|t64 - t_mp| / max(|t_mp|, T_c)`` (``T_c`` of :func:`time_scale`); ``nan``
        if there is no event or the mpmath root did not converge (ill-conditioned).
    event_residual : float
        ``|f_mp(t64)| / S_f``: the exact exit function at the float64 event time over
        the size of its terms (``mu_s m g`` plus the three force terms for rolling;
        ``|x'| + R|theta'|``, at least the velocity scale ``S_v``, for slips).  The
        backward error of the event, small even where its time is ill-conditioned;
        ``nan`` at ``T_END``.
    end_state_error : float
        ``max_i (|y64_i - y_mp_i| - 16 ulp(y64_i)) / S_i`` at the *same* time ``t64``
        (so the closed form's accuracy is not mixed with the event-time error; 16
        ulps are the stored number's representation limit).
    end_state_errors : ndarray, shape (4,)
        Per component.
    scales : ndarray, shape (4,)
        The :func:`state_scales` used.
    dps : int
    """

    regime: Regime
    t_start: float
    t_end: float
    event: EventRoot | None
    event_time_error: float
    event_residual: float
    end_state_error: float
    end_state_errors: np.ndarray = field(repr=False)
    scales: np.ndarray = field(repr=False)
    dps: int = DEFAULT_DPS

    @property
    def ill_conditioned(self) -> bool:
        """True when the event exists but mpmath found no nearby upward crossing."""
        return self.event is not None and not self.event.converged


def confirm_segment(params: DiskParams, segment: Segment, dps: int = DEFAULT_DPS,
                    scales: ArrayLike | None = None) -> SegmentReport:
    """Confirm a float64 segment's event time and end state in mpmath.

    Parameters
    ----------
    params : DiskParams
    segment : Segment
        A segment of the exact solver (or any segment with ``regime``,
        ``t_start``, ``y_start``, ``t_end``, ``y_end``, ``end_reason``).
    dps : int
        Working precision (``>= 30``; default 40).
    scales : sequence of 4 floats, optional
        Component scales for the state error; default :func:`state_scales` of
        the segment's two end states.

    Returns
    -------
    SegmentReport
    """
    hp = HPSegment(params, segment.regime, segment.t_start, segment.y_start, dps)
    ends = np.array([segment.y_start, segment.y_end], dtype=float).T
    S = np.asarray(scales, dtype=float) if scales is not None else state_scales(params, ends)
    y_mp = hp.state(segment.t_end)
    # discount 16 ulps of the stored float64 values (their representation limit)
    errs = np.array([max(0.0, abs(float(mpf(a) - b)) - 16 * EPS * abs(a)) for a, b in
                     zip(segment.y_end, y_mp)], dtype=float)
    errs = errs / S
    event = None
    t_err = float("nan")
    resid = float("nan")
    reason = getattr(segment.end_reason, "value", segment.end_reason)
    if reason != "t_end":
        # direction 0: hp_event_time picks the rolling side from P_r at the guess
        event = hp_event_time(params, hp, t_guess=segment.t_end, direction=0, dps=dps)
        floor = params.static_limit if segment.regime is Regime.ROLL else float(S[1])
        resid = float(abs(event.f_at_guess) / max(event.scale, mpf(floor)))
        if event.converged:
            with mpmath.workdps(hp.work_dps):
                t_mp = cast(MPNumber, event.t)   # converged: the root is set
                den = max(abs(t_mp), mpf(time_scale(params)))
                t_err = float(abs(mpf(segment.t_end) - event.t) / den)
    return SegmentReport(segment.regime, segment.t_start, segment.t_end, event, t_err, resid,
                         float(np.max(errs)), errs, S, dps)
