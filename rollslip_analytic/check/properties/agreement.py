"""Agreement of the method under test with the independent numerical solver.

``segment_agreement`` compares every segment with
:func:`~rollslip_analytic.check.numeric.integrate_segment` from the same state;
``trajectory_agreement`` compares whole runs with
:func:`~rollslip_analytic.check.numeric.solve_ode` over the reproducible prefix
(:mod:`.horizon`).  Disagreements go to the referee (:mod:`.referee`); the
continuation after an event is read from the one rulebook,
:func:`rollslip_analytic.model.switching.next_regime` (``docs/model.md``,
section 6).
"""

from __future__ import annotations

from typing import Sequence, cast

import numpy as np

from ...model.regimes import Regime
from ...model.switching import next_regime
from ...solution import EndReason, Solution
from ..highprec import HPSegment
from ..numeric import OdeSegmentDense, integrate_segment, solve_ode
from . import referee as _ref
from .cases import Case, Method
from .horizon import compare_over_prefix
from .measures import segment_scales, shift_state, state_err, t_allow, time_scale
from .outcomes import Outcome, fail
from .referee import Frame
from .tolerances import TOL_NUMERIC, numeric_max_step

__all__ = ["check_segment_agreement", "check_trajectory_agreement"]


def check_segment_agreement(case: Case, method: Method) -> Outcome:
    """Every exact segment versus :func:`~rollslip_analytic.check.numeric.integrate_segment`
    started from the same state in the same regime (DOP853, rtol 1e-12, steps of at
    most ``NUMERIC_MAX_STEP / rate_max``): same exit
    time (``TOL_NUMERIC`` over ``max(|t|, T_c)``), same end state (``TOL_NUMERIC``
    component-wise over the segment's state scales) and the same continuation
    (stick / reversal / slip direction).  Where the exit times differ, the mpmath
    referee (:func:`.referee.adjudicate_event`) decides; an ill-conditioned event is then
    compared through the mpmath state at the numerical end time.

    Parameters
    ----------
    case : Case
        The example.
    method : Method
        The solver under test.

    Returns
    -------
    Outcome

    Raises
    ------
    PropertyFailure
        When the property does not hold for ``case``.
    """
    prop = "segment_agreement"
    p = case.params
    sol = method.run(case)
    worst = 0.0
    notes = {"segments": 0}
    maxima = {"time": 0.0, "state": 0.0}
    for i, a in enumerate(sol.segments):
        if not a.t_start < case.t_end:
            # an event exactly on the horizon: the run ends with a zero-length segment in
            # the regime that follows (nothing to integrate; its state is the last end's)
            if a.t_end != a.t_start or a.end_reason is not EndReason.T_END:
                fail(prop, f"segment {i} ({a.regime.value}) starts at the horizon "
                            f"t={a.t_start!r} but ends at {a.t_end!r} ({a.end_reason.value})")
            notes["horizon-switch"] = notes.get("horizon-switch", 0) + 1
            continue
        b = integrate_segment(p, a.regime, a.t_start, a.y_start, case.t_end, rtol=1e-12,
                              max_step=numeric_max_step(p))
        S = segment_scales(p, a)
        a_ev = a.end_reason is not EndReason.T_END
        b_ev = b.end_reason is not EndReason.T_END
        v = _ref.adjudicate_event(p, a.regime, a.t_start, a.y_start, a.t_end, a_ev, b.t_end, b_ev,
                              S, names=("analytic", "numeric"), tol_t=TOL_NUMERIC)
        if not v.ok:
            fail(prop, f"segment {i} ({a.regime.value} from t={a.t_start!r}): {v.message}",
                  v.time_error, TOL_NUMERIC)
        notes["segments"] += 1
        ya: Sequence[float]
        yb: Sequence[float] | np.ndarray
        yb = b.y_end
        if v.kind == "match":
            worst = max(worst, v.time_error)
            maxima["time"] = max(maxima["time"], v.time_error)
            ya = a.y_end
            yb = shift_state(p, b.regime, b.t_end, b.y_end, a.t_end)
        elif v.kind == "ill-conditioned":
            notes["ill-conditioned"] = notes.get("ill-conditioned", 0) + 1
            ya = tuple(float(u) for u in HPSegment(p, a.regime, a.t_start, a.y_start).state(b.t_end))
        else:
            notes[v.kind] = notes.get(v.kind, 0) + 1
            continue
        serr = state_err(ya, yb, S, t_allow(p, b.t_end))
        if serr > TOL_NUMERIC:
            fail(prop, f"segment {i} ({a.regime.value}, t={a.t_start!r}..{a.t_end!r}): end states "
                        f"differ by {serr:.3e} > {TOL_NUMERIC:.0e}: analytic {ya}, numeric "
                        f"{tuple(float(v) for v in yb)} (at the analytic end time)",
                  serr, TOL_NUMERIC)
        worst = max(worst, serr)
        maxima["state"] = max(maxima["state"], serr)
        if v.kind == "match" and a_ev:
            nxt_a = next_regime(p, a.regime, a.t_end, a.y_end)[0]
            # two events that match: the numeric segment names the regime that follows
            nxt_b = cast(Regime, cast(OdeSegmentDense, b.dense).next_regime)
            if nxt_a is not nxt_b and not (a.regime.is_slip and _ref.slip_end_is_tie(p, a)
                                           and _ref.slip_end_is_tie(p, b)):
                fail(prop, f"segment {i} ({a.regime.value}) ends at t={a.t_end!r}: analytic "
                            f"continues in {nxt_a.value}, numeric in {nxt_b.value}; not a tie")
    return Outcome(worst, TOL_NUMERIC, notes, maxima)


def check_trajectory_agreement(case: Case, method: Method) -> Outcome:
    """Whole runs of :func:`~rollslip_analytic.solve` and
    :func:`~rollslip_analytic.check.numeric.solve_ode` (DOP853, rtol 1e-12, capped steps) over the
    reproducible prefix (:func:`.horizon.reproducible_prefix`): the same regime sequence, the
    same switch times and states (``TOL_NUMERIC``).  A mismatch ends the comparison
    only if both solutions put it within the tie band (or the mpmath referee accepts
    the event, see :func:`.referee.compare_runs`); otherwise the property fails.

    Parameters
    ----------
    case : Case
        The example.
    method : Method
        The solver under test.

    Returns
    -------
    Outcome

    Raises
    ------
    PropertyFailure
        When the property does not hold for ``case``.
    """
    p = case.params

    def numeric_run(sol: Solution, n: int) -> Solution:
        t_stop = min(case.t_end, sol.segments[n - 1].t_end + 0.25 * time_scale(p))
        return solve_ode(p, t_stop, y0=case.y0, t0=case.t0, rtol=1e-12,
                         max_step=numeric_max_step(p))

    return compare_over_prefix("trajectory_agreement", case, method, numeric_run, Frame(p),
                               TOL_NUMERIC, ("analytic", "numeric"), with_maxima=True)
