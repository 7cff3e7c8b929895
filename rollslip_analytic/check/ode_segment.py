"""One regime segment of the ODE cross-check: right-hand sides, dense output, integration.

The dimensional equations of motion (``docs/model.md``, "Equations"), state
``y = (x, x_dot, theta, theta_dot)``, ``Q = F(t) - c x_dot - k (x - L)`` with the
shear forcing ``F(t)`` (``F sin(omega t)``, or with a preload and harmonics,
:func:`~rollslip_analytic.model.forces.shear_forcing`):

* rolling: ``m_eff x'' = Q`` and ``theta'' = x''/R`` (so that ``theta_dot``
  stays equal to ``x_dot/R`` up to rounding);
* slip ``s = +-1``: ``m x'' = Q - s mu_k N(t)`` and ``I theta'' = s mu_k N(t) R``,
  with the normal load ``N(t)`` (``m g`` by default; ``N_mean`` plus harmonics,
  :func:`~rollslip_analytic.model.forces.kinetic_friction`).

A segment is integrated with :func:`scipy.integrate.solve_ivp` until its first
exit event (:mod:`~rollslip_analytic.check.ode_events`); what follows is
decided by :func:`rollslip_analytic.model.switching.after_event`.  An event that
the rulebook calls no end (a tangential touch of the friction limit while
rolling, a tie pointing back into the same slip) is passed over: the same
regime is integrated on from the event, its exit function re-armed only once
it is strictly before its threshold again.

With ``mu_s = 0`` (frictionless contact) the rulebook rolls only where ``P_r``
vanishes identically (no forcing, at the equilibrium); such a roll has no exit
(``frictionless_rest``, asked at the segment start) and is integrated without
exit events to ``t_max``.  Everywhere else the rulebook slips.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Callable, NamedTuple, cast

import numpy as np
from scipy.integrate import OdeSolution, solve_ivp

from ..model.errors import EventSearchError, IntegrationError
from ..model.forces import applied_force, kinetic_friction
from ..model.params import DiskParams
from ..model.regimes import Regime
from ..model.switching import (EPS, MAX_RESUME, after_event, forced_end, frictionless_rest,
                               resume_window, start_state)
from ..solution import DenseOutput, EndReason, Segment, State
from .ode_events import exit_events, scan_dt_cap, scan_for_crossing
from .scales import time_scale

__all__ = ["CHUNK_PERIODS", "OdeSegmentDense", "integrate_regime"]

#: With ``detect_grazing=True`` one ``solve_ivp`` call covers at most this many
#: periods ``2 pi / max(omega, sqrt(k/m_eff))``; a longer segment is continued
#: by further calls from the last accepted step (its dense output is one
#: ``OdeSolution`` all the same).  This bounds the integration wasted past a
#: hidden crossing, which ``solve_ivp`` itself does not stop at.
CHUNK_PERIODS = 8.0


class _Const(NamedTuple):
    params: DiskParams
    m: float
    R: float
    I: float
    m_eff: float
    fk: float       # mu_k N_mean (mu_k m g by default); mu_k N(t) when varying_load
    dt_cap: float   # spacing of the grazing scan's grid [s] (ode_events.scan_dt_cap)
    chunk: float    # longest solve_ivp call with grazing detection [s]


def _const(p: DiskParams) -> _Const:
    return _Const(params=p, m=p.m, R=p.R, I=cast(float, p.I), m_eff=p.m_eff, fk=p.kinetic_force,
                  dt_cap=scan_dt_cap(p), chunk=CHUNK_PERIODS * time_scale(p))


def _rhs(C: _Const, regime: Regime) -> Callable[[float, np.ndarray], list[float]]:
    """``f(t, y)`` of ``regime`` for ``solve_ivp``, with ``Q`` from
    :func:`~rollslip_analytic.model.forces.applied_force`."""
    p = C.params
    if regime is Regime.ROLL:
        m_eff, R = C.m_eff, C.R

        def f_roll(t: float, y: np.ndarray) -> list[float]:
            x, v, _th, w = y.tolist()
            a = applied_force(p, t, x, v) / m_eff
            return [v, a, w, a / R]
        return f_roll
    m = C.m
    s = regime.sign
    if p.varying_load:
        R, I = C.R, C.I

        def f_slip_n(t: float, y: np.ndarray) -> list[float]:
            x, v, _th, w = y.tolist()
            sfk = s * kinetic_friction(p, t)
            return [v, (applied_force(p, t, x, v) - sfk) / m, w, sfk * R / I]
        return f_slip_n
    sfk = s * C.fk
    th_acc = sfk * C.R / C.I

    def f_slip(t: float, y: np.ndarray) -> list[float]:
        x, v, _th, w = y.tolist()
        a = (applied_force(p, t, x, v) - sfk) / m
        return [v, a, w, th_acc]
    return f_slip


class OdeSegmentDense(DenseOutput):
    """Dense output of one ODE segment: ``dense(t) -> (4, n)`` on ``[t_start, t_end]``.

    Attributes
    ----------
    ode_solution : scipy.integrate.OdeSolution
        The wrapped scipy object (it may extend beyond ``t_end`` when the segment
        was truncated at a hidden crossing).
    t_start, t_end : float
    nfev, njev, nlu, n_steps : int
        Work of the ``solve_ivp`` calls that produced the segment.
    hidden_crossing : bool
        Whether the segment was truncated at a crossing that the step-end scan of
        ``solve_ivp`` did not report first.
    next_regime : Regime or None
        The regime that follows (``None`` at ``t_end`` of the run).
    y_next : tuple or None
        Start state of the next segment.
    """

    def __init__(self, ode_solution: OdeSolution, t_start: float, t_end: float, *, nfev: int,
                 njev: int, nlu: int, n_steps: int, hidden_crossing: bool,
                 next_regime: Regime | None, y_next: State | None) -> None:
        self.ode_solution = ode_solution
        self.t_start = float(t_start)
        self.t_end = float(t_end)
        self.nfev = int(nfev)
        self.njev = int(njev)
        self.nlu = int(nlu)
        self.n_steps = int(n_steps)
        self.hidden_crossing = bool(hidden_crossing)
        self.next_regime = next_regime
        self.y_next = y_next
        self._slack = 8.0 * EPS * max(abs(self.t_start), abs(self.t_end), 1.0)

    def __call__(self, t: Any) -> np.ndarray:
        """State at time(s) ``t``: shape ``(4,)`` for a scalar, ``(4, n)`` for a 1-D array.

        Raises
        ------
        ValueError
            If a time lies outside ``[t_start, t_end]`` (beyond a few ulps).
        """
        t_arr = np.asarray(t, dtype=float)
        if t_arr.size:
            lo, hi = float(np.min(t_arr)), float(np.max(t_arr))
            if not (lo >= self.t_start - self._slack and hi <= self.t_end + self._slack):
                raise ValueError(f"t outside the segment [{self.t_start!r}, {self.t_end!r}]: "
                                 f"min {lo!r}, max {hi!r}")
        elif t_arr.ndim == 1:
            return np.empty((4, 0))
        return self.ode_solution(t_arr)

    def __repr__(self) -> str:
        return (f"OdeSegmentDense([{self.t_start!r}, {self.t_end!r}], steps={self.n_steps}, "
                f"nfev={self.nfev}, hidden_crossing={self.hidden_crossing})")


def _check_finite(regime: Regime, t_start: float, y_start: Sequence[float], ts: Any,
                  ys: np.ndarray) -> None:
    if not np.all(np.isfinite(ys)):
        bad = int(np.argmax(~np.all(np.isfinite(ys), axis=0)))
        raise FloatingPointError(
            f"non-finite state {tuple(ys[:, bad].tolist())!r} at t={float(ts[bad])!r} in a "
            f"{regime.value} segment that started at t={t_start!r} from {tuple(y_start)!r}")


def integrate_regime(params: DiskParams, regime: Regime, t_start: float, y_start: State,
                     t_max: float, method: str, rtol: float, atol: float | np.ndarray,
                     detect_grazing: bool,
                     max_step: float, touch_rel: float, C: _Const | None = None) -> Segment:
    """Integrate ``regime`` from ``(t_start, y_start)`` to its first real exit event
    (per the rulebook) or to ``t_max``; arguments already checked.

    ``touch_rel`` is the relative evaluation error of ``P_r`` handed to the
    rulebook's tangential-touch test (the integration's own accuracy).

    Raises
    ------
    IntegrationError
        If ``solve_ivp`` fails (time and regime in the message).
    FloatingPointError
        If the state becomes non-finite (time, regime and state).
    EventSearchError
        After more than ``MAX_RESUME`` no-end events in the segment.
    """
    C = _const(params) if C is None else C
    fun = _rhs(C, regime)
    dt_cap = C.dt_cap
    ts_all, interps = [t_start], []
    nfev = njev = nlu = nsteps = 0
    t_a, y_a = t_start, y_start
    hidden = False
    resumes = 0
    t_last = t_start
    window = resume_window(params)
    unarmed = False
    nxt = y_next = None
    # mu_s = 0 at the unforced equilibrium: P_r = 0 identically, the roll has no exit
    no_exit = regime is Regime.ROLL and frictionless_rest(params, t_start, y_start[0],
                                                          y_start[1])
    while True:
        # with grazing detection, long segments are integrated in chunks so that the work
        # spent past a hidden crossing (which solve_ivp does not stop at) stays bounded
        t_b = min(t_max, t_a + C.chunk) if detect_grazing else t_max
        if t_max - t_b <= 1e-9 * (t_b - t_a):
            t_b = t_max
        events = [] if no_exit else exit_events(params, regime, t_a, y_a, unarmed)
        res = solve_ivp(fun, (t_a, t_b), np.array(y_a), method=method, rtol=rtol,
                        atol=atol, max_step=max_step, dense_output=True,
                        events=[e.scalar for e in events])
        nfev += res.nfev
        njev += res.njev
        nlu += res.nlu
        nsteps += len(res.t) - 1
        if res.status == -1:
            raise IntegrationError(
                f"solve_ivp failed in a {regime.value} segment that started at t={t_start!r} "
                f"from {tuple(y_start)!r}, near t={float(res.t[-1])!r}: {res.message}")
        _check_finite(regime, t_start, y_start, res.t, res.y)
        sol = res.sol
        t_stop = float(res.t[-1])
        y_stop = np.asarray(res.y[:, -1], dtype=float)
        fired = None
        if res.status == 1:
            for ie, te in enumerate(res.t_events):
                if te.size:
                    fired = ie
                    t_stop = float(te[0])
                    y_stop = np.asarray(res.y_events[ie][0], dtype=float)
                    break
        if detect_grazing:
            found = scan_for_crossing(
                sol, t_stop, fired is not None, events, dt_cap,
                f"a {regime.value} segment that started at t={t_start!r} from {tuple(y_start)!r}")
            if found is not None:
                t_c, ie, hi = found
                if fired is None or hi != t_stop:
                    hidden = True
                    fired = ie
                    t_stop = t_c
                    y_stop = np.asarray(sol(t_c), dtype=float)
                # else: the crossing found is solve_ivp's own event
        _check_finite(regime, t_start, y_start, [t_stop], y_stop[:, None])
        ts_all.extend(float(v) for v in sol.ts[1:])
        interps.extend(sol.interpolants)
        if fired is not None and t_stop < t_max:
            y_end = cast(State, tuple(float(v) for v in y_stop))
            nxt, reason, y_next = after_event(params, regime, t_stop, y_end, rel=touch_rel)
            if reason is not None:
                break
            if t_stop <= t_a:
                # a no-end event the integration cannot leave: a real end after all
                nxt, reason = forced_end(params, regime, t_stop, y_end)
                y_next = start_state(params, y_end)
                break
            if t_stop - t_last > window:
                resumes = 0
            resumes += 1
            t_last = t_stop
            if resumes > MAX_RESUME:
                raise EventSearchError(
                    f"a {regime.value} segment that started at t={t_start!r} from "
                    f"{tuple(y_start)!r} met more than {MAX_RESUME} rounding-level zeros of "
                    f"vc or tangential touches in a row; last at t={t_stop!r}")
            # pass the no-end event: the same regime on from it (dense output cut there)
            while len(ts_all) >= 3 and ts_all[-2] >= t_stop:
                ts_all.pop()
                interps.pop()
            ts_all[-1] = t_stop
            t_a, y_a, unarmed = t_stop, y_end, True
            continue
        if fired is not None or t_b >= t_max:
            reason, t_stop = EndReason.T_END, t_max
            break
        t_a, y_a, unarmed = t_b, cast(State, tuple(float(v) for v in y_stop)), False

    y_end = cast(State, tuple(float(v) for v in y_stop))
    if reason is EndReason.T_END:
        nxt = y_next = None
    ode_solution = sol if len(interps) == len(sol.interpolants) else OdeSolution(ts_all, interps)
    dense = OdeSegmentDense(ode_solution, t_start, t_stop, nfev=nfev, njev=njev, nlu=nlu,
                            n_steps=nsteps, hidden_crossing=hidden, next_regime=nxt,
                            y_next=y_next)
    return Segment(regime=regime, t_start=t_start, t_end=t_stop, y_start=y_start, y_end=y_end,
                   end_reason=reason, dense=dense)
