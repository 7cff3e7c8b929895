"""The benchmark's reference and how it is confirmed.

The reference is the exact solver's own solution.  It is confirmed in the same
run by

(a) :func:`highprec_check`: every segment recomputed in mpmath by
    :func:`rollslip_analytic.check.highprec.confirm_segment` from its own
    float64 start state (event time, end state), which bounds the *local*
    error of every segment;
(b) :func:`highprec_chain`: the whole run followed in mpmath event by event,
    which measures the *global* error where the run is reproducible and says
    where it stops being so;
(c) the exact solver with ``refine="brentq"`` instead of the default
    Halley/Newton refinement (same closed forms, independent root refinement):
    the difference samples how rounding-level perturbations propagate;
(d) the tightest DOP853 run of the matrix, whose difference is an *upper bound*
    on the exact solver's error (it contains DOP853's own error).

:func:`analytic_error` combines them into the error attributed to the exact
solver in the tables and the plot.  The switching rule along the mpmath chain
is the package's one rulebook, :func:`rollslip_analytic.model.switching.next_regime`
(``docs/model.md``, section 6).
"""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np

from ..model.params import DiskParams
from ..model.regimes import Regime
from ..model.switching import EPS, next_regime
from ..solution import Solution
from .compare import state_error, velocity_scale

__all__ = ["highprec_check", "highprec_chain", "analytic_error"]


def highprec_check(params: DiskParams, sol: Solution, max_segments: int = 5000) -> dict | None:
    """Confirm the exact solver's segments one by one in mpmath.

    Every segment (evenly sampled if there are more than ``max_segments``) is
    recomputed by :func:`~rollslip_analytic.check.highprec.confirm_segment`
    from its own float64 start state: event time, event residual and end state.

    Parameters
    ----------
    params : DiskParams
    sol : Solution
        The exact run.
    max_segments : int
        Largest number of segments checked.

    Returns
    -------
    dict or None
        ``None`` when :mod:`rollslip_analytic.check.highprec` is not importable.
        Otherwise ``available``, ``used`` (the check ran on at least one
        segment), ``n_checked``, ``n_segments``, ``n_failed`` (segments whose
        confirmation raised; ``first_error`` names the first),
        ``n_ill_conditioned`` (events whose mpmath root did not converge:
        near-grazing double roots), ``event_dt_max`` [s] (absolute event-time
        error over the converged events), ``event_rel_max`` (relative to
        ``max(|t|, T_c)``), ``event_residual_max``, ``end_state_max`` (in the
        metric of :func:`~rollslip_analytic.bench.compare.state_error`, [m]),
        ``end_theta_max`` [rad] and ``worst`` (index of the segment with the
        largest end-state error).
    """
    try:
        from ..check.highprec import confirm_segment, time_scale
    except ImportError:
        return None
    segs = sol.segments
    idx = range(len(segs)) if len(segs) <= max_segments else \
        sorted(set(np.linspace(0, len(segs) - 1, max_segments).astype(int).tolist()))
    w = velocity_scale(params)
    Tc = time_scale(params)
    dt_max = rel_max = res_max = st_max = th_max = 0.0
    n_ill = n_failed = 0
    worst = None
    first_error = None
    for i in idx:
        s = segs[i]
        try:
            r = confirm_segment(params, s)
        except Exception as exc:   # recorded in the result: one bad segment must not end a run
            n_failed += 1
            first_error = first_error or f"segment {i}: {type(exc).__name__}: {exc}"
            continue
        e = np.asarray(r.end_state_errors, dtype=float) * np.asarray(r.scales, dtype=float)
        st = float(max(e[0], e[1] / w))
        if st > st_max:
            st_max, worst = st, i
        th_max = max(th_max, float(e[2]))
        if r.ill_conditioned:
            n_ill += 1
        elif math.isfinite(r.event_time_error):
            rel_max = max(rel_max, r.event_time_error)
            dt_max = max(dt_max, r.event_time_error * max(abs(s.t_end), Tc))
        if math.isfinite(r.event_residual):
            res_max = max(res_max, r.event_residual)
    n_checked = len(idx) - n_failed
    out = {"available": True, "used": n_checked > 0, "n_checked": n_checked,
           "n_segments": len(segs), "n_failed": n_failed, "n_ill_conditioned": n_ill,
           "event_dt_max": dt_max, "event_rel_max": rel_max, "event_residual_max": res_max,
           "end_state_max": st_max, "end_theta_max": th_max, "worst": worst}
    if first_error:
        out["first_error"] = first_error
    return out


def highprec_chain(params: DiskParams, sol: Solution, dps: int = 40) -> dict | None:
    """Follow the exact solver's whole run in mpmath, event by event.

    Starting from the run's initial state, every segment is recomputed by
    :class:`~rollslip_analytic.check.highprec.HPSegment` from the *mpmath* end
    state of the previous one, its exit time is found by
    :func:`~rollslip_analytic.check.highprec.hp_event_time` (Newton from the
    float64 event time, which must converge within ``1e-6 T_c`` of it), and the
    switching rule (:func:`~rollslip_analytic.model.switching.next_regime`,
    evaluated at the mpmath state rounded to float64; the rule's tie band is
    orders of magnitude wider than that rounding) must give the float64 run's
    next regime.  The chain stops where
    the mpmath trajectory no longer produces the float64 run's next event
    nearby (an ill-conditioned, near-tangent crossing that rounding decides) or
    would switch differently.

    Parameters
    ----------
    params : DiskParams
    sol : Solution
        The exact run.
    dps : int
        Working precision [decimal digits] (10 guard digits are added).

    Returns
    -------
    dict or None
        ``None`` when :mod:`rollslip_analytic.check.highprec` is not importable.
        Otherwise ``complete`` (the chain reached ``t_end``), ``n_followed``
        (switches reproduced), ``n_switches``, ``event_dt_max`` /
        ``event_dt_median`` [s] (float64 against mpmath event times along the
        chain), ``t_event_dt_max``, ``final`` (:func:`state_error` of the
        float64 final state against the chain's, when complete) and, when the
        chain stopped, ``stopped_at`` (segment index, time, reason and, for a
        non-converged event, the exit function at the float64 time and its
        nearby extremum relative to the size of its terms).
    """
    try:
        import mpmath
        from ..check.highprec import HPSegment, hp_event_time
    except ImportError:
        return None
    mpf = mpmath.mpf
    p = params
    segs = sol.segments
    t_mp = mpf(sol.t0)
    y_mp = [mpf(v) for v in segs[0].y_start]
    dts: list[float] = []
    t_at: list[float] = []
    out: dict[str, Any] = {"n_switches": len(segs) - 1, "complete": False}
    with mpmath.workdps(dps + 10):
        R = mpf(p.R)
        for i, s in enumerate(segs):
            try:
                hp = HPSegment(p, s.regime, t_mp, y_mp, dps)
                if i == len(segs) - 1:
                    y_end = [float(v) for v in hp.state(sol.t_end)]
                    out["complete"] = True
                    out["final"] = state_error(p, sol.y_end, y_end)
                    break
                nxt = segs[i + 1].regime
                d = nxt.sign if s.regime is Regime.ROLL else 0
                ev = hp_event_time(p, hp, t_guess=s.t_end, direction=d, dps=dps)
            except Exception as exc:   # recorded: the chain's end is a result, not a crash
                out["stopped_at"] = {"segment": i, "t": s.t_end,
                                     "reason": f"{type(exc).__name__}: {exc}"}
                break
            # HPEvent types its mpf fields as object (mpmath has no stubs): handle them as Any
            t_ev, f_guess, f_ext, scale = cast(Any, (ev.t, ev.f_at_guess, ev.f_extremum, ev.scale))
            if not ev.converged:
                out["stopped_at"] = {
                    "segment": i, "t": s.t_end, "regime": s.regime.value,
                    "reason": "no mpmath crossing within 1e-6 T_c of the float64 event",
                    "f_at_guess_rel": float(f_guess / scale),
                    "f_extremum_rel": (None if f_ext is None else float(f_ext / scale))}
                break
            y = list(hp.state(t_ev))
            if s.regime is not Regime.ROLL:
                y[3] = y[1] / R        # every switch at vc = 0, as the float64 solver does
            new, reason = next_regime(p, s.regime, float(t_ev), [float(v) for v in y])
            if reason is None or new is not nxt:
                got = "no switch (the slip goes on)" if reason is None else new.value
                out["stopped_at"] = {"segment": i, "t": s.t_end, "regime": s.regime.value,
                                     "reason": f"the switching rule at the mpmath state gives "
                                               f"{got}, float64 {nxt.value}"}
                break
            dts.append(float(abs(t_ev - mpf(s.t_end))))
            t_at.append(s.t_end)
            t_mp, y_mp = t_ev, y
    out["n_followed"] = len(dts)
    out["event_dt_max"] = max(dts) if dts else None
    out["event_dt_median"] = float(np.median(dts)) if dts else None
    out["t_event_dt_max"] = t_at[int(np.argmax(dts))] if dts else None
    return out


def analytic_error(p: DiskParams, sol: Solution, sensitive: bool, conf: dict,
                   tight: dict | None) -> dict:
    """The error attributed to the exact solver, with its source and an upper bound.

    Rules: a scenario whose whole run the mpmath chain followed (and that is
    not sensitive) gets the chain's final-state difference, which is the error
    itself.  Otherwise the estimate is the larger of the brentq difference
    (final state, or per segment for a sensitive scenario) and the largest
    per-segment error of :func:`highprec_check`.  The estimate is floored at
    one ulp of ``max(L, |x_end|)``.

    Parameters
    ----------
    p : DiskParams
    sol : Solution
        The exact run.
    sensitive : bool
        Whether the scenario is judged segment by segment.
    conf : dict
        The confirmation record: ``brentq_final``, ``brentq_segmentwise``,
        ``highprec`` and ``highprec_chain``.
    tight : dict or None
        The result row of the tightest DOP853 run that was judged
        successfully (``None`` if there is none).

    Returns
    -------
    dict
        ``error_estimate`` [m], ``error_floored``, ``error_bound`` (the tight
        run's difference, ``None`` without one), ``error_source`` and
        ``check_run`` (the tight run's name).
    """
    if sensitive:
        est = conf["brentq_segmentwise"]["err_max"]
        bound = tight["segmentwise"]["err_max"] if tight else None
        source = "sensitive: newton vs brentq per segment"
    else:
        est = conf["brentq_final"]["state"]
        bound = tight["final"]["state"] if tight else None
        source = "newton vs brentq"
    hp = conf.get("highprec")
    if hp and hp.get("used"):
        est = max(est, hp["end_state_max"])
        source = ("highprec per segment" if sensitive
                  else "max(newton vs brentq, highprec per segment)")
    chain = conf.get("highprec_chain")
    if not sensitive and chain and chain.get("complete"):
        est = chain["final"]["state"]
        source = "highprec chain over the whole run"
    floor = EPS * max(p.L, abs(float(sol.y_end[0])))
    return {"error_estimate": max(est, floor), "error_floored": est < floor,
            "error_bound": bound, "error_source": source,
            "check_run": tight["name"] if tight else None}
