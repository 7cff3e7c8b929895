"""The switching rulebook: which regime follows a state, written once.

Every solver of the package (the exact one and the numerical cross-check) and
the property suite's referee decide regimes through these functions; they
differ in how they integrate and locate events, never in the rules.  The rules
(``docs/model.md``, "Switching rules"):

* **Frictionless contact** (``mu_s = 0``, hence ``mu_k = 0``;
  :func:`frictionless_decision`), tested before everything else.  The friction
  cone is the single point ``P_r = 0``, so a roll is consistent only for as long
  as ``P_r`` stays exactly 0 under the rolling dynamics.  That happens only
  where ``P_r`` vanishes identically: no forcing (``F sin(omega t) = 0`` for
  all ``t``: ``F = 0`` or ``omega = 0``) and ``P_r = dP_r/dt = 0`` (for the
  unforced linear rolling dynamics these two pin the state at the equilibrium
  ``x = L + F_mean/k``, ``x' = 0``; ``P_r`` counts as zero within its evaluation
  error, :data:`TOUCH_ULPS` ulps of its terms, the phase rounding ``|F'| |t|``
  among them, and ``dP_r/dt`` within what a rest disturbed by that error gives,
  the error times the rolling motion's fastest rate ``sqrt(k/m_eff) + c/m_eff``,
  so a slip that decays onto the equilibrium with a rounding-level velocity
  rests).  There the disk rolls (rests) for
  ever, and a rolling segment from there has no exit (:func:`frictionless_rest`).
  Everywhere else a contact at rest slips, in direction ``sign(P_r)``, or the
  sign of the first non-zero of ``dP_r/dt``, ``d2P_r/dt2``, ``d3P_r/dt3`` when
  ``P_r = 0`` (with forcing, ``P_r = dP_r/dt = d2P_r/dt2 = 0`` leaves
  ``d3P_r/dt3 = -(1 - gamma) F omega^3 cos(omega t) != 0``).  The reason: any
  other choice is a zero-length roll (the band and tie rule below, of width
  ``TIE_BAND * mu_s m g = 0`` here, would roll at ``P_r = 0`` and exit at once).
* **Contact at rest** (``vc = 0``, ``mu_s > 0``; :func:`contact_decision`).
  With ``band = TIE_BAND * mu_s m g``: inside the band
  (``| |P_r| - mu_s m g | <= band``, tested first) the **tie rule** decides;
  below it rolls; above it slips in direction ``sign(P_r)``.
* **Tie rule** (:func:`tie_decision`): slip in direction ``sign(P_r)`` if
  ``|P_r|`` is moving outward under the rolling dynamics
  (``sign(P_r) dP_r/dt > 0``; ``P_r = 0``, reached only by a direct call, slips
  in direction ``sign(dP_r/dt)``), roll otherwise (inward or stationary).
* **Initial state** (:func:`initial_regime`): ``vc0`` not zero (beyond
  :data:`VC_ZERO_ULPS` ulps of its terms, :func:`vc_is_zero`) starts a slip in
  direction ``sign(vc0)``; ``vc0 = 0`` is a contact at rest.  A segment that
  starts at ``vc = 0`` starts with ``theta' = x'/R`` exactly
  (:func:`start_state`).
* **Roll -> slip** when ``|P_r|`` reaches ``mu_s m g``; the slip direction is
  ``s = sign(P_r)``; the slip starts with ``vc = 0`` exactly.  Except a
  **tangential touch** (:func:`is_tangential_touch`): ``|P_r|`` arrives with a
  rate at rounding level and an inward curvature, i.e. the largest excursion
  beyond ``mu_s m g`` that rate and curvature allow is below the evaluation
  error of ``P_r``.  Such a touch is a tie in the friction cone and rolls on:
  the event is no end (``next_regime`` returns ``(ROLL, None)``).
  With ``mu_s = 0`` there are no touches: the frictionless rule decides.
* **End of slip ``s``** when ``s vc`` decreases through 0: a contact at rest.
  Rolling is a stick, a slip ``-s`` a reversal.  A tie that points back into
  the same slip ``s`` (possible only for ``mu_k`` within the band of
  ``mu_s``) is no end: the slip goes on (``next_regime`` returns
  ``(regime, None)``).

**Varying normal load** (``DiskParams.normal_harmonics``): every ``mu_s m g`` above
reads ``mu_s N(t)`` at the instant decided, the band is ``TIE_BAND * mu_s N(t)``, and
"outward" means that the gap ``|P_r| - mu_s N(t)`` grows: ``sign(P_r) dP_r/dt`` above
the rate of ``mu_s N(t)`` (so a slip can start while ``|P_r|`` falls, when the limit
falls faster).  A slip's friction is ``mu_k N(t)``.

End reasons are used only as documented on :class:`EndReason`: ``SLIP_ONSET``
ends a rolling segment, ``STICK`` and ``REVERSAL`` end a slip, ``T_END`` the
last segment.
"""

from __future__ import annotations

import enum
from typing import TYPE_CHECKING, Sequence, Union, cast

from . import rules as _rules
from .errors import EventSearchError, SegmentLimitError
from . import packed as _packed
from .packed import NO_END, params_vector as _pv
from .params import DiskParams
from .regimes import REGIME_BY_CODE, REGIME_CODE, Regime

if TYPE_CHECKING:
    import numpy as np

#: A state ``(x, x', theta, theta')``: a tuple, list or array of four floats.
State = Union[Sequence[float], "np.ndarray"]
#: A state as a tuple of four floats.
State4 = tuple[float, float, float, float]

__all__ = ["EPS", "TIE_BAND", "VC_ZERO_ULPS", "TOUCH_ULPS", "TOUCH_RTOL_FACTOR", "MAX_RESUME",
           "MAX_ZERO_RUN", "EndReason", "END_REASON_CODE", "END_REASON_BY_CODE", "vc_is_zero",
           "tie_decision", "frictionless_decision", "frictionless_rest", "contact_decision",
           "is_tangential_touch", "slip_onset_regime",
           "initial_regime", "start_state", "next_regime", "after_event", "touch_rel",
           "resume_window", "run_start", "RunGuard", "forced_end"]

# The rulebook's tolerances (defined in the compiled rulebook, :mod:`.rules`):
#: float64 machine epsilon, the unit of every rounding-level tolerance of the package.
EPS = _rules.EPS
#: Relative width of the boundary tie band: at ``vc = 0`` a rolling force with
#: ``| |P_r| - mu_s m g | <= TIE_BAND * mu_s m g`` is "on the boundary" and the
#: tie rule decides.  Far wider than the float64 error of an analytic event
#: (~1e-15 relative), narrower than any physical margin.
TIE_BAND = _rules.TIE_BAND
#: ``vc = x' - R theta'`` counts as zero within this many ulps of its terms,
#: ``|vc| <= VC_ZERO_ULPS * EPS * max(|x'|, R |theta'|)``: the rounding of the
#: subtraction ``x' - R (x'/R)`` is at most ~2 ulps, so 4 ulps is zero, and any
#: larger ``vc0`` is a real (if tiny) slip velocity.
VC_ZERO_ULPS = _rules.VC_ZERO_ULPS
#: Evaluation error of ``P_r`` in exact arithmetic, in ulps of the sum of its
#: terms' magnitudes (:func:`is_tangential_touch`): the same 16 ulps the exact
#: event scan allows for the exit function next to a segment start.  A real
#: overshoot of relative size ``d`` is at least ``d`` above this (the grazing
#: guarantee is tested down to ``d = 1e-10``).
TOUCH_ULPS = _rules.TOUCH_ULPS

#: Evaluation error of ``P_r`` for a numerical integration with relative tolerance
#: ``rtol`` (:func:`touch_rel`), in units of ``rtol``: the state (``x`` included, whose
#: size is ``L``) is accurate to a few ``rtol``, which is all an overshoot can mean
#: to such an integration.  4 lets ``solve_ode`` at ``rtol = 1e-12`` see the
#: tangential touches of the corner cases as touches, and still resolve an overshoot
#: of ``1e-10`` of ``mu_s m g`` (the grazing tests' thinnest) as a crossing.
TOUCH_RTOL_FACTOR = 4.0

#: Guards of both solvers (not rules, but where the rules could fail to make progress):
#: no-end events (rounding-level zeros of ``vc``, ties back into the slip, tangential
#: touches) one segment may pass in a row, each within :func:`resume_window` of the
#: previous one, before the event search gives up; far more than a real segment meets
#: (a few zeros of ``vc`` next to a slip start; touches come half a period apart) ...
MAX_RESUME = 64
#: ... and zero-length segments in a row before the switching counts as chattering
#: (a legitimate zero-length switch chain, e.g. stick -> onset at once, has at most 2).
MAX_ZERO_RUN = 8


class EndReason(str, enum.Enum):
    """Why a segment ended (``docs/model.md``, section 6).

    A string enumeration: ``EndReason("stick") is EndReason.STICK`` and
    ``str(EndReason.STICK) == "stick"``, so records and JSON carry the plain value.
    Each value is used only as documented: ``SLIP_ONSET`` ends a rolling
    segment, ``STICK`` and ``REVERSAL`` end a slip, ``T_END`` ends the last
    segment of a run (and only it).
    """

    SLIP_ONSET = "slip_onset"  #: ends a rolling segment: ``|P_r|`` reached mu_s m g (roll -> slip)
    STICK = "stick"            #: ends a slip: vc returned to 0 and rolling follows
    REVERSAL = "reversal"      #: ends a slip s: vc returned to 0 and slip -s follows
    T_END = "t_end"            #: the last segment: the end of the requested time span

    def __str__(self) -> str:
        return self.value


#: The integer code of each end reason in array storage (``int8`` columns of a
#: segment table and the compiled kernel, :mod:`.packed`): ``0`` slip_onset, ``1``
#: stick, ``2`` reversal, ``3`` t_end.  :data:`END_REASON_BY_CODE` is the inverse.
END_REASON_CODE = {EndReason.SLIP_ONSET: _packed.SLIP_ONSET, EndReason.STICK: _packed.STICK,
                   EndReason.REVERSAL: _packed.REVERSAL, EndReason.T_END: _packed.T_END}
#: The end reason of each code of :data:`END_REASON_CODE` (a tuple indexed by code).
END_REASON_BY_CODE = (EndReason.SLIP_ONSET, EndReason.STICK, EndReason.REVERSAL, EndReason.T_END)
_REGIMES = REGIME_BY_CODE
_REASONS = END_REASON_BY_CODE
_CODE = REGIME_CODE
_RESUME = _packed.RESUME


def vc_is_zero(params: DiskParams, x_dot: float, theta_dot: float) -> bool:
    """Whether ``vc = x' - R theta'`` is zero to within :data:`VC_ZERO_ULPS` ulps."""
    return bool(_rules.vc_is_zero(_pv(params), float(x_dot), float(theta_dot)))


def tie_decision(P: float, dP: float, dthr: float = 0.0) -> Regime:
    """The tie rule from ``P_r`` and ``dP_r/dt``: slip ``sign(P_r)`` when ``|P_r| -
    mu_s N(t)`` moves outward, i.e. the rate of ``|P_r|`` exceeds ``dthr``, the rate of
    the limit ``mu_s N(t)`` (0 for a constant normal load; ``sign(dP_r/dt)`` when
    ``P_r = 0``), roll otherwise (rates compared, never products)."""
    return _REGIMES[_rules.tie_decision(float(P), float(dP), float(dthr))]


def frictionless_decision(params: DiskParams, t: float, x: float, x_dot: float) -> Regime:
    """The regime at an instant with ``vc = 0`` of a frictionless contact (``mu_s = 0``).

    Rolling only where ``P_r`` vanishes identically under the rolling dynamics (no
    forcing, ``F = 0`` or ``omega = 0``, and ``P_r = dP_r/dt = 0``: the equilibrium);
    otherwise slip in direction ``sign(P_r)``, or the sign of the first non-zero of
    ``dP_r/dt``, ``d2P_r/dt2``, ``d3P_r/dt3`` (module docstring; signs compared,
    never products).  ``P_r`` and ``dP_r/dt`` count as zero within their evaluation
    error, :data:`TOUCH_ULPS` ulps of the sum of their terms' magnitudes: a rounding
    residue has no sign (e.g. ``F sin(omega t)`` at ``omega t = 2 pi`` in float64).

    Parameters
    ----------
    params : DiskParams
        Read as frictionless whatever its ``mu_s`` (callers test ``mu_s = 0``).
    t, x, x_dot : float
        The instant and the state.

    Returns
    -------
    Regime
    """
    return _REGIMES[_rules.frictionless_decision(_pv(params), float(t), float(x),
                                                  float(x_dot))]


def frictionless_rest(params: DiskParams, t: float, x: float, x_dot: float) -> bool:
    """Whether a rolling segment from ``(t, x, x')`` has no exit because ``mu_s = 0``
    and ``P_r`` vanishes identically (:func:`frictionless_decision` rolls): the disk
    rests at the equilibrium for ever.  False whenever ``mu_s > 0``."""
    return bool(_rules.frictionless_rest(_pv(params), float(t), float(x), float(x_dot)))


def contact_decision(params: DiskParams, t: float, x: float, x_dot: float) -> Regime:
    """The regime at an instant with ``vc = 0``: :func:`frictionless_decision` for
    ``mu_s = 0``; otherwise the tie rule inside the band (tested first), rolling
    below it, slip ``sign(P_r)`` above it."""
    return _REGIMES[_rules.contact_decision(_pv(params), float(t), float(x), float(x_dot))]


def is_tangential_touch(params: DiskParams, t: float, x: float, x_dot: float,
                        rel: float = TOUCH_ULPS * EPS) -> bool:
    """Whether ``|P_r|`` reaching ``mu_s N(t)`` at ``(t, x, x')`` is a tangential touch.

    With the gap ``g = |P_r| - mu_s N(t)`` (``mu_s m g`` constant by default), the
    touch is tangential when the gap's curvature points inward (``g'' < 0``; for a
    constant load ``sign(P_r) d2P_r/dt2 < 0``) and the excursion beyond the event
    point that its rate allows, ``g'^2 / (2 |g''|)`` (zero when the gap is already
    closing), is at most the evaluation error of ``P_r``, ``rel * (1 - gamma)
    (|F(t)| + |F'(t)| |t| + |c x'| + k (|x| + |L|))`` (the terms of ``P_r`` as computed
    from the state: ``x - L`` carries the rounding of ``x``, the phases ``j omega t``
    the rounding of ``t``; ``|F(t)|`` and ``|F'(t)|`` bounded by sums over the
    forcing's amplitudes), plus ``rel mu_s (|N| + |N'| |t|)`` (bounds likewise) when
    the limit moves.

    Parameters
    ----------
    params : DiskParams
    t, x, x_dot : float
        The instant and the state at the event.
    rel : float
        Relative evaluation error of ``P_r`` (default :data:`TOUCH_ULPS` ulps,
        exact arithmetic; a numerical integration passes its own accuracy).
    """
    pv = _pv(params)
    x, x_dot = float(x), float(x_dot)
    P, dP, d2P = _rules.rolling_rates(pv, float(t), x, x_dot)
    return bool(_rules.touch(pv, float(t), P, dP, d2P, x, x_dot, float(rel)))





def slip_onset_regime(params: DiskParams, t: float, x: float, x_dot: float) -> Regime:
    """The slip that a roll -> slip switch starts: direction ``sign(P_r)``; for
    ``mu_s = 0`` the direction :func:`frictionless_decision` gives (``+1`` where it
    rolls); ``sign(dP_r/dt)`` if ``P_r = 0`` otherwise (``+1`` if both vanish)."""
    return _REGIMES[_rules.slip_onset_regime(_pv(params), float(t), float(x), float(x_dot))]


def resume_window(params: DiskParams) -> float:
    """``1/16`` of the shortest period ``2 pi / max(omega, sqrt(k/m))`` [s]: no-end
    events further apart than this do not count as one run for :data:`MAX_RESUME`."""
    return float(_pv(params)[_RESUME])


def touch_rel(rtol: float | None = None) -> float:
    """The relative evaluation error of ``P_r`` handed to :func:`is_tangential_touch`:
    :data:`TOUCH_ULPS` ulps in exact arithmetic (``rtol is None``), else
    ``TOUCH_RTOL_FACTOR * rtol`` (never below the exact value)."""
    exact = TOUCH_ULPS * EPS
    return exact if rtol is None else max(exact, TOUCH_RTOL_FACTOR * rtol)


def initial_regime(params: DiskParams, t: float, y: State) -> Regime:
    """The regime a run starting at time ``t`` in state ``y = (x, x', theta, theta')``
    begins in."""
    x, xd, _, thd = y
    return _REGIMES[_rules.initial_regime(_pv(params), float(t), float(x), float(xd),
                                          float(thd))]


def start_state(params: DiskParams, y: State) -> State4:
    """The start state of a segment that begins at ``vc = 0`` (a switch, or an
    initial state whose ``vc0`` counts as zero): ``theta' = x'/R`` exactly."""
    return (y[0], y[1], y[2], y[1] / params.R)


def forced_end(params: DiskParams, regime: Regime, t: float, y: State
               ) -> tuple[Regime, EndReason]:
    """The end taken when a no-end event cannot be passed (the solver's scan or
    integration cannot leave it): a slip sticks (the rolling scan leaves at once
    in turn if ``|P_r|`` is outside the friction cone); a rolling touch slips in
    direction ``sign(P_r)``, so no segment has zero length."""
    new, why = _rules.forced_end(_pv(params), _CODE[regime], float(t), float(y[0]),
                                 float(y[1]))
    return _REGIMES[new], _REASONS[why]


def next_regime(params: DiskParams, regime: Regime, t: float, y: State, *,
                rel: float = TOUCH_ULPS * EPS) -> tuple[Regime, EndReason | None]:
    """The regime after an exit event of ``regime`` at time ``t`` and state ``y``,
    and the segment's end reason.

    Returns ``(regime, None)`` when the event is no real end: a tangential touch
    of the friction limit while rolling (:func:`is_tangential_touch`, with
    evaluation error ``rel``), or a slip end whose tie points back into the
    same slip.  The caller then continues the same regime from the event.  With
    ``mu_s = 0`` a rolling event is decided by :func:`frictionless_decision`
    (``(ROLL, None)`` only where ``P_r`` vanishes identically, which no solver
    scans: such a roll has no exit, :func:`frictionless_rest`)."""
    new, why = _rules.next_regime(_pv(params), _CODE[Regime(regime)], float(t), float(y[0]),
                                  float(y[1]), float(rel))
    return _REGIMES[new], (None if why == NO_END else _REASONS[why])


def after_event(params: DiskParams, regime: Regime, t: float, y: State, *,
                rel: float = TOUCH_ULPS * EPS
                ) -> tuple[Regime, EndReason | None, State4]:
    """:func:`next_regime` plus the start state of what follows.

    Returns ``(regime, end_reason, y_next)``: ``y_next`` is :func:`start_state`
    of ``y`` after a real switch (every switch happens at ``vc = 0``), ``y``
    itself when the event is no end (``end_reason is None``)."""
    new, reason = next_regime(params, regime, t, y, rel=rel)
    if reason is None:
        return new, None, (float(y[0]), float(y[1]), float(y[2]), float(y[3]))
    return new, reason, start_state(params, y)


def run_start(params: DiskParams, t: float, y: State) -> tuple[Regime, State4, bool]:
    """How a run that starts at time ``t`` in state ``y`` begins.

    Returns
    -------
    regime : Regime
        :func:`initial_regime`.
    y : tuple of 4 floats
        The start state: ``y`` itself, or :func:`start_state` when ``vc0`` counts
        as zero (a run starting at ``vc = 0`` starts from ``vc = 0`` exactly, as at
        a switch).
    vc_zero : bool
        Whether ``vc0`` counted as zero.
    """
    regime = initial_regime(params, t, y)
    vc_zero = vc_is_zero(params, y[1], y[3])
    return regime, (start_state(params, y) if vc_zero else cast(State4, tuple(y))), vc_zero


class RunGuard:
    """The guards of a run, the same in both solvers: at most ``max_segments``
    segments (:class:`~rollslip_analytic.model.errors.SegmentLimitError`), and
    at most :data:`MAX_ZERO_RUN` zero-length segments in a row, which only
    switching rules that contradict each other can produce
    (:class:`~rollslip_analytic.model.errors.EventSearchError`).  Each message
    says where: time, regime and state."""

    __slots__ = ("max_segments", "n", "zero_run")

    def __init__(self, max_segments: int) -> None:
        self.max_segments = max_segments
        self.n = 0
        self.zero_run = 0

    def before_segment(self, t: float, regime: Regime, y: State) -> None:
        """Call before computing a segment that starts at ``(t, y)`` in ``regime``."""
        if self.n >= self.max_segments:
            raise SegmentLimitError(
                f"more than max_segments={self.max_segments} segments: stopped at t={t!r} in "
                f"regime {regime.value} with state {y!r}")

    def after_segment(self, t_start: float, t_end: float, regime: Regime, y_end: State) -> None:
        """Call after each segment that a switch follows."""
        self.n += 1
        self.zero_run = self.zero_run + 1 if t_end == t_start else 0
        if self.zero_run > MAX_ZERO_RUN:
            raise EventSearchError(
                f"the switching rules chatter: {self.zero_run} zero-length segments in a row "
                f"at t={t_start!r}, last regime {regime.value}, state {y_end!r}")
