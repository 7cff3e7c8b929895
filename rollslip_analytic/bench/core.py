"""Benchmark: the exact solver against scipy's ODE integrators.

``rollslip bench`` (or ``python benchmarks/bench_vs_ode.py``) runs the exact
piecewise solver (:func:`rollslip_analytic.solve`) and the library's
independent numerical solver (:func:`rollslip_analytic.numeric.solve_ode`,
one ``solve_ivp`` call per regime with terminal events) on the same scenarios,
and reports, side by side:

* wall time (best of several repeats) and CPU time, time per segment;
* the error of the final state against the reference;
* the error of every event (switch) time, max and median over matched events;
* missed and spurious switches (see *Matching switches* below);
* for the sensitive scenarios, per-segment errors and steady-state statistics;
* how the wall time scales with the horizon (10 to 10,000 periods).

Output: a table on stdout, ``bench_vs_ode.json`` and ``bench_vs_ode.md``
(markdown tables) in the output directory, and ``work_precision.png`` when
matplotlib is installed.

Reference
---------
The reference is the exact solver's own solution.  It is confirmed in the same
run by

(a) ``rollslip_analytic.highprec.confirm_segment`` when that module is
    importable: every segment is recomputed in mpmath from its own float64
    start state (event time, end state), which bounds the *local* error of
    every segment;
(b) the exact solver with ``refine="brentq"`` instead of the default
    Halley/Newton refinement: the same closed forms with independent root
    refinement; the difference of the two runs samples how rounding-level
    perturbations propagate to the final state;
(c) the tightest DOP853 run of the matrix, whose difference is an *upper
    bound* on the exact solver's error (it contains DOP853's own error).

The error attributed to the exact solver in the tables and the plot is the
larger of (a) (largest per-segment end-state error) and (b), floored at one
ulp of ``max(L, |x|)``; the bound (c) is reported next to it.  Without
``highprec`` it is (b) alone.

Two thesis cases are *sensitive*: ``omega = 0.815, mu_s = 0.01`` amplifies
perturbations several-fold per slip for the whole run, and ``omega = 0.83,
mu_s = 0.004`` does so (about 5x per slip cycle) during its roll-slip
transient, whose slip onsets near ``t = 520 s`` are nearly tangent to the
threshold.  In both, no two double-precision runs agree on the regime sequence
after some point (the second one's final state agrees again to about
``1e-7 m`` only because 1300 periods of damped rolling follow).  There each
ODE configuration is judged (1) *segment by segment*:
:func:`~rollslip_analytic.numeric.integrate_segment` is started from every
exact segment's start state and its exit event and state are compared with
the exact ones (the "error" is the largest per-segment end-state error); (2)
by the number of leading switches on which the full runs agree before they
diverge; and (3) by the RMS of ``x - L`` over the last 400 periods (the last
40 % of the horizon in the small run) against the exact run's.  The final-state
difference is recorded too, for information.  The mpmath chain (above) shows
where each of these runs stops being reproducible.
With ``segmentwise_all`` (the default of the full run) every scenario
is also judged segment by segment, which separates switches an ODE run misses
*locally* (event detection) from switches that differ because the run has
drifted onto a different trajectory.

Matching switches
-----------------
A *switch* is an interior breakpoint with its kind, e.g. ``roll>slip+``.  The
switches of a run are matched to the reference's by a time-constrained longest
common subsequence: a pair may match only if the kinds are equal and the times
differ by at most ``T/4`` (``T`` the forcing period), and matches keep the
time order (solved as a longest increasing subsequence, Hunt-Szymanski).
Reference switches left unmatched are *missed*, run switches left unmatched
are *spurious*; the event-time error is taken over the matched pairs.  (A plain
``difflib.SequenceMatcher`` on the kind strings is also recorded, as
``seq_missed``/``seq_spurious``; it ignores times and on a periodic sequence
may align a run with the reference one period off, so the time-constrained
counts are the ones reported.)  Segment by segment, an ODE segment whose exit
lies more than ``T/4`` after the exact one (or that reaches its horizon) missed
the switch; one that exits more than ``T/4`` earlier made a spurious switch;
one that exits on time into a different regime made a wrong switch.

Timing
------
Each configuration is run up to ``repeats`` times and the best wall time is
kept; a run is not repeated once the runs so far took more than ``budget``
seconds, except the DOP853 ``rtol = 1e-10`` configuration the issue compares
against, which always gets ``repeats`` runs.  The exact solver gets at least
five.  CPU time (``time.process_time``) is recorded too: on a shared machine it
is less disturbed by other processes.  The load average is recorded at the
start and the end.
"""

from __future__ import annotations

import argparse
import bisect
import dataclasses
import datetime
import difflib
import json
import math
import os
import platform
import sys
import time
from typing import Callable, Sequence

import numpy as np

from ..model.params import DiskParams
from ..solution import EndReason, Solution
from ..exact.solver import advance_segment, solve

__all__ = ["Scenario", "Config", "SCENARIOS", "full_configs", "small_configs",
           "run_benchmark", "match_switches", "switch_list", "add_bench_parser", "main"]

_EPS = float(np.finfo(float).eps)


# ====================================================================== configuration
@dataclasses.dataclass(frozen=True)
class Scenario:
    """One benchmark scenario.

    Attributes
    ----------
    name : str
        Short identifier (JSON key).
    label : str
        Human-readable description.
    overrides : dict
        Arguments of :meth:`DiskParams.thesis` (``omega``, ``mu_s`` and any
        field override).
    periods_full, periods_small : float
        Horizon in forcing periods for the full and the small run.
    thesis : bool
        One of the four thesis cases (the issue's speed/accuracy targets apply).
    sensitive : bool
        Final state not reproducible: judged segment by segment and by statistics.
    """

    name: str
    label: str
    overrides: dict
    periods_full: float
    periods_small: float
    thesis: bool = False
    sensitive: bool = False

    def params(self) -> DiskParams:
        """The :class:`DiskParams` of the scenario."""
        return DiskParams.thesis(**self.overrides)


SCENARIOS = (
    Scenario("thesis_w0.83_mu0.01", "thesis omega=0.83, mu_s=0.01 (pure rolling)",
             dict(omega=0.83, mu_s=0.01), 1400, 100, thesis=True),
    # sensitive too: its roll-slip transient amplifies perturbations about 5x per slip (the
    # slip onsets near t = 520 s are nearly tangent), so the regime sequence after that is
    # decided by rounding; the final state, after 1300 periods of damped rolling, is not
    Scenario("thesis_w0.83_mu0.004", "thesis omega=0.83, mu_s=0.004 (roll-slip transient, "
             "sensitive, then rolling)", dict(omega=0.83, mu_s=0.004), 1400, 100, thesis=True,
             sensitive=True),
    Scenario("thesis_w0.815_mu0.004", "thesis omega=0.815, mu_s=0.004 (periodic roll-slip)",
             dict(omega=0.815, mu_s=0.004), 1400, 100, thesis=True),
    Scenario("thesis_w0.815_mu0.01", "thesis omega=0.815, mu_s=0.01 (irregular roll-slip, "
             "sensitive)", dict(omega=0.815, mu_s=0.01), 1400, 100, thesis=True,
             sensitive=True),
    Scenario("overdamped_c3", "overdamped c=3 (both regimes), F=1, omega=0.815, mu_s=0.01",
             dict(omega=0.815, mu_s=0.01, c=3.0, F=1.0), 400, 50),
    Scenario("undamped_c0", "undamped c=0, omega=0.815, mu_s=0.004",
             dict(omega=0.815, mu_s=0.004, c=0.0), 400, 50),
    Scenario("strong_F0.15", "strong forcing F=0.15 (50x), omega=0.815, mu_s=0.01: "
             "slip reversals", dict(omega=0.815, mu_s=0.01, F=0.15), 400, 50),
)


@dataclasses.dataclass(frozen=True)
class Config:
    """One ODE competitor (arguments of :func:`~rollslip_analytic.numeric.solve_ode`).

    Attributes
    ----------
    family : str
        Curve of the work-precision plot: ``"RK45"``, ``"DOP853"``, ``"LSODA"``,
        ``"Radau"``, ``"RK45 default"`` or ``"naive"``.
    method : str
        ``solve_ivp`` method.
    rtol : float
    atol : float or None
        ``None``: :func:`~rollslip_analytic.numeric.default_atol`.
    detect_grazing : bool
        ``False`` is the naive loop (step-end sign changes only).
    """

    family: str
    method: str
    rtol: float
    atol: float | None = None
    detect_grazing: bool = True

    @property
    def name(self) -> str:
        tol = "default" if self.atol is not None else f"{self.rtol:.0e}"
        return ("naive " if not self.detect_grazing else "") + f"{self.method} {tol}"

    @property
    def is_headline(self) -> bool:
        """The configuration the issue's targets compare against (DOP853, rtol 1e-10)."""
        return self.method == "DOP853" and self.rtol == 1e-10 and self.detect_grazing \
            and self.atol is None

    def to_dict(self) -> dict:
        return {"name": self.name, "family": self.family, "method": self.method,
                "rtol": self.rtol, "atol": self.atol, "detect_grazing": self.detect_grazing}


_RK45_DEFAULT = Config("RK45 default", "RK45", 1e-3, 1e-6)
_HEADLINE = Config("DOP853", "DOP853", 1e-10)


def full_configs() -> list:
    """The issue's full matrix of ODE competitors.

    RK45 at scipy's default tolerances; RK45 and DOP853 at every decade of
    rtol from 1e-4 to 1e-12; LSODA at 1e-6 and 1e-9; Radau at 1e-6 and 1e-8;
    the naive loop with RK45 at default tolerances and DOP853 at 1e-6 and 1e-10.
    All with grazing detection except the naive ones.
    """
    rtols = [10.0 ** -e for e in range(4, 13)]
    cfgs = [_RK45_DEFAULT]
    cfgs += [Config("RK45", "RK45", r) for r in rtols]
    cfgs += [Config("DOP853", "DOP853", r) for r in rtols]
    cfgs += [Config("LSODA", "LSODA", r) for r in (1e-6, 1e-9)]
    cfgs += [Config("Radau", "Radau", r) for r in (1e-6, 1e-8)]
    cfgs += [Config("naive", "RK45", 1e-3, 1e-6, False),
             Config("naive", "DOP853", 1e-6, None, False),
             Config("naive", "DOP853", 1e-10, None, False)]
    return cfgs


def small_configs() -> list:
    """The subset used by the default (small) run."""
    cfgs = [_RK45_DEFAULT]
    cfgs += [Config("RK45", "RK45", r) for r in (1e-6, 1e-8)]
    cfgs += [Config("DOP853", "DOP853", r) for r in (1e-6, 1e-8, 1e-10, 1e-12)]
    cfgs += [Config("LSODA", "LSODA", 1e-6), Config("Radau", "Radau", 1e-6)]
    cfgs += [Config("naive", "RK45", 1e-3, 1e-6, False),
             Config("naive", "DOP853", 1e-10, None, False)]
    return cfgs


def _mini_configs() -> list:
    return [Config("DOP853", "DOP853", 1e-8), Config("DOP853", "DOP853", 1e-10),
            Config("naive", "DOP853", 1e-6, None, False)]


# ====================================================================== helpers
def _timed(fn: Callable, repeats: int, budget: float, force: bool = False):
    """Run ``fn`` up to ``repeats`` times; return ``(last result, walls, cpus)``.

    Stops early once the cumulative wall time exceeds ``budget`` (unless
    ``force``); always runs at least once.
    """
    walls, cpus = [], []
    out = None
    for _ in range(max(1, repeats)):
        c0 = time.process_time()
        w0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
        if not force and sum(walls) > budget:
            break
    return out, walls, cpus


def _loadavg():
    try:
        return list(os.getloadavg())
    except (OSError, AttributeError):
        return None


def _source_info():
    """Git commit and modified files of the package's checkout, or ``None`` if not in git."""
    import subprocess
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    try:
        commit = subprocess.run(["git", "-C", root, "rev-parse", "HEAD"], capture_output=True,
                                text=True, timeout=10, check=True).stdout.strip()
        status = subprocess.run(["git", "-C", root, "status", "--porcelain", "rollslip_analytic"],
                                capture_output=True, text=True, timeout=10,
                                check=True).stdout.splitlines()
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": commit, "modified": [ln.strip() for ln in status if ln.strip()]}


def _w_char(p: DiskParams) -> float:
    """Characteristic frequency ``max(omega, sqrt(k/m_eff))`` used to scale velocities."""
    return max(p.omega, p.w_roll)


def _state_error(p: DiskParams, ya, yb) -> dict:
    """Absolute differences of two states; ``state`` = ``max(|dx|, |dx_dot|/w)`` [m]."""
    d = np.abs(np.asarray(ya, dtype=float) - np.asarray(yb, dtype=float))
    w = _w_char(p)
    return {"x": float(d[0]), "x_dot": float(d[1]), "theta": float(d[2]),
            "theta_dot": float(d[3]), "state": float(max(d[0], d[1] / w))}


def switch_list(sol: Solution):
    """The interior switches of a solution.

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


def match_switches(t_ref, k_ref, t_run, k_run, tol: float):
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
        ``tol`` (longest increasing subsequence over the candidate pairs).
    """
    t_ref = np.asarray(t_ref, dtype=float)
    t_run = np.asarray(t_run, dtype=float)
    lo = np.searchsorted(t_run, t_ref - tol, side="left")
    hi = np.searchsorted(t_run, t_ref + tol, side="right")
    pairs = []
    for i in range(t_ref.size):
        cand = [j for j in range(int(lo[i]), int(hi[i])) if k_run[j] == k_ref[i]]
        # j descending within one i, so at most one j per i enters an increasing chain
        cand.sort(reverse=True)
        pairs.extend((i, j) for j in cand)
    # longest strictly increasing subsequence in j (patience sorting with back pointers)
    tails_j, tails_idx = [], []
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


def _sequence_counts(k_ref, k_run) -> tuple[int, int]:
    """Missed and spurious switch counts from ``difflib.SequenceMatcher`` (times ignored)."""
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
    seq_m, seq_s = _sequence_counts(kr, ku)
    return {
        "n_ref": int(tr.size), "n_run": int(tu.size), "n_matched": len(pairs),
        "missed": int(tr.size - len(pairs)), "spurious": int(tu.size - len(pairs)),
        "dt_max": float(dts.max()) if dts.size else None,
        "dt_median": float(np.median(dts)) if dts.size else None,
        "seq_missed": seq_m, "seq_spurious": seq_s,
        "n_agree": n_agree,
        "t_diverge": float(tr[n_agree]) if n_agree < tr.size else None,
    }


def _rms(sol: Solution, periods: float, window: float):
    from ..studies.analysis import steady_state_metrics
    m = steady_state_metrics(sol, periods=(periods - window, periods))
    return m.rms_displacement


def _segmentwise_ode(ref: Solution, cfg: Config, tol: float) -> dict:
    """Start the ODE solver from every reference segment's start state and compare exits."""
    from ..check.numeric import integrate_segment
    p = ref.params
    T = p.period
    segs = ref.segments
    missed = spurious = wrong = 0
    dts, errs = [], []
    for i, s in enumerate(segs):
        last = i == len(segs) - 1
        t_max = ref.t_end if last else s.t_end + 0.5 * T
        o = integrate_segment(p, s.regime, s.t_start, s.y_start, t_max, method=cfg.method,
                              rtol=cfg.rtol, atol=cfg.atol, detect_grazing=cfg.detect_grazing)
        tc = min(o.t_end, s.t_end)
        errs.append(_state_error(p, s(tc), o.dense(tc))["state"])
        if last:
            if o.end_reason is not EndReason.T_END:
                spurious += 1
            continue
        nxt = segs[i + 1].regime
        if o.end_reason is EndReason.T_END or o.t_end > s.t_end + tol:
            missed += 1
        elif o.t_end < s.t_end - tol:
            spurious += 1
        elif o.dense.next_regime is not nxt:
            wrong += 1
        else:
            dts.append(abs(o.t_end - s.t_end))
    dts = np.array(dts)
    return {"n_segments": len(segs), "n_matched": int(dts.size), "missed": missed,
            "spurious": spurious, "wrong": wrong,
            "dt_max": float(dts.max()) if dts.size else None,
            "dt_median": float(np.median(dts)) if dts.size else None,
            "err_max": float(max(errs)), "err_median": float(np.median(errs))}


def _segmentwise_analytic(ref: Solution, tol: float) -> dict:
    """``refine="brentq"`` from every (newton) reference segment's start: exit agreement."""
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
        errs.append(_state_error(p, s(tc), b(tc))["state"])
        if abs(b.t_end - s.t_end) > tol or b.end_reason is not s.end_reason:
            differ += 1
        else:
            dts.append(abs(b.t_end - s.t_end))
    dts = np.array(dts)
    return {"n_segments": len(segs), "n_differ": differ,
            "dt_max": float(dts.max()) if dts.size else None,
            "dt_median": float(np.median(dts)) if dts.size else None,
            "err_max": float(max(errs)), "err_median": float(np.median(errs))}


# ---------------------------------------------------------------------- high precision
def _highprec_check(params: DiskParams, sol: Solution, max_segments: int = 5000):
    """Confirm the exact solver's segments with ``rollslip_analytic.highprec``.

    Every segment (evenly sampled if there are more than ``max_segments``) is
    recomputed in mpmath from its own float64 start state by
    ``highprec.confirm_segment``: event time, event residual and end state.

    Returns
    -------
    dict or None
        ``None`` when the module is not importable.  Otherwise ``used`` (the
        check ran), ``n_checked``, ``n_ill_conditioned`` (events for which the
        mpmath root did not converge: near-grazing double roots),
        ``event_dt_max`` [s] (absolute event-time error over the converged
        events), ``event_rel_max`` (relative to ``max(|t|, T_c)``),
        ``event_residual_max``, ``end_state_max`` (absolute, in the metric
        ``max(|dx|, |dx_dot|/w)`` [m]), ``end_theta_max`` [rad], ``worst`` (index
        of the segment with the largest end-state error) and ``n_failed``.
    """
    try:
        from ..check.highprec import confirm_segment, time_scale
    except Exception:   # missing, or broken while being written
        return None
    segs = sol.segments
    idx = range(len(segs)) if len(segs) <= max_segments else \
        sorted(set(np.linspace(0, len(segs) - 1, max_segments).astype(int).tolist()))
    w = _w_char(params)
    Tc = time_scale(params)
    dt_max = rel_max = res_max = st_max = th_max = 0.0
    n_ill = n_failed = 0
    worst = None
    first_error = None
    for i in idx:
        s = segs[i]
        try:
            r = confirm_segment(params, s)
        except Exception as exc:   # an interface change while it is being written
            n_failed += 1
            first_error = first_error or f"{type(exc).__name__}: {exc}"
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


def _highprec_chain(params: DiskParams, sol: Solution, dps: int = 40):
    """Follow the exact solver's whole run in mpmath, event by event.

    Starting from the run's initial state, every segment is recomputed by
    ``highprec.HPSegment`` from the *mpmath* end state of the previous one, its
    exit time is found by ``highprec.hp_event_time`` (Newton from the float64
    event time, which must converge within ``1e-6 T_c`` of it) and the
    switching rule is re-evaluated in mpmath.  The regime sequence is the
    float64 run's; the chain stops where the mpmath trajectory no longer
    produces the float64 run's next event nearby (an ill-conditioned,
    near-tangent crossing that rounding decides) or would switch differently.

    Returns
    -------
    dict or None
        ``None`` without ``highprec``.  Otherwise ``complete`` (the chain reached
        ``t_end``), ``n_followed`` (switches reproduced), ``n_switches``,
        ``event_dt_max`` / ``event_dt_median`` [s] (float64 against mpmath event
        times along the chain), ``t_event_dt_max``, ``final`` (state errors of
        the float64 final state against the chain's, when complete) and, when
        the chain stopped, ``stopped_at`` (segment index, time, reason, exit
        function at the float64 time and its nearby extremum, relative to the
        size of its terms).
    """
    try:
        import mpmath
        from ..check.highprec import HPSegment, hp_event_time
    except Exception:
        return None
    from ..model.regimes import Regime
    mpf = mpmath.mpf
    p = params
    segs = sol.segments
    t_mp = mpf(sol.t0)
    y_mp = [mpf(v) for v in segs[0].y_start]
    R = mpf(p.R)
    dts, t_at = [], []
    out = {"n_switches": len(segs) - 1, "complete": False}
    with mpmath.workdps(dps + 10):
        m, I, g = mpf(p.m), mpf(p.I), mpf(p.g)
        omg = I / (I + m * R * R)
        lim = mpf(p.mu_s) * m * g
        for i, s in enumerate(segs):
            try:
                hp = HPSegment(p, s.regime, t_mp, y_mp, dps)
                if i == len(segs) - 1:
                    y_end = [float(v) for v in hp.state(sol.t_end)]
                    out["complete"] = True
                    out["final"] = _state_error(p, sol.y_end, y_end)
                    break
                nxt = segs[i + 1].regime
                d = nxt.sign if s.regime is Regime.ROLL else 0
                ev = hp_event_time(p, hp, t_guess=s.t_end, direction=d, dps=dps)
            except Exception as exc:   # an interface change while highprec is written
                out["stopped_at"] = {"segment": i, "t": s.t_end,
                                     "reason": f"{type(exc).__name__}: {exc}"}
                break
            if not ev.converged:
                out["stopped_at"] = {
                    "segment": i, "t": s.t_end, "regime": s.regime.value,
                    "reason": "no mpmath crossing within 1e-6 T_c of the float64 event",
                    "f_at_guess_rel": float(ev.f_at_guess / ev.scale),
                    "f_extremum_rel": (None if ev.f_extremum is None
                                       else float(ev.f_extremum / ev.scale))}
                break
            y = list(hp.state(ev.t))
            if s.regime is not Regime.ROLL:
                y[3] = y[1] / R        # every switch at vc = 0, as the float64 solver does
                Pr = omg * (mpf(p.F) * mpmath.sin(mpf(p.omega) * ev.t) - mpf(p.c) * y[1]
                            - mpf(p.k) * (y[0] - mpf(p.L)))
                new = Regime.ROLL if abs(Pr) < lim else Regime.slip(-s.regime.sign)
                if new is not nxt:
                    out["stopped_at"] = {"segment": i, "t": s.t_end, "regime": s.regime.value,
                                         "reason": f"mpmath switching rule gives {new.value}, "
                                                   f"float64 {nxt.value}"}
                    break
            dts.append(float(abs(ev.t - mpf(s.t_end))))
            t_at.append(s.t_end)
            t_mp, y_mp = ev.t, y
    out["n_followed"] = len(dts)
    out["event_dt_max"] = max(dts) if dts else None
    out["event_dt_median"] = float(np.median(dts)) if dts else None
    out["t_event_dt_max"] = t_at[int(np.argmax(dts))] if dts else None
    return out


# ====================================================================== the run
def _judge(row, sc, cfg, ref, sol, conf, periods, rms_window, tol, agree_tol,
           segmentwise_all) -> None:
    """Fill ``row`` with the accuracy measures of ``sol`` against the reference ``ref``."""
    p = ref.params
    row["switches"] = compare_switches(ref, sol, tol, agree_tol)
    row["final"] = _state_error(p, ref.y_end, sol.y_end)   # informative only if sensitive
    if sc.sensitive:
        row["rms"] = _rms(sol, periods, rms_window)
        row["rms_rel_diff"] = abs(row["rms"] - conf["rms_ref"]) / conf["rms_ref"]
    local = sc.sensitive or segmentwise_all
    if local:
        row["segmentwise"] = _segmentwise_ode(ref, cfg, tol)
    row["error"] = (row["segmentwise"]["err_max"] if sc.sensitive
                    else row["final"]["state"])
    sw = row["switches"]
    row["missed_run"], row["spurious_run"] = sw["missed"], sw["spurious"]
    if local:
        sg = row["segmentwise"]
        row["missed_local"] = sg["missed"] + sg["wrong"]
        row["spurious_local"] = sg["spurious"] + sg["wrong"]
        row["missed"], row["spurious"] = row["missed_local"], row["spurious_local"]
    else:
        row["missed_local"] = row["spurious_local"] = None
        row["missed"], row["spurious"] = row["missed_run"], row["spurious_run"]


def _run_scenario(sc: Scenario, periods: float, configs: Sequence[Config], repeats: int,
                  budget: float, rms_window: float, segmentwise_all: bool, log) -> dict:
    p = sc.params()
    T = p.period
    t_end = periods * T
    tol = 0.25 * T
    agree_tol = 1e-4 * T
    load0 = _loadavg()
    log(f"\n== {sc.name}: {sc.label}; {periods:g} periods (t_end = {t_end:.6g} s)")

    ref, walls, cpus = _timed(lambda: solve(p, t_end), max(5, repeats), budget, force=True)
    wall_b = min(walls)
    ana = {"wall_best": wall_b, "walls": walls, "cpu_best": min(cpus),
           "n_repeats": len(walls), "n_segments": ref.n_segments,
           "us_per_segment": 1e6 * wall_b / ref.n_segments,
           "regime_counts": ref.regime_counts(),
           "end_reasons": {r.value: sum(1 for s in ref.segments if s.end_reason is r)
                           for r in EndReason},
           "y_end": list(map(float, ref.y_end))}
    log(f"   analytic: {ref.n_segments} segments, best {1e3 * wall_b:.2f} ms "
        f"({ana['us_per_segment']:.1f} us/segment)")

    w0 = time.perf_counter()
    ref_b = solve(p, t_end, refine="brentq")
    conf = {"brentq_wall": time.perf_counter() - w0, "brentq_n_segments": ref_b.n_segments,
            "brentq_final": _state_error(p, ref.y_end, ref_b.y_end),
            "brentq_switches": compare_switches(ref, ref_b, tol, agree_tol)}
    conf["brentq_segmentwise"] = _segmentwise_analytic(ref, tol)
    if sc.sensitive:
        conf["rms_window_periods"] = rms_window
        conf["rms_ref"] = _rms(ref, periods, rms_window)
        conf["rms_brentq"] = _rms(ref_b, periods, rms_window)
    hp = _highprec_check(p, ref)
    conf["highprec"] = hp
    chain = _highprec_chain(p, ref)
    conf["highprec_chain"] = chain
    floor = _EPS * max(p.L, abs(ref.y_end[0]))

    runs = []
    for cfg in configs:
        def job(cfg=cfg):
            from ..check.numeric import solve_ode
            return solve_ode(p, t_end, method=cfg.method, rtol=cfg.rtol, atol=cfg.atol,
                             detect_grazing=cfg.detect_grazing)
        row = cfg.to_dict()
        try:
            sol, walls, cpus = _timed(job, repeats, budget, force=cfg.is_headline)
        except Exception as exc:   # report a failing competitor, keep going
            row.update(failed=f"{type(exc).__name__}: {exc}")
            runs.append(row)
            log(f"   {cfg.name:22s} FAILED: {row['failed']}")
            continue
        wb = min(walls)
        row.update(wall_best=wb, walls=walls, cpu_best=min(cpus), n_repeats=len(walls),
                   n_segments=sol.n_segments, us_per_segment=1e6 * wb / sol.n_segments,
                   n_steps=sol.stats["n_steps"], nfev=sol.stats["nfev"],
                   n_hidden_crossings=sol.stats["n_hidden_crossings"],
                   time_ratio=wb / wall_b, cpu_ratio=min(cpus) / ana["cpu_best"])
        try:
            _judge(row, sc, cfg, ref, sol, conf, periods, rms_window, tol, agree_tol,
                   segmentwise_all)
        except Exception as exc:   # a comparison that fails must not end a long run
            row.update(failed=f"comparison failed: {type(exc).__name__}: {exc}")
            runs.append(row)
            log(f"   {cfg.name:22s} {row['failed']}")
            continue
        runs.append(row)
        sw = row["switches"]
        local = row["missed_local"] is not None
        log(f"   {cfg.name:22s} {wb:8.3f} s  x{row['time_ratio']:9.1f}  err {row['error']:.2e}"
            f"  missed/spurious: " + (f"local {row['missed_local']}/{row['spurious_local']}, "
                                      if local else "")
            + f"full run {sw['missed']}/{sw['spurious']} "
            f"(difflib {sw['seq_missed']}/{sw['seq_spurious']})")
        del sol

    # the analytic solver's own error, its bound and its switch check
    tight = [r for r in runs if "failed" not in r and r["method"] == "DOP853"
             and r["detect_grazing"]]
    tight = min(tight, key=lambda r: r["rtol"]) if tight else None
    if sc.sensitive:
        est = conf["brentq_segmentwise"]["err_max"]
        bound = tight["segmentwise"]["err_max"] if tight else None
    else:
        est = conf["brentq_final"]["state"]
        bound = tight["final"]["state"] if tight else None
    source = "sensitive: newton vs brentq per segment" if sc.sensitive else "newton vs brentq"
    if hp and hp.get("used"):
        est = max(est, hp["end_state_max"])
        source = ("highprec per segment" if sc.sensitive
                  else "max(newton vs brentq, highprec per segment)")
    if not sc.sensitive and chain and chain.get("complete"):
        # the whole run followed in mpmath: its difference is the error itself
        est = chain["final"]["state"]
        source = "highprec chain over the whole run"
    ana["error_estimate"] = max(est, floor)
    ana["error_floored"] = est < floor
    ana["error_bound"] = bound
    ana["error_source"] = source
    ana["check_run"] = tight["name"] if tight else None
    if tight:
        # the check run's spurious switches are switches the analytic solver missed
        ana["missed_vs_check"] = tight["spurious"]
        ana["spurious_vs_check"] = tight["missed"]
        ana["missed_vs_check_run"] = tight["spurious_run"]
        ana["spurious_vs_check_run"] = tight["missed_run"]
    # segments whose exit the analytic solver and its brentq variant disagree on
    ana["differ_vs_brentq_local"] = conf["brentq_segmentwise"]["n_differ"]
    ana["differ_vs_brentq_run"] = (conf["brentq_switches"]["missed"]
                                   + conf["brentq_switches"]["spurious"])
    head = next((r for r in runs if r.get("wall_best") is not None
                 and Config(r["family"], r["method"], r["rtol"], r["atol"],
                            r["detect_grazing"]).is_headline), None)
    summary = None
    if head is not None:
        summary = {"speedup": head["time_ratio"], "cpu_speedup": head["cpu_ratio"],
                   "ode_us_per_segment": head["us_per_segment"],
                   "analytic_us_per_segment": ana["us_per_segment"],
                   "ode_error": head["error"], "analytic_error": ana["error_estimate"],
                   "accuracy_ratio": head["error"] / ana["error_estimate"],
                   "accuracy_ratio_lower_bound": (head["error"] / bound if bound else None),
                   "analytic_missed": ana.get("missed_vs_check"),
                   "ode_missed": head["missed"], "ode_spurious": head["spurious"],
                   "rolling_time_fraction": sum(s.duration for s in ref.segments
                                                if not s.regime.is_slip) / (t_end)}
    return {"name": sc.name, "label": sc.label, "params": p.to_dict(), "periods": periods,
            "t_end": t_end, "period": T, "thesis": sc.thesis, "sensitive": sc.sensitive,
            "match_tol": tol, "agree_tol": agree_tol, "load_start": load0,
            "load_end": _loadavg(), "analytic": ana, "confirmation": conf, "runs": runs,
            "summary": summary}


def _run_scaling(sc: Scenario, horizons: Sequence[float], cfg: Config, repeats: int,
                 budget: float, log) -> dict:
    from ..check.numeric import solve_ode
    p = sc.params()
    rows = []
    log(f"\n== scaling on {sc.name} ({cfg.name} vs analytic)")
    for h in horizons:
        t_end = h * p.period
        sol, wa, _ = _timed(lambda: solve(p, t_end), max(5, repeats), budget)
        n = sol.n_segments
        _, wo, _ = _timed(lambda: solve_ode(p, t_end, method=cfg.method, rtol=cfg.rtol,
                                            atol=cfg.atol, detect_grazing=cfg.detect_grazing),
                          repeats, budget)
        rows.append({"periods": h, "n_segments": n, "analytic_wall": min(wa),
                     "ode_wall": min(wo), "ratio": min(wo) / min(wa)})
        log(f"   {h:8g} periods {n:6d} segments  analytic {1e3 * min(wa):9.2f} ms  "
            f"ODE {min(wo):8.3f} s")

    def slope(key, lo=0.0):
        sel = [r for r in rows if r["periods"] >= lo]
        if len(sel) < 2:
            return None
        x = np.log([r["periods"] for r in sel])
        y = np.log([r[key] for r in sel])
        return float(np.polyfit(x, y, 1)[0])

    return {"scenario": sc.name, "ode_config": cfg.name, "rows": rows,
            "slope_analytic": slope("analytic_wall"), "slope_ode": slope("ode_wall"),
            "slope_analytic_ge100": slope("analytic_wall", 100.0),
            "slope_ode_ge100": slope("ode_wall", 100.0)}


def run_benchmark(full: bool = False, repeats: int = 3, out_dir: str = "benchmarks/out",
                  plot: bool = True, budget: float | None = None, scenarios=None,
                  configs=None, scaling: bool = True, segmentwise_all: bool | None = None,
                  verbose: bool = True, _mini: bool = False) -> dict:
    """Run the benchmark and write its outputs.

    Parameters
    ----------
    full : bool
        The issue's full matrix (1400 periods for the thesis cases, 400 for the
        others, every competitor, scaling to 10,000 periods).  Default: a small
        run (100/50 periods, a subset of competitors, scaling to 300 periods).
    repeats : int
        Runs per configuration (best wall time kept; see the module docstring).
    out_dir : str or None
        Where ``bench_vs_ode.json``, ``bench_vs_ode.md`` and
        ``work_precision.png`` go (created if needed); ``None`` writes nothing.
    plot : bool
        Write the PNG (when matplotlib is importable).
    budget : float or None
        Seconds after which a configuration is not repeated (default 30 for
        the full run, 10 otherwise).
    scenarios : sequence of str or None
        Scenario names to run (default all of :data:`SCENARIOS`).
    configs : sequence of Config or None
        Competitors (default :func:`full_configs` or :func:`small_configs`).
    scaling : bool
        Run the scaling study.
    segmentwise_all : bool or None
        Judge every scenario segment by segment (the sensitive ones always are);
        this roughly doubles the ODE work.  Default: ``full``.
    verbose : bool
        Print progress and the tables.

    Returns
    -------
    dict
        ``meta``, ``scenarios`` (one dict per scenario: ``analytic``,
        ``confirmation``, ``runs``, ``summary``), ``scaling`` and ``files``;
        the same structure is written as JSON.
    """
    log = print if verbose else (lambda *a, **k: None)
    if budget is None:
        budget = 30.0 if full else 10.0
    repeats = max(1, int(repeats))
    if segmentwise_all is None:
        segmentwise_all = bool(full)
    if _mini:
        cfgs = list(configs) if configs is not None else _mini_configs()
        periods_of = {s.name: (45 if s.sensitive else 20 if s.thesis else 4) for s in SCENARIOS}
        horizons = [5, 20]
        rms_frac = 0.5
    else:
        cfgs = list(configs) if configs is not None else (full_configs() if full
                                                          else small_configs())
        periods_of = {s.name: (s.periods_full if full else s.periods_small) for s in SCENARIOS}
        horizons = [10, 30, 100, 300, 1000, 3000, 10000] if full else [10, 30, 100, 300]
        rms_frac = None
    chosen = [s for s in SCENARIOS if scenarios is None or s.name in scenarios]
    if scenarios is not None and len(chosen) != len(set(scenarios)):
        known = [s.name for s in SCENARIOS]
        raise ValueError(f"unknown scenario in {list(scenarios)!r}; known: {known}")

    import scipy
    meta = {"date": datetime.datetime.now().isoformat(timespec="seconds"),
            "full": bool(full), "mini": bool(_mini), "repeats": repeats, "budget_s": budget,
            "python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "platform": platform.platform(),
            "machine": platform.machine(), "cpu_count": os.cpu_count(),
            "load_start": _loadavg(), "source": _source_info()}
    try:
        from .._version import __version__
        meta["rollslip_analytic"] = __version__
    except ImportError:
        pass
    wall0 = time.perf_counter()
    # warm-up (imports, caches) so that the first timed configuration is not penalised
    from ..check.numeric import solve_ode
    pw = SCENARIOS[2].params()
    solve(pw, 20 * pw.period)
    solve_ode(pw, 2 * pw.period, method="DOP853", rtol=1e-8)
    results = []
    for sc in chosen:
        periods = periods_of[sc.name]
        window = (rms_frac * periods if rms_frac else
                  (400.0 if periods >= 1000 else 0.4 * periods))
        results.append(_run_scenario(sc, periods, cfgs, repeats, budget, window,
                                     segmentwise_all, log))
        if out_dir is not None:   # checkpoint: a long run that dies keeps what it measured
            os.makedirs(out_dir, exist_ok=True)
            with open(os.path.join(out_dir, "bench_vs_ode.partial.json"), "w") as fh:
                json.dump({"meta": meta, "scenarios": results, "partial": True}, fh,
                          indent=1, default=_json_default)
    scal = None
    if scaling:
        sc = next(s for s in SCENARIOS if s.name == "thesis_w0.815_mu0.004")
        scal = _run_scaling(sc, horizons, _HEADLINE if not _mini else cfgs[0], repeats,
                            budget, log)
    meta["load_end"] = _loadavg()
    meta["total_wall_s"] = time.perf_counter() - wall0
    hp = [r["confirmation"]["highprec"] for r in results]
    if any(h and h.get("used") for h in hp):
        meta["reference"] = (
            "the analytic solution; every segment re-computed in mpmath from its own start "
            "state by rollslip_analytic.highprec.confirm_segment (event time, end state), and "
            "cross-checked by the analytic solver with refine='brentq' and by the tightest "
            "DOP853 run")
    else:
        meta["reference"] = (
            "the analytic solution; rollslip_analytic.highprec not available, so confirmed by "
            "the analytic solver with refine='brentq' (error estimate) and by the tightest "
            "DOP853 run (upper bound)")
    out = {"meta": meta, "scenarios": results, "scaling": scal, "files": {}}

    text = format_tables(out)
    md = format_markdown(out)
    log("\n" + text)
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
        jpath = os.path.join(out_dir, "bench_vs_ode.json")
        mpath = os.path.join(out_dir, "bench_vs_ode.md")
        out["files"]["json"] = jpath
        out["files"]["markdown"] = mpath
        if plot:
            png = os.path.join(out_dir, "work_precision.png")
            if plot_work_precision(out, png):
                out["files"]["png"] = png
                log(f"work-precision plot: {png}")
            else:
                log("matplotlib not installed: no plot")
        with open(mpath, "w") as fh:
            fh.write(md)
        with open(jpath, "w") as fh:
            json.dump(out, fh, indent=1, default=_json_default)
        partial = os.path.join(out_dir, "bench_vs_ode.partial.json")
        if os.path.exists(partial):
            os.remove(partial)
        log(f"JSON: {jpath}\nmarkdown: {mpath}")
    return out


def _json_default(o):
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


# ====================================================================== reports
def _f(v, fmt="{:.1e}", none="-"):
    return none if v is None else fmt.format(v)


def _rows(out) -> list:
    """One list of cells per (scenario, solver) for the tables (columns :data:`_HEAD`)."""
    table = []
    for sc in out["scenarios"]:
        a = sc["analytic"]
        conf = sc["confirmation"]
        sens = sc["sensitive"]
        ev = conf["brentq_segmentwise"] if sens else conf["brentq_switches"]
        rms = (_f(abs(conf["rms_brentq"] - conf["rms_ref"]) / conf["rms_ref"]) if sens else "")
        table.append([sc["name"], "analytic", _f(a["wall_best"], "{:.4f}"),
                      _f(a["us_per_segment"], "{:.1f}"), "1", str(a["n_segments"]), "",
                      _f(a["error_estimate"]) + ("*" if a["error_floored"] else ""),
                      _f(ev["dt_max"]), _f(ev["dt_median"]),
                      _f(conf["highprec"]["event_dt_max"] if conf.get("highprec")
                         and conf["highprec"].get("used")
                         else conf["brentq_segmentwise"]["dt_max"]),
                      _f(a.get("missed_vs_check"), "{}"), _f(a.get("spurious_vs_check"), "{}"),
                      f"{_f(a.get('missed_vs_check_run'), '{}')}/"
                      f"{_f(a.get('spurious_vs_check_run'), '{}')}", rms])
        for r in sc["runs"]:
            if "failed" in r:
                table.append([sc["name"], r["name"], "failed"] + [""] * (len(_HEAD) - 3))
                continue
            d = r["segmentwise"] if sens else r["switches"]
            table.append([sc["name"], r["name"], _f(r["wall_best"], "{:.3f}"),
                          _f(r["us_per_segment"], "{:.0f}"), _f(r["time_ratio"], "{:.0f}"),
                          str(r["n_segments"]), str(r["n_hidden_crossings"]) if
                          r["detect_grazing"] else "-", _f(r["error"]), _f(d["dt_max"]),
                          _f(d["dt_median"]),
                          _f(r["segmentwise"]["dt_max"]) if "segmentwise" in r else "",
                          str(r["missed"]), str(r["spurious"]),
                          f"{r['missed_run']}/{r['spurious_run']}",
                          _f(r.get("rms_rel_diff")) if sens else ""])
    return table


#: Columns of the per-solver table.
_HEAD = ["scenario", "solver", "wall [s]", "us/seg", "t/t_ana", "segs", "hidden", "error",
         "ev dt max", "ev dt med", "loc dt max", "missed", "spur", "run m/s", "RMS rel"]

_NOTES = (
    "wall: best of the repeats; us/seg: wall / segments of that run; t/t_ana: wall / analytic "
    "wall; hidden: crossings found by the grazing scan inside steps (that a step-end check "
    "misses).\n"
    "error: final-state error max(|dx|, |dx_dot|/w) [m] against the analytic reference; for the "
    "sensitive cases the largest per-segment error (each segment started from the analytic "
    "state); analytic row: its estimated error (see the JSON: newton vs brentq, highprec), "
    "* = floored at 1 ulp.\n"
    "ev dt: event-time error [s] over matched switches (full run; sensitive cases: per segment); "
    "analytic row: newton vs brentq.  loc dt max: largest event-time error per segment (each "
    "segment started from the analytic state); analytic row: against highprec.\n"
    "missed/spur: switches missed / spurious, per segment where judged so (every scenario in "
    "--full, the sensitive ones always), else over the full run; run m/s: the same over the full "
    "run (time-constrained alignment, tolerance T/4), which also counts switches shifted by "
    "divergence; analytic row: against the tightest DOP853 run.  RMS rel: relative difference "
    "of RMS(x - L) over the statistics window.")


def format_tables(out) -> str:
    """Plain-text tables: per scenario and solver, the headline summary, missed switches, scaling."""
    lines = [f"reference: {out['meta']['reference']}",
             f"load average start {out['meta']['load_start']}, end {out['meta']['load_end']}; "
             f"{out['meta']['cpu_count']} cores; total {out['meta'].get('total_wall_s', 0):.0f} s",
             _NOTES, ""]
    rows = _rows(out)
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(_HEAD)]
    fmt = "  ".join("{:<%d}" % w if i < 2 else "{:>%d}" % w for i, w in enumerate(widths))
    lines.append(fmt.format(*_HEAD))
    prev = None
    for r in rows:
        if prev is not None and r[0] != prev:
            lines.append("")
        lines.append(fmt.format(*r))
        prev = r[0]
    lines += ["", _summary_text(out), "", _confirmation_text(out), "", _missed_text(out)]
    if out.get("scaling"):
        lines += ["", _scaling_text(out["scaling"])]
    return "\n".join(lines)


def _confirmation_lines(out):
    head = ["scenario", "hp segs", "hp ill-cond", "hp loc dt max", "hp loc err max",
            "chain followed", "chain final err", "chain stop t", "chain dt max",
            "newton-brentq", "tight DOP853 diff", "analytic error"]
    rows = []
    for sc in out["scenarios"]:
        c = sc["confirmation"]
        hp = c.get("highprec") or {}
        ch = c.get("highprec_chain") or {}
        a = sc["analytic"]
        used = hp.get("used")
        rows.append([
            sc["name"], str(hp.get("n_checked", "-")) if used else "-",
            str(hp.get("n_ill_conditioned", "-")) if used else "-",
            _f(hp.get("event_dt_max")) if used else "-",
            _f(hp.get("end_state_max")) if used else "-",
            f"{ch['n_followed']}/{ch['n_switches']}" if ch else "-",
            _f(ch["final"]["state"]) if ch.get("complete") else "-",
            _f((ch.get("stopped_at") or {}).get("t"), "{:.1f}"),
            _f(ch.get("event_dt_max")) if ch else "-",
            _f(c["brentq_final"]["state"]),
            _f(a.get("error_bound")), _f(a["error_estimate"]) + ("*" if a["error_floored"]
                                                                  else "")])
    return head, rows


def _confirmation_text(out) -> str:
    head, rows = _confirmation_lines(out)
    w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    fmt = "  ".join(("{:<%d}" if i == 0 else "{:>%d}") % x for i, x in enumerate(w))
    return "\n".join(["reference confirmation (hp: highprec.confirm_segment on every segment, "
                      "local; chain: the whole run followed in mpmath; errors [m], times [s]):",
                      fmt.format(*head)] + [fmt.format(*r) for r in rows])


def _summary_lines(out):
    rows = []
    for sc in out["scenarios"]:
        s = sc["summary"]
        if not sc["thesis"] or s is None:
            continue
        rows.append([sc["name"], f"{s['speedup']:.0f}", f"{s['cpu_speedup']:.0f}",
                     f"{s['analytic_us_per_segment']:.1f}", f"{s['ode_us_per_segment']:.0f}",
                     f"{s['rolling_time_fraction']:.2f}", f"{s['accuracy_ratio']:.1e}",
                     _f(s["accuracy_ratio_lower_bound"]), str(s["analytic_missed"]),
                     f"{s['ode_missed']}/{s['ode_spurious']}"])
    head = ["thesis scenario", "speedup", "cpu speedup", "ana us/seg", "ode us/seg",
            "roll frac", "acc ratio", "acc ratio >=", "ana missed", "ode miss/spur"]
    return head, rows


def _summary_text(out) -> str:
    head, rows = _summary_lines(out)
    if not rows:
        return ""
    w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    fmt = "  ".join("{:>%d}" % x for x in w)
    return "\n".join(["analytic vs DOP853 rtol=1e-10 (with grazing detection):",
                      fmt.format(*head)] + [fmt.format(*r) for r in rows])


def _missed_matrix(out):
    names = []
    for sc in out["scenarios"]:
        for r in sc["runs"]:
            if r["name"] not in names:
                names.append(r["name"])
    head = ["configuration"] + [sc["name"] for sc in out["scenarios"]]
    rows = []
    for n in names:
        row = [n]
        for sc in out["scenarios"]:
            r = next((r for r in sc["runs"] if r["name"] == n), None)
            if r is None or "failed" in r:
                row.append("-")
            elif r["missed_local"] is not None:
                row.append(f"{r['missed']}/{r['spurious']} ({r['missed_run']}/{r['spurious_run']})")
            else:
                row.append(f"{r['missed_run']}/{r['spurious_run']} run")
        rows.append(row)
    return head, rows


def _missed_text(out) -> str:
    head, rows = _missed_matrix(out)
    w = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(head)]
    fmt = "  ".join(("{:<%d}" if i == 0 else "{:>%d}") % x for i, x in enumerate(w))
    return "\n".join(["missed/spurious switches per ODE configuration: per segment (full run in "
                      "parentheses; 'run': full run only):", fmt.format(*head)]
                     + [fmt.format(*r) for r in rows])


def _scaling_text(s) -> str:
    lines = [f"scaling on {s['scenario']} (analytic vs {s['ode_config']}):",
             f"{'periods':>8} {'segments':>8} {'analytic [s]':>12} {'ODE [s]':>9} {'ratio':>7}"]
    for r in s["rows"]:
        lines.append(f"{r['periods']:8g} {r['n_segments']:8d} {r['analytic_wall']:12.5f} "
                     f"{r['ode_wall']:9.3f} {r['ratio']:7.0f}")
    lines.append(f"fitted log-log slope: analytic {_f(s['slope_analytic'], '{:.2f}')}, ODE "
                 f"{_f(s['slope_ode'], '{:.2f}')} (>= 100 periods: "
                 f"{_f(s['slope_analytic_ge100'], '{:.2f}')}, {_f(s['slope_ode_ge100'], '{:.2f}')})")
    return "\n".join(lines)


def _md_table(head, rows) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(c.replace("|", "/") for c in r) + " |" for r in rows]
    return "\n".join(out)


def format_markdown(out) -> str:
    """The tables of :func:`format_tables` as markdown."""
    parts = []
    head, rows = _summary_lines(out)
    if rows:
        parts += ["Analytic solver vs DOP853 at rtol 1e-10 (with grazing detection):", "",
                  _md_table(head, rows), ""]
    head, rows = _confirmation_lines(out)
    parts += ["Reference confirmation: `hp` = `highprec.confirm_segment` on every segment (mpmath, "
              "from the segment's own float64 start; local errors), `chain` = the whole run "
              "followed in mpmath event by event (global; stops at a switch that rounding "
              "decides); errors in m, times in s:", "", _md_table(head, rows), ""]
    head, rows = _missed_matrix(out)
    parts += ["Missed/spurious switches per ODE configuration: judged segment by segment (each "
              "segment started from the analytic state), full-run alignment in parentheses "
              "('run': full run only):", "", _md_table(head, rows), ""]
    if out.get("scaling"):
        s = out["scaling"]
        rows = [[f"{r['periods']:g}", str(r["n_segments"]), f"{r['analytic_wall']:.5f}",
                 f"{r['ode_wall']:.3f}", f"{r['ratio']:.0f}"] for r in s["rows"]]
        parts += [f"Scaling on `{s['scenario']}` (analytic vs {s['ode_config']}); fitted log-log "
                  f"slope: analytic {_f(s['slope_analytic'], '{:.2f}')}, ODE "
                  f"{_f(s['slope_ode'], '{:.2f}')}:", "",
                  _md_table(["periods", "segments", "analytic [s]", "ODE [s]", "ratio"], rows), ""]
    parts += ["Every solver on every scenario:", "", _md_table(_HEAD, _rows(out)), "",
              _NOTES.replace("\n", "\n\n"), ""]
    return "\n".join(parts)


def plot_work_precision(out, path: str) -> bool:
    """Error against wall time, one panel per scenario, plus the scaling panel.

    Returns ``False`` (and writes nothing) when matplotlib is not installed.
    """
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    scs = out["scenarios"]
    n = len(scs) + (1 if out.get("scaling") else 0)
    ncol = min(4, n)
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.6 * nrow), squeeze=False)
    styles = {"RK45": ("C0", "o"), "DOP853": ("C1", "s"), "LSODA": ("C2", "^"),
              "Radau": ("C4", "v"), "RK45 default": ("C0", "D"), "naive": ("C3", "x")}
    for ax, sc in zip(axes.flat, scs):
        floor = 1e-17
        for fam, (col, sty) in styles.items():
            rs = [r for r in sc["runs"] if r["family"] == fam and "failed" not in r]
            if not rs:
                continue
            if fam != "naive":
                rs.sort(key=lambda r: r["rtol"])
            ax.plot([r["wall_best"] for r in rs], [max(r["error"], floor) for r in rs],
                    marker=sty, color=col, ms=5, label=fam if fam != "naive" else "naive loop",
                    linestyle="none" if fam in ("naive", "RK45 default") else "-")
            for r in rs:   # how many switches the configuration missed
                if r["missed"]:
                    ax.annotate(f"{r['missed']}", (r["wall_best"], max(r["error"], floor)),
                                textcoords="offset points", xytext=(4, 2), fontsize=6,
                                color="C3")
        a = sc["analytic"]
        ax.plot([a["wall_best"]], [a["error_estimate"]], "*", color="k", ms=13, label="analytic")
        if a.get("error_bound"):
            ax.plot([a["wall_best"]] * 2, [a["error_estimate"], a["error_bound"]], "k:", lw=1,
                    label="analytic vs tightest DOP853")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(sc["name"] + f" ({sc['periods']:g} T)", fontsize=9)
        ax.set_xlabel("wall time [s]", fontsize=8)
        ax.set_ylabel("per-segment error [m]" if sc["sensitive"] else "final-state error [m]",
                      fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", alpha=0.3)
    axes.flat[0].legend(fontsize=7, loc="best")
    if out.get("scaling"):
        s = out["scaling"]
        ax = axes.flat[len(scs)]
        h = [r["periods"] for r in s["rows"]]
        ax.loglog(h, [r["analytic_wall"] for r in s["rows"]], "k*-",
                  label=f"analytic (slope {s['slope_analytic']:.2f})")
        ax.loglog(h, [r["ode_wall"] for r in s["rows"]], "s-", color="C1",
                  label=f"{s['ode_config']} (slope {s['slope_ode']:.2f})")
        ax.set_title(f"scaling, {s['scenario']}", fontsize=9)
        ax.set_xlabel("horizon [periods]", fontsize=8)
        ax.set_ylabel("wall time [s]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle("rollslip_analytic: exact solver vs solve_ivp with regime switching "
                 f"({out['meta']['date']}); red numbers: switches missed", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


# ====================================================================== command line
def add_bench_parser(subparsers) -> argparse.ArgumentParser:
    """Register the ``bench`` subcommand on an ``argparse`` subparsers object.

    Options: ``--full``, ``--repeats N``, ``--out DIR``, ``--no-plot``.  Sets
    ``func`` so that ``args.func(args)`` runs the benchmark and returns an
    exit code.
    """
    ap = subparsers.add_parser(
        "bench", help="benchmark the exact solver against scipy's ODE integrators",
        description="Benchmark the exact solver against solve_ivp (RK45, DOP853, LSODA, "
                    "Radau, a naive event loop): work-precision, events, scaling.")
    _add_options(ap)
    ap.set_defaults(func=cmd_bench)
    return ap


def _add_options(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--full", action="store_true",
                    help="the full matrix: 1400 periods, every competitor (1-2 hours)")
    ap.add_argument("--repeats", type=int, default=3,
                    help="runs per configuration, best wall time kept (default 3)")
    ap.add_argument("--out", metavar="DIR", default="benchmarks/out",
                    help="output directory for JSON, markdown and PNG (default benchmarks/out)")
    ap.add_argument("--no-plot", action="store_true", help="do not write the PNG")
    ap.add_argument("--mini", action="store_true", help=argparse.SUPPRESS)


def cmd_bench(args) -> int:
    """Run :func:`run_benchmark` from parsed arguments; return an exit code."""
    if args.repeats < 1:
        print("rollslip bench: error: --repeats must be >= 1", file=sys.stderr)
        return 2
    run_benchmark(full=args.full, repeats=args.repeats, out_dir=args.out,
                  plot=not args.no_plot, _mini=getattr(args, "mini", False))
    return 0


def main(argv=None) -> int:
    """Stand-alone entry point (``benchmarks/bench_vs_ode.py``)."""
    ap = argparse.ArgumentParser(prog="bench_vs_ode",
                                 description="Benchmark the exact solver against solve_ivp.")
    _add_options(ap)
    return cmd_bench(ap.parse_args(argv))
