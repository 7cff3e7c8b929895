"""The plain ``solve_ivp`` event loop a user would write for this model, without the package's care.

:func:`plain_solve_ivp` is the benchmark's honest competitor
(``benchmarks/plain_ivp.py``, :mod:`rollslip_analytic.bench.plain_run`): the
event loop a user who knows scipy would write for the roll-slip disk.  Per
regime a right-hand side from the package's physics (``Q`` from
:func:`~rollslip_analytic.model.forces.applied_force`, the slip's friction
terms from :func:`~rollslip_analytic.model.regimes.linear_coefficients`),
event functions from :func:`~rollslip_analytic.model.forces.rolling_force`
and :func:`~rollslip_analytic.model.forces.contact_velocity`, terminal
events, and a restart at every event:

* **rolling**: two terminal events, ``P_r - mu_s m g`` crossing upward and
  ``P_r + mu_s m g`` crossing downward (``mu_s N(t)`` under a varying normal load; a
  slip's friction is then ``s mu_k N(t)``); the one that fires starts a slip in
  its direction (``sign(P_r)``);
* **slip s**: one terminal event, ``vc`` crossing zero in direction ``-s``;
  there the regime is decided the obvious way (:func:`decide_at_rest`): roll
  (stick) if ``|P_r| < mu_s m g``, else slip in direction ``sign(P_r)``;
* the initial state (at rest, ``vc = 0``) is decided in the same way.

What it does *not* do, on purpose: no scan for crossings inside a step
(``solve_ivp`` only sees sign changes between step ends, so a threshold that
``|P_r|`` crosses and re-crosses within one step is missed), no tie band around
``mu_s m g``, no tangential-touch rule, no reset of ``theta' = x'/R`` at a
stick (the state is taken as the integrator returns it).  The package's
switching rulebook (:mod:`rollslip_analytic.model.switching`, the rules of
``docs/model.md`` section 6) is not used: that is the point of the competitor.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable, NamedTuple, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..model.errors import EventSearchError, IntegrationError, SegmentLimitError
from ..model.forces import (applied_force, contact_velocity, kinetic_friction, normal_load,
                            rolling_force)
from ..model.params import DiskParams
from ..model.regimes import Regime, linear_coefficients

__all__ = ["PlainRun", "plain_solve_ivp", "plain_first_event", "decide_at_rest",
           "MAX_ZERO_SEGMENTS"]

#: Largest number of consecutive zero-length segments before the loop gives up.
MAX_ZERO_SEGMENTS = 20


@dataclasses.dataclass
class PlainRun:
    """What the plain loop produced.

    Attributes
    ----------
    switch_times : ndarray
        Times of the regime changes [s].
    switch_kinds : list of str
        ``"<before>><after>"`` per switch, e.g. ``"roll>slip+"``.
    regimes : list of Regime
        Regime of every segment (``len(switch_times) + 1`` of them).
    y_end : ndarray, shape (4,)
        State at ``t_end``.
    n_events : int
        Terminal events handled (restarts); more than the switches when an
        event is followed by the same regime.
    n_zero : int
        Zero-length segments (an event at the restart time).
    nfev, n_steps : int
        Right-hand-side evaluations and accepted steps over all calls.
    """

    switch_times: np.ndarray
    switch_kinds: list[str]
    regimes: list[Regime]
    y_end: np.ndarray
    n_events: int
    n_zero: int
    nfev: int
    n_steps: int

    @property
    def n_segments(self) -> int:
        """Number of segments (switches plus one)."""
        return len(self.regimes)


def decide_at_rest(params: DiskParams, t: float, y: Sequence[float] | np.ndarray) -> Regime:
    """The naive decision at ``vc = 0``: roll if ``|P_r| < mu_s m g``, else slip in ``sign(P_r)``.

    Parameters
    ----------
    params : DiskParams
    t : float
    y : sequence of 4 floats

    Returns
    -------
    Regime
    """
    P = rolling_force(params, t, float(y[0]), float(y[1]))
    if abs(P) < _limit(params, t):
        return Regime.ROLL
    return Regime.SLIP_POS if P > 0 else Regime.SLIP_NEG


def _limit(params: DiskParams, t: float) -> float:
    """The static limit ``mu_s N(t)`` (the constant ``mu_s m g`` for a constant load)."""
    if not params.varying_load:
        return params.static_limit
    return params.mu_s * normal_load(params, t)[0]


def _rhs(params: DiskParams, regime: Regime) -> Callable[[float, np.ndarray], list[float]]:
    """The right-hand side of the regime: ``x'' = Q / m_eff`` and ``theta'' = x''/R``
    while rolling; ``x'' = Q / m + C`` and ``theta'' = theta_acc`` in slip, ``C`` and
    ``theta_acc`` from :func:`linear_coefficients`."""
    R, m_eff, m = params.R, params.m_eff, params.m
    if regime is Regime.ROLL:
        def roll(t: float, y: np.ndarray) -> list[float]:
            a = applied_force(params, t, y[0], y[1]) / m_eff
            return [y[1], a, y[3], a / R]
        return roll
    if params.F_mean != 0.0 or params.varying_load:
        # Q already holds the preload; the friction s mu_k N(t) at each instant
        s, inertia = regime.sign, params.I

        def slip_loaded(t: float, y: np.ndarray) -> list[float]:
            fk = s * kinetic_friction(params, t)
            return [y[1], (applied_force(params, t, y[0], y[1]) - fk) / m, y[3],
                    fk * R / inertia]
        return slip_loaded
    coef = linear_coefficients(params, regime)
    C, th_acc = coef.C, coef.theta_acc

    def slip(t: float, y: np.ndarray) -> list[float]:
        return [y[1], applied_force(params, t, y[0], y[1]) / m + C, y[3], th_acc]
    return slip


def _events(params: DiskParams, regime: Regime) -> list[Callable[[float, np.ndarray], float]]:
    """Terminal events: ``P_r -/+ mu_s m g`` while rolling, ``vc`` (direction ``-s``) in
    slip ``s``."""
    lim = params.static_limit
    if regime is Regime.ROLL and params.varying_load:
        def up(t: float, y: np.ndarray) -> float:
            return rolling_force(params, t, y[0], y[1]) - _limit(params, t)

        def down(t: float, y: np.ndarray) -> float:
            return rolling_force(params, t, y[0], y[1]) + _limit(params, t)
        up.terminal, up.direction = True, 1.0       # type: ignore[attr-defined]
        down.terminal, down.direction = True, -1.0  # type: ignore[attr-defined]
        return [up, down]
    if regime is Regime.ROLL:
        def up(t: float, y: np.ndarray) -> float:
            return rolling_force(params, t, y[0], y[1]) - lim

        def down(t: float, y: np.ndarray) -> float:
            return rolling_force(params, t, y[0], y[1]) + lim
        up.terminal, up.direction = True, 1.0       # type: ignore[attr-defined]
        down.terminal, down.direction = True, -1.0  # type: ignore[attr-defined]
        return [up, down]

    def vc(t: float, y: np.ndarray) -> float:
        return contact_velocity(params, y[1], y[3])
    vc.terminal, vc.direction = True, float(-regime.sign)  # type: ignore[attr-defined]
    return [vc]


def _next_after(params: DiskParams, regime: Regime, k: int, t: float, y: np.ndarray) -> Regime:
    """The regime after event ``k`` of ``regime``: the slip of the threshold that fired while
    rolling, :func:`decide_at_rest` at the end of a slip."""
    if regime is Regime.ROLL:
        return Regime.SLIP_POS if k == 0 else Regime.SLIP_NEG
    return decide_at_rest(params, t, y)


class _Call(NamedTuple):
    """One ``solve_ivp`` call: the event (``t_event = None``: none before the horizon),
    the regime after it, the state at its end and its work."""

    t_event: float | None
    new: Regime | None
    y: np.ndarray
    nfev: int
    n_steps: int


def _call(params: DiskParams, regime: Regime, t: float, y: np.ndarray, t_max: float,
          method: str, rtol: float, atol: ArrayLike, rhs: Callable, events: list) -> _Call:
    from scipy.integrate import solve_ivp
    sol = solve_ivp(rhs, (t, t_max), y, method=method, rtol=rtol, atol=atol, events=events)
    if sol.status == -1:
        raise IntegrationError(f"solve_ivp failed at t={t!r} in {regime.value} from state "
                               f"{y.tolist()}: {sol.message}")
    work = (int(sol.nfev), len(sol.t) - 1)
    if sol.status == 0:
        return _Call(None, None, sol.y[:, -1].copy(), *work)
    k = next(i for i, te in enumerate(sol.t_events) if te.size)
    te, ye = float(sol.t_events[k][0]), np.array(sol.y_events[k][0], dtype=float)
    return _Call(te, _next_after(params, regime, k, te, ye), ye, *work)


def plain_first_event(params: DiskParams, regime: Regime, t: float, y: ArrayLike, t_max: float,
                      method: str, rtol: float, atol: ArrayLike | None = None
                      ) -> tuple[float | None, Regime | None]:
    """One ``solve_ivp`` call of the plain loop: the first event of ``regime`` from ``(t, y)``.

    Parameters
    ----------
    params : DiskParams
    regime : Regime
        The regime integrated (not re-decided at the start).
    t : float
        Start time [s].
    y : sequence of 4 floats
        Start state.
    t_max : float
        Horizon [s].
    method, rtol, atol
        As :func:`plain_solve_ivp`.

    Returns
    -------
    (float or None, Regime or None)
        The event time and the regime the loop would continue in, or
        ``(None, None)`` when no event fires before ``t_max``.

    Raises
    ------
    IntegrationError
        If ``solve_ivp`` fails.
    """
    from .numeric import default_atol
    y = np.asarray(y, dtype=float)
    if atol is None:
        atol = default_atol(params, y.tolist(), rtol)
    c = _call(params, regime, t, y, t_max, method, rtol, atol, _rhs(params, regime),
              _events(params, regime))
    return c.t_event, c.new


def plain_solve_ivp(params: DiskParams, t_end: float, method: str = "DOP853",
                    rtol: float = 1e-8, atol: ArrayLike | None = None,
                    y0: ArrayLike | None = None, t0: float = 0.0,
                    max_events: int = 200_000) -> PlainRun:
    """Integrate the disk by the plain ``solve_ivp`` event loop of the module docstring.

    Parameters
    ----------
    params : DiskParams
    t_end : float
        End of the span [s], ``> t0``.
    method : str
        ``solve_ivp`` method.
    rtol : float
        Relative tolerance, ``> 0``.
    atol : float or array_like of 4, optional
        Absolute tolerances; default
        :func:`~rollslip_analytic.check.numeric.default_atol` (``rtol`` times a
        scale per component).
    y0 : sequence of 4 floats, optional
        Initial state; default rest at ``x = L``, ``theta = 0``.
    t0 : float
        Start time [s].
    max_events : int
        Guard against runaway switching.

    Returns
    -------
    PlainRun

    Raises
    ------
    ValueError
        For ``t_end <= t0`` or ``rtol <= 0`` (before any work).
    IntegrationError
        ``solve_ivp`` failed (time, regime and state in the message).
    SegmentLimitError
        More than ``max_events`` events.
    EventSearchError
        More than :data:`MAX_ZERO_SEGMENTS` zero-length segments in a row.
    """
    from .numeric import default_atol
    if not (math.isfinite(t0) and math.isfinite(t_end) and t_end > t0):
        raise ValueError(f"t_end must be finite and > t0, got t0={t0!r}, t_end={t_end!r}")
    if not rtol > 0:
        raise ValueError(f"rtol must be > 0, got {rtol!r}")
    y = np.array([params.L, 0.0, 0.0, 0.0] if y0 is None else y0, dtype=float)
    if atol is None:
        atol = default_atol(params, y.tolist(), rtol)
    rhs = {r: _rhs(params, r) for r in Regime}
    events = {r: _events(params, r) for r in Regime}
    t = float(t0)
    regime = decide_at_rest(params, t, y)
    regimes, times, kinds = [regime], [], []
    n_events = n_zero = zero_run = nfev = n_steps = 0
    while True:
        c = _call(params, regime, t, y, t_end, method, rtol, atol, rhs[regime], events[regime])
        nfev += c.nfev
        n_steps += c.n_steps
        if c.t_event is None or c.new is None:
            y = c.y
            break
        te, new = c.t_event, c.new
        n_events += 1
        if n_events > max_events:
            raise SegmentLimitError(f"more than {max_events} events by t={te!r}")
        if te <= t:
            n_zero += 1
            zero_run += 1
            if zero_run > MAX_ZERO_SEGMENTS:
                raise EventSearchError(f"{zero_run} zero-length segments in a row at t={te!r} "
                                       f"({regime.value} -> {new.value}), state {c.y.tolist()}")
        else:
            zero_run = 0
        if new is not regime:
            times.append(te)
            kinds.append(f"{regime.value}>{new.value}")
            regimes.append(new)
        t, y, regime = te, c.y, new
    return PlainRun(np.array(times, dtype=float), kinds, regimes, y, n_events, n_zero, nfev,
                    n_steps)
