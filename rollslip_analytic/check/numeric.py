"""Independent numerical cross-check: event-driven ODE integration with scipy.

:func:`solve_ode` integrates the dimensional equations of motion
(``docs/model.md``, "Equations") with :func:`scipy.integrate.solve_ivp`, one
call per regime segment (segments longer than
:data:`~rollslip_analytic.check.ode_segment.CHUNK_PERIODS` periods take
several calls when grazing detection is on).  It is independent of the
closed-form solver: it never imports :mod:`rollslip_analytic.exact`.  Its
independence lies in the *integration and event location*
(:mod:`~rollslip_analytic.check.ode_segment`,
:mod:`~rollslip_analytic.check.ode_events`, which states the grazing
guarantee); the *rules* that decide regimes are the package's one rulebook,
:mod:`rollslip_analytic.model.switching`, shared with the exact solver, and
the forces come from :mod:`rollslip_analytic.model.forces`:

* the initial regime is ``initial_regime``; a start whose ``vc0`` counts as
  zero, and every switch, starts with ``theta' = x'/R`` exactly
  (``start_state``);
* at every located exit event ``after_event`` says what follows.  A
  **tangential touch** of the friction limit while rolling (``|P_r|`` arrives
  with a rate at the integration's accuracy and its curvature inward) rolls
  on, and a slip end whose tie points back into the same slip continues the
  slip: the segment is integrated on from the event.
* ``mu_s = 0`` (frictionless contact): rolling only where ``P_r`` vanishes
  identically (no forcing, at the equilibrium ``x = L``, ``x' = 0``), as a
  roll with a zero friction cone lasts only while ``P_r = 0``; that roll has no
  exit (the rulebook's ``frictionless_rest``, asked at its start) and lasts to
  ``t_end``.  Everywhere else it slips, in direction ``sign(P_r)`` or that of
  its first non-zero derivative, so no roll has zero length.

The same contract as the exact solver: the same argument checks and messages
(:mod:`rollslip_analytic.model.inputs`), :class:`SegmentLimitError` for the
segment guard, :class:`EventSearchError` when the switching makes no progress,
:class:`IntegrationError` when ``solve_ivp`` fails, ``FloatingPointError`` for
a non-finite state; each message gives time, regime and state.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from ..model.inputs import (check_max_segments, check_params, check_state, check_time_span,
                            default_max_segments)
from ..model.params import DiskParams, finite_real
from ..model.regimes import Regime
from ..model.switching import RunGuard, run_start, touch_rel
from ..solution import EndReason, Segment, Solution, State
from .ode_events import SUBSTEPS_PER_PERIOD
from .ode_segment import OdeSegmentDense, _const, integrate_regime
from .scales import forcing_size, friction_size

__all__ = ["METHODS", "SUBSTEPS_PER_PERIOD", "OdeSegmentDense", "default_atol",
           "integrate_segment", "solve_ode"]

#: ``solve_ivp`` methods accepted by this module.
METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


# ---------------------------------------------------------------------------- arguments
def _check_method(method: Any) -> str:
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return method


def _check_rtol(rtol: Any) -> float:
    try:
        r = float(rtol)
    except (TypeError, ValueError):
        raise ValueError(f"rtol must be a positive number, got {rtol!r}") from None
    if not (math.isfinite(r) and r > 0.0):
        raise ValueError(f"rtol must be a positive finite number, got {rtol!r}")
    return r


def _check_atol(atol: Any) -> float | np.ndarray | None:
    if atol is None:
        return None
    try:
        arr = np.asarray(atol, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"atol must be a positive number or 4 positive numbers, got {atol!r}") from None
    if arr.shape not in ((), (4,)) or not np.all(np.isfinite(arr)) or not np.all(arr > 0.0):
        raise ValueError(f"atol must be a positive number or 4 positive numbers, got {atol!r}")
    return float(arr) if arr.shape == () else arr.copy()


def _check_max_step(max_step: Any) -> float:
    if max_step is None:
        return math.inf
    try:
        ms = float(max_step)
    except (TypeError, ValueError):
        raise ValueError(f"max_step must be None or a positive number, got {max_step!r}") from None
    if not ms > 0.0 or math.isnan(ms):
        raise ValueError(f"max_step must be None or a positive number, got {max_step!r}")
    return ms


def default_atol(params: DiskParams, y0: Sequence[float], rtol: float) -> np.ndarray:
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
        largest of ``|F|/k`` (static deflection under the forcing; with a
        preload or harmonics the bound ``(|F| + |F_mean| + sum |A_j|)/k``,
        :func:`~rollslip_analytic.check.scales.forcing_size`),
        ``mu_k m g/k`` (static deflection under kinetic friction, the size of
        the slip equilibrium shift; with a varying normal load
        ``mu_k (N_mean + sum |B_j|)/k``,
        :func:`~rollslip_analytic.check.scales.friction_size`), ``|x0 - L|`` and
        ``max(|x_dot0|, R |theta_dot0|)/w`` (initial amplitude), with a floor of
        ``1e-9 L``.  These scales are deliberately no larger than the motion,
        so ``atol`` only matters near zero crossings of a component; ``x``
        itself is of size ``L`` and is controlled by ``rtol``.
    """
    x, v, _th, w_dot = (float(a) for a in y0)
    w = max(params.omega, params.w_roll)
    Y = max(forcing_size(params) / params.k, friction_size(params) / params.k,
            abs(x - params.L),
            max(abs(v), params.R * abs(w_dot)) / w, 1e-9 * params.L)
    return rtol * np.array([Y, w * Y, Y / params.R, w * Y / params.R])



# ---------------------------------------------------------------------------- public API
def integrate_segment(params: DiskParams, regime: Regime, t_start: float, y_start: State,
                      t_max: float, *, method: str = "DOP853", rtol: float = 1e-12,
                      atol: ArrayLike | None = None, detect_grazing: bool = True,
                      max_step: float | None = None) -> Segment:
    """Integrate one regime from a start state until its first exit event or ``t_max``.

    The exit events never fire at the start point itself (see
    :mod:`~rollslip_analytic.check.ode_events` on arming), and events the
    rulebook calls no end are passed over.

    Parameters
    ----------
    params : DiskParams
    regime : Regime or str
        ``"roll"``, ``"slip+"`` or ``"slip-"``.  The start state is used as
        given: a rolling start with ``vc != 0`` keeps its ``vc`` constant, and
        an inconsistent start (``|P_r| > mu_s N(t)`` for rolling, ``vc``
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
        Look for hidden crossings inside steps.
    max_step : float or None
        Largest step of ``solve_ivp`` (``None``: unbounded).

    Returns
    -------
    Segment
        ``end_reason`` is ``SLIP_ONSET`` (ends a rolling segment), ``STICK`` or
        ``REVERSAL`` (end a slip), or ``T_END``.  ``y_end`` is the dense-output
        state at the located event time.  The ``dense`` member is an
        :class:`OdeSegmentDense`; its ``next_regime`` and ``y_next`` say how to
        continue.

    Raises
    ------
    ValueError
        For invalid arguments (named in the message).
    IntegrationError, FloatingPointError, EventSearchError
        If ``solve_ivp`` fails, the state becomes non-finite or the switching
        makes no progress (time, regime and state in the message).
    """
    check_params(params)
    try:
        regime = Regime(regime)
    except ValueError:
        raise ValueError(f"regime must be 'roll', 'slip+' or 'slip-', got {regime!r}") from None
    t_start = finite_real("t_start", t_start)
    t_max = finite_real("t_max", t_max)
    if not t_max > t_start:
        raise ValueError(f"t_max must be > t_start={t_start!r}, got {t_max!r}")
    y_start = check_state(params, y_start, "y_start")
    method = _check_method(method)
    rtol = _check_rtol(rtol)
    atol = _check_atol(atol)
    max_step = _check_max_step(max_step)
    if atol is None:
        atol = default_atol(params, y_start, rtol)
    return integrate_regime(params, regime, t_start, y_start, t_max, method, rtol, atol,
                            bool(detect_grazing), max_step, touch_rel(rtol))


def solve_ode(params: DiskParams, t_end: float, y0: ArrayLike | None = None, t0: float = 0.0, *,
              method: str = "DOP853", rtol: float = 1e-12, atol: ArrayLike | None = None,
              detect_grazing: bool = True, max_segments: int | None = None,
              max_step: float | None = None) -> Solution:
    """Numerical solution of the roll-slip oscillator on ``[t0, t_end]``.

    One ``solve_ivp`` call per regime segment with terminal, directional exit
    events, restarted at every switch as the rulebook
    (:mod:`rollslip_analytic.model.switching`) says; a tangential touch of the
    friction limit rolls on (module docstring).

    Parameters
    ----------
    params : DiskParams
    t_end : float
        End time, finite and ``> t0``.
    y0 : sequence of 4 floats or None
        Initial ``(x, x_dot, theta, theta_dot)``; default rest at ``x = L``,
        ``theta = 0``.  If ``vc0`` counts as zero
        (:func:`~rollslip_analytic.model.switching.vc_is_zero`), ``theta_dot``
        is set to ``x_dot / R``.
    t0 : float
        Start time.
    method : str
        ``solve_ivp`` method (:data:`METHODS`).
    rtol : float
        Relative tolerance.
    atol : float, array of 4 floats or None
        Absolute tolerance; ``None`` means :func:`default_atol` of ``y0``.
    detect_grazing : bool
        Detect hidden crossings inside steps
        (:mod:`~rollslip_analytic.check.ode_events` states the guarantee).
        ``False`` is a naive step-end event loop.
    max_segments : int, optional
        Guard against runaway switching; default
        :func:`~rollslip_analytic.model.inputs.default_max_segments`, as for
        the exact solver.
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
        For invalid arguments, naming the argument and its value (the same
        checks and messages as the exact solver).
    SegmentLimitError
        More than ``max_segments`` segments (time, regime and state).
    EventSearchError
        The switching makes no progress (time, regime and state).
    IntegrationError, FloatingPointError
        ``solve_ivp`` fails, or the state becomes non-finite.
    """
    check_params(params)
    t0, t_end = check_time_span(t0, t_end)
    y = check_state(params, y0)
    method = _check_method(method)
    rtol = _check_rtol(rtol)
    atol = _check_atol(atol)
    if max_segments is None:
        max_segments = default_max_segments(params, t_end - t0)
    else:
        max_segments = check_max_segments(max_segments)
    max_step = _check_max_step(max_step)
    if atol is None:
        atol = default_atol(params, y, rtol)

    wall0 = time.perf_counter()
    C = _const(params)
    rel = touch_rel(rtol)
    regime, y, _ = run_start(params, t0, y)
    t = t0
    segments: list[Segment] = []
    nfev = njev = nlu = nsteps = nhidden = 0
    guard = RunGuard(max_segments)
    while True:
        guard.before_segment(t, regime, y)
        seg = integrate_regime(params, regime, t, y, t_end, method, rtol, atol,
                               bool(detect_grazing), max_step, rel, C)
        segments.append(seg)
        d = cast(OdeSegmentDense, seg.dense)
        nfev += d.nfev
        njev += d.njev
        nlu += d.nlu
        nsteps += d.n_steps
        nhidden += int(d.hidden_crossing)
        if seg.end_reason is EndReason.T_END:
            break
        guard.after_segment(seg.t_start, seg.t_end, regime, seg.y_end)
        # not T_END: the dense output names the regime and state that follow
        regime, y, t = cast(Regime, d.next_regime), cast(State, d.y_next), seg.t_end
    stats = {
        "nfev": nfev, "njev": njev, "nlu": nlu, "n_steps": nsteps,
        "n_hidden_crossings": nhidden, "n_segments": len(segments),
        "wall_time": time.perf_counter() - wall0, "rtol": rtol,
        "atol": atol.tolist() if isinstance(atol, np.ndarray) else atol,
        "detect_grazing": bool(detect_grazing),
    }
    return Solution(params=params, segments=tuple(segments), t0=t0, t_end=t_end,
                    method=f"ode:{method}", stats=stats)
