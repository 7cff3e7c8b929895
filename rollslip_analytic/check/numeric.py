"""Independent numerical cross-check: event-driven ODE integration with scipy.

This module integrates the dimensional equations of motion of MODEL.md section 3
with :func:`scipy.integrate.solve_ivp`, one call per regime segment (segments
longer than :data:`CHUNK_PERIODS` periods take several calls when grazing
detection is on), and switches regimes with its own implementation of the rules
of MODEL.md section 6.  It is
deliberately independent of the closed-form solver of the package: it imports
only :mod:`~rollslip_analytic.params`, :mod:`~rollslip_analytic.regimes` and
:mod:`~rollslip_analytic.solution`.

State and equations
-------------------
The state is ``y = (x, x_dot, theta, theta_dot)``.  With
``Q = F sin(omega t) - c x_dot - k (x - L)``:

* rolling: ``m_eff x'' = Q`` and ``theta'' = x''/R`` (so that ``theta_dot``
  stays equal to ``x_dot/R`` up to rounding);
* slip ``s = +-1``: ``m x'' = Q - s mu_k m g`` and ``I theta'' = s mu_k m g R``.

Exit events (each written as a function ``h`` whose *upward* crossing of 0 ends
the segment):

* rolling: ``h = P_r - mu_s m g`` and ``h = -P_r - mu_s m g``, with the rolling
  force ``P_r = (1 - gamma) Q`` (positive toward -x);
* slip ``s``: ``h = -s vc`` with ``vc = x_dot - R theta_dot`` (``s vc``
  decreasing through 0).

No event may fire at the start of its own segment.  An event function is
*armed* at the start only if it is strictly on its pre-crossing side there
(``h < 0``; for a slip, ``s vc0 > VC_REL_TOL * max(|x_dot|, R |theta_dot|)``).
An unarmed event function becomes armed the first time it is negative later
on, and only an armed function can cross.  This makes a reversal, which starts
a slip at ``vc = 0``, and ``mu_s == mu_k``, whose slip starts with
``vc' = 0``, safe.

Grazing (hidden crossings)
--------------------------
``solve_ivp`` only compares the signs of the event functions at step ends.  With
``detect_grazing=True`` every accepted step ``[a, b]`` of the segment is also
cut into ``n = max(SUBSTEPS_MIN, ceil((b - a) / dt_cap))`` equal sub-intervals,
``dt_cap = 2 pi / max(omega, sqrt(k/m)) / SUBSTEPS_PER_PERIOD``.  On that grid
the event function ``h`` and its exact time derivative (computed from the state,
see :func:`rolling_force_rate` and :func:`slip_velocity_rate`) are evaluated
from the dense output.  Wherever the derivative changes sign from + to -
between two consecutive grid points (a maximum of ``h``), the maximum is
located with ``brentq`` on the derivative and inserted in the grid.  The first
armed sign change ``h < 0 -> h >= 0`` on this refined grid is then located with
``brentq`` on ``h``; if it is earlier than the step-end event of ``solve_ivp``
(or there was none), the segment is truncated there and counted as a hidden
crossing.

**Guarantee** (with ``detect_grazing=True``).  Let ``h`` be evaluated on the dense
output.  Every armed upward crossing of 0 by ``h`` is found (and the segment
ends at the first one) if its overshoot (the stretch where ``h >= 0``) either
contains a grid point, or has its maximum bracketed by the *only* sign change
(+ to -) of the derivative between two consecutive grid points.  The size of
the overshoot does not matter, down to the accuracy of the dense output (about
``rtol`` relative to the state), which is the only meaning an overshoot can
have.  What can be missed: an overshoot lying entirely between two grid points
whose derivatives have the same sign (rise and fall in one sub-interval), or
whose sub-interval holds three or more derivative sign changes.  With grid
spacing at most ``1/SUBSTEPS_PER_PERIOD`` of the shortest forcing or natural
period that requires a derivative oscillating ~8 times faster than any
time scale of the model.  For slips the same applies to minima of ``s vc``.

With ``detect_grazing=False`` only the step-end sign changes of ``solve_ivp``
are used: a naive event loop, kept for benchmarks and for demonstrating that
grazing matters.
"""

from __future__ import annotations

import math
import time
from typing import Callable, NamedTuple

import numpy as np
from scipy.integrate import OdeSolution, solve_ivp
from scipy.optimize import brentq

from ..model.params import DiskParams, finite_real
from ..model.switching import TIE_BAND
from ..model.regimes import Regime, contact_velocity, rolling_force
from ..solution import EndReason, Segment, Solution

__all__ = [
    "METHODS",
    "VC_REL_TOL",
    "SUBSTEPS_MIN",
    "SUBSTEPS_PER_PERIOD",
    "CHUNK_PERIODS",
    "OdeSegmentDense",
    "default_atol",
    "rolling_force_rate",
    "slip_velocity_rate",
    "contact_velocity_is_zero",
    "regime_at_rest_contact",
    "tie_rule",
    "initial_regime",
    "slip_end_transition",
    "integrate_segment",
    "solve_ode",
]

#: ``solve_ivp`` methods accepted by this module.
METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")

#: ``|vc| <= VC_REL_TOL * max(|x_dot|, R |theta_dot|)`` counts as ``vc = 0``.
#: It is ~4500 ulps: far above the rounding of ``x_dot - R (x_dot / R)`` and far
#: below any physical contact velocity.
VC_REL_TOL = 1e-12

#: Minimum number of grazing-scan sub-intervals per accepted step.
SUBSTEPS_MIN = 4

#: Grazing-scan sub-intervals per shortest period ``2 pi / max(omega, sqrt(k/m))``.
SUBSTEPS_PER_PERIOD = 16

#: With ``detect_grazing=True`` one ``solve_ivp`` call covers at most this many
#: periods ``2 pi / max(omega, sqrt(k/m_eff))``; a longer segment is continued
#: by further calls from the last accepted step (its dense output is one
#: ``OdeSolution`` all the same).  This bounds the integration wasted past a
#: hidden crossing, which ``solve_ivp`` itself does not stop at.
CHUNK_PERIODS = 8.0

_EPS = float(np.finfo(float).eps)
_BRENT_XTOL = 4.0 * _EPS
_BRENT_RTOL = 4.0 * _EPS
#: Value returned by an unarmed event function at its start point: positive, so
#: that ``solve_ivp`` (which fires an upward event when ``g_old <= 0 <= g_new``)
#: cannot fire in the first step.
_UNARMED = 1e-300


# ---------------------------------------------------------------------------- helpers
class _Const(NamedTuple):
    m: float
    R: float
    k: float
    c: float
    L: float
    F: float
    om: float
    g: float
    I: float
    m_eff: float
    omg: float      # 1 - gamma
    lim: float      # mu_s m g
    fk: float       # mu_k m g
    w_max: float    # max(omega, sqrt(k/m)) for the scan grid
    chunk: float    # longest solve_ivp call with grazing detection [s]


def _const(p: DiskParams) -> _Const:
    return _Const(m=p.m, R=p.R, k=p.k, c=p.c, L=p.L, F=p.F, om=p.omega, g=p.g, I=p.I,
                  m_eff=p.m_eff, omg=p.one_minus_gamma, lim=p.static_limit,
                  fk=p.kinetic_force, w_max=max(p.omega, math.sqrt(p.k / p.m)),
                  chunk=CHUNK_PERIODS * 2.0 * math.pi / max(p.omega, p.w_roll))


def _check_params(params) -> None:
    if not isinstance(params, DiskParams):
        raise TypeError(f"params must be a DiskParams, got {type(params).__name__}")


def _state4(name: str, value) -> tuple:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be four finite numbers (x, x_dot, theta, theta_dot), "
                         f"got {value!r}") from None
    if arr.shape != (4,) or not np.all(np.isfinite(arr)) or np.asarray(value).dtype == bool:
        raise ValueError(f"{name} must be four finite numbers (x, x_dot, theta, theta_dot), "
                         f"got {value!r}")
    return tuple(float(v) for v in arr)


def _check_method(method) -> str:
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return method


def _check_rtol(rtol) -> float:
    try:
        r = float(rtol)
    except (TypeError, ValueError):
        raise ValueError(f"rtol must be a positive number, got {rtol!r}") from None
    if not (math.isfinite(r) and r > 0.0):
        raise ValueError(f"rtol must be a positive finite number, got {rtol!r}")
    return r


def _check_atol(atol):
    if atol is None:
        return None
    try:
        arr = np.asarray(atol, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"atol must be a positive number or 4 positive numbers, got {atol!r}") from None
    if arr.shape not in ((), (4,)) or not np.all(np.isfinite(arr)) or not np.all(arr > 0.0):
        raise ValueError(f"atol must be a positive number or 4 positive numbers, got {atol!r}")
    return float(arr) if arr.shape == () else arr.copy()


def _check_max_step(max_step) -> float:
    if max_step is None:
        return math.inf
    try:
        ms = float(max_step)
    except (TypeError, ValueError):
        raise ValueError(f"max_step must be None or a positive number, got {max_step!r}") from None
    if not ms > 0.0 or math.isnan(ms):
        raise ValueError(f"max_step must be None or a positive number, got {max_step!r}")
    return ms


def default_atol(params: DiskParams, y0, rtol: float) -> np.ndarray:
    """Default absolute tolerances, ``rtol`` times a scale per state component.

    Parameters
    ----------
    params : DiskParams
    y0 : sequence of 4 floats
        Initial state ``(x, x_dot, theta, theta_dot)``.
    rtol : float
        Relative tolerance.

    Returns
    -------
    ndarray, shape (4,)
        ``rtol * (Y, w Y, Y/R, w Y/R)`` where ``w = max(omega, sqrt(k/m_eff))``
        is the characteristic frequency and the length scale ``Y`` is the
        largest of ``|F|/k`` (static deflection under the forcing),
        ``mu_k m g/k`` (static deflection under kinetic friction, the size of
        the slip equilibrium shift), ``|x0 - L|`` and
        ``max(|x_dot0|, R |theta_dot0|)/w`` (initial amplitude), with a floor of
        ``1e-9 L``.  These scales are deliberately no larger than the motion,
        so ``atol`` only matters near zero crossings of a component; ``x``
        itself is of size ``L`` and is controlled by ``rtol``.
    """
    x, v, _th, w_dot = (float(a) for a in y0)
    w = max(params.omega, params.w_roll)
    Y = max(abs(params.F) / params.k, params.kinetic_force / params.k, abs(x - params.L),
            max(abs(v), params.R * abs(w_dot)) / w, 1e-9 * params.L)
    return rtol * np.array([Y, w * Y, Y / params.R, w * Y / params.R])


# ---------------------------------------------------------------------------- physics
def rolling_force_rate(params: DiskParams, t, x, x_dot):
    """Time derivative of the rolling force under the rolling dynamics.

    ``dP_r/dt = (1 - gamma) (F omega cos(omega t) - c x''_roll - k x_dot)`` with
    ``x''_roll = Q / m_eff``.  Works elementwise on arrays.

    Parameters
    ----------
    params : DiskParams
    t, x, x_dot : float or array_like

    Returns
    -------
    float or ndarray
    """
    p = params
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    x_dot = np.asarray(x_dot, dtype=float)
    q_app = p.F * np.sin(p.omega * t) - p.c * x_dot - p.k * (x - p.L)
    acc = q_app / p.m_eff
    return p.one_minus_gamma * (p.F * p.omega * np.cos(p.omega * t) - p.c * acc - p.k * x_dot)


def slip_velocity_rate(params: DiskParams, s: int, t, x, x_dot):
    """Time derivative of the contact velocity while slipping in direction ``s``.

    ``vc' = x'' - R theta''`` with ``m x'' = Q - s mu_k m g`` and
    ``I theta'' = s mu_k m g R`` (equal to ``(P_r - s mu_k m g)/(m (1-gamma))``).

    Parameters
    ----------
    params : DiskParams
    s : int
        Slip direction, ``+1`` or ``-1``.
    t, x, x_dot : float or array_like

    Returns
    -------
    float or ndarray
    """
    p = params
    q_app = p.F * np.sin(p.omega * np.asarray(t, dtype=float)) \
        - p.c * np.asarray(x_dot, dtype=float) - p.k * (np.asarray(x, dtype=float) - p.L)
    fk = p.kinetic_force
    return (q_app - s * fk) / p.m - s * fk * p.R * p.R / p.I


def contact_velocity_is_zero(params: DiskParams, x_dot: float, theta_dot: float) -> bool:
    """Whether ``vc = x_dot - R theta_dot`` counts as zero.

    True when ``|vc| <= VC_REL_TOL * max(|x_dot|, R |theta_dot|)`` (so exactly
    zero when both velocities are zero).
    """
    vc = float(contact_velocity(params, x_dot, theta_dot))
    return abs(vc) <= VC_REL_TOL * max(abs(float(x_dot)), params.R * abs(float(theta_dot)))


def tie_rule(params: DiskParams, t: float, y) -> Regime:
    """The boundary tie rule of MODEL.md section 6 (at ``vc = 0``).

    Slip in direction ``sign(P_r)`` if ``|P_r|`` is moving outward under the
    rolling dynamics (``sign(P_r) dP_r/dt > 0``, see :func:`rolling_force_rate`),
    roll otherwise (inward or stationary).  If ``P_r == 0`` (possible only for
    ``mu_s == 0``) the direction is ``sign(dP_r/dt)``.

    Returns
    -------
    Regime
    """
    pr = float(rolling_force(params, t, y[0], y[1]))
    dpr = float(rolling_force_rate(params, t, y[0], y[1]))
    if pr == 0.0:
        return Regime.ROLL if dpr == 0.0 else Regime.slip(1 if dpr > 0.0 else -1)
    s = 1 if pr > 0.0 else -1
    return Regime.slip(s) if s * dpr > 0.0 else Regime.ROLL


def regime_at_rest_contact(params: DiskParams, t: float, y) -> Regime:
    """Regime chosen at an instant with ``vc = 0`` from the rolling force.

    With ``lim = mu_s m g``: inside the tie band
    (``| |P_r| - lim | <= TIE_BAND lim``) the :func:`tie_rule` decides;
    otherwise ``|P_r| < lim`` rolls and ``|P_r| > lim`` slips in direction
    ``sign(P_r)``.  (The band is tested first, so ``mu_s = 0`` with
    ``P_r = 0`` goes to the tie rule.)

    Returns
    -------
    Regime
    """
    lim = params.static_limit
    apr = abs(float(rolling_force(params, t, y[0], y[1])))
    if abs(apr - lim) <= TIE_BAND * lim:
        return tie_rule(params, t, y)
    if apr < lim:
        return Regime.ROLL
    pr = float(rolling_force(params, t, y[0], y[1]))
    return Regime.slip(1 if pr > 0.0 else -1)


def initial_regime(params: DiskParams, t: float, y) -> Regime:
    """Regime of an initial state (MODEL.md section 6, "Initial state").

    ``vc0 = x_dot - R theta_dot`` not zero (beyond :data:`VC_REL_TOL`, see
    :func:`contact_velocity_is_zero`) starts a slip in direction ``sign(vc0)``;
    otherwise :func:`regime_at_rest_contact` decides (roll below the tie band,
    slip ``sign(P_r)`` above it, the tie rule inside it).

    Parameters
    ----------
    params : DiskParams
    t : float
    y : sequence of 4 floats
        ``(x, x_dot, theta, theta_dot)``.

    Returns
    -------
    Regime
    """
    _check_params(params)
    t = finite_real("t", t)
    y = _state4("y", y)
    if not contact_velocity_is_zero(params, y[1], y[3]):
        vc0 = float(contact_velocity(params, y[1], y[3]))
        return Regime.slip(1 if vc0 > 0.0 else -1)
    return regime_at_rest_contact(params, t, y)


def slip_end_transition(params: DiskParams, s: int, t: float, y):
    """What follows a slip in direction ``s`` whose ``s vc`` just reached 0.

    With ``lim = mu_s m g`` and ``P_r`` the rolling force at ``(t, y)``:
    ``|P_r| <= lim (1 - TIE_BAND)`` -> stick: roll, with ``theta_dot`` set to
    ``x_dot / R`` exactly; ``|P_r| >= lim (1 + TIE_BAND)`` -> reversal: slip in
    direction ``-s``; inside the tie band the :func:`tie_rule` decides (a roll is
    a stick; a slip ``-s`` a reversal; a slip in the *same* direction ``s``,
    possible only when ``mu_k >= mu_s (1 - TIE_BAND)``, is reported as
    ``EndReason.SLIP_ONSET``: an instantaneous stick followed at once by a slip
    onset).

    Parameters
    ----------
    params : DiskParams
    s : int
        The direction of the slip that just ended (``+1`` or ``-1``).
    t : float
    y : sequence of 4 floats
        State at the end of the slip.

    Returns
    -------
    end_reason : EndReason
    next_regime : Regime
    y_next : tuple of 4 floats
        Start state of the next segment (``y`` itself, except that a stick sets
        ``theta_dot = x_dot / R``).
    """
    y = tuple(float(v) for v in y)
    lim = params.static_limit
    apr = abs(float(rolling_force(params, t, y[0], y[1])))
    if abs(apr - lim) <= TIE_BAND * lim:
        new = tie_rule(params, t, y)
    elif apr < lim:
        new = Regime.ROLL
    else:
        new = Regime.slip(-s)
    if new is Regime.ROLL:
        return EndReason.STICK, new, (y[0], y[1], y[2], y[1] / params.R)
    if new.sign == -s:
        return EndReason.REVERSAL, new, y
    return EndReason.SLIP_ONSET, new, y


# ---------------------------------------------------------------------------- dense output
class OdeSegmentDense:
    """Dense output of one ODE segment: ``dense(t) -> (4, n)`` on ``[t_start, t_end]``.

    Attributes
    ----------
    ode_solution : scipy.integrate.OdeSolution
        The wrapped scipy object (it may extend beyond ``t_end`` when the segment
        was truncated at a hidden crossing).
    t_start, t_end : float
    nfev, njev, nlu, n_steps : int
        Work of the ``solve_ivp`` call that produced the segment.
    hidden_crossing : bool
        Whether the segment was truncated at a crossing that the step-end scan of
        ``solve_ivp`` did not report first.
    next_regime : Regime or None
        The regime that follows (``None`` at ``t_end`` of the run).
    y_next : tuple or None
        Start state of the next segment.
    """

    def __init__(self, ode_solution, t_start, t_end, *, nfev, njev, nlu, n_steps,
                 hidden_crossing, next_regime, y_next):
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
        self._slack = 8.0 * _EPS * max(abs(self.t_start), abs(self.t_end), 1.0)

    def __call__(self, t):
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


# ---------------------------------------------------------------------------- regime machinery
class _Event(NamedTuple):
    """One exit condition: ``h`` crosses 0 upward.  ``h_vec``/``dh_vec`` take (t, Y)."""

    scalar: Callable      # scipy event function (t, y) -> float, masked at t_start
    h_vec: Callable       # (t_array, Y (4, n)) -> h
    dh_vec: Callable      # (t_array, Y (4, n)) -> dh/dt
    armed: bool           # armed at t_start
    tag: int              # roll: +1 / -1 slip direction that follows; slip: 0


def _rhs(C: _Const, regime: Regime):
    F, om, c, k, L = C.F, C.om, C.c, C.k, C.L
    sin = math.sin
    if regime is Regime.ROLL:
        m_eff, R = C.m_eff, C.R

        def f(t, y):
            x, v, _th, w = y.tolist()
            a = (F * sin(om * t) - c * v - k * (x - L)) / m_eff
            return [v, a, w, a / R]
        return f
    s = regime.sign
    m = C.m
    sfk = s * C.fk
    th_acc = sfk * C.R / C.I

    def f(t, y):
        x, v, _th, w = y.tolist()
        a = (F * sin(om * t) - c * v - k * (x - L) - sfk) / m
        return [v, a, w, th_acc]
    return f


def _events(C: _Const, regime: Regime, t_start: float, y_start: tuple) -> list:
    F, om, c, k, L, omg, lim = C.F, C.om, C.c, C.k, C.L, C.omg, C.lim
    sin = math.sin
    events = []
    if regime is Regime.ROLL:
        m_eff = C.m_eff

        def pr_vec(t, Y):
            return omg * (F * np.sin(om * t) - c * Y[1] - k * (Y[0] - L))

        def dpr_vec(t, Y):
            acc = (F * np.sin(om * t) - c * Y[1] - k * (Y[0] - L)) / m_eff
            return omg * (F * om * np.cos(om * t) - c * acc - k * Y[1])

        x0, v0 = y_start[0], y_start[1]
        pr0 = omg * (F * sin(om * t_start) - c * v0 - k * (x0 - L))
        for sgn in (1.0, -1.0):
            armed = (sgn * pr0 - lim) < 0.0

            def ev(t, y, sgn=sgn, armed=armed):
                if t == t_start and not armed:
                    return _UNARMED
                return sgn * omg * (F * sin(om * t) - c * y[1] - k * (y[0] - L)) - lim

            ev.terminal = True
            ev.direction = 1.0
            events.append(_Event(ev,
                                 lambda t, Y, sgn=sgn: sgn * pr_vec(t, Y) - lim,
                                 lambda t, Y, sgn=sgn: sgn * dpr_vec(t, Y),
                                 armed, int(sgn)))
        return events

    s = float(regime.sign)
    R, m, fk, I = C.R, C.m, C.fk, C.I
    vc0 = y_start[1] - R * y_start[3]
    armed = s * vc0 > VC_REL_TOL * max(abs(y_start[1]), R * abs(y_start[3]))
    vc_acc_fric = s * fk / m + s * fk * R * R / I   # friction part of vc'

    def ev(t, y):
        if t == t_start and not armed:
            return _UNARMED
        return -s * (y[1] - R * y[3])

    ev.terminal = True
    ev.direction = 1.0

    def dh_vec(t, Y):
        vcd = (F * np.sin(om * t) - c * Y[1] - k * (Y[0] - L)) / m - vc_acc_fric
        return -s * vcd

    events.append(_Event(ev, lambda t, Y: -s * (Y[1] - R * Y[3]), dh_vec, armed, 0))
    return events


def _scan_for_crossing(sol, t_stop: float, has_event: bool, events: list, dt_cap: float):
    """Earliest armed upward crossing over the refined grid of every step.

    ``t_stop`` is the end of the last step (solve_ivp's event root when
    ``has_event``).  Returns ``(t_cross, event_index, bracket_hi)`` or ``None``;
    when ``has_event`` and ``bracket_hi == t_stop`` the crossing is solve_ivp's
    own event and ``t_cross = t_stop``.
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
        raise RuntimeError(f"non-finite dense output at t={tau[bad]!r}")

    best = None   # (t_cross, event_index, bracket_hi)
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

        def hfun(t, ev=ev):
            return float(ev.h_vec(t, sol(t)))

        def dhfun(t, ev=ev):
            return float(ev.dh_vec(t, sol(t)))

        for i in cand:
            t_star = brentq(dhfun, tau[i], tau[i + 1], xtol=_BRENT_XTOL, rtol=_BRENT_RTOL)
            if hfun(t_star) >= 0.0:
                lo, hi = float(tau[i]), float(t_star)
                break
        if lo is None and direct.size:
            lo, hi = float(tau[j0]), float(tau[j0 + 1])
        if lo is None:
            continue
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


def _integrate(C: _Const, params: DiskParams, regime: Regime, t_start: float, y_start: tuple,
               t_max: float, method: str, rtol: float, atol, detect_grazing: bool,
               max_step: float) -> Segment:
    fun = _rhs(C, regime)
    dt_cap = 2.0 * math.pi / C.w_max / SUBSTEPS_PER_PERIOD
    ts_all, interps = [t_start], []
    nfev = njev = nlu = nsteps = 0
    t_a, y_a = t_start, y_start
    fired = None
    hidden = False
    while True:
        # with grazing detection, long segments are integrated in chunks so that the work
        # spent past a hidden crossing (which solve_ivp does not stop at) stays bounded
        t_b = min(t_max, t_a + C.chunk) if detect_grazing else t_max
        if t_max - t_b <= 1e-9 * (t_b - t_a):
            t_b = t_max
        events = _events(C, regime, t_a, y_a)
        res = solve_ivp(fun, (t_a, t_b), np.array(y_a), method=method, rtol=rtol,
                        atol=atol, max_step=max_step, dense_output=True,
                        events=[e.scalar for e in events])
        nfev += res.nfev
        njev += res.njev
        nlu += res.nlu
        nsteps += len(res.t) - 1
        if res.status == -1:
            raise RuntimeError(f"solve_ivp failed in regime {regime.value} (segment started at "
                               f"t={t_start!r}) near t={float(res.t[-1])!r}: {res.message}")
        if not np.all(np.isfinite(res.y)):
            bad = int(np.argmax(~np.all(np.isfinite(res.y), axis=0)))
            raise RuntimeError(f"non-finite state in regime {regime.value} at "
                               f"t={float(res.t[bad])!r} (segment started at t={t_start!r}, "
                               f"y={y_start!r})")
        sol = res.sol
        t_stop = float(res.t[-1])
        y_stop = np.asarray(res.y[:, -1], dtype=float)
        if res.status == 1:
            for ie, te in enumerate(res.t_events):
                if te.size:
                    fired = ie
                    t_stop = float(te[0])
                    y_stop = np.asarray(res.y_events[ie][0], dtype=float)
                    break
        if detect_grazing:
            found = _scan_for_crossing(sol, t_stop, fired is not None, events, dt_cap)
            if found is not None:
                t_c, ie, hi = found
                if fired is None or hi != t_stop:
                    hidden = True
                    fired = ie
                    t_stop = t_c
                    y_stop = np.asarray(sol(t_c), dtype=float)
                # else: the crossing found is solve_ivp's own event
        ts_all.extend(float(v) for v in sol.ts[1:])
        interps.extend(sol.interpolants)
        if fired is not None or t_b >= t_max:
            break
        t_a, y_a = t_b, tuple(float(v) for v in y_stop)

    if not np.all(np.isfinite(y_stop)):
        raise RuntimeError(f"non-finite state in regime {regime.value} at t={t_stop!r}")
    y_end = tuple(float(v) for v in y_stop)
    ode_solution = sol if len(interps) == len(sol.interpolants) else OdeSolution(ts_all, interps)

    if fired is None or t_stop >= t_max:
        reason, nxt, y_next = EndReason.T_END, None, None
        t_stop = t_max
    elif regime is Regime.ROLL:
        reason, nxt, y_next = EndReason.SLIP_ONSET, Regime.slip(events[fired].tag), y_end
    else:
        reason, nxt, y_next = slip_end_transition(params, regime.sign, t_stop, y_end)

    dense = OdeSegmentDense(ode_solution, t_start, t_stop, nfev=nfev, njev=njev, nlu=nlu,
                            n_steps=nsteps, hidden_crossing=hidden, next_regime=nxt,
                            y_next=y_next)
    return Segment(regime=regime, t_start=t_start, t_end=t_stop, y_start=y_start, y_end=y_end,
                   end_reason=reason, dense=dense)


# ---------------------------------------------------------------------------- public API
def integrate_segment(params: DiskParams, regime, t_start: float, y_start, t_max: float, *,
                      method: str = "DOP853", rtol: float = 1e-12, atol=None,
                      detect_grazing: bool = True, max_step=None) -> Segment:
    """Integrate one regime from a start state until its first exit event or ``t_max``.

    The exit events never fire at the start point itself (see the module
    docstring on arming).

    Parameters
    ----------
    params : DiskParams
    regime : Regime or str
        ``"roll"``, ``"slip+"`` or ``"slip-"``.  The start state is used as
        given: a rolling start with ``vc != 0`` keeps its ``vc`` constant, and
        an inconsistent start (``|P_r| > mu_s m g`` for rolling, ``vc``
        moving against ``s`` for a slip) is integrated as such, its exit
        function staying unarmed until it has been strictly before its
        threshold.
    t_start : float
    y_start : sequence of 4 floats
        ``(x, x_dot, theta, theta_dot)`` at ``t_start``.
    t_max : float
        Integration horizon, ``> t_start``.
    method : str
        A ``solve_ivp`` method, one of :data:`METHODS`.
    rtol : float
        Relative tolerance (scipy raises it to ``100 eps`` if lower).
    atol : float, array of 4 floats or None
        Absolute tolerance; ``None`` means :func:`default_atol` of ``y_start``
        (which differs from the one ``solve_ode`` derives from its ``y0``: pass
        ``atol`` explicitly to reproduce a segment of a ``solve_ode`` run, e.g.
        ``sol.stats["atol"]``).
    detect_grazing : bool
        Look for hidden crossings inside steps (module docstring).
    max_step : float or None
        Largest step of ``solve_ivp`` (``None``: unbounded).

    Returns
    -------
    Segment
        ``end_reason`` is ``SLIP_ONSET`` (roll -> slip), ``STICK`` or
        ``REVERSAL`` (end of a slip, per :func:`slip_end_transition`, which may
        also report ``SLIP_ONSET`` for a same-direction tie), or ``T_END``.
        ``y_end`` is the dense-output state at the located event time.  The
        ``dense`` member is an :class:`OdeSegmentDense`; its ``next_regime`` and
        ``y_next`` say how to continue.

    Raises
    ------
    ValueError
        For invalid arguments (named in the message).
    RuntimeError
        If ``solve_ivp`` fails or the state becomes non-finite.
    """
    _check_params(params)
    try:
        regime = Regime(regime)
    except ValueError:
        raise ValueError(f"regime must be 'roll', 'slip+' or 'slip-', got {regime!r}") from None
    t_start = finite_real("t_start", t_start)
    t_max = finite_real("t_max", t_max)
    if not t_max > t_start:
        raise ValueError(f"t_max must be > t_start={t_start!r}, got {t_max!r}")
    y_start = _state4("y_start", y_start)
    method = _check_method(method)
    rtol = _check_rtol(rtol)
    atol = _check_atol(atol)
    max_step = _check_max_step(max_step)
    if atol is None:
        atol = default_atol(params, y_start, rtol)
    return _integrate(_const(params), params, regime, t_start, y_start, t_max, method, rtol,
                      atol, bool(detect_grazing), max_step)


def solve_ode(params: DiskParams, t_end: float, y0=None, t0: float = 0.0, *,
              method: str = "DOP853", rtol: float = 1e-12, atol=None,
              detect_grazing: bool = True, max_segments: int = 1_000_000,
              max_step=None) -> Solution:
    """Numerical solution of the roll-slip oscillator on ``[t0, t_end]``.

    One ``solve_ivp`` call per regime segment with terminal, directional exit
    events, restarted at every switch according to MODEL.md section 6
    (:func:`initial_regime`, :func:`slip_end_transition`; a roll -> slip switch
    slips in direction ``sign(P_r)``).

    Parameters
    ----------
    params : DiskParams
    t_end : float
        End time, finite and ``> t0``.
    y0 : sequence of 4 floats or None
        Initial ``(x, x_dot, theta, theta_dot)``; default rest at ``x = L``,
        ``theta = 0``.  If the initial regime is rolling and ``vc0`` counts as
        zero (:data:`VC_REL_TOL`), ``theta_dot`` is set to ``x_dot / R``.
    t0 : float
        Start time.
    method : str
        ``solve_ivp`` method (:data:`METHODS`).
    rtol : float
        Relative tolerance.
    atol : float, array of 4 floats or None
        Absolute tolerance; ``None`` means :func:`default_atol` of ``y0``.
    detect_grazing : bool
        Detect hidden crossings inside steps (module docstring states the exact
        guarantee).  ``False`` is a naive step-end event loop.
    max_segments : int
        Guard against chattering: more segments raise ``RuntimeError``.
    max_step : float or None
        Largest ``solve_ivp`` step.

    Returns
    -------
    Solution
        ``method == "ode:" + method``; ``stats`` holds ``nfev``, ``njev``,
        ``nlu``, ``n_steps``, ``n_hidden_crossings``, ``n_segments``,
        ``wall_time`` [s], ``rtol``, ``atol`` and ``detect_grazing``.

    Raises
    ------
    ValueError
        For invalid arguments, naming the argument and its value.
    RuntimeError
        If the segment count exceeds ``max_segments`` or ``solve_ivp`` fails or
        the state becomes non-finite (message gives time and regime/state).
    """
    _check_params(params)
    t0 = finite_real("t0", t0)
    t_end = finite_real("t_end", t_end)
    if not t_end > t0:
        raise ValueError(f"t_end must be > t0={t0!r}, got {t_end!r}")
    if y0 is None:
        y = (params.L, 0.0, 0.0, 0.0)
    else:
        y = _state4("y0", y0)
    method = _check_method(method)
    rtol = _check_rtol(rtol)
    atol = _check_atol(atol)
    if isinstance(max_segments, (bool, np.bool_)) or not isinstance(max_segments, (int, np.integer)) \
            or max_segments < 1:
        raise ValueError(f"max_segments must be a positive integer, got {max_segments!r}")
    max_step = _check_max_step(max_step)
    if atol is None:
        atol = default_atol(params, y, rtol)

    wall0 = time.perf_counter()
    C = _const(params)
    regime = initial_regime(params, t0, y)
    if regime is Regime.ROLL:
        y = (y[0], y[1], y[2], y[1] / params.R)
    t = t0
    segments = []
    nfev = njev = nlu = nsteps = nhidden = 0
    while True:
        seg = _integrate(C, params, regime, t, y, t_end, method, rtol, atol,
                         bool(detect_grazing), max_step)
        segments.append(seg)
        d = seg.dense
        nfev += d.nfev
        njev += d.njev
        nlu += d.nlu
        nsteps += d.n_steps
        nhidden += int(d.hidden_crossing)
        if seg.end_reason is EndReason.T_END:
            break
        if len(segments) >= max_segments:
            raise RuntimeError(f"more than max_segments={max_segments} segments: at t={seg.t_end!r}, "
                               f"state {seg.y_end!r}, switching {seg.regime.value} -> "
                               f"{d.next_regime.value}")
        regime, y, t = d.next_regime, d.y_next, seg.t_end
    stats = {
        "nfev": nfev, "njev": njev, "nlu": nlu, "n_steps": nsteps,
        "n_hidden_crossings": nhidden, "n_segments": len(segments),
        "wall_time": time.perf_counter() - wall0, "rtol": rtol,
        "atol": atol.tolist() if isinstance(atol, np.ndarray) else atol,
        "detect_grazing": bool(detect_grazing),
    }
    return Solution(params=params, segments=tuple(segments), t0=t0, t_end=t_end,
                    method=f"ode:{method}", stats=stats)
