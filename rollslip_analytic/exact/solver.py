"""The exact piecewise solver: regime -> closed form -> next event -> switching rule.

Switching rules (MODEL.md section 6)
------------------------------------
* **Roll -> slip** when ``|P_r|`` reaches ``mu_s m g``; the slip direction is
  ``s = sign(P_r)``.  The slip starts with ``vc = 0`` exactly.
* **End of slip ``s``** when ``s vc`` decreases through 0.  With ``P_r`` the
  rolling force at that instant and ``band = TIE_BAND * mu_s m g``:
  ``|P_r| <= mu_s m g - band``: roll (``theta' = x'/R`` is set exactly);
  ``|P_r| >= mu_s m g + band``: reversal, slip ``-s`` starting from ``vc = 0``
  (``theta' = x'/R``; the change is the located root's residue, a few ulps);
  otherwise the **tie rule**: slip in direction ``sign(P_r)`` if ``|P_r|`` is
  moving outward under the rolling dynamics, roll if not.  A tie that points
  back into slip ``s`` (possible only for ``mu_s ~ mu_k``, where ``vc`` starts
  quadratically and can touch 0 at rounding level) is no event: the slip goes on
  and its scan resumes from that point.  So does a located zero of ``vc`` where
  ``s vc`` is rising (by more than rounding): the event is directional.
* **Initial state**: ``vc0 != 0`` (beyond ``4 eps max(|x'|, R|theta'|)``)
  starts a slip in direction ``sign(vc0)``; ``vc0 = 0`` rolls below the band,
  slips in direction ``sign(P_r)`` above it and uses the tie rule inside it.
* ``mu_s == mu_k`` is allowed; ``mu_s < mu_k`` is rejected by :class:`DiskParams`.
* A guard on the number of segments raises :class:`SegmentLimitError` with the
  time and state, instead of looping forever.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .closed_form import ClosedForm
from .events import ScanStats, find_exit
from ..model.errors import EventSearchError, SegmentLimitError
from ..model.inputs import check_max_segments, default_max_segments, check_params, check_state, check_time_span
from ..model.params import DiskParams
from ..model.switching import TIE_BAND
from ..model.regimes import Regime
from ..solution import EndReason, Segment, Solution

__all__ = ["solve", "advance_segment", "initial_regime", "next_regime", "SegmentLimitError"]

_EPS = 2.220446049250313e-16


# ---------------------------------------------------------------------- switching
def _rolling_force_and_rate(params: DiskParams, t: float, x: float, xd: float):
    """``P_r`` and ``dP_r/dt`` under the rolling dynamics at a state."""
    w = params.omega
    wt = w * t
    Q = params.F * math.sin(wt) - params.c * xd - params.k * (x - params.L)
    xdd = Q / params.m_eff
    Qd = params.F * w * math.cos(wt) - params.c * xdd - params.k * xd
    omg = params.one_minus_gamma
    return omg * Q, omg * Qd


def _tie_decision(P: float, dP: float) -> Regime:
    if (P > 0.0 and dP > 0.0) or (P < 0.0 and dP < 0.0):
        return Regime.slip(1 if P > 0.0 else -1)
    return Regime.ROLL


def _vc_is_zero(params: DiskParams, y) -> bool:
    """``vc0 = x' - R theta'`` is zero to within 4 ulps of its terms."""
    xd, thd = y[1], y[3]
    return abs(xd - params.R * thd) <= 4.0 * _EPS * max(abs(xd), abs(params.R * thd))


def initial_regime(params: DiskParams, t: float, y) -> Regime:
    """The regime a run starting at state ``y`` and time ``t`` begins in."""
    x, xd, th, thd = y
    vc = xd - params.R * thd
    if not _vc_is_zero(params, y):
        return Regime.slip(1 if vc > 0.0 else -1)
    P, dP = _rolling_force_and_rate(params, t, x, xd)
    thr = params.static_limit
    band = TIE_BAND * thr
    aP = abs(P)
    if aP <= thr - band:
        return Regime.ROLL
    if aP >= thr + band:
        return Regime.slip(1 if P > 0.0 else -1)
    return _tie_decision(P, dP)


def next_regime(params: DiskParams, regime: Regime, t: float, y
                ) -> tuple[Regime, EndReason | None]:
    """Regime after an exit event of ``regime`` at time ``t`` and state ``y``.

    Returns ``(regime, None)`` when the event was not a real end: a slip whose
    ``vc`` touched 0 at rounding level (``mu_s ~ mu_k``) while ``|P_r|`` sits in
    the tie band moving outward.  Rolling is then inconsistent (``|P_r|`` would
    leave the friction cone at once) and the tie rule continues the same slip."""
    x, xd = y[0], y[1]
    P, dP = _rolling_force_and_rate(params, t, x, xd)
    if regime is Regime.ROLL:
        return Regime.slip(1 if P >= 0.0 else -1), EndReason.SLIP_ONSET
    thr = params.static_limit
    band = TIE_BAND * thr
    aP = abs(P)
    if aP <= thr - band:
        return Regime.ROLL, EndReason.STICK
    if aP >= thr + band:
        return Regime.slip(-regime.sign), EndReason.REVERSAL
    new = _tie_decision(P, dP)
    if new is Regime.ROLL:
        return Regime.ROLL, EndReason.STICK
    if new is regime:
        return regime, None
    return new, EndReason.REVERSAL


# ---------------------------------------------------------------------- one segment
def advance_segment(params: DiskParams, regime: Regime, t_start: float, y_start, t_max: float,
                    *, vc_start: float | None = None, refine: str = "newton",
                    stats: ScanStats | None = None) -> Segment:
    """Integrate one regime exactly from ``(t_start, y_start)`` to its first exit
    event or to ``t_max``.  The returned segment's ``end_reason`` says what
    comes next (:func:`next_regime` gives the regime)."""
    return _advance(params, Regime(regime), t_start, tuple(float(v) for v in y_start), t_max,
                    vc_start, refine, stats)[0]


_MAX_RESUME = 64   # rounding-level zeros of vc that one slip segment may pass through


def _rising_through_zero(cf: ClosedForm, sig: float, y_end) -> bool:
    """Whether a located slip end is a rounding-level zero of ``vc`` rather than the
    end of the slip: ``s vc`` must be decreasing there (the event is directional),
    but its exact derivative says it is increasing by more than the derivative's
    own rounding error.  This happens only where ``vc`` itself is at rounding
    level, next to a slip start with ``mu_s ~ mu_k`` (``vc`` grows quadratically)."""
    rc = cf._rc
    dv = cf.exit3(sig)[1]
    if dv <= 0.0:
        return False
    y, yd = y_end[0] - cf.params.L, y_end[1]
    noise = 16.0 * _EPS * (abs(rc.A) + abs(rc.p * yd) + abs(rc.q * y) + abs(rc.C) + abs(rc.taR))
    return dv > noise


def _advance(params, regime, t_start, y_start, t_max, vc_start, refine, stats):
    cf = ClosedForm(params, regime, t_start, y_start, vc_start=vc_start)
    span = t_max - t_start
    sig_from = 0.0
    for _ in range(_MAX_RESUME):
        sig = find_exit(cf, span, params.static_limit, refine=refine, stats=stats,
                        sigma_from=sig_from)
        if sig is None:
            t_end, y_end, reason, new = t_max, cf.state_scalar(span), EndReason.T_END, None
        else:
            # the end state is taken at the local time the absolute end time stands for
            # (t_end - t_start, as the dense output computes it), not at the unrounded
            # root: otherwise segment end state and dense output differ by up to half
            # an ulp of t in time (1e-9 of a 7e-4 s segment at t = 9e3 s).  Rounded to
            # nearest (rounding up would bias every switch the same way)
            t_end = t_start + sig
            sig = t_end - t_start
            y_end = cf.state_scalar(sig)
        for v in y_end:
            if not math.isfinite(v):
                raise FloatingPointError(
                    f"non-finite state {y_end!r} at t={t_end!r} at the end of a "
                    f"{regime.value} segment that started at t={t_start!r} from "
                    f"{tuple(y_start)!r}")
        if sig is None:
            break
        # the scan moved on from where it started (or resumed): a zero of vc that is
        # no slip end may be passed over; one it cannot leave at once is a stick
        moved = sig > sig_from
        if not (regime.is_slip and moved and _rising_through_zero(cf, sig, y_end)):
            new, reason = next_regime(params, regime, t_end, y_end)
            if reason is not None:
                break
            if not moved:
                # a tie pointing back into slip s, but slip s leaves at once (s vc
                # falls by more than rounding): roll; its own scan leaves at once in
                # turn if |P_r| is outside the friction cone
                new, reason = Regime.ROLL, EndReason.STICK
                break
        sig_from = sig        # a rounding-level zero of vc inside the slip: scan on from it
    else:
        raise EventSearchError(
            f"a {regime.value} segment that started at t={t_start!r} from {tuple(y_start)!r} "
            f"met more than {_MAX_RESUME} rounding-level zeros of vc; last at t={t_end!r}")
    return Segment._trusted(regime, t_start, t_end, y_start, y_end, reason, cf), new


# ---------------------------------------------------------------------- the run
def solve(params: DiskParams, t_end: float, y0=None, t0: float = 0.0, *,
          max_segments: int | None = None, refine: str = "newton") -> Solution:
    """Exact motion of the roll-slip disk on ``[t0, t_end]``.

    Parameters
    ----------
    params : DiskParams
    t_end : float
        End of the time span [s]; must be finite and greater than ``t0``.
    y0 : sequence of 4 floats, optional
        ``(x, x_dot, theta, theta_dot)`` at ``t0``; default rest at ``x = L``,
        ``theta = 0`` (rolling).
    t0 : float
        Start time [s].  The forcing is ``F sin(omega t)`` in absolute time.
    max_segments : int, optional
        Guard against runaway switching; default ``10000`` plus 100 per period
        of the fastest time scale in the span.
    refine : {"newton", "brentq"}
        Root refinement of event brackets (see :mod:`rollslip_analytic.events`).

    Returns
    -------
    Solution
        ``segments`` hold :class:`~rollslip_analytic.closed_form.ClosedForm`
        objects as their dense output.

    Raises
    ------
    ValueError
        For a bad ``t0``, ``t_end``, ``y0``, ``max_segments`` or ``refine``,
        before any work.
    SegmentLimitError, EventSearchError, FloatingPointError
        When the run cannot continue, with the time and state.
    """
    check_params(params)
    t0f, tef = check_time_span(t0, t_end)
    y = check_state(params, y0)
    if refine not in ("newton", "brentq"):
        raise ValueError(f"refine must be 'newton' or 'brentq', got {refine!r}")
    if max_segments is None:
        max_segments = default_max_segments(params, tef - t0f)
    else:
        max_segments = check_max_segments(max_segments)

    wall = time.perf_counter()
    stats = ScanStats()
    regime = initial_regime(params, t0f, y)
    vc_start = None
    if regime.is_slip and _vc_is_zero(params, y):
        # a slip started by the tie rule from vc0 = 0: make vc0 exactly 0, as at a switch
        vc_start = 0.0
        y = (y[0], y[1], y[2], y[1] / params.R)
    segments = []
    t = t0f
    R = params.R
    zero_run = 0
    while True:
        if len(segments) >= max_segments:
            raise SegmentLimitError(
                f"more than max_segments={max_segments} segments: stopped at t={t!r} in "
                f"regime {regime.value} with state {y!r}")
        seg, new = _advance(params, regime, t, y, tef, vc_start, refine, stats)
        segments.append(seg)
        if new is None:
            break
        zero_run = zero_run + 1 if seg.t_end == seg.t_start else 0
        if zero_run > 8:
            raise EventSearchError(
                f"the switching rules chatter: {zero_run} zero-length segments in a row at "
                f"t={t!r}, last regime {regime.value}, state {seg.y_end!r}")
        t = seg.t_end
        x, xd, th, thd = seg.y_end
        thd = xd / R          # every switch happens at vc = 0: make it exact
        y = (x, xd, th, thd)
        vc_start = 0.0 if new.is_slip else None
        regime = new
    wall = time.perf_counter() - wall
    return Solution(params, tuple(segments), t0f, tef, method="analytic",
                    stats={"n_eval": stats.n_eval, "n_skip": stats.n_skip,
                           "n_refine": stats.n_refine, "wall_time": wall})
