"""The referee: when a disagreement between two solutions is excused.

A disagreement between two solutions (a different regime, or a switch time
outside the tolerance) fails a property unless it is explained
(``docs/model.md``, sections 6 and 7):

* a stick/reversal decision that both solutions put within the tie band
  (:func:`switch_is_tie`, :func:`slip_end_is_tie`);
* an exit event the mpmath twin of the regime (:mod:`..highprec`) declares a tie
  (overshoot within the band), ill-conditioned (a near-tangent crossing, both
  times roots to the band), or, for the numerical solver only, a crossing its
  documented arming rule cannot see (an excursion that starts at the segment
  start and lasts less than one of its scan sub-intervals), see
  :func:`adjudicate_event`.

A missed real crossing, an event that is not a root of the exact exit function, a
different decision outside the band, or states that differ by more than the
tolerance fail, with the offending values in the message.  The functions here
call each other through this module's globals, so a test can replace one (make
the referee more lenient) and see the suite's negative tests catch it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence, cast

import mpmath
import numpy as np

from ...model import forces
from ...model.params import DiskParams
from ...model.regimes import Regime
from ...model.switching import TIE_BAND
from ...solution import EndReason, Segment, Solution
from ..highprec import HPSegment, MPNumber, hp_event_time
from ..ode_events import scan_dt_cap
from .measures import shift_state, sol_scales, state_err, t_allow, time_err
from .outcomes import fail

__all__ = ["band_scale", "mp_sup", "EventVerdict", "adjudicate_event", "switch_is_tie",
           "slip_end_is_tie", "Frame", "compare_runs"]


def band_scale(p: DiskParams, regime: Regime, S: Sequence[float] | np.ndarray) -> float:
    """What the tie band is relative to: ``mu_s m g`` (``mu_s N_mean``) for rolling (the
    documented TIE_BAND; under a varying normal load the band at an instant is relative
    to ``mu_s N(t)``, within ``sum |B_j| / N_mean`` of this), the velocity scale for the
    ``vc = 0`` threshold of a slip.

    Parameters
    ----------
    p : DiskParams
    regime : Regime
    S : array_like, shape (4,)

    Returns
    -------
    float
    """
    return p.static_limit if regime is Regime.ROLL else float(S[1])


def _climb(hp: HPSegment, t0: MPNumber, a: float, b: float, h: MPNumber
           ) -> tuple[MPNumber, MPNumber]:
    """Newton on ``f'`` from ``t0``, kept inside ``[a, b]``: the nearby local maximum
    of the exit function, ``(t, f)`` in mpmath."""
    t = mpmath.mpf(t0)
    for _ in range(40):
        d1 = hp.exit_function(t)[1]
        eps = h * mpmath.mpf(10) ** -12
        d2 = (hp.exit_function(t + eps)[1] - hp.exit_function(t - eps)[1]) / (2 * eps)
        if d2 == 0:
            break
        step = d1 / d2
        t_new = t - step
        if not (a <= t_new <= b):
            break
        t = t_new
        if abs(step) < h * mpmath.mpf(10) ** -25:
            break
    return t, hp.exit_function(t)[0]


def mp_sup(hp: HPSegment, a: float, b: float, n: int = 24) -> tuple[float, float]:
    """Largest value of the mpmath exit function on ``[a, b]``.

    Sampled at ``n + 1`` points, then refined by Newton on ``f'`` from the best
    interior sample and from each end whose slope points into the interval (an
    excursion narrower than the sampling, next to an end, is found that way: e.g.
    a crossing one solver reports at ``a`` and the other misses).

    Parameters
    ----------
    hp : HPSegment
    a, b : float
        The interval (either order).
    n : int
        Sampling intervals.

    Returns
    -------
    (t, f) : tuple of float
    """
    if b < a:
        a, b = b, a
    ts = [a + (b - a) * i / n for i in range(n + 1)]
    vals = [hp.exit_function(t)[0] for t in ts]
    i = max(range(len(ts)), key=lambda j: vals[j])
    t_best, f_best = ts[i], vals[i]
    with mpmath.workdps(hp.work_dps):
        starts = [t_best] if 0 < i < n else []
        if b > a and hp.exit_function(a)[1] > 0:
            starts.append(a)
        if b > a and hp.exit_function(b)[1] < 0:
            starts.append(b)
        h = mpmath.mpf(b - a) / n
        for t0 in starts:
            t, f = _climb(hp, t0, a, b, h)
            if f > f_best:
                t_best, f_best = float(t), f
    return float(t_best), float(f_best)


@dataclass
class EventVerdict:
    """The referee's verdict on two exits of one regime.

    Attributes
    ----------
    ok : bool
        Whether the difference is excused.
    kind : str
        ``"match"``, ``"ill-conditioned"``, ``"tie"``, ``"numeric-arming"`` (excused),
        ``"false-event"``, ``"horizon"`` or ``"missed-crossing"`` (not).
    message : str
        What was found, for a failure.
    time_error : float
        ``|t_a - t_b| / max(|t|, T_c)``.
    """

    ok: bool
    kind: str      # "match", "ill-conditioned", "tie", "numeric-arming", or a failure kind
    message: str = ""
    time_error: float = 0.0


def adjudicate_event(p: DiskParams, regime: Regime, t_start: float, y_start: Sequence[float],
                      t_a: float, a_is_event: bool, t_b: float, b_is_event: bool,
                      S: Sequence[float] | np.ndarray,
                      names: tuple[str, str] = ("analytic", "numeric"),
                      tol_t: float = 1e-8) -> EventVerdict:
    """Decide whether two solvers' different exit times of the same regime from the same
    start state are acceptable.  The mpmath twin (started from ``(t_start, y_start)``)
    is the referee.

    Acceptable: (1) the two times are within ``tol_t``; (2) *ill-conditioned*: both
    are events and the exact exit function stays within the tie band of 0 between
    them (a near-tangent crossing, whose time no float64 solver can pin down); (3)
    *tie*: the earlier event is an overshoot of at most the tie band, which the other
    solver was entitled to miss; (4) *numeric-arming*: the numerical solver (``names``
    entry ``"numeric"``) missed a real crossing whose whole excursion began at the
    segment start with the exit function at 0 and lasted less than one of its scan
    sub-intervals, which its documented arming rule cannot see (module docstring of
    :mod:`rollslip_analytic.check.numeric`, "No event may fire at the start"); (5)
    *horizon-tie*: one end is an event and the other the horizon, within ``tol_t`` of
    each other (an event that falls on the horizon to rounding is recorded by one run
    and not by the other; the comparison stops there).  Anything else (a missed real crossing or an event that is not a root) fails.

    Parameters
    ----------
    p : DiskParams
    regime : Regime
        The regime both solvers ran.
    t_start, y_start : float, sequence of 4 floats
        Where both started it.
    t_a, t_b : float
        The two end times.
    a_is_event, b_is_event : bool
        Whether each end is an exit event (else the horizon).
    S : array_like, shape (4,)
        State scales (``S[1]`` sets the band of a slip's ``vc = 0``).
    names : tuple of 2 str
        The solvers, in the order of ``a`` and ``b``; ``"numeric"`` has the arming excuse.
    tol_t : float
        Time tolerance of a plain match.

    Returns
    -------
    EventVerdict
    """
    terr = time_err(p, t_a, t_b)
    if terr <= tol_t and a_is_event == b_is_event:
        return EventVerdict(True, "match", time_error=terr)
    if terr <= tol_t:
        # (5) an event on the horizon: one run records it as its last switch, the other
        # ends at the horizon first; within the time tolerance the two are the same end
        return EventVerdict(True, "horizon-tie", time_error=terr)
    band = TIE_BAND * band_scale(p, regime, S)
    hp = HPSegment(p, regime, t_start, y_start)
    # every reported event must be a root of the exact exit function (to the band)
    for t, is_ev, who in ((t_a, a_is_event, names[0]), (t_b, b_is_event, names[1])):
        if is_ev:
            f = float(hp.exit_function(t)[0])
            if abs(f) > band:
                return EventVerdict(False, "false-event",
                                     f"{who} ends {regime.value} at t={t!r} where the exact exit "
                                     f"function is {f:.3e} (tie band {band:.3e})", terr)
    (t1, e1, w1), (t2, e2, w2) = sorted(((t_a, a_is_event, names[0]), (t_b, b_is_event, names[1])))
    if not e1:   # the earlier end is a horizon: nothing to adjudicate (cannot happen)
        return EventVerdict(False, "horizon", f"{w1} ends at the horizon before {w2}'s event", terr)
    t_sup, f_sup = mp_sup(hp, t1, t2)
    if e2 and f_sup <= band:
        return EventVerdict(True, "ill-conditioned", time_error=terr)
    if f_sup <= band:
        return EventVerdict(True, "tie", time_error=terr)
    # the exact exit function exceeds the band between the two ends: the later solver
    # (w2) missed a real crossing at about t1 -- unless it is the numeric arming case
    if w2 == "numeric":
        dt_cap = scan_dt_cap(p)
        f0 = float(hp.exit_function(t_start)[0])
        if abs(f0) <= band and t1 - t_start <= dt_cap:
            return EventVerdict(True, "numeric-arming", time_error=terr)
    return EventVerdict(False, "missed-crossing",
                         f"{w2} misses the exit of {regime.value} that {w1} finds at t={t1!r}: "
                         f"the exact exit function reaches {f_sup:.3e} at t={t_sup!r} "
                         f"(tie band {band:.3e}); {w2} ends at t={t2!r}", terr)


def switch_is_tie(p: DiskParams, t: float, y: Sequence[float]) -> bool:
    """Whether the stick/reversal decision at a slip end at ``(t, y)`` is a tie:
    ``| |P_r| - mu_s N(t) | <= TIE_BAND mu_s N(t)`` (the documented tie band; ``mu_s m g``
    for a constant normal load).

    Parameters
    ----------
    p : DiskParams
    t : float
    y : sequence of 4 floats

    Returns
    -------
    bool
    """
    apr = abs(float(forces.rolling_force_array(p, t, y[0], y[1])))
    lim = p.static_limit if not p.varying_load else p.mu_s * forces.normal_load(p, t)[0]
    return abs(apr - lim) <= TIE_BAND * lim * (1.0 + 1e-6)


def slip_end_is_tie(p: DiskParams, seg: Segment) -> bool:
    """Whether a solver's slip segment ends in a tie of the stick/reversal decision, by
    that solver's own state (:func:`switch_is_tie`) or, failing that, by the exact
    continuation of its own segment start: the mpmath twin from ``(t_start,
    y_start)`` of the segment, its exact slip end near ``t_end``, and ``|P_r|`` there.
    The second reading removes the solver's integration error inside the segment
    (for the numerical solver it can exceed the tie band, e.g. ``|P_r|`` formed
    from a displacement much smaller than ``x``) while keeping its own view of the
    motion up to the segment start.

    Parameters
    ----------
    p : DiskParams
    seg : Segment
        A slip segment (``regime``, ``t_start``, ``y_start``, ``t_end``, ``y_end``).

    Returns
    -------
    bool
    """
    if switch_is_tie(p, seg.t_end, seg.y_end):
        return True
    hp = HPSegment(p, seg.regime, seg.t_start, seg.y_start)
    root = hp_event_time(p, hp, t_guess=seg.t_end)
    if not root.converged:
        return False
    t_root = cast(MPNumber, root.t)   # converged: the root is set
    y = [float(v) for v in hp.state(t_root)]
    return switch_is_tie(p, float(t_root), y)


@dataclass
class Frame:
    """How to read a second run in the frame of the reference run."""

    params: DiskParams
    regime: Callable = staticmethod(lambda r: r)
    time: Callable = staticmethod(lambda t: t)
    state: Callable = staticmethod(lambda y: np.asarray(y, dtype=float))


def compare_runs(prop: str, ref: Solution, other: Solution, n_prefix: int, frame: Frame,
                 tol_state: float, tol_time: float,
                 names: tuple[str, str] = ("analytic", "other")) -> dict[str, Any]:
    """Compare two runs segment by segment over the first ``n_prefix`` segments of ``ref``.

    ``other`` is read through ``frame`` (regime, time and state maps into the frame of
    ``ref``).  Regimes must agree; switch times must agree to ``tol_time``
    (``|dt| / max(|t|, T_c)``) and end states to ``tol_state`` (component-wise over
    the run's state scales, :func:`rollslip_analytic.check.scales.state_scales`).  A
    disagreement ends the comparison without failing only if it is a tie of both runs
    (a stick/reversal decision within the tie band at the switch, see
    :func:`switch_is_tie`) or an event the mpmath referee accepts
    (:func:`adjudicate_event`); otherwise :class:`PropertyFailure` is raised.

    Returns
    -------
    dict
        ``compared`` (segments), ``state_error``, ``time_error`` (worst seen) and
        ``stop`` (why the comparison stopped early, or ``""``).
    """
    p = ref.params
    S = sol_scales(ref)
    worst_s = worst_t = 0.0
    out: dict[str, Any] = {"compared": 0, "state_error": 0.0, "time_error": 0.0, "stop": ""}
    osegs = other.segments
    for i in range(min(n_prefix, len(ref.segments))):
        a = ref.segments[i]
        if i >= len(osegs):
            fail(prop, f"{names[1]} has only {len(osegs)} segments, {names[0]} has a segment "
                        f"{i} ({a.regime.value} from t={a.t_start!r})")
        b = osegs[i]
        rb = frame.regime(b.regime)
        if rb is not a.regime:
            if i == 0:
                yb0 = b.y_start
                tie = switch_is_tie(p, a.t_start, a.y_start) and \
                    switch_is_tie(frame.params, b.t_start, yb0)
            else:
                prev_a, prev_b = ref.segments[i - 1], osegs[i - 1]
                tie = prev_a.regime.is_slip and prev_b.regime.is_slip and \
                    slip_end_is_tie(p, prev_a) and slip_end_is_tie(frame.params, prev_b)
            if tie:
                out["stop"] = f"tie at switch {i}"
                break
            fail(prop, f"segment {i}: {names[0]} is in {a.regime.value}, {names[1]} in "
                        f"{rb.value} (from t={a.t_start!r}); not a tie of the switching rule")
        a_ev = a.end_reason is not EndReason.T_END
        b_ev = b.end_reason is not EndReason.T_END
        tb = frame.time(b.t_end)
        terr = time_err(p, a.t_end, tb)
        if a_ev != b_ev or terr > tol_time:
            v = adjudicate_event(p, a.regime, a.t_start, a.y_start, a.t_end, a_ev, tb, b_ev,
                                  S, names=names, tol_t=tol_time)
            if not v.ok:
                fail(prop, f"segment {i} ({a.regime.value} from t={a.t_start!r}): {v.message}",
                      terr, tol_time)
            out["stop"] = f"{v.kind} at segment {i}"
            break
        worst_t = max(worst_t, terr)
        yb = shift_state(p, a.regime, tb, frame.state(b.y_end), a.t_end)
        serr = state_err(a.y_end, yb, S, t_allow(p, a.t_end))
        if serr > tol_state:
            fail(prop, f"segment {i} ({a.regime.value}, t={a.t_start!r}..{a.t_end!r}): end states "
                        f"differ by {serr:.3e} (relative, tolerance {tol_state:.1e}): "
                        f"{names[0]} {a.y_end}, {names[1]} {tuple(float(v) for v in yb)} "
                        f"(moved from its switch time {tb!r})",
                  serr, tol_state)
        worst_s = max(worst_s, serr)
        out["compared"] = i + 1
        if not a_ev:
            break
    out["state_error"], out["time_error"] = worst_s, worst_t
    return out
