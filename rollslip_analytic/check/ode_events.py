"""Exit events of the ODE cross-check and the grazing scan that finds hidden crossings.

Exit events (each written as a function ``h`` whose *upward* crossing of 0 ends
the segment):

* rolling: ``h = P_r - mu_s N(t)`` and ``h = -P_r - mu_s N(t)``, with the rolling
  force ``P_r`` of :mod:`rollslip_analytic.model.forces` and the static limit
  ``mu_s N(t)`` (the constant ``mu_s m g``, or ``mu_s N_mean``, for a constant
  normal load; with ``normal_harmonics`` the limit moves, and ``h`` is the gap
  ``|P_r| - mu_s N(t)`` on either side, its rate ``s dP_r/dt - mu_s N'(t)``);
* slip ``s``: ``h = -s vc`` with ``vc = x_dot - R theta_dot`` (``s vc``
  decreasing through 0).

No event may fire at the start of its own segment.  An event function is
*armed* at the start only if it is strictly on its pre-crossing side there
(``h < 0``; for a slip, ``s vc0 > 0`` with ``vc0`` not zero by
:func:`~rollslip_analytic.model.switching.vc_is_zero`).  An unarmed event
function becomes armed the first time it is negative later on, and only an
armed function can cross.  This makes a reversal, which starts a slip at
``vc = 0``, and ``mu_s == mu_k``, whose slip starts with ``vc' = 0``, safe.

Grazing (hidden crossings)
--------------------------
``solve_ivp`` only compares the signs of the event functions at step ends.  With
``detect_grazing=True`` every accepted step ``[a, b]`` of the segment is also
cut into ``n = max(SUBSTEPS_MIN, ceil((b - a) / dt_cap))`` equal sub-intervals,
``dt_cap = 2 pi / max(j_max omega, sqrt(k/m)) / SUBSTEPS_PER_PERIOD``, ``j_max`` the
highest harmonic of the shear forcing and of the normal load (1 for the
single-harmonic model).  On that grid the event function ``h`` and its exact time
derivative (computed from the state with
:func:`~rollslip_analytic.model.forces.rolling_force_rate`, the rate of the moving
limit from :func:`~rollslip_analytic.model.forces.normal_load`, and
:func:`~rollslip_analytic.model.forces.slip_velocity_rate`) are evaluated from
the dense output: for rolling under a varying normal load the scan runs on the gap
``|P_r| - mu_s N(t)`` itself, so an overshoot is found where the gap peaks, which
can be well after a peak of ``|P_r|`` (the limit may be falling), never on ``P_r``
alone.  Wherever the derivative changes sign from + to - between two
consecutive grid points (a maximum of ``h``), the maximum is located with
``brentq`` on the derivative and inserted in the grid.  The first armed sign
change ``h < 0 -> h >= 0`` on this refined grid is then located with ``brentq``
on ``h``; if it is earlier than the step-end event of ``solve_ivp`` (or there
was none), the segment is truncated there and counted as a hidden crossing.

**Guarantee** (with ``detect_grazing=True``).  Let ``h`` be evaluated on the dense
output.  Every armed upward crossing of 0 by ``h`` is found (and the segment
ends at the first one) if its overshoot (the stretch where ``h >= 0``) either
contains a grid point, or has its maximum bracketed by the *only* sign change
(+ to -) of the derivative between two consecutive grid points.  The size of
the overshoot does not matter, down to the accuracy of the dense output (about
``rtol`` relative to the state), which is the only meaning an overshoot can
have.  What can be missed: an overshoot lying entirely between two grid points
whose derivatives have the same sign (rise and fall in one sub-interval), or
whose sub-interval holds three or more derivative sign changes.  An unarmed
function is armed at its first dip below 0, found the same way: a dip between
two grid points with ``h >= 0`` is seen when its minimum is bracketed by a
- to + change of the derivative (e.g. the thin first lobe of ``s vc`` of a
slip that the tie rule starts from ``vc = 0`` with ``mu_s == mu_k``).  With grid
spacing at most ``1/SUBSTEPS_PER_PERIOD`` of the shortest forcing period (of the
highest harmonic) or natural period that requires a derivative oscillating ~8 times faster than any
time scale of the model.  For slips the same applies to minima of ``s vc``.

With ``detect_grazing=False`` only the step-end sign changes of ``solve_ivp``
are used: a naive event loop, kept for benchmarks and for demonstrating that
grazing matters.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Callable, NamedTuple, Protocol, cast

import numpy as np
from scipy.integrate import OdeSolution
from scipy.optimize import brentq

from ..model.forces import normal_load, rolling_force, rolling_force_rate, slip_velocity_rate
from ..model.params import DiskParams
from ..model.regimes import Regime
from ..model.switching import EPS, vc_is_zero
from .scales import fastest_rate

__all__ = ["SUBSTEPS_MIN", "SUBSTEPS_PER_PERIOD", "exit_events", "scan_dt_cap", "scan_for_crossing"]

#: Minimum number of grazing-scan sub-intervals per accepted step.
SUBSTEPS_MIN = 4

#: Grazing-scan sub-intervals per shortest period ``2 pi / max(omega, sqrt(k/m))``.
SUBSTEPS_PER_PERIOD = 16


def scan_dt_cap(p: DiskParams) -> float:
    """The grazing scan's grid spacing [s]: ``2 pi / max(j_max omega, sqrt(k/m)) /
    SUBSTEPS_PER_PERIOD`` with ``j_max`` the highest harmonic of the loading (1 for the
    single-harmonic model; the guarantee of the module docstring is stated on it)."""
    return 2.0 * math.pi / fastest_rate(p, p.w_n) / SUBSTEPS_PER_PERIOD

_BRENT_XTOL = 4.0 * EPS
_BRENT_RTOL = 4.0 * EPS
#: Value returned by an unarmed event function at its start point: positive, so
#: that ``solve_ivp`` (which fires an upward event when ``g_old <= 0 <= g_new``)
#: cannot fire in the first step.
_UNARMED = 1e-300


class _ScipyEvent(Protocol):
    """A ``solve_ivp`` event function with the attributes scipy reads from it."""

    terminal: bool
    direction: float

    def __call__(self, t: float, y: np.ndarray) -> float: ...


class _Event(NamedTuple):
    """One exit condition: ``h`` crosses 0 upward.  ``h_vec``/``dh_vec`` take (t, Y)."""

    scalar: Callable      # scipy event function (t, y) -> float, masked at t_start
    h_vec: Callable       # (t_array, Y (4, n)) -> h
    dh_vec: Callable      # (t_array, Y (4, n)) -> dh/dt
    armed: bool           # armed at t_start


def exit_events(params: DiskParams, regime: Regime, t_start: float, y_start: Sequence[float],
                unarmed: bool = False) -> list[_Event]:
    """The exit events of a segment of ``regime`` that starts at ``(t_start, y_start)``;
    ``unarmed=True`` starts them all unarmed (resuming after a no-end event, which
    must not fire again before its function has been strictly negative)."""
    p = params
    lim = p.static_limit
    events: list[_Event] = []
    if regime is Regime.ROLL and p.varying_load:
        return _rolling_events_moving(p, t_start, y_start, unarmed)
    if regime is Regime.ROLL:
        pr0 = rolling_force(p, t_start, y_start[0], y_start[1])
        for sgn in (1.0, -1.0):
            armed = (sgn * pr0 - lim) < 0.0 and not unarmed

            def ev(t: float, y: np.ndarray, sgn: float = sgn, armed: bool = armed) -> float:
                if t == t_start and not armed:
                    return _UNARMED
                return sgn * rolling_force(p, t, y[0], y[1]) - lim

            cast(_ScipyEvent, ev).terminal = True
            cast(_ScipyEvent, ev).direction = 1.0
            events.append(_Event(
                ev,
                lambda t, Y, sgn=sgn: sgn * rolling_force(p, t, Y[0], Y[1], np) - lim,
                lambda t, Y, sgn=sgn: sgn * rolling_force_rate(p, t, Y[0], Y[1], np),
                armed))
        return events

    s = float(regime.sign)
    R = p.R
    vc0 = y_start[1] - R * y_start[3]
    armed = s * vc0 > 0.0 and not vc_is_zero(p, y_start[1], y_start[3]) and not unarmed

    def ev_slip(t: float, y: np.ndarray) -> float:
        if t == t_start and not armed:
            return _UNARMED
        return -s * (y[1] - R * y[3])

    cast(_ScipyEvent, ev_slip).terminal = True
    cast(_ScipyEvent, ev_slip).direction = 1.0
    events.append(_Event(ev_slip, lambda t, Y: -s * (Y[1] - R * Y[3]),
                         lambda t, Y: -s * slip_velocity_rate(p, regime.sign, t, Y[0], Y[1], np),
                         armed))
    return events


def _rolling_events_moving(p: DiskParams, t_start: float, y_start: Sequence[float],
                           unarmed: bool) -> list[_Event]:
    """The rolling exits under a varying normal load: ``h = sgn P_r - mu_s N(t)`` for
    ``sgn = +-1``, the gap to the moving limit, with rate ``sgn dP_r/dt - mu_s N'(t)``."""
    mu = p.mu_s
    pr0 = rolling_force(p, t_start, y_start[0], y_start[1])
    lim0 = mu * normal_load(p, t_start)[0]
    events: list[_Event] = []
    for sgn in (1.0, -1.0):
        armed = (sgn * pr0 - lim0) < 0.0 and not unarmed

        def ev(t: float, y: np.ndarray, sgn: float = sgn, armed: bool = armed) -> float:
            if t == t_start and not armed:
                return _UNARMED
            return sgn * rolling_force(p, t, y[0], y[1]) - mu * normal_load(p, t)[0]

        def h_vec(t: Any, Y: np.ndarray, sgn: float = sgn) -> Any:
            return sgn * rolling_force(p, t, Y[0], Y[1], np) - mu * normal_load(p, t, np)[0]

        def dh_vec(t: Any, Y: np.ndarray, sgn: float = sgn) -> Any:
            return sgn * rolling_force_rate(p, t, Y[0], Y[1], np) - mu * normal_load(p, t, np)[1]

        cast(_ScipyEvent, ev).terminal = True
        cast(_ScipyEvent, ev).direction = 1.0
        events.append(_Event(ev, h_vec, dh_vec, armed))
    return events


def scan_for_crossing(sol: OdeSolution, t_stop: float, has_event: bool, events: list[_Event],
                      dt_cap: float, where: str = "a segment"
                      ) -> tuple[float, int, float] | None:
    """Earliest armed upward crossing over the refined grid of every step.

    ``t_stop`` is the end of the last step (solve_ivp's event root when
    ``has_event``).  Returns ``(t_cross, event_index, bracket_hi)`` or ``None``;
    when ``has_event`` and ``bracket_hi == t_stop`` the crossing is solve_ivp's
    own event and ``t_cross = t_stop``.  ``where`` names the segment in messages.

    Raises
    ------
    FloatingPointError
        If the dense output is not finite on the grid (the time is named).
    """
    ts = np.asarray(sol.ts, dtype=float)
    a = ts[:-1]
    hstep = ts[1:] - a
    n = np.maximum(SUBSTEPS_MIN, np.ceil(hstep / dt_cap)).astype(np.int64)
    total = int(n.sum())
    step_of = np.repeat(np.arange(n.size), n)
    first = np.cumsum(n) - n
    j = np.arange(total) - np.repeat(first, n)
    tau = np.empty(total + 1)
    tau[:-1] = a[step_of] + hstep[step_of] * (j / n[step_of])
    tau[-1] = t_stop
    Y = sol(tau)
    if not np.all(np.isfinite(Y)):
        bad = int(np.argmax(~np.all(np.isfinite(Y), axis=0)))
        raise FloatingPointError(f"non-finite state {tuple(Y[:, bad].tolist())!r} at "
                                 f"t={tau[bad]!r} in {where} (dense output)")

    best: tuple[float, int, float] | None = None   # (t_cross, event_index, bracket_hi)
    for ie, ev in enumerate(events):
        h = ev.h_vec(tau, Y)
        if not ev.armed:
            h[0] = _UNARMED
        dh = ev.dh_vec(tau, Y)
        neg = h < 0.0
        direct = np.nonzero(neg[:-1] & ~neg[1:])[0]
        j0 = int(direct[0]) if direct.size else tau.size   # first direct transition
        lim_idx = j0 if best is None else min(j0, int(np.searchsorted(tau, best[0])))
        cand = np.nonzero((dh[:-1] > 0.0) & (dh[1:] < 0.0) & neg[:-1] & neg[1:])[0]
        cand = cand[cand < lim_idx]
        lo = hi = None

        def hfun(t: float, ev: _Event = ev) -> float:
            return float(ev.h_vec(t, sol(t)))

        def dhfun(t: float, ev: _Event = ev) -> float:
            return float(ev.dh_vec(t, sol(t)))

        for i in cand:
            t_star = brentq(dhfun, tau[i], tau[i + 1], xtol=_BRENT_XTOL, rtol=_BRENT_RTOL)
            if hfun(t_star) >= 0.0:
                lo, hi = float(tau[i]), float(t_star)
                break
        if lo is None and direct.size:
            lo, hi = float(tau[j0]), float(tau[j0 + 1])
        if not ev.armed:
            # an unarmed function is armed where it first dips below 0: a dip may lie
            # between two grid points where h >= 0 (a thin first lobe of s vc next to a
            # slip start); its minimum is bracketed by a - to + change of dh
            first_neg = int(np.argmax(neg)) if neg.any() else tau.size
            dip = np.nonzero((dh[:-1] < 0.0) & (dh[1:] > 0.0) & ~neg[:-1] & ~neg[1:])[0]
            for i in dip[dip < first_neg - 1]:
                t_min = brentq(dhfun, tau[i], tau[i + 1], xtol=_BRENT_XTOL, rtol=_BRENT_RTOL)
                if hfun(t_min) < 0.0:
                    if lo is None or t_min < lo:
                        lo, hi = float(t_min), float(tau[i + 1])
                    break
        if lo is None:
            continue
        hi = cast(float, hi)   # hi is set together with lo
        if best is not None and lo >= best[0]:
            continue
        if has_event and hi == t_stop:
            # the step-end event located by solve_ivp: its root is t_stop
            t_c = t_stop
        else:
            h_hi = hfun(hi)
            t_c = hi if h_hi == 0.0 else brentq(hfun, lo, hi, xtol=_BRENT_XTOL, rtol=_BRENT_RTOL)
        if best is None or t_c < best[0]:
            best = (t_c, ie, hi)
    return best
