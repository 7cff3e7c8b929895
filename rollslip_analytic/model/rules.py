"""The switching rulebook in compiled form: the decisions of :mod:`.switching`, written once.

Every function here takes the parameter vector of :mod:`.packed` and plain
floats, and answers with the integer codes defined there (regimes ``ROLL``,
``SLIP_POS``, ``SLIP_NEG``; end reasons, ``NO_END`` when an event is no end).
The exact kernel calls them from compiled code; :mod:`.switching` wraps them
for the interpreter (with :class:`Regime` and :class:`EndReason`), and the
numerical cross-check and the property suite use those wrappers: one rulebook
for every solver.  The rules themselves are stated in :mod:`.switching`'s
docstring and ``docs/model.md``, "Switching rules".
"""

from __future__ import annotations

import math

import numpy as np

from .forces import applied_accel_from, applied_from, applied_rate_from
from .jit import kernel
from .packed import (C, F, K, L, M_EFF, NO_END, OMG, R, REVERSAL, ROLL, SLIP_NEG,
                     SLIP_ONSET, SLIP_POS, STICK, THR, W)

__all__ = ["EPS", "TIE_BAND", "VC_ZERO_ULPS", "TOUCH_ULPS", "rolling_rates", "vc_is_zero",
           "slip_code", "tie_decision", "p_noise", "frictionless_decision", "frictionless_rest",
           "contact_decision", "touch", "onset", "slip_onset_regime", "forced_end",
           "next_regime", "initial_regime"]

#: float64 machine epsilon, the unit of every rounding-level tolerance of the package.
EPS = 2.220446049250313e-16
#: Relative width of the boundary tie band (see :mod:`.switching`).
TIE_BAND = 1e-9
#: ``vc`` counts as zero within this many ulps of its terms (see :mod:`.switching`).
VC_ZERO_ULPS = 4.0
#: Evaluation error of ``P_r`` in ulps of its terms (see :mod:`.switching`).
TOUCH_ULPS = 16.0

_applied = kernel(applied_from)
_applied_rate = kernel(applied_rate_from)
_applied_accel = kernel(applied_accel_from)


@kernel
def rolling_rates(P: np.ndarray, t: float, x: float, x_dot: float) -> tuple[float, float, float]:
    """``(P_r, dP_r/dt, d2P_r/dt2)`` under the rolling dynamics (:mod:`.forces`)."""
    w = P[W]
    wt = w * t
    fs = P[F] * math.sin(wt)
    Q = _applied(fs, P[C], P[K], P[L], x, x_dot)
    me = P[M_EFF]
    Qd = _applied_rate(P[F], w, math.cos(wt), P[C], P[K], me, Q, x_dot)
    Qdd = _applied_accel(fs, w, P[C], P[K], me, Q, Qd)
    omg = P[OMG]
    return omg * Q, omg * Qd, omg * Qdd


@kernel
def vc_is_zero(P: np.ndarray, x_dot: float, theta_dot: float) -> bool:
    """Whether ``vc = x' - R theta'`` is zero to within ``VC_ZERO_ULPS`` ulps of its terms."""
    rt = P[R] * theta_dot
    return abs(x_dot - rt) <= VC_ZERO_ULPS * EPS * max(abs(x_dot), abs(rt))


@kernel
def slip_code(s: float) -> int:
    """The slip regime code of direction ``s`` (``s > 0``: positive, else negative)."""
    return SLIP_POS if s > 0.0 else SLIP_NEG


@kernel
def tie_decision(Pr: float, dP: float) -> int:
    """The tie rule: slip ``sign(P_r)`` when ``|P_r|`` moves outward (``sign(dP)`` at
    ``P_r = 0``), roll otherwise (signs compared, never products)."""
    if Pr == 0.0:
        if dP == 0.0:
            return ROLL
        return SLIP_POS if dP > 0.0 else SLIP_NEG
    if (Pr > 0.0 and dP > 0.0) or (Pr < 0.0 and dP < 0.0):
        return SLIP_POS if Pr > 0.0 else SLIP_NEG
    return ROLL


@kernel
def p_noise(P: np.ndarray, x: float, x_dot: float, rel: float) -> float:
    """The evaluation error of ``P_r`` at a state: ``rel (1 - gamma)`` times the sizes
    of its terms, ``|F| + |c x'| + k (|x| + |L|)``."""
    return rel * P[OMG] * (abs(P[F]) + abs(P[C] * x_dot) + P[K] * (abs(x) + abs(P[L])))


@kernel
def frictionless_decision(P: np.ndarray, t: float, x: float, x_dot: float) -> int:
    """The regime at ``vc = 0`` of a frictionless contact (see :mod:`.switching`)."""
    Pr, dP, d2P = rolling_rates(P, t, x, x_dot)
    rel = TOUCH_ULPS * EPS * P[OMG]
    if abs(Pr) > p_noise(P, x, x_dot, TOUCH_ULPS * EPS):
        return SLIP_POS if Pr > 0.0 else SLIP_NEG
    Q = Pr / P[OMG]
    if abs(dP) > rel * (abs(P[F] * P[W]) + abs(P[C] * Q) / P[M_EFF] + P[K] * abs(x_dot)):
        return SLIP_POS if dP > 0.0 else SLIP_NEG
    if P[F] == 0.0 or P[W] == 0.0:
        return ROLL          # P_r = 0 for ever (to rounding): rest at the equilibrium
    if d2P != 0.0:
        return SLIP_POS if d2P > 0.0 else SLIP_NEG
    # Q = Q' = Q'' = 0 leave Q''' = -F omega^3 cos(omega t), omega > 0 here
    up = (P[F] > 0.0) != (math.cos(P[W] * t) > 0.0)
    return SLIP_POS if up else SLIP_NEG


@kernel
def frictionless_rest(P: np.ndarray, t: float, x: float, x_dot: float) -> bool:
    """Whether a roll from ``(t, x, x')`` has no exit: ``mu_s = 0`` and ``P_r = 0``
    identically (the frictionless rule rolls)."""
    return P[THR] == 0.0 and frictionless_decision(P, t, x, x_dot) == ROLL


@kernel
def contact_decision(P: np.ndarray, t: float, x: float, x_dot: float) -> int:
    """The regime at an instant with ``vc = 0`` (see :mod:`.switching`)."""
    thr = P[THR]
    if thr == 0.0:
        return frictionless_decision(P, t, x, x_dot)
    Pr, dP, _ = rolling_rates(P, t, x, x_dot)
    aP = abs(Pr)
    if abs(aP - thr) <= TIE_BAND * thr:
        return tie_decision(Pr, dP)
    if aP < thr:
        return ROLL
    return SLIP_POS if Pr > 0.0 else SLIP_NEG


@kernel
def touch(P: np.ndarray, Pr: float, dP: float, d2P: float, x: float, x_dot: float,
          rel: float) -> bool:
    """Whether ``|P_r|`` reaching ``mu_s m g`` with these rates is a tangential touch:
    curvature inward and the excursion ``dP^2 / (2 |d2P|)`` within the evaluation
    error of ``P_r`` (see :mod:`.switching`)."""
    if Pr == 0.0 or not ((Pr > 0.0 and d2P < 0.0) or (Pr < 0.0 and d2P > 0.0)):
        return False
    if (Pr > 0.0 and dP <= 0.0) or (Pr < 0.0 and dP >= 0.0):
        return True
    return dP * dP <= 2.0 * abs(d2P) * p_noise(P, x, x_dot, rel)


@kernel
def onset(Pr: float, dP: float) -> int:
    """Slip direction ``sign(P_r)`` of a slip onset; ``sign(dP)`` at ``P_r = 0``
    (positive if both vanish)."""
    if Pr == 0.0:
        return SLIP_NEG if dP < 0.0 else SLIP_POS
    return SLIP_POS if Pr > 0.0 else SLIP_NEG


@kernel
def slip_onset_regime(P: np.ndarray, t: float, x: float, x_dot: float) -> int:
    """The slip a roll -> slip switch starts (see :mod:`.switching`)."""
    if P[THR] == 0.0:
        new = frictionless_decision(P, t, x, x_dot)
        return new if new != ROLL else SLIP_POS
    Pr, dP, _ = rolling_rates(P, t, x, x_dot)
    return onset(Pr, dP)


@kernel
def forced_end(P: np.ndarray, regime: int, t: float, x: float, x_dot: float
               ) -> tuple[int, int]:
    """The end taken when a no-end event cannot be passed: a slip sticks, a rolling
    touch slips in direction ``sign(P_r)``."""
    if regime != ROLL:
        return ROLL, STICK
    return slip_onset_regime(P, t, x, x_dot), SLIP_ONSET


@kernel
def next_regime(P: np.ndarray, regime: int, t: float, x: float, x_dot: float,
                rel: float) -> tuple[int, int]:
    """The regime after an exit event of ``regime`` and the end reason (``NO_END``
    when the event is no real end; see :mod:`.switching`)."""
    if regime == ROLL:
        if P[THR] == 0.0:
            new = frictionless_decision(P, t, x, x_dot)
            return new, (NO_END if new == ROLL else SLIP_ONSET)
        Pr, dP, d2P = rolling_rates(P, t, x, x_dot)
        if touch(P, Pr, dP, d2P, x, x_dot, rel):
            return ROLL, NO_END
        return onset(Pr, dP), SLIP_ONSET
    new = contact_decision(P, t, x, x_dot)
    if new == ROLL:
        return ROLL, STICK
    if new == regime:
        return regime, NO_END
    return new, REVERSAL


@kernel
def initial_regime(P: np.ndarray, t: float, x: float, x_dot: float, theta_dot: float) -> int:
    """The regime a run starting in this state begins in (see :mod:`.switching`)."""
    if not vc_is_zero(P, x_dot, theta_dot):
        return SLIP_POS if x_dot - P[R] * theta_dot > 0.0 else SLIP_NEG
    return contact_decision(P, t, x, x_dot)
