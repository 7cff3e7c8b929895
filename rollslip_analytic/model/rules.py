"""The switching rulebook in compiled form: the decisions of :mod:`.switching`, written once.

Every function here takes the parameter vector of :mod:`.packed` and plain
floats, and answers with the integer codes defined there (regimes ``ROLL``,
``SLIP_POS``, ``SLIP_NEG``; end reasons, ``NO_END`` when an event is no end).
The exact kernel calls them from compiled code; :mod:`.switching` wraps them
for the interpreter (with :class:`Regime` and :class:`EndReason`), and the
numerical cross-check and the property suite use those wrappers: one rulebook
for every solver.  The rules themselves are stated in :mod:`.switching`'s
docstring and ``docs/model.md``, "Switching rules".

The loading enters through :func:`shear_rates` (the forcing ``F(t)`` and its
rates) and :func:`threshold_rates` (the static limit ``mu_s N(t)`` and its
rates): with a varying normal load the friction cone moves, and "outward" means
that ``|P_r| - mu_s N(t)`` increases.  With the single-harmonic model the two
give ``F sin(omega t)`` and the constant ``mu_s m g`` computed as always, so every
decision is bit for bit what it was.
"""

from __future__ import annotations

import math

import numpy as np

from .forces import (applied_accel_from, applied_from, applied_rate_from, harmonic_from,
                     phase_step, shifted_from)
from .jit import kernel
from .packed import (C, F, F_MEAN, HARM, K, L, M_EFF, MU_S, N_FH, N_MEAN, N_NH, NO_END, OMG, R,
                     REVERSAL, ROLL, SLIP_NEG, SLIP_ONSET, SLIP_POS, STICK, TERM, THR, W)

__all__ = ["EPS", "TIE_BAND", "VC_ZERO_ULPS", "TOUCH_ULPS", "shear_rates", "threshold_rates",
           "forcing_bounds", "load_bounds", "rolling_rates", "vc_is_zero",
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
_harmonic = kernel(harmonic_from)
_step = kernel(phase_step)
_shifted = kernel(shifted_from)


@kernel
def _add_terms(P: np.ndarray, o0: int, n: int, s1: float, c1: float, v: float, v1: float,
               v2: float, v3: float) -> tuple[float, float, float, float]:
    """``(v, v1, v2, v3)`` plus, one after the other, the ``n`` harmonic terms of ``P``
    from offset ``o0`` and their first three rates, from ``(s1, c1) = (sin, cos)(omega
    t)``: harmonic ``j`` from the ``j``-th power of ``e^{i omega t}``
    (:func:`.forces.phase_step`; the power carried from one term to the next while ``j``
    grows, else taken afresh: the same products either way, and the same sums, as
    :func:`.forces.shear_forcing` and :func:`.forces.normal_load` form them)."""
    w = P[W]
    zr, zi = c1, s1
    jp = 1
    for i in range(n):
        o = o0 + TERM * i
        j = int(P[o])
        if j < jp:
            zr, zi = c1, s1
            jp = 1
        while jp < j:
            zr, zi = _step(zr, zi, c1, s1)
            jp += 1
        sn, cs = _shifted(zr, zi, P[o + 3], P[o + 4])
        a, a1, a2, a3 = _harmonic(P[o + 1], P[o] * w, sn, cs)
        v, v1, v2, v3 = v + a, v1 + a1, v2 + a2, v3 + a3
    return v, v1, v2, v3


@kernel
def shear_rates(P: np.ndarray, t: float) -> tuple[float, float, float, float]:
    """The shear forcing ``F(t)`` and its first three rates (:func:`.forces.shear_forcing`)."""
    w = P[W]
    wt = w * t
    s1, c1 = math.sin(wt), math.cos(wt)
    f, fd, fdd, f3 = _harmonic(P[F], w, s1, c1)
    n = int(P[N_FH])
    if n > 0 or P[F_MEAN] != 0.0:
        f, fd, fdd, f3 = _add_terms(P, HARM, n, s1, c1, f + P[F_MEAN], fd, fdd, f3)
    return f, fd, fdd, f3


@kernel
def threshold_rates(P: np.ndarray, t: float) -> tuple[float, float, float]:
    """The static limit ``mu_s N(t)`` and its first two rates (:func:`.forces.normal_load`);
    the constant ``P[THR]`` and zeros for a constant normal load."""
    n = int(P[N_NH])
    if n == 0:
        return P[THR], 0.0, 0.0
    wt = P[W] * t
    s1, c1 = math.sin(wt), math.cos(wt)
    N, Nd, Ndd, _ = _add_terms(P, HARM + TERM * int(P[N_FH]), n, s1, c1, P[N_MEAN], 0.0, 0.0,
                               0.0)
    mu = P[MU_S]
    return mu * N, mu * Nd, mu * Ndd


@kernel
def forcing_bounds(P: np.ndarray) -> tuple[float, float, float]:
    """Bounds on ``|F(t)|``, ``|F'(t)|`` and ``|F''(t)|``: ``|F| + |F_mean| + sum |A_j|``,
    ``|F| omega + sum |A_j| j omega`` and ``|F| omega^2 + sum |A_j| (j omega)^2``."""
    w = P[W]
    a = abs(P[F])
    s0, s1, s2 = a, a * w, a * w * w
    n = int(P[N_FH])
    if n > 0 or P[F_MEAN] != 0.0:
        s0 += abs(P[F_MEAN])
        for i in range(n):
            o = HARM + TERM * i
            aj = abs(P[o + 1])
            jw = P[o] * w
            s0, s1, s2 = s0 + aj, s1 + aj * jw, s2 + aj * jw * jw
    return s0, s1, s2


@kernel
def load_bounds(P: np.ndarray) -> tuple[float, float]:
    """Bounds on ``|N(t)|`` and ``|N'(t)|`` of a varying normal load: ``N_mean + sum
    |B_j|`` and ``sum |B_j| j omega``."""
    s0, s1 = P[N_MEAN], 0.0
    o0 = HARM + TERM * int(P[N_FH])
    for i in range(int(P[N_NH])):
        o = o0 + TERM * i
        b = abs(P[o + 1])
        s0, s1 = s0 + b, s1 + b * P[o] * P[W]
    return s0, s1


@kernel
def power_bound(P: np.ndarray, o0: int, n: int, rate: bool) -> float:
    """``sum |A_j| j / 4`` (``rate``: ``sum |A_j| j omega j / 4``) over the ``n``
    harmonic terms of ``P`` from offset ``o0``: what the powers of ``e^{i omega t}`` add
    to the rounding of the terms (of their rates), about ``3 j`` ulps of ``|A_j|``
    (``|A_j| j omega``, :func:`.forces.phase_step`), in units of ``TOUCH_ULPS`` ulps."""
    s = 0.0
    for i in range(n):
        o = o0 + TERM * i
        a = abs(P[o + 1]) * P[o]
        s += a * P[o] * P[W] if rate else a
    return 0.25 * s


@kernel
def rolling_rates(P: np.ndarray, t: float, x: float, x_dot: float) -> tuple[float, float, float]:
    """``(P_r, dP_r/dt, d2P_r/dt2)`` under the rolling dynamics (:mod:`.forces`)."""
    fs, fd, fdd, _ = shear_rates(P, t)
    Q = _applied(fs, P[C], P[K], P[L], x, x_dot)
    me = P[M_EFF]
    Qd = _applied_rate(fd, P[C], P[K], me, Q, x_dot)
    Qdd = _applied_accel(fdd, P[C], P[K], me, Q, Qd)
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
def tie_decision(Pr: float, dP: float, dthr: float) -> int:
    """The tie rule: slip ``sign(P_r)`` when ``|P_r| - mu_s N(t)`` moves outward, i.e. the
    rate of ``|P_r|`` exceeds the limit's rate ``dthr`` (``sign(dP)`` at ``P_r = 0``),
    roll otherwise (rates compared, never products; ``dthr = 0`` for a constant load)."""
    if Pr == 0.0:
        if not abs(dP) > dthr:
            return ROLL
        return SLIP_POS if dP > 0.0 else SLIP_NEG
    if (Pr > 0.0 and dP > dthr) or (Pr < 0.0 and dP < -dthr):
        return SLIP_POS if Pr > 0.0 else SLIP_NEG
    return ROLL


@kernel
def p_noise(P: np.ndarray, t: float, x: float, x_dot: float, rel: float) -> float:
    """The evaluation error of ``P_r`` at a state: ``rel (1 - gamma)`` times the sizes
    of its terms, ``|F(t)| + |F'(t)| |t| + |c x'| + k (|x| + |L|)`` (bounds of
    :func:`forcing_bounds`; the second term is the rounding of the phases ``j omega t``,
    which grows with the time), and with shear harmonics the rounding of the powers
    that give them (:func:`power_bound`)."""
    s0, s1, _ = forcing_bounds(P)
    n = int(P[N_FH])
    if n > 0:
        s0 = s0 + power_bound(P, HARM, n, False)
    return rel * P[OMG] * (s0 + s1 * abs(t) + abs(P[C] * x_dot)
                           + P[K] * (abs(x) + abs(P[L])))


@kernel
def frictionless_decision(P: np.ndarray, t: float, x: float, x_dot: float) -> int:
    """The regime at ``vc = 0`` of a frictionless contact (see :mod:`.switching`).

    ``P_r`` within its evaluation error ``e`` (:func:`p_noise`) counts as zero; then
    ``dP_r/dt`` is compared with what a state within rounding of a rest produces,
    ``e`` times the fastest rate of the rolling motion, ``sqrt(k/m_eff) + c/m_eff``
    (a rest disturbed by rounding: a velocity ``|x'| <= e sqrt(k/m_eff) / k``), plus
    the evaluation error of the rate's own terms.  A disk on its equilibrium with a
    rounding-level velocity left by a decayed slip therefore rests, as it does
    exactly."""
    Pr, dP, d2P = rolling_rates(P, t, x, x_dot)
    rel = TOUCH_ULPS * EPS
    noise = p_noise(P, t, x, x_dot, rel)
    if abs(Pr) > noise:
        return SLIP_POS if Pr > 0.0 else SLIP_NEG
    me = P[M_EFF]
    _, s1, s2 = forcing_bounds(P)
    if int(P[N_FH]) > 0:
        s1 = s1 + power_bound(P, HARM, int(P[N_FH]), True)
    Q = Pr / P[OMG]
    rate_noise = noise * (math.sqrt(P[K] / me) + P[C] / me) + rel * P[OMG] * (
        s1 + s2 * abs(t) + abs(P[C] * Q) / me + P[K] * abs(x_dot))
    if abs(dP) > rate_noise:
        return SLIP_POS if dP > 0.0 else SLIP_NEG
    single = int(P[N_FH]) == 0
    if P[W] == 0.0 or (P[F] == 0.0 and single):
        return ROLL          # P_r = 0 for ever (to rounding): rest at the equilibrium
    if d2P != 0.0:
        return SLIP_POS if d2P > 0.0 else SLIP_NEG
    if single:
        # Q = Q' = Q'' = 0 leave Q''' = -F omega^3 cos(omega t), omega > 0 here
        up = (P[F] > 0.0) != (math.cos(P[W] * t) > 0.0)
        return SLIP_POS if up else SLIP_NEG
    # Q = Q' = Q'' = 0 leave Q''' = F'''(t); positive if it vanishes too
    return SLIP_NEG if shear_rates(P, t)[3] < 0.0 else SLIP_POS


@kernel
def frictionless_rest(P: np.ndarray, t: float, x: float, x_dot: float) -> bool:
    """Whether a roll from ``(t, x, x')`` has no exit: ``mu_s = 0`` and ``P_r = 0``
    identically (the frictionless rule rolls)."""
    return P[MU_S] == 0.0 and frictionless_decision(P, t, x, x_dot) == ROLL


@kernel
def contact_decision(P: np.ndarray, t: float, x: float, x_dot: float) -> int:
    """The regime at an instant with ``vc = 0`` (see :mod:`.switching`)."""
    if P[MU_S] == 0.0:
        return frictionless_decision(P, t, x, x_dot)
    thr, dthr, _ = threshold_rates(P, t)
    Pr, dP, _ = rolling_rates(P, t, x, x_dot)
    aP = abs(Pr)
    if abs(aP - thr) <= TIE_BAND * thr:
        return tie_decision(Pr, dP, dthr)
    if aP < thr:
        return ROLL
    return SLIP_POS if Pr > 0.0 else SLIP_NEG


@kernel
def touch(P: np.ndarray, t: float, Pr: float, dP: float, d2P: float, x: float, x_dot: float,
          rel: float) -> bool:
    """Whether ``|P_r|`` reaching ``mu_s N(t)`` with these rates is a tangential touch:
    the gap ``g = |P_r| - mu_s N(t)`` curving inward and its excursion ``g'^2 / (2 |g''|)``
    within the evaluation error of ``P_r`` (plus that of the limit when it moves, ``rel``
    times ``mu_s`` times the bounds of :func:`load_bounds`, ``|N| + |N'| |t|``, and the
    rounding of the powers, :func:`power_bound`; see
    :mod:`.switching`).  For a constant load
    ``g' = sign(P_r) dP``, ``g'' = sign(P_r) d2P``: the tests are sign comparisons."""
    if Pr == 0.0:
        return False
    noise = p_noise(P, t, x, x_dot, rel)
    if int(P[N_NH]) == 0:
        gd, gdd = (dP, d2P) if Pr > 0.0 else (-dP, -d2P)
    else:
        _, dthr, d2thr = threshold_rates(P, t)
        gd, gdd = (dP - dthr, d2P - d2thr) if Pr > 0.0 else (-dP - dthr, -d2P - d2thr)
        n0, n1 = load_bounds(P)
        n0 = n0 + power_bound(P, HARM + TERM * int(P[N_FH]), int(P[N_NH]), False)
        noise += rel * P[MU_S] * (n0 + n1 * abs(t))
    if not gdd < 0.0:
        return False
    if gd <= 0.0:
        return True
    return gd * gd <= 2.0 * abs(gdd) * noise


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
    if P[MU_S] == 0.0:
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
        if P[MU_S] == 0.0:
            new = frictionless_decision(P, t, x, x_dot)
            return new, (NO_END if new == ROLL else SLIP_ONSET)
        Pr, dP, d2P = rolling_rates(P, t, x, x_dot)
        if touch(P, t, Pr, dP, d2P, x, x_dot, rel):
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
