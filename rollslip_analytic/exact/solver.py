"""The exact piecewise solver: regime -> closed form -> next event -> switching rule.

Every regime decision is taken by :mod:`rollslip_analytic.model.switching`
(the rulebook shared with the numerical cross-check; ``docs/model.md``,
"Switching rules"); this module only integrates the closed forms and locates
the events:

* the initial regime is ``initial_regime``; a segment that starts at
  ``vc = 0`` (every switch, and an initial ``vc0`` that counts as zero) starts
  with ``theta' = x'/R`` exactly (``start_state``);
* at every located exit event ``next_regime`` says what follows.  It may say
  the event is no end, and the same regime goes on, its scan resumed from the
  event point:

  - **tangential touch** while rolling: ``|P_r|`` reaches ``mu_s m g`` with a
    rate at rounding level and its curvature pointing inward (e.g. released at
    rest exactly on the friction limit with ``c = F = 0``, where ``|P_r|``
    touches the limit at every turning point): a tangential touch rolls on.  A
    real overshoot, however thin (tested down to ``1e-10`` of the threshold),
    still starts a slip;
  - a slip end whose tie points back into the same slip (``mu_k`` within the
    tie band of ``mu_s``, where ``vc`` starts quadratically and can touch 0 at
    rounding level).  So does a located zero of ``vc`` where ``s vc`` is
    rising (by more than rounding): the event is directional.

  A no-end event the scan cannot leave at once is taken as a real end (a slip
  sticks; a touch slips in direction ``sign(P_r)``), so no segment has zero
  length.
* ``mu_s = 0`` (frictionless contact): the rulebook rolls only where ``P_r``
  vanishes identically (no forcing, at the equilibrium ``x = L``, ``x' = 0``),
  since a roll with a zero friction cone lasts only while ``P_r = 0``; such a
  rolling segment has no exit (``frictionless_rest``: the closed form is the
  constant equilibrium) and lasts to ``t_end``.  Everywhere else it slips, in
  direction ``sign(P_r)`` or that of its first non-zero derivative, so no roll
  has zero length.
* ``mu_s == mu_k`` is allowed; ``mu_s < mu_k`` is rejected by :class:`DiskParams`.
* Guards: more than ``max_segments`` segments raise :class:`SegmentLimitError`;
  more than :data:`_MAX_RESUME` no-end events in one segment, or more than
  ``MAX_ZERO_RUN`` zero-length segments in a row (``model.switching.RunGuard``), raise
  :class:`EventSearchError`; a non-finite state raises ``FloatingPointError``.
  Each message gives the time, regime and state.
"""

from __future__ import annotations

import math
import time

from .closed_form import ClosedForm
from .events import ScanStats, find_exit
from .table_dense import CLOSED_FORM, closed_form_table
from ..model.errors import EventSearchError
from ..model.inputs import (check_max_segments, check_params, check_state, check_time_span,
                            default_max_segments)
from ..model.params import DiskParams
from ..model.forces import rolling_force_rates
from ..model.regimes import Regime
from ..model.switching import (EPS, MAX_RESUME, RunGuard, State, State4, forced_end,
                               frictionless_rest, next_regime, resume_window, run_start,
                               start_state)
from ..solution import EndReason, Segment, Solution

__all__ = ["solve", "advance_segment"]

# ---------------------------------------------------------------------- one segment
def advance_segment(params: DiskParams, regime: Regime, t_start: float, y_start: State,
                    t_max: float,
                    *, vc_start: float | None = None, refine: str = "newton",
                    stats: ScanStats | None = None) -> Segment:
    """Integrate one regime exactly from ``(t_start, y_start)`` to its first exit
    event or to ``t_max``.  The returned segment's ``end_reason`` says what
    comes next (:func:`next_regime` gives the regime)."""
    # (type: ignore: a state has four entries, which a generator's type cannot say)
    return _advance(params, Regime(regime), t_start,
                    tuple(float(v) for v in y_start), t_max,  # type: ignore[arg-type]
                    vc_start, refine, stats)[0]


#: The rulebook's progress guards (module globals, so tests can lower them).
_MAX_RESUME = MAX_RESUME


def _rising_through_zero(cf: ClosedForm, sig: float, y_end: State) -> bool:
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
    noise = 16.0 * EPS * (abs(rc.A) + abs(rc.p * yd) + abs(rc.q * y) + abs(rc.C) + abs(rc.taR))
    return dv > noise


def _advance(params: DiskParams, regime: Regime, t_start: float, y_start: State4, t_max: float,
             vc_start: float | None, refine: str,
             stats: ScanStats | None) -> tuple[Segment, Regime | None]:
    cf = ClosedForm(params, regime, t_start, y_start, vc_start=vc_start)
    span = t_max - t_start
    sig_from = sig_last = 0.0
    resumes = 0
    window: float | None = None
    # mu_s = 0 at the unforced equilibrium: P_r = 0 identically, the roll has no exit
    # (the exit function |P_r| - 0 would be zero, not negative, from the start)
    no_exit = regime is Regime.ROLL and frictionless_rest(params, t_start, y_start[0],
                                                          y_start[1])
    while True:
        sig = None if no_exit else find_exit(cf, span, params.static_limit, refine=refine,
                                             stats=stats, sigma_from=sig_from)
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
        # no slip end may be passed over; a no-end event it cannot leave at once ends it
        moved = sig > sig_from
        if not (regime.is_slip and moved and _rising_through_zero(cf, sig, y_end)):
            # (type: ignore: reason may be None here, but only a non-None one leaves the loop)
            new, reason = next_regime(params, regime, t_end, y_end)  # type: ignore[assignment]
            if reason is not None:
                break
            if not moved:
                new, reason = forced_end(params, regime, t_end, y_end)
                break
        if window is None:
            window = resume_window(params)
        if sig - sig_last > window:
            resumes = 0
        resumes += 1
        if resumes > _MAX_RESUME:
            raise EventSearchError(
                f"a {regime.value} segment that started at t={t_start!r} from "
                f"{tuple(y_start)!r} met more than {_MAX_RESUME} rounding-level zeros of vc "
                f"or tangential touches in a row; last at t={t_end!r}")
        sig_last = sig
        # a no-end event inside the segment: scan on from it; past a tangential touch,
        # from its mirror point, where |P_r| is back at its level and moving inward
        sig_from = sig if regime.is_slip else sig + _touch_skip(params, t_end, y_end)
    return Segment._trusted(regime, t_start, t_end, y_start, y_end, reason, cf), new


def _touch_skip(params: DiskParams, t: float, y: State) -> float:
    """Time from a tangential touch to its mirror point, ``2 |dP_r/dt| / |d2P_r/dt2|``
    (the stretch where ``|P_r|`` stays within its rounding of ``mu_s m g``)."""
    _, dP, d2P = rolling_force_rates(params, t, y[0], y[1])
    return 2.0 * abs(dP) / abs(d2P)


# ---------------------------------------------------------------------- the run
def solve(params: DiskParams, t_end: float, y0: State | None = None, t0: float = 0.0, *,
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
        Guard against runaway switching; default
        :func:`~rollslip_analytic.model.inputs.default_max_segments` (``10000``
        plus 100 per period of the fastest time scale in the span).
    refine : {"newton", "brentq"}
        Root refinement of event brackets (see :mod:`rollslip_analytic.exact.events`).

    Returns
    -------
    Solution
        Backed by a :class:`~rollslip_analytic.solution.SegmentTable` with the
        closed-form coefficients, evaluated by the ``"closed-form"`` table dense
        output (:mod:`rollslip_analytic.exact.table_dense`); its ``segments``
        views hold :class:`~rollslip_analytic.exact.closed_form.ClosedForm`
        objects as their dense output.

    Raises
    ------
    ValueError
        For a bad ``t0``, ``t_end``, ``y0``, ``max_segments`` or ``refine``,
        before any work.
    SegmentLimitError
        More than ``max_segments`` segments (time, regime and state in the message).
    EventSearchError
        The event search or the switching rules cannot make progress.
    FloatingPointError
        A non-finite state (time, regime and state in the message).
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
    regime, y, vc_zero = run_start(params, t0f, y)
    vc_start = 0.0 if (vc_zero and regime.is_slip) else None
    segments = []
    t = t0f
    guard = RunGuard(max_segments)
    while True:
        guard.before_segment(t, regime, y)
        seg, new = _advance(params, regime, t, y, tef, vc_start, refine, stats)
        segments.append(seg)
        if new is None:
            break
        guard.after_segment(seg.t_start, seg.t_end, regime, seg.y_end)
        t = seg.t_end
        y = start_state(params, seg.y_end)    # every switch happens at vc = 0: make it exact
        vc_start = 0.0 if new.is_slip else None
        regime = new
    wall = time.perf_counter() - wall
    return Solution.from_table(params, closed_form_table(segments), t0f, tef, method="analytic",
                               dense=CLOSED_FORM,
                               stats={"n_eval": stats.n_eval, "n_skip": stats.n_skip,
                                      "n_refine": stats.n_refine, "wall_time": wall})
