"""Compiled segment advance and run loop: regime -> closed form -> next event -> rule.

The flow is documented in :mod:`rollslip_analytic.exact.solver`; this module is
its one implementation over plain arrays.  :func:`advance` integrates one regime
to its first real exit event (passing the no-end events the rulebook names);
:func:`run_chunk` strings segments together into preallocated output arrays
until the end of the span, a full buffer, or a fault.  Faults are status codes
with their numbers in ``err`` (``err[8:14]`` the segment's regime, start time
and start state, for the message).

Both are compiled twice from this one source (:mod:`._variants`): :func:`run_chunk` and
:func:`advance` with the extra harmonics' branches, and :data:`run_chunk_plain`,
:data:`advance_plain` without them, for a model with neither shear harmonics nor a
varying normal load (bit for bit the same results there).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.jit import kernel
from ..model.packed import N_NH, NO_END, R as P_R, RESUME, ROLL, T_END, THR
from ..model.rules import (EPS, TOUCH_ULPS, forced_end, frictionless_rest, next_regime,
                           rolling_rates, threshold_rates)
from ..model.switching import MAX_ZERO_RUN
from ._core import cf_init, state_rate
from ._harm import cf_init_x, state_rate_x
from ._scan import NONE, find_exit, find_exit_plain
from ._variants import plain_instances
from .layout import COEF_COLUMNS, RC_A, RC_C, RC_L, RC_NH, RC_P, RC_Q, RC_TAR, RC_XNOISE

__all__ = ["advance", "run_chunk", "advance_plain", "run_chunk_plain", "OK", "DONE", "FULL",
           "E_STATE_NAN", "E_RESUME", "E_SEGLIMIT", "E_CHATTER", "N_ERR", "N_RUNSTATE"]

OK, DONE, FULL = 0, 3, 4
E_STATE_NAN, E_RESUME, E_SEGLIMIT, E_CHATTER = 20, 21, 22, 23
#: Length of the ``err`` array and of the run state of :func:`run_chunk`.
N_ERR = 16
N_RUNSTATE = 10
HARM = True     # the extra harmonics' branches compiled in (False: plain, :mod:`._variants`)


@kernel
def _context(err: np.ndarray, r: int, t: float, x: float, v: float, th: float,
             thd: float) -> None:
    err[8], err[9], err[10], err[11], err[12], err[13] = r, t, x, v, th, thd


@kernel
def _rising_through_zero(rc: np.ndarray, x: float, xd: float, dv: float) -> bool:
    """Whether a located slip end is a rounding-level zero of ``vc`` rather than the end
    of the slip: ``s vc`` must be decreasing there, but its exact derivative ``dv`` says
    it is increasing by more than the derivative's own rounding error."""
    if dv <= 0.0:
        return False
    y = x - rc[RC_L]
    noise = 16.0 * EPS * (abs(rc[RC_A]) + abs(rc[RC_P] * xd) + abs(rc[RC_Q] * y) + abs(rc[RC_C])
                          + abs(rc[RC_TAR]))
    if rc[RC_NH] != 0.0:
        noise += 16.0 * EPS * rc[RC_XNOISE]
    return dv > noise


@kernel
def advance(P: np.ndarray, RC: np.ndarray, r: int, t_start: float, x0: float, v0: float,
            th0: float, thd0: float, t_max: float, vc_start: float, use_vc: bool, method: int,
            max_resume: int, stats: np.ndarray, err: np.ndarray, cf: np.ndarray,
            y_end: np.ndarray) -> tuple[int, float, int, int]:
    """One segment of regime ``r`` from ``(t_start, y)`` to its first real exit event or
    ``t_max``: ``(status, t_end, end reason, next regime)``, the end state in ``y_end``
    and the segment's record in ``cf``.  The end state is taken at the local time the
    absolute end time stands for (``t_end - t_start``), so the segment's end state and
    its dense output agree to the last bit."""
    _context(err, r, t_start, x0, v0, th0, thd0)
    rc = RC[r]
    # (the plain closed forms called directly without harmonics: a call through the
    # harmonic wrappers costs ~10 % of the single-harmonic run)
    harm = HARM and rc[RC_NH] != 0.0
    if harm:
        cf_init_x(P, RC, r, t_start, x0, v0, th0, thd0, vc_start, use_vc, cf)
    else:
        cf_init(P, RC, r, t_start, x0, v0, th0, thd0, vc_start, use_vc, cf)
    span = t_max - t_start
    sig_from = sig_last = 0.0
    resumes = 0
    window = P[RESUME]
    # mu_s = 0 at the unforced equilibrium: P_r = 0 identically, the roll has no exit
    no_exit = r == ROLL and frictionless_rest(P, t_start, x0, v0)
    rel = TOUCH_ULPS * EPS
    while True:
        sig = 0.0
        st = NONE
        if not no_exit:
            st, sig = find_exit(rc, cf, span, P[THR], method, sig_from, stats, err)
            if st >= 10:
                return st, t_start, -1, -1
        if st == NONE:
            t_end, sig = t_max, span
        else:
            t_end = t_start + sig        # rounded to nearest, then the local time it stands for
            sig = t_end - t_start
        # the end state, and the exit quantity's rate there (for a located slip end)
        if harm:
            x, xd, th, thd, dv = state_rate_x(rc, cf, sig)
        else:
            x, xd, th, thd, dv = state_rate(rc, cf, sig)
        y_end[0], y_end[1], y_end[2], y_end[3] = x, xd, th, thd
        if not (math.isfinite(x) and math.isfinite(xd) and math.isfinite(th)
                and math.isfinite(thd)):
            err[0], err[1], err[2], err[3], err[4] = t_end, x, xd, th, thd
            return E_STATE_NAN, t_end, -1, -1
        if st == NONE:
            return OK, t_end, T_END, -1
        # the scan moved on from where it started (or resumed): a zero of vc that is no
        # slip end may be passed over; a no-end event it cannot leave at once ends it
        moved = sig > sig_from
        if not (r != ROLL and moved and _rising_through_zero(rc, x, xd, dv)):
            new, why = next_regime(P, r, t_end, x, xd, rel)
            if why != NO_END:
                return OK, t_end, why, new
            if not moved:
                new, why = forced_end(P, r, t_end, x, xd)
                return OK, t_end, why, new
        if sig - sig_last > window:
            resumes = 0
        resumes += 1
        if resumes > max_resume:
            err[0] = t_end
            return E_RESUME, t_end, -1, -1
        sig_last = sig
        # a no-end event inside the segment: scan on from it; past a tangential touch,
        # from its mirror point, where |P_r| is back at its level and moving inward
        # (with a varying normal load, where |P_r| - mu_s N(t) is back at 0)
        if r != ROLL:
            sig_from = sig
        else:
            Pr, dP, d2P = rolling_rates(P, t_end, x, xd)
            if P[N_NH] > 0.0:
                _, dthr, d2thr = threshold_rates(P, t_end)
                if Pr < 0.0:
                    dP, d2P = -dP, -d2P
                dP, d2P = dP - dthr, d2P - d2thr
            sig_from = sig + 2.0 * abs(dP) / abs(d2P)


@kernel(allocates=True)
def run_chunk(P: np.ndarray, RC: np.ndarray, method: int, t_final: float, max_segments: int,
              max_resume: int, run: np.ndarray, ts: np.ndarray, te: np.ndarray,
              reg: np.ndarray, why: np.ndarray, ys: np.ndarray, ye: np.ndarray,
              coef: np.ndarray, stats: np.ndarray, err: np.ndarray, cf: np.ndarray
              ) -> tuple[int, int]:
    """Segments from the run state ``run`` (``t, x, x', theta, theta', vc_start,
    use_vc, regime, segments so far, zero-length run``) into the output arrays, until
    ``t_final`` (``DONE``), a full buffer (``FULL``; ``run`` then holds where to go on)
    or a fault.  Returns ``(status, segments written)``."""
    y_end = np.empty(4)
    n_out = 0
    cap = ts.size
    while n_out < cap:
        t, x, v, th, thd = run[0], run[1], run[2], run[3], run[4]
        r = int(run[7])
        if run[8] >= max_segments:
            _context(err, r, t, x, v, th, thd)
            return E_SEGLIMIT, n_out
        st, t_end, reason, new = advance(P, RC, r, t, x, v, th, thd, t_final, run[5],
                                         run[6] != 0.0, method, max_resume, stats, err, cf,
                                         y_end)
        if st != OK:
            return st, n_out
        ts[n_out] = t
        te[n_out] = t_end
        reg[n_out] = r
        why[n_out] = reason
        ys[n_out, 0], ys[n_out, 1], ys[n_out, 2], ys[n_out, 3] = x, v, th, thd
        for k in range(4):
            ye[n_out, k] = y_end[k]
        for k in range(len(COEF_COLUMNS)):
            coef[n_out, k] = cf[COEF_COLUMNS[k]]
        n_out += 1
        if reason == T_END:
            return DONE, n_out
        run[8] += 1
        run[9] = run[9] + 1 if t_end == t else 0
        if run[9] > MAX_ZERO_RUN:
            err[0] = run[9]
            _context(err, r, t, y_end[0], y_end[1], y_end[2], y_end[3])
            return E_CHATTER, n_out
        # every switch happens at vc = 0: the next segment starts with theta' = x'/R exactly
        run[0] = t_end
        run[1], run[2], run[3], run[4] = y_end[0], y_end[1], y_end[2], y_end[1] / P[P_R]
        run[5] = 0.0
        run[6] = 1.0 if new != ROLL else 0.0
        run[7] = new
    return FULL, n_out


#: The plain instances (no extra harmonics compiled in, :mod:`._variants`): the run loop of
#: the single-harmonic, constant-load model.
PLAIN = plain_instances(globals(), ("advance", "run_chunk"),
                         find_exit=find_exit_plain)
advance_plain, run_chunk_plain = PLAIN["advance"], PLAIN["run_chunk"]
