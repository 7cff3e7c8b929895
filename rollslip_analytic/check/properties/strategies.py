"""Hypothesis strategies of the property suite: the examples it draws.

``disk_params`` covers the parameter space (damping, friction, forcing and
frequency corners, exact binary structures), ``initial_states`` the starts the
switching rules care about (``docs/model.md``, section 6), ``cases`` whole
examples and ``numeric_cases`` those for the comparisons with the numerical
solver.  Without hypothesis installed every strategy raises
:class:`HypothesisMissing`, which says what to install.
"""

from __future__ import annotations

import functools
import math
import os
from typing import Any, Callable, cast

from ...model import forces
from ...model.params import DiskParams
from ...model.switching import EPS, VC_ZERO_ULPS, vc_is_zero
from ...solution import State
from .cases import Case

try:  # the strategies need hypothesis; the checks themselves do not
    from hypothesis import strategies as st
except ImportError:  # pragma: no cover - exercised by a test that hides hypothesis
    st = cast(Any, None)   # typing only: the module's stand-in when hypothesis is missing

__all__ = ["HypothesisMissing", "require_hypothesis", "disk_params", "initial_states", "cases",
           "numeric_cases", "release_on_limit", "PENDING_CORNERS"]


class HypothesisMissing(ImportError):
    """The property suite's strategies need the ``hypothesis`` package."""


#: What to tell a user without hypothesis.
INSTALL_HINT = ('the property suite needs the "hypothesis" package (a test dependency): '
                'pip install "rollslip_analytic[test]"')


def require_hypothesis() -> None:
    """Raise :class:`HypothesisMissing` unless hypothesis can be imported.

    Raises
    ------
    HypothesisMissing
        With the package and the extra to install.
    """
    try:
        import hypothesis  # noqa: F401
    except ImportError as exc:
        raise HypothesisMissing(INSTALL_HINT) from exc


def _composite(fn: Callable[..., Any]) -> Callable[..., Any]:
    """``st.composite`` with hypothesis; without it, a strategy that raises
    :class:`HypothesisMissing` when asked for."""
    if st is not None:
        return st.composite(fn)

    @functools.wraps(fn)
    def missing(*args: Any, **kwargs: Any) -> Any:
        raise HypothesisMissing(INSTALL_HINT)
    return missing


def _logu(lo: float, hi: float) -> Any:
    """Log-uniform floats in ``[lo, hi]``."""
    return st.floats(math.log(lo), math.log(hi)).map(math.exp)

def _snapped(lo: float, hi: float, tiny: float = 1e-3) -> Any:
    """Uniform floats in ``[lo, hi]`` with ``|u| < tiny`` snapped to 0 (hypothesis
    otherwise likes values such as 4e-193, a motion far below any solver's
    absolute tolerance; see the verification note on ``solve_ode``)."""
    return st.floats(lo, hi).map(lambda u: 0.0 if abs(u) < tiny else u)

def _signed(strategy: Any) -> Any:
    return st.tuples(st.sampled_from((1.0, -1.0)), strategy).map(lambda t: t[0] * t[1])


#: Corners whose examples currently fail for a reason outside the suite, drawn only
#: with ``ROLLSLIP_ALL_CORNERS=1`` in the environment (each has a strict-xfail fixed
#: example in ``tests/check/test_corners.py``, so the entry goes when its fix lands):
#: none at present (``mu_s_zero``, ``mu_s = mu_k = 0``, is drawn since the rulebook's
#: frictionless rule: rolling only where ``P_r`` vanishes identically).
_PENDING: frozenset = frozenset()
PENDING_CORNERS = frozenset() if os.environ.get("ROLLSLIP_ALL_CORNERS") == "1" else _PENDING

#: Friction coefficient that sets the force and length scales when ``mu_s = 0``.
_MU_REF = 0.01


def _y_nat(p: DiskParams) -> float:
    """The natural length scale ``max(|F|, mu_s m g)/k`` (``mu_s`` read as ``_MU_REF``
    for a frictionless contact)."""
    return max(abs(p.F), (p.mu_s if p.mu_s > 0.0 else _MU_REF) * p.m * p.g) / p.k


def release_on_limit(p: DiskParams, t0: float, sign: float) -> State:
    """A release from rest at ``t0`` with ``|P_r| = mu_s m g`` as exactly as float64 allows.

    ``x0`` solves ``P_r(t0, x0, 0) = sign mu_s m g`` and is then moved by ulps toward
    the float64 number whose rolling force
    (:func:`rollslip_analytic.model.forces.rolling_force`) is closest to the limit
    (often equal to it).

    Parameters
    ----------
    p : DiskParams
    t0 : float
    sign : float
        ``+1`` or ``-1``: the side of the friction cone.

    Returns
    -------
    tuple of 4 floats
        ``(x0, 0, 0, 0)``.
    """
    target = sign * p.static_limit
    x0 = p.L + (p.F * math.sin(p.omega * t0) - target / p.one_minus_gamma) / p.k
    best, best_d = x0, abs(forces.rolling_force(p, t0, x0, 0.0) - target)
    for _ in range(64):
        d = forces.rolling_force(p, t0, x0, 0.0) - target
        if abs(d) < best_d:
            best, best_d = x0, abs(d)
        if d == 0.0:
            break
        x0 = math.nextafter(x0, math.inf if d > 0.0 else -math.inf)   # P_r falls as x grows
    return (best, 0.0, 0.0, 0.0)


def _tiny_vc_state(p: DiskParams, x0: float, v: float, th0: float, r: float) -> State:
    """A slipping state whose ``vc = x' - R theta'`` is ``r`` (relative, signed) of its
    terms, moved by ulps until the rulebook no longer reads it as zero
    (:func:`rollslip_analytic.model.switching.vc_is_zero`)."""
    thd = v * (1.0 - r) / p.R
    away = -math.inf if (v > 0.0) == (r > 0.0) else math.inf
    for _ in range(16):
        if not vc_is_zero(p, v, thd):
            break
        thd = math.nextafter(thd, away)
    return (x0, v, th0, thd)

@_composite
def disk_params(draw: Callable[..., Any], structure: str | None = None,
                L_ratio: tuple[float, float] = (0.3, 300.0)) -> tuple[DiskParams, str]:
    """``DiskParams`` covering the whole parameter space.

    * mass ``0.1..10``, radius ``0.05..2``, ``I/(m R^2)`` ``0.05..2`` or the
      uniform disk, stiffness ``0.1..100``, ``g`` 9.81 or ``1..20``;
    * damping: zero, light, moderate, over-damped, and near/at critical
      damping of either regime (rolling ``c = 2 sqrt(k m_eff)``, slip
      ``c = 2 sqrt(k m)``), relative offsets down to ``1e-12``;
    * friction: ``mu_k`` 0 or ``1e-3..0.5``; ``mu_s`` equal to ``mu_k``, just
      above it, anywhere up to 10, exactly 10, or a frictionless contact
      ``mu_s = mu_k = 0`` (force and length scales then taken at ``mu_s = 0.01``);
    * forcing: 0, or ``1e-3..100`` times the rolling limit
      ``mu_s m g/(1-gamma)`` (or of ``m g``), either sign;
    * frequency: 0, across a decade either side of, near (``1e-8..1e-2``
      relative) or at the rolling resonance ``sqrt(k/m_eff)`` or the slip
      resonance ``sqrt(k/m)``;
    * exact structures in binary arithmetic: critical damping and undamped
      resonance of either regime, exactly (``structure`` forces one);
    * spring rest length ``L`` = ``L_ratio`` (log-uniform) times the natural
      length scale ``max(|F|, mu_s m g)/k`` of the motion.

    Parameters
    ----------
    structure : str or None
        Force one structure (``"generic"``, ``"exact_crit_roll"``, ...); ``None`` draws it.
    L_ratio : tuple of 2 floats
        Range of ``L`` over the natural length scale.

    Returns
    -------
    SearchStrategy of (DiskParams, str)
        The parameters and a label of the corners drawn.
    """
    if structure is None:
        structure = draw(st.sampled_from(
            ["generic"] * 12 + ["exact_crit_roll", "exact_crit_slip",
                               "exact_res_roll", "exact_res_slip"]))
    label = [structure]
    if structure == "generic":
        m = draw(_logu(0.1, 10.0))
        R = draw(_logu(0.05, 2.0))
        ratio = draw(st.one_of(st.none(), _logu(0.05, 2.0)))
        I = None if ratio is None else ratio * m * R * R
        k = draw(_logu(0.1, 100.0))
    else:
        # powers of two: every derived coefficient is exact in binary
        m = 2.0 ** draw(st.integers(-2, 3))
        R = 2.0 ** draw(st.integers(-3, 1))
        I = None
        if structure in ("exact_crit_roll", "exact_crit_slip"):
            kb = draw(st.integers(-3, 5))
            kb += (kb + int(math.log2(m))) % 2      # exponent of k m even
            k = 2.0 ** kb * (1.5 if structure == "exact_crit_roll" else 1.0)
        else:
            wexp = draw(st.integers(-2, 2))
            w = 2.0 ** wexp
            k = (1.5 if structure == "exact_res_roll" else 1.0) * m * w * w
    g = draw(st.one_of(st.just(9.81), st.floats(1.0, 20.0)))
    m_eff = m + (0.5 * m * R * R if I is None else I) / (R * R)
    c_roll, c_slip = 2.0 * math.sqrt(k * m_eff), 2.0 * math.sqrt(k * m)
    if structure == "exact_crit_roll":
        c = math.sqrt(4.0 * k * m_eff)   # 3 * 2^j: exact
        label.append("crit_roll")
    elif structure == "exact_crit_slip":
        c = math.sqrt(4.0 * k * m)
        label.append("crit_slip")
    elif structure.startswith("exact_res"):
        c = 0.0
        label.append("c0")
    else:
        kind = draw(st.sampled_from(["zero", "light", "light", "moderate", "over",
                                     "near_crit_roll", "near_crit_slip"]))
        label.append(kind)
        if kind == "zero":
            c = 0.0
        elif kind == "light":
            c = draw(_logu(1e-5, 0.05)) * c_slip
        elif kind == "moderate":
            c = draw(st.floats(0.05, 0.9)) * c_slip
        elif kind == "over":
            c = draw(_logu(1.05, 10.0)) * c_slip
        else:
            base = c_roll if kind == "near_crit_roll" else c_slip
            eps = draw(st.one_of(st.just(0.0), _signed(_logu(1e-12, 1e-3))))
            c = base * (1.0 + eps)
    # friction
    if draw(st.integers(0, 15)) == 0:
        mu_k = 0.0
    else:
        mu_k = draw(_logu(1e-3, 0.5))
    ms_kind = draw(st.sampled_from(["equal", "near", "range", "range", "range", "ten", "zero", "zero"]))
    if ms_kind == "zero" and "mu_s_zero" in PENDING_CORNERS:
        ms_kind = "range"
    label.append(f"mu_s:{ms_kind}")
    if ms_kind == "zero":   # frictionless contact: mu_s = mu_k = 0, rolling only at P_r = 0
        mu_s = mu_k = 0.0
    elif ms_kind == "equal":
        mu_s = mu_k
    elif ms_kind == "near":
        mu_s = mu_k * (1.0 + draw(_logu(1e-6, 1e-2)))
    elif ms_kind == "ten":
        mu_s = 10.0
    else:
        lo = max(mu_k, 1e-3)
        mu_s = min(10.0, max(mu_k, draw(_logu(lo, 10.0))))
    if mu_s == 0.0 and ms_kind != "zero":   # mu_k = 0 drawn: keep the tie band meaningful
        mu_s = 1e-3
    gamma = m * R * R / ((0.5 * m * R * R if I is None else I) + m * R * R)
    mu_ref = mu_s if mu_s > 0.0 else _MU_REF   # the force scale of a frictionless contact
    ref = (mu_ref * m * g) / (1.0 - gamma)
    f_kind = draw(st.sampled_from(["zero", "weak", "moderate", "moderate", "strong"]))
    label.append(f"F:{f_kind}")
    if f_kind == "zero":
        F = 0.0
    elif f_kind == "weak":
        F = draw(_signed(_logu(1e-3, 0.1))) * ref
    elif f_kind == "moderate":
        F = draw(_signed(_logu(0.1, 3.0))) * ref
    else:
        F = draw(_signed(_logu(3.0, 100.0))) * ref
    # frequency
    w_roll, w_slip = math.sqrt(k / m_eff), math.sqrt(k / m)
    if structure == "exact_res_roll":
        omega = math.sqrt(k / m_eff)      # exact: k/m_eff = w^2 with w a power of two
        label.append("w:res_roll")
    elif structure == "exact_res_slip":
        omega = math.sqrt(k / m)
        label.append("w:res_slip")
    else:
        w_kind = draw(st.sampled_from(["zero", "broad", "broad", "near_roll", "near_slip",
                                       "at_roll", "at_slip"]))
        label.append(f"w:{w_kind}")
        if w_kind == "zero":
            omega = 0.0
        elif w_kind == "broad":
            omega = draw(_logu(0.1, 10.0)) * draw(st.sampled_from([w_roll, w_slip]))
        elif w_kind.startswith("near"):
            base = w_roll if w_kind == "near_roll" else w_slip
            omega = base * (1.0 + draw(_signed(_logu(1e-8, 1e-2))))
        else:
            omega = w_roll if w_kind == "at_roll" else w_slip
    # spring rest length, relative to the natural length scale of the motion
    y_nat = max(abs(F), mu_ref * m * g) / k
    L = draw(_logu(*L_ratio)) * y_nat
    p = DiskParams(m=m, R=R, k=k, c=c, L=L, F=F, omega=omega, mu_s=mu_s, mu_k=mu_k, I=I, g=g)
    return p, "/".join(label)

@_composite
def initial_states(draw: Callable[..., Any], params: DiskParams, t0: float = 0.0
                   ) -> tuple[State | None, str]:
    """Initial states: rest (``None``), rolling (``theta' = x'/R``), slipping
    (``vc != 0``), slipping with a contact velocity just beyond the rulebook's zero
    (``vc_tiny``: ``|vc|`` between ``VC_ZERO_ULPS`` ulps and ``1e-12`` of its terms), or
    rolling on the friction threshold (``|P_r|`` at ``mu_s m g`` within ``0..1e-6``
    relative, the tie rule's domain).  Returns ``(y0, kind)``.

    Parameters
    ----------
    params : DiskParams
    t0 : float
        Start time (the friction-threshold states depend on the forcing phase).

    Returns
    -------
    SearchStrategy of (tuple or None, str)
    """
    p = params
    kind = draw(st.sampled_from(["rest", "rolling", "rolling", "slipping", "slipping", "tie",
                                 "vc_tiny", "vc_tiny"]))
    if kind == "vc_tiny" and "vc_tiny" in PENDING_CORNERS:
        kind = "slipping"
    y_nat = _y_nat(p)
    w = max(p.omega, p.w_roll)
    th0 = draw(st.floats(-math.pi, math.pi))
    if kind == "rest":
        return None, kind
    x0 = p.L + draw(_snapped(-3.0, 3.0)) * y_nat
    v0 = draw(_snapped(-3.0, 3.0)) * w * y_nat
    if kind == "rolling":
        return (x0, v0, th0, v0 / p.R), kind
    if kind == "slipping":
        dvc = draw(_signed(_logu(1e-3, 3.0))) * w * y_nat
        return (x0, v0, th0, (v0 - dvc) / p.R), kind
    if kind == "vc_tiny":
        v = v0 if v0 != 0.0 else w * y_nat
        r = draw(_signed(_logu(2.0 * VC_ZERO_ULPS * EPS, 1e-12)))
        return _tiny_vc_state(p, x0, v, th0, r), kind
    s = draw(st.sampled_from((1.0, -1.0)))
    eps = draw(st.one_of(st.just(0.0), _signed(_logu(1e-12, 1e-6))))
    target = s * p.static_limit * (1.0 + eps) / p.one_minus_gamma   # required Q
    x0 = p.L + (p.F * math.sin(p.omega * t0) - p.c * v0 - target) / p.k
    return (x0, v0, th0, v0 / p.R), kind

@_composite
def cases(draw: Callable[..., Any], max_periods: float = 20.0, max_natural_periods: float = 60.0,
          structure: str | None = None, L_ratio: tuple[float, float] = (0.3, 300.0)) -> Case:
    """Whole examples: parameters, start time, initial state and horizon.

    The horizon is ``1..max_periods`` forcing periods (``2 pi/sqrt(k/m_eff)`` if
    ``omega = 0``), capped at ``max_natural_periods`` periods of the fastest
    time scale ``2 pi/max(omega, sqrt(k/m))`` to bound the cost.  The start time
    is 0, a fraction of a period, or up to ``1e4`` s (segment-local time).
    ``L_ratio`` is passed to :func:`disk_params`.  One example in six is a
    release from rest exactly on the friction limit (:func:`release_on_limit`),
    with ``c = 0``, ``F = 0`` and ``mu_k = mu_s`` each imposed half of the time.

    Parameters
    ----------
    max_periods, max_natural_periods : float
        Horizon bounds (see above).
    structure : str or None
        Passed to :func:`disk_params`.
    L_ratio : tuple of 2 floats
        Passed to :func:`disk_params`.

    Returns
    -------
    SearchStrategy of Case
    """
    p, label = draw(disk_params(structure, L_ratio))
    corner = draw(st.sampled_from(["none"] * 5 + ["limit"]))
    if corner == "limit":
        changes = {}
        if draw(st.booleans()):
            changes["c"] = 0.0
        if draw(st.booleans()):
            changes["F"] = 0.0
        if draw(st.booleans()):
            changes["mu_k"] = p.mu_s
        p = p.replace(**changes)
        label += "/limit:" + (",".join(sorted(changes)) or "-")
    t_kind = draw(st.sampled_from(["zero", "zero", "small", "large"]))
    T_f = p.period if p.omega > 0 else 2.0 * math.pi / p.w_roll
    if t_kind == "zero":
        t0 = 0.0
    elif t_kind == "small":
        t0 = draw(st.floats(0.0, 3.0)) * T_f
    else:
        t0 = draw(_logu(1.0, 1e4))
    y0, y_kind = draw(initial_states(p, t0))
    if corner == "limit":
        y0, y_kind = release_on_limit(p, t0, draw(st.sampled_from((1.0, -1.0)))), "limit"
    n = draw(st.floats(1.0, max_periods))
    T_fast = 2.0 * math.pi / max(p.omega, math.sqrt(p.k / p.m))
    span = min(n * T_f, max_natural_periods * T_fast)
    return Case(p, t0 + span, y0, t0, f"{label}/y0:{y_kind}/t0:{t_kind}")


def numeric_cases() -> Any:
    """Examples for the comparisons with the numerical solver: ``L`` at most 30
    times the motion's natural length scale.  ``solve_ode`` integrates ``x`` itself,
    so its error per step is ``rtol |x|`` with ``|x| ~ L``: for ``L`` hundreds of
    times the motion that alone accumulates to ~1e-8 of the motion over a few
    hundred segments (the exact solver is checked at large ``L`` by every other
    property).

    Returns
    -------
    SearchStrategy of Case
    """
    return cases(L_ratio=(0.3, 30.0))
