"""How the benchmark compares two runs: error measures, switch matching, segment-wise checks.

Error measure
-------------
The error of a state is ``max(|dx|, |dx_dot| / w)`` [m] with
``w = max(omega, sqrt(k/m_eff))`` (the faster of the forcing and the rolling
natural frequency), so velocity errors count at the scale of the motion.

Matching switches
-----------------
A *switch* is an interior breakpoint with its kind, e.g. ``roll>slip+``.  The
switches of a run are matched to the reference's by a time-constrained longest
common subsequence (:func:`match_switches`): a pair may match only if the kinds
are equal and the times differ by at most the tolerance (``T/4`` in the
benchmark, ``T`` the forcing period), and matches keep the time order.
Reference switches left unmatched are *missed*, run switches left unmatched are
*spurious*; the event-time error is taken over the matched pairs.  A plain
``difflib.SequenceMatcher`` on the kind strings is recorded too
(``seq_missed``/``seq_spurious``); it ignores times and on a periodic sequence
may align a run with the reference one period off.

Segment by segment (:func:`segmentwise_ode`), an ODE segment started from an
exact segment's start state whose exit lies more than the tolerance after the
exact one (or that reaches its horizon) missed the switch; one that exits more
than the tolerance earlier made a spurious switch; one that exits on time into
a different regime made a wrong switch.
"""

from __future__ import annotations

import bisect
import difflib
from typing import TYPE_CHECKING, Sequence, cast

import numpy as np
from numpy.typing import ArrayLike

from ..exact.solver import advance_segment
from ..model.params import DiskParams
from ..solution import EndReason, Solution
from .config import Config

if TYPE_CHECKING:
    from ..check.ode_segment import OdeSegmentDense

__all__ = ["velocity_scale", "state_error", "switch_list", "match_switches",
           "sequence_counts", "compare_switches", "rms_displacement", "segmentwise_ode",
           "segmentwise_analytic"]


def velocity_scale(p: DiskParams) -> float:
    """Frequency that turns a velocity error into a length, ``max(omega, sqrt(k/m_eff))``.

    Parameters
    ----------
    p : DiskParams

    Returns
    -------
    float
        [rad/s].
    """
    return max(p.omega, p.w_roll)


def state_error(p: DiskParams, ya: ArrayLike, yb: ArrayLike) -> dict:
    """Absolute differences of two states ``(x, x_dot, theta, theta_dot)``.

    Parameters
    ----------
    p : DiskParams
    ya, yb : sequence of 4 floats

    Returns
    -------
    dict
        ``x``, ``x_dot``, ``theta``, ``theta_dot`` (absolute differences) and
        ``state = max(|dx|, |dx_dot| / w)`` [m], ``w`` from :func:`velocity_scale`.
    """
    d = np.abs(np.asarray(ya, dtype=float) - np.asarray(yb, dtype=float))
    w = velocity_scale(p)
    return {"x": float(d[0]), "x_dot": float(d[1]), "theta": float(d[2]),
            "theta_dot": float(d[3]), "state": float(max(d[0], d[1] / w))}


def switch_list(sol: Solution) -> tuple[np.ndarray, list[str]]:
    """The interior switches of a solution.

    Parameters
    ----------
    sol : Solution

    Returns
    -------
    times : ndarray
        Switch times (``t_end`` of every segment but the last).
    kinds : list of str
        ``"<regime before>><regime after>"``, e.g. ``"roll>slip+"``.
    """
    segs = sol.segments
    times = np.array([s.t_end for s in segs[:-1]], dtype=float)
    kinds = [f"{a.regime.value}>{b.regime.value}" for a, b in zip(segs[:-1], segs[1:])]
    return times, kinds


def match_switches(t_ref: ArrayLike, k_ref: Sequence[str], t_run: ArrayLike, k_run: Sequence[str],
                   tol: float) -> list[tuple[int, int]]:
    """Time-constrained longest common subsequence of two switch lists.

    Parameters
    ----------
    t_ref, t_run : array_like
        Increasing switch times.
    k_ref, k_run : sequence of str
        Switch kinds.
    tol : float
        Largest time difference of a matched pair.

    Returns
    -------
    list of (int, int)
        Matched index pairs ``(i, j)``, increasing in both; the number of pairs
        is maximal among order-preserving matchings of equal kinds within
        ``tol`` (longest increasing subsequence over the candidate pairs,
        Hunt-Szymanski).
    """
    t_ref = np.asarray(t_ref, dtype=float)
    t_run = np.asarray(t_run, dtype=float)
    lo = np.searchsorted(t_run, t_ref - tol, side="left")
    hi = np.searchsorted(t_run, t_ref + tol, side="right")
    pairs: list[tuple[int, int]] = []
    for i in range(t_ref.size):
        cand = [j for j in range(int(lo[i]), int(hi[i])) if k_run[j] == k_ref[i]]
        # j descending within one i, so at most one j per i enters an increasing chain
        cand.sort(reverse=True)
        pairs.extend((i, j) for j in cand)
    # longest strictly increasing subsequence in j (patience sorting with back pointers)
    tails_j: list[int] = []
    tails_idx: list[int] = []
    prev = [-1] * len(pairs)
    for n, (_i, j) in enumerate(pairs):
        pos = bisect.bisect_left(tails_j, j)
        if pos > 0:
            prev[n] = tails_idx[pos - 1]
        if pos == len(tails_j):
            tails_j.append(j)
            tails_idx.append(n)
        else:
            tails_j[pos] = j
            tails_idx[pos] = n
    out = []
    n = tails_idx[-1] if tails_idx else -1
    while n >= 0:
        out.append(pairs[n])
        n = prev[n]
    out.reverse()
    return out


def sequence_counts(k_ref: Sequence[str], k_run: Sequence[str]) -> tuple[int, int]:
    """Missed and spurious switch counts from ``difflib.SequenceMatcher`` (times ignored).

    Parameters
    ----------
    k_ref, k_run : sequence of str
        Switch kinds of the reference and of the run.

    Returns
    -------
    (int, int)
        Reference kinds deleted or replaced, run kinds inserted or replaced.
    """
    sm = difflib.SequenceMatcher(None, k_ref, k_run, autojunk=False)
    missed = spurious = 0
    for tag, i1, i2, j1, j2 in sm.get_opcodes():
        if tag in ("delete", "replace"):
            missed += i2 - i1
        if tag in ("insert", "replace"):
            spurious += j2 - j1
    return missed, spurious


def compare_switches(ref: Solution, run: Solution, tol: float, agree_tol: float) -> dict:
    """Missed/spurious switches and event-time errors of ``run`` against ``ref``.

    Parameters
    ----------
    ref, run : Solution
        The reference and the run judged.
    tol : float
        Matching tolerance of :func:`match_switches` [s].
    agree_tol : float
        A leading switch counts as agreeing while it is matched within this [s].

    Returns
    -------
    dict
        ``n_ref``, ``n_run``, ``n_matched``, ``missed``, ``spurious``,
        ``dt_max``, ``dt_median`` (over matched pairs; ``None`` if none),
        ``seq_missed``, ``seq_spurious`` (difflib), ``n_agree`` (leading
        reference switches matched in order within ``agree_tol``) and
        ``t_diverge`` (time of the first reference switch that is not;
        ``None`` if all agree).
    """
    tr, kr = switch_list(ref)
    tu, ku = switch_list(run)
    pairs = match_switches(tr, kr, tu, ku, tol)
    dts = np.array([abs(tu[j] - tr[i]) for i, j in pairs], dtype=float)
    n_agree = 0
    for n, (i, j) in enumerate(pairs):
        if i != n or j != n or dts[n] > agree_tol:
            break
        n_agree += 1
    seq_m, seq_s = sequence_counts(kr, ku)
    return {
        "n_ref": int(tr.size), "n_run": int(tu.size), "n_matched": len(pairs),
        "missed": int(tr.size - len(pairs)), "spurious": int(tu.size - len(pairs)),
        **_dt_summary(dts),
        "seq_missed": seq_m, "seq_spurious": seq_s,
        "n_agree": n_agree,
        "t_diverge": float(tr[n_agree]) if n_agree < tr.size else None,
    }


def rms_displacement(sol: Solution, periods: float, window: float) -> float:
    """RMS of ``x - L`` over the last ``window`` of ``periods`` forcing periods.

    Parameters
    ----------
    sol : Solution
    periods : float
        Horizon of the run [forcing periods].
    window : float
        Length of the statistics window at the end of the run [forcing periods].

    Returns
    -------
    float
        [m], from :func:`rollslip_analytic.studies.metrics.steady_state_metrics`.
    """
    from ..studies.metrics import steady_state_metrics
    m = steady_state_metrics(sol, periods=(periods - window, periods))
    return m.rms_displacement


def _dt_summary(dts: ArrayLike) -> dict:
    """``dt_max`` and ``dt_median`` of event-time errors (``None`` for none)."""
    dts = np.asarray(dts, dtype=float)
    return {"dt_max": float(dts.max()) if dts.size else None,
            "dt_median": float(np.median(dts)) if dts.size else None}


def _summary(dts: ArrayLike, errs: Sequence[float]) -> dict:
    return {**_dt_summary(dts), "err_max": float(max(errs)), "err_median": float(np.median(errs))}


def segmentwise_ode(ref: Solution, cfg: Config, tol: float) -> dict:
    """Start the ODE solver from every reference segment's start state and compare exits.

    Parameters
    ----------
    ref : Solution
        The reference (exact) run.
    cfg : Config
        The ODE configuration, run through
        :func:`~rollslip_analytic.check.numeric.integrate_segment`.
    tol : float
        Matching tolerance for the exit time [s].

    Returns
    -------
    dict
        ``n_segments``, ``n_matched``, ``missed``, ``spurious``, ``wrong``
        (see the module docstring), ``dt_max``, ``dt_median`` (exit-time errors
        of the matched exits) and ``err_max``, ``err_median`` (:func:`state_error`
        of every segment's end, compared at the earlier of the two exits).
    """
    from ..check.numeric import integrate_segment
    p = ref.params
    T = p.period
    segs = ref.segments
    missed = spurious = wrong = 0
    dts, errs = [], []
    for i, s in enumerate(segs):
        last = i == len(segs) - 1
        t_max = ref.t_end if last else s.t_end + 0.5 * T
        o = integrate_segment(p, s.regime, s.t_start, s.y_start, t_max, **cfg.solver_options())
        tc = min(o.t_end, s.t_end)
        dense = cast("OdeSegmentDense", o.dense)    # what integrate_segment puts there
        errs.append(state_error(p, s(tc), dense(tc))["state"])
        if last:
            if o.end_reason is not EndReason.T_END:
                spurious += 1
            continue
        nxt = segs[i + 1].regime
        if o.end_reason is EndReason.T_END or o.t_end > s.t_end + tol:
            missed += 1
        elif o.t_end < s.t_end - tol:
            spurious += 1
        elif dense.next_regime is not nxt:
            wrong += 1
        else:
            dts.append(abs(o.t_end - s.t_end))
    return {"n_segments": len(segs), "n_matched": len(dts), "missed": missed,
            "spurious": spurious, "wrong": wrong, **_summary(dts, errs)}


def segmentwise_analytic(ref: Solution, tol: float) -> dict:
    """Recompute every reference segment with ``refine="brentq"`` and compare exits.

    Parameters
    ----------
    ref : Solution
        The exact run with the default (Newton/Halley) refinement.
    tol : float
        Exit times further apart than this [s] (or a different end reason)
        count as differing.

    Returns
    -------
    dict
        ``n_segments``, ``n_differ``, ``dt_max``, ``dt_median`` (exit-time
        differences of the agreeing segments), ``err_max``, ``err_median``
        (:func:`state_error` at the earlier exit).
    """
    p = ref.params
    segs = ref.segments
    dts, errs = [], []
    differ = 0
    for i, s in enumerate(segs):
        vc_start = 0.0 if (i > 0 and s.regime.is_slip) else None
        t_max = ref.t_end if i == len(segs) - 1 else s.t_end + 0.5 * p.period
        b = advance_segment(p, s.regime, s.t_start, s.y_start, t_max,
                            vc_start=vc_start, refine="brentq")
        tc = min(b.t_end, s.t_end)
        errs.append(state_error(p, s(tc), b(tc))["state"])
        if abs(b.t_end - s.t_end) > tol or b.end_reason is not s.end_reason:
            differ += 1
        else:
            dts.append(abs(b.t_end - s.t_end))
    return {"n_segments": len(segs), "n_differ": differ, **_summary(dts, errs)}
