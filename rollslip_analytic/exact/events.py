"""Event location with a proof: no crossing of the exit threshold is ever skipped.

Exit functions (``docs/model.md``, section 6)
-----------------------------------
* Rolling ends when ``|P_r|`` reaches the friction limit ``mu_s N(t)`` (``mu_s m g``
  by default).  Two smooth functions are watched, ``f+ = P_r - mu_s N(t)`` and
  ``f- = -P_r - mu_s N(t)``; the event is the first time either reaches 0 from
  below.  With a varying normal load both are still exponential polynomials
  (:mod:`rollslip_analytic.exact._harm`), and the scan works on them as they are:
  values, slopes and derivative bounds of ``+-P_r - mu_s N(t)`` (the limit's own
  bounds added to those of ``P_r``), never of ``P_r`` alone.
* Slip ``s`` ends when ``s vc`` decreases through 0; we watch ``g = -s vc``,
  which is ``<= 0`` at the start, and the event is the first time ``g`` reaches
  0 from below after the start.

The scan and its guarantee
--------------------------
From a point ``sigma_i`` where an exit function has value ``f < 0`` and slope
``f'``, and with a rigorous bound ``M2 >= |f''|`` on ``[sigma_i, sigma_i + H]``
(from :meth:`ClosedForm.derivative_bound`, built from the closed form's own
coefficients), Taylor's theorem gives::

    f(sigma_i + d) <= f + f' d + M2 d^2 / 2 < 0   for 0 <= d < d* ,
    d* = 2|f| / (f' + sqrt(f'^2 + 2 M2 |f|)).

The scan advances by ``min(d*, H)``, so every step is *proven* free of
crossings, however thin the overshoot that follows it (the near-grazing slip
onsets of ``docs/model.md``, section 7).  Steps shrink only next to the threshold and
grow again after an extremum is passed.  The lower Taylor bound
``f + f' d - M2 d^2/2`` proves a crossing once it reaches 0 at some
``d_lo <= H``; ``[sigma_i + d*, sigma_i + d_lo]`` is then a bracket whose left
end is proven crossing-free, so the root found in it is the *first* crossing.

During rolling the response is ``Re(e^{i omega s}(a + b e^{-a1 s}))``, whose
slowly varying amplitude ``|a + b e^{-a1 s}|`` changes at most
``|b||a1| e^{-p s/2}`` per second: whole stretches of periods where that
amplitude stays below ``mu_s m g`` are skipped without evaluating the state,
and a decayed transient (a global bound below the threshold) ends the scan.

**Guarantee.**  In exact arithmetic no crossing is missed.  In float64 the exit
function is evaluated with an absolute error of a few ulps of the largest term
in it (about ``1e-16`` relative to ``mu_s m g``); every crossing whose
overshoot exceeds that error is found, and an overshoot smaller than it is a
tie whichever way it is decided.  Bounds carry a relative safety factor
``1 + 1e-9``.  Tests check overshoots down to ``1e-10`` of the threshold.

The guarantee holds unchanged for a moving limit ``mu_s N(t)`` and for shear
harmonics: the Taylor bounds are those of ``+-P_r - mu_s N(t)`` (each harmonic's
part bounded by its own amplitude, ``exact/_harm_bounds.py``), so a crossing is
found wherever ``|P_r| - mu_s N(t)`` has its worst margin, also while ``|P_r|``
falls and well after its peak (``tests/exact/test_harmonic_graze.py``: overshoots
down to ``1e-12`` of the limit, 0.12 periods after the peak of ``|P_r|``).  The
envelope skip uses the lowest limit ``mu_s (N_mean - sum |B_j|)`` and adds the
harmonics' particular parts to the envelope.

Starting on the boundary
------------------------
A slip starts with ``vc = 0`` (and, for ``mu_s == mu_k``, ``vc' = 0``: ``vc``
grows quadratically).  Its first interval is proven by the Taylor bound at the
start (:func:`~rollslip_analytic.exact.taylor.start_step`); a slope of rounding size pointing outward is passed
over only if the excursion it allows is below the exit function's evaluation
error, and a real outward slope ends the segment at once.  Next to such a start
``vc`` is itself at rounding level, and its sign can flip on noise; the solver
therefore checks every located slip end with the exact derivative (the event is
directional: ``s vc`` must be decreasing) and resumes the scan from a point
where it is rising (``sigma_from``).

Refinement
----------
The bracket is refined by a safeguarded Halley iteration (bisection whenever
a step leaves the bracket), using the exact derivatives of the exit function,
to a width of ``4 eps |t|`` (``t`` the absolute time), or with Brent's method
(inverse quadratic interpolation, secant and bisection, the algorithm of
``scipy.optimize.brentq``, compiled here) at the same tolerance when
``refine="brentq"``.
The returned time is the bracket's right end, where the exit function is
``>= 0``: the new regime starts on the correct side of the threshold.

Faults
------
A segment whose state/force scale would overflow float64 in the scan's
arithmetic (:data:`SCALE_LIMIT`), a scan that cannot advance, and a refinement
that does not converge raise :class:`EventSearchError`; a NaN exit function
raises :class:`FloatingPointError`.  Each message names the segment's regime,
start time and start state, and why.

Implementation: the scan and the refinement are compiled (:mod:`._scan`, numba,
status codes instead of exceptions); this module is their interpreter-side
face and turns a fault code into the exception (:func:`fault`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..model.errors import EventSearchError
from ..model.switching import MAX_RESUME
from . import _run, _scan
from .closed_form import ClosedForm
from ._scan import SCALE_LIMIT
from .layout import RC_NH

__all__ = ["find_exit", "EventSearchError", "ScanStats", "SCALE_LIMIT", "fault",
           "REFINE_METHODS"]

#: ``refine`` argument -> the kernel's method code.
REFINE_METHODS = {"newton": _scan.NEWTON, "brentq": _scan.BRENT}


class ScanStats:
    """Counters of the event scan (``docs/model.md``, section 7), accumulated over
    the calls of :func:`find_exit` that share it: ``n_eval`` closed-form
    evaluations, ``n_skip`` envelope skips, ``n_refine`` refinement evaluations."""

    __slots__ = ("counts",)

    def __init__(self) -> None:
        self.counts = np.zeros(3, dtype=np.int64)

    @property
    def n_eval(self) -> int:
        """Closed-form evaluations of the scan."""
        return int(self.counts[0])

    @property
    def n_skip(self) -> int:
        """Stretches skipped on the rolling force's envelope."""
        return int(self.counts[1])

    @property
    def n_refine(self) -> int:
        """Evaluations of the bracket refinement."""
        return int(self.counts[2])


def _where(regime: str, t_start: float, y_start: Sequence[float]) -> str:
    return f"in a {regime} segment that started at t={t_start!r} from state {tuple(y_start)!r}"


def fault(status: int, err: np.ndarray, regime: str, t_start: float,
          y_start: Sequence[float], max_resume: int = MAX_RESUME) -> Exception:
    """The exception for a kernel fault ``status`` with the numbers ``err`` it left,
    in a segment of ``regime`` that started at ``(t_start, y_start)`` (``max_resume``:
    the no-end events a segment was allowed)."""
    where = _where(regime, t_start, y_start)
    e = [float(v) for v in err]
    if status == _scan.E_SCALE:
        return EventSearchError(
            f"the state/force scale {e[0]:.3g} of this segment overflows float64 in the "
            f"event scan (it must stay below {SCALE_LIMIT:.0e}; the scan squares slopes of "
            f"this size) {where}")
    if status in (_scan.E_STALL, _scan.E_STALL_NAN):
        what = "proven step" if e[0] == 0 else "proven step of the two-sided rolling scan"
        detail = f"(exit function {e[3]!r}, slope {e[4]!r}, bounds M2={e[5]!r}, M3={e[6]!r})"
        if status == _scan.E_STALL:
            return EventSearchError(f"the event scan cannot advance: the {what} is {e[2]!r} "
                                    f"at t={t_start + e[1]!r} {detail} {where}")
        return FloatingPointError(f"the event scan met a non-finite value: the {what} is "
                                  f"{e[2]!r} at t={t_start + e[1]!r} {detail} {where}")
    if status == _scan.E_TIME_NAN:
        return FloatingPointError(f"the event scan reached a non-finite local time {e[0]!r} "
                                  f"(a NaN exit function or bound) {where}")
    if status == _scan.E_MAX_ITER:
        return EventSearchError(f"the event scan made no progress after {_scan._MAX_ITER} "
                                f"points: at t={t_start + e[0]!r}, {e[1]!r} s before the end "
                                f"of the span, {where}")
    if status == _scan.E_REFINE_NAN:
        return FloatingPointError(f"the exit function is {e[1]!r} at t={t_start + e[0]!r} "
                                  f"during the event refinement {where}")
    if status == _scan.E_REFINE:
        return EventSearchError(
            f"the event refinement did not converge in {_scan._MAX_REFINE} iterations: "
            f"bracket [t={t_start + e[0]!r}, t={t_start + e[1]!r}] still wider than "
            f"{e[2]!r} s {where}")
    if status == _run.E_STATE_NAN:
        y_end = (e[1], e[2], e[3], e[4])
        return FloatingPointError(f"non-finite state {y_end!r} at t={e[0]!r} at the end of a "
                                  f"{regime} "
                                  f"segment that started at t={t_start!r} from "
                                  f"{tuple(y_start)!r}")
    if status == _run.E_RESUME:
        return EventSearchError(
            f"a {regime} segment that started at t={t_start!r} from {tuple(y_start)!r} met "
            f"more than {max_resume} rounding-level zeros of vc or tangential touches in a "
            f"row; last at t={e[0]!r}")
    return RuntimeError(f"the exact kernel returned the unknown status {status} {where}")


def find_exit(cf: ClosedForm, sigma_max: float, threshold: float, *, refine: str = "newton",
              stats: ScanStats | None = None, sigma_from: float = 0.0) -> float | None:
    """First exit time of the segment ``cf`` in local time ``(0, sigma_max]``, located
    with the guarantee of the module docstring (``docs/model.md``, sections 6 and 7).

    Parameters
    ----------
    cf : ClosedForm
        The segment's exact solution.
    sigma_max : float
        Length of the time span left [s].
    threshold : float
        ``mu_s N_mean`` [N] (``mu_s m g`` by default; used by rolling segments, which add
        the harmonic part of a varying normal load themselves).
    refine : {"newton", "brentq"}
        Bracket refinement (see the module docstring).
    stats : ScanStats, optional
        Counters to accumulate into.
    sigma_from : float
        Local time to scan from (default the start).  A slip scan resumed at an
        earlier event that was no slip end (a rounding-level zero of ``vc`` where
        ``s vc`` is rising, or a tie pointing back into the slip) treats that point
        as its start on the boundary.

    Returns
    -------
    float or None
        Local time of the event, or ``None`` if the segment reaches
        ``sigma_max`` without one.

    Raises
    ------
    ValueError
        For an unknown ``refine``.
    EventSearchError
        When the segment's state/force scale is beyond :data:`SCALE_LIMIT` (its
        squares would overflow float64), when the scan cannot advance or the
        refinement does not converge.  The message names the segment's regime,
        start time and start state, and why.
    FloatingPointError
        When the exit function or its bounds turn out NaN.
    """
    method = REFINE_METHODS.get(refine)
    if method is None:
        raise ValueError(f"refine must be 'newton' or 'brentq', got {refine!r}")
    counts = (stats or ScanStats()).counts
    err = np.zeros(_run.N_ERR)
    scan = _scan.find_exit if cf._row[RC_NH] != 0.0 else _scan.find_exit_plain
    status, sig = scan(cf._row, cf._cf, float(sigma_max), float(threshold), method,
                       float(sigma_from), counts, err)
    if status == _scan.EVENT:
        return float(sig)
    if status == _scan.NONE:
        return None
    raise fault(status, err, cf.regime.value, cf.t_start, cf.y_start)
