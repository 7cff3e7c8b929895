"""The exact piecewise solver: regime -> closed form -> next event -> switching rule.

Every regime decision is taken by :mod:`rollslip_analytic.model.switching`
(the rulebook shared with the numerical cross-check; ``docs/model.md``,
"Switching rules"); this module only integrates the closed forms and locates
the events:

* the initial regime is ``initial_regime``; a segment that starts at
  ``vc = 0`` (every switch, and an initial ``vc0`` that counts as zero) starts
  with ``theta' = x'/R`` exactly (``start_state``);
* at every located exit event ``next_regime`` says what follows.  It may say
  the event is no end, and the same regime goes on, its scan resumed from the
  event point:

  - **tangential touch** while rolling: ``|P_r|`` reaches ``mu_s m g`` with a
    rate at rounding level and its curvature pointing inward (e.g. released at
    rest exactly on the friction limit with ``c = F = 0``, where ``|P_r|``
    touches the limit at every turning point): a tangential touch rolls on.  A
    real overshoot, however thin (tested down to ``1e-10`` of the threshold),
    still starts a slip;
  - a slip end whose tie points back into the same slip (``mu_k`` within the
    tie band of ``mu_s``, where ``vc`` starts quadratically and can touch 0 at
    rounding level).  So does a located zero of ``vc`` where ``s vc`` is
    rising (by more than rounding): the event is directional.

  A no-end event the scan cannot leave at once is taken as a real end (a slip
  sticks; a touch slips in direction ``sign(P_r)``), so no segment has zero
  length.
* ``mu_s = 0`` (frictionless contact): the rulebook rolls only where ``P_r``
  vanishes identically (no forcing, at the equilibrium ``x = L``, ``x' = 0``),
  since a roll with a zero friction cone lasts only while ``P_r = 0``; such a
  rolling segment has no exit (``frictionless_rest``: the closed form is the
  constant equilibrium) and lasts to ``t_end``.  Everywhere else it slips, in
  direction ``sign(P_r)`` or that of its first non-zero derivative, so no roll
  has zero length.
* an event located exactly at ``t_end`` is taken: the run ends with a zero-length
  segment (``T_END``) in the regime that follows it.
* ``mu_s == mu_k`` is allowed; ``mu_s < mu_k`` is rejected by :class:`DiskParams`.
* Guards: more than ``max_segments`` segments raise :class:`SegmentLimitError`;
  more than :data:`_MAX_RESUME` no-end events in one segment, or more than
  ``MAX_ZERO_RUN`` zero-length segments in a row (``model.switching.RunGuard``), raise
  :class:`EventSearchError`; a non-finite state raises ``FloatingPointError``.
  Each message gives the time, regime and state.

Implementation: the loop is compiled (:mod:`._run`, numba) and fills arrays in
chunks; this module checks the arguments, applies ``keep`` between chunks and
builds the :class:`~rollslip_analytic.solution.Solution`.  Faults come back as
status codes and are raised here as the documented exceptions.
"""

from __future__ import annotations

import math
import os
import time
import warnings
from typing import Any, Callable

import numpy as np

from . import _run
from ._variants import has_harmonics
from .closed_form import ClosedForm
from .events import REFINE_METHODS, ScanStats, fault
from .layout import COEF_COLUMNS, N_CF, regime_table
from ..model.errors import EventSearchError, RunTooLargeError, SegmentLimitError
from ..model.inputs import (check_max_segments, check_params, check_state, check_time_span,
                            default_max_segments)
from ..model.packed import params_vector
from ..model.params import DiskParams, finite_real
from ..model.regimes import Regime
from ..model.switching import MAX_RESUME, State, run_start
from ..solution import EndReason, Segment, SegmentTable, Solution
from .table_dense import CLOSED_FORM

__all__ = ["solve", "advance_segment", "BYTES_PER_SEGMENT"]

#: The rulebook's progress guard (a module global, so tests can lower it).
_MAX_RESUME = MAX_RESUME

_REGIMES = (Regime.ROLL, Regime.SLIP_POS, Regime.SLIP_NEG)
_REASONS = (EndReason.SLIP_ONSET, EndReason.STICK, EndReason.REVERSAL, EndReason.T_END)
_CODE = {r: i for i, r in enumerate(_REGIMES)}
#: Memory a kept segment takes in a Solution: times, start and end states, the
#: closed-form coefficients (float64) and the regime and end-reason codes.
BYTES_PER_SEGMENT = 8 * (2 + 4 + 4 + len(COEF_COLUMNS)) + 2
_FIRST_CHUNK, _LARGEST_CHUNK = 1024, 1 << 16
#: Fraction of the available memory a run with ``keep="all"`` may plan to fill.
_MEMORY_SHARE = 0.5

#: The output arrays of one chunk of segments.
Chunk = dict[str, np.ndarray]


def _method(refine: str) -> int:
    method = REFINE_METHODS.get(refine) if isinstance(refine, str) else None
    if method is None:
        raise ValueError(f"refine must be 'newton' or 'brentq', got {refine!r}")
    return method


# ---------------------------------------------------------------------- one segment
def advance_segment(params: DiskParams, regime: Regime, t_start: float, y_start: State,
                    t_max: float,
                    *, vc_start: float | None = None, refine: str = "newton",
                    stats: ScanStats | None = None) -> Segment:
    """Integrate one regime exactly from ``(t_start, y_start)`` to its first exit
    event or to ``t_max``.  The returned segment's ``end_reason`` says what
    comes next (:func:`~rollslip_analytic.model.switching.next_regime` gives the regime)."""
    regime = Regime(regime)
    method = _method(refine)
    x0, v0, th0, thd0 = (float(v) for v in y_start)
    err = np.zeros(_run.N_ERR)
    cf = np.empty(N_CF)
    y_end = np.empty(4)
    counts = (stats or ScanStats()).counts
    RC = regime_table(params)
    advance = _run.advance if has_harmonics(RC) else _run.advance_plain
    status, t_end, reason, _ = advance(
        params_vector(params), RC, _CODE[regime], float(t_start), x0, v0,
        th0, thd0, float(t_max), 0.0 if vc_start is None else float(vc_start),
        vc_start is not None, method, _MAX_RESUME, counts, err, cf, y_end)
    if status != _run.OK:
        raise fault(status, err, regime.value, float(t_start), (x0, v0, th0, thd0),
                    _MAX_RESUME)
    ye = (float(y_end[0]), float(y_end[1]), float(y_end[2]), float(y_end[3]))
    return Segment._trusted(regime, float(t_start), float(t_end), (x0, v0, th0, thd0), ye,
                            _REASONS[reason],
                            ClosedForm._from_record(params, regime, cf))


# ---------------------------------------------------------------------- the run
def _new_chunk(n: int) -> Chunk:
    return {"t_start": np.empty(n), "t_end": np.empty(n), "regime": np.empty(n, np.int8),
            "end_reason": np.empty(n, np.int8), "y_start": np.empty((n, 4)),
            "y_end": np.empty((n, 4)), "coef": np.empty((n, len(COEF_COLUMNS)))}


def _trim(chunk: Chunk, n: int, start: int = 0) -> Chunk:
    return {k: v[start:n] for k, v in chunk.items()}


def _available_memory() -> float | None:
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):   # not a POSIX system that says
        return None


def _check_keep(keep: Any, params: DiskParams) -> float | Callable[[Chunk], Any] | None:
    """``keep`` as ``None`` (everything), a window length [s] or a callable."""
    if isinstance(keep, str):
        if keep == "all":
            return None
        raise ValueError(f"keep must be 'all', a number of periods or a callable, got {keep!r}")
    if callable(keep):
        return keep
    n = finite_real("keep", keep)
    if not n > 0.0:
        raise ValueError(f"keep must be a positive number of periods, got {keep!r}")
    if not math.isfinite(params.period):
        raise ValueError("keep as a number of forcing periods needs omega > 0, got omega = 0")
    return n * params.period


def solve(params: DiskParams, t_end: float, y0: State | None = None, t0: float = 0.0, *,
          max_segments: int | None = None, refine: str = "newton", keep: Any = "all",
          progress: Callable[[float], Any] | None = None) -> Solution:
    """Exact motion of the roll-slip disk on ``[t0, t_end]``.

    Parameters
    ----------
    params : DiskParams
    t_end : float
        End of the time span [s]; must be finite and greater than ``t0``.
    y0 : sequence of 4 floats, optional
        ``(x, x_dot, theta, theta_dot)`` at ``t0``; default rest at ``x = L``,
        ``theta = 0`` (rolling).
    t0 : float
        Start time [s].  The forcing is ``F sin(omega t)`` in absolute time.
    max_segments : int, optional
        Guard against runaway switching; default
        :func:`~rollslip_analytic.model.inputs.default_max_segments` (``10000``
        plus 100 per period of the fastest time scale in the span).
    refine : {"newton", "brentq"}
        Root refinement of event brackets (see :mod:`rollslip_analytic.exact.events`).
    keep : "all", float or callable
        Which segments the returned solution keeps: ``"all"`` (default); a number
        ``N``: the segments that reach into the last ``N`` forcing periods (the
        solution then starts at the first kept segment's start); or a callable,
        which receives every chunk of segments as it is computed (a dict of arrays
        ``t_start, t_end, regime, end_reason, y_start, y_end, coef``; regime and end
        reason as the integer codes of :mod:`rollslip_analytic.model.packed`) and the
        returned solution keeps only the last segment.  With ``"all"``, a run whose
        segments are estimated (after the first chunk) to need more than half of the
        available memory raises :class:`~rollslip_analytic.model.errors.RunTooLargeError`.
    progress : callable, optional
        Called with the fraction of the time span done after every chunk of segments.

    Returns
    -------
    Solution
        Backed by a :class:`~rollslip_analytic.solution.SegmentTable` (struct of
        arrays, with the closed-form coefficients) evaluated by the compiled kernel;
        ``segments`` are views whose ``dense`` is a
        :class:`~rollslip_analytic.exact.closed_form.ClosedForm`.

    Raises
    ------
    ValueError
        For a bad ``t0``, ``t_end``, ``y0``, ``max_segments``, ``refine`` or ``keep``,
        before any work.
    SegmentLimitError
        More than ``max_segments`` segments (time, regime and state in the message).
    EventSearchError
        The event search or the switching rules cannot make progress.
    FloatingPointError
        A non-finite state (time, regime and state in the message).
    RunTooLargeError
        The kept segments would not fit in memory (see ``keep``).
    """
    check_params(params)
    t0f, tef = check_time_span(t0, t_end)
    y = check_state(params, y0)
    method = _method(refine)
    window = _check_keep(keep, params)
    if max_segments is None:
        max_segments = default_max_segments(params, tef - t0f)
    else:
        max_segments = check_max_segments(max_segments)

    wall = time.perf_counter()
    P, RC = params_vector(params), regime_table(params)
    # the harmonic-capable run loop is compiled only for a model with extra harmonics
    run_chunk = _run.run_chunk if has_harmonics(RC) else _run.run_chunk_plain
    regime, ys, vc_zero = run_start(params, t0f, y)
    run = np.zeros(_run.N_RUNSTATE)
    run[0], run[1:5] = t0f, ys
    run[6] = 1.0 if (vc_zero and regime.is_slip) else 0.0
    run[7] = _CODE[regime]
    counts = np.zeros(3, dtype=np.int64)
    err = np.zeros(_run.N_ERR)
    cf = np.empty(N_CF)
    parts: list[Chunk] = []
    size = _FIRST_CHUNK
    n_total = 0
    while True:
        chunk = _new_chunk(size)
        status, n = run_chunk(P, RC, method, tef, max_segments, _MAX_RESUME, run,
                              chunk["t_start"], chunk["t_end"], chunk["regime"],
                              chunk["end_reason"], chunk["y_start"], chunk["y_end"],
                              chunk["coef"], counts, err, cf)
        part = _trim(chunk, n)
        n_total += n
        if status not in (_run.DONE, _run.FULL):
            _raise(status, err, max_segments)
        if callable(window):
            window(part)
            parts = [_trim(part, n, n - 1)] if n else parts
        else:
            parts.append(part)
            if window is not None:
                parts = _keep_window(parts, float(run[0]) - window)
        if progress is not None:
            progress((float(run[0]) - t0f) / (tef - t0f) if status == _run.FULL else 1.0)
        if status == _run.DONE:
            break
        if n_total == n and not callable(window):     # after the first chunk
            _check_memory(n_total, float(run[0]), t0f, tef, window)
        size = min(2 * size, _LARGEST_CHUNK)
    wall = time.perf_counter() - wall
    table = (parts[0] if len(parts) == 1 else
             {k: np.concatenate([p[k] for p in parts]) for k in parts[0]})
    # own arrays (a view of a chunk would keep the whole chunk alive)
    table = {k: (v.copy() if v.base is not None else v) for k, v in table.items()}
    return _solution(params, table, tef, wall, counts)


def _keep_window(parts: list[Chunk], t_from: float) -> list[Chunk]:
    """The chunks' segments that end after ``t_from`` (a window of the last periods)."""
    out = []
    for p in parts:
        if p["t_end"].size and p["t_end"][-1] > t_from:
            first = int(np.searchsorted(p["t_end"], t_from, side="right"))
            out.append(_trim(p, p["t_end"].size, first))
    return out


def _check_memory(n_done: int, t_now: float, t0: float, t_end: float,
                  window: float | None) -> None:
    """Raise :class:`RunTooLargeError` when the run's segments, extrapolated from the
    first chunk, would need more than :data:`_MEMORY_SHARE` of the available memory;
    with a window (``keep=<periods>``), warn when the window's segments would."""
    avail = _available_memory()
    if avail is None or not t_now > t0:
        return
    rate = n_done / (t_now - t0)
    if window is not None:
        kept = rate * min(window, t_end - t0)
        if kept * BYTES_PER_SEGMENT * 2.0 > _MEMORY_SHARE * avail:
            warnings.warn(f"keep={window / 1.0:.6g} s of segments is about {kept:.3g} segments "
                          f"({kept * BYTES_PER_SEGMENT * 2.0 / 1e9:.3g} GB while they are "
                          f"joined), more than half of the {avail / 1e9:.3g} GB of memory "
                          f"available", ResourceWarning, stacklevel=3)
        return
    estimate = rate * (t_end - t0)
    need = estimate * BYTES_PER_SEGMENT * 2.0     # the chunks and their concatenation
    if need > _MEMORY_SHARE * avail:
        raise RunTooLargeError(
            f"this run would keep about {estimate:.3g} segments ({need / 1e9:.3g} GB with "
            f"the copy made at the end; extrapolated from the first {n_done} segments, which "
            f"reach t={t_now!r} of [{t0!r}, {t_end!r}]), more than half of the "
            f"{avail / 1e9:.3g} GB of memory available; keep fewer with keep=<periods> or "
            f"stream them with keep=<callable>")


def _raise(status: int, err: np.ndarray, max_segments: int) -> None:
    r = _REGIMES[int(err[8])].value
    t, y = float(err[9]), (float(err[10]), float(err[11]), float(err[12]), float(err[13]))
    if status == _run.E_SEGLIMIT:
        raise SegmentLimitError(
            f"more than max_segments={max_segments} segments: stopped at t={t!r} in "
            f"regime {r} with state {y!r}")
    if status == _run.E_CHATTER:
        raise EventSearchError(
            f"the switching rules chatter: {int(err[0])} zero-length segments in a row "
            f"at t={t!r}, last regime {r}, state {y!r}")
    raise fault(status, err, r, t, y, _MAX_RESUME)


def _solution(params: DiskParams, table: Chunk, t_end: float, wall: float,
              counts: np.ndarray) -> Solution:
    # the kernel's columns: float64/int8, C-contiguous, finite (checked as they were made),
    # tiling [t0, t_end] by construction
    return Solution._trusted_table(
        params, SegmentTable._trusted(**table), float(table["t_start"][0]), t_end,
        "analytic", CLOSED_FORM, {"n_eval": int(counts[0]), "n_skip": int(counts[1]),
                                  "n_refine": int(counts[2]), "wall_time": wall})
