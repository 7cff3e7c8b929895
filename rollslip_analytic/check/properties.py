"""Property checks of the exact solver and the hypothesis strategies that drive them.

This module holds the *one copy* of every property of the verification suite.  The
pytest suite (``tests/test_properties.py``, strategies re-exported by
``tests/strategies.py``) and ``rollslip verify`` (:mod:`rollslip_analytic.verify`)
both run the functions registered in :data:`PROPERTIES` on examples drawn from
the strategies below.

A property is a function ``check(case) -> Outcome``: it solves the case, measures
the worst error of its kind (a dimensionless relative error, defined in the
property's docstring and next to its tolerance), and raises
:class:`PropertyFailure` when the error exceeds the tolerance.

Scales used by the relative errors
----------------------------------
* States: component-wise, over the scales of
  :func:`rollslip_analytic.highprec.state_scales` of the stretch of motion being
  compared (a segment or a run, ends plus dense samples): position relative to the
  motion's amplitude ``max|x - L|`` (never below ``1e-4 |x|``), velocity
  ``max(|x'|, R|theta'|, w amplitude)``, angle ``max(|theta|, amplitude/R)``, angle rate
  ``S_v/R``.  The error of a state is the largest component error over its scale,
  after discounting ``ULP_DISCOUNT = 16`` ulps of the stored numbers and the
  resolution of the absolute time (``16 eps |t| rate_max``, :func:`_t_allow`): below
  those no float64 computation can go, at any ``L`` or ``t``.
* Two solutions that switch at slightly different times are compared at the same
  instant (:func:`_shift_state`); the switch times themselves are compared as
  ``|dt| / max(|t|, T_c)`` with ``T_c = 2 pi / max(omega, sqrt(k/m_eff))``.
* Forces: relative to ``mu_s m g`` (the tie band) plus the size of the force terms.
* Energies: relative to the largest term of the ledger (:func:`_ledger`).

Reproducible horizons
---------------------
Roll-slip motion can be sensitive: perturbations grow several-fold per slip, so
two correct solvers (or one solver and a transformed copy of the problem) part
ways after a while.  Comparisons of whole runs therefore only cover the
*reproducible prefix* (:func:`reproducible_prefix`): the segments over which the
exact solver started from states perturbed by ``PERTURBATIONS = (1e-9, 1e-12)``
(relative to the state scales) keeps the same regime sequence and an amplification
of either perturbation of at most ``AMP_MAX = 100``.  Inside the prefix the other
solver's errors (``<~ 1e-11``) stay below ``1e-9``, well inside the tolerances.

Mismatches and the mpmath referee
---------------------------------
A disagreement between two solutions (a different regime, or a switch time outside
the tolerance) fails the property unless it is explained:

* a stick/reversal decision that both solutions put within the tie band
  (:func:`switch_is_tie`, :func:`_slip_end_is_tie`);
* an exit event the mpmath twin of the regime (:mod:`rollslip_analytic.highprec`)
  declares a tie (overshoot within the band), ill-conditioned (a near-tangent
  crossing, both times roots to the band), or, for the numerical solver only, a
  crossing its documented arming rule cannot see (an excursion that starts at the
  segment start and lasts less than one of its scan sub-intervals), see
  :func:`_adjudicate_event`.

A missed real crossing, an event that is not a root of the exact exit function, a
different decision outside the band, or states that differ by more than the
tolerance fail, with the offending values in the message.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .highprec import time_scale
from ..model.params import DiskParams
from ..model.switching import TIE_BAND
from ..model.regimes import Regime, rolling_force
from ..solution import EndReason, Solution

try:  # the strategies need hypothesis; the checks themselves do not
    from hypothesis import strategies as st
except ImportError:  # pragma: no cover - hypothesis is a test dependency
    st = None

__all__ = [
    "Case", "Outcome", "PropertyFailure", "Property", "PROPERTIES", "property_names",
    "disk_params", "initial_states", "cases", "numeric_cases",
    "reproducible_prefix", "compare_runs", "switch_is_tie",
    "AMP_MAX", "PERTURBATIONS",
]

#: Relative sizes of the perturbations of the initial state that measure sensitivity.
#: Two sizes, because near a grazing switch the response is not linear (a slip of
#: length ~ sqrt(overshoot) appears or vanishes): a small perturbation is then
#: amplified far more than a large one.
PERTURBATIONS = (1e-9, 1e-12)
#: Largest amplification of that perturbation inside a reproducible prefix.
AMP_MAX = 100.0


# ============================================================================ cases
def _fmt(v) -> str:
    return repr(float(v))


@dataclass(frozen=True)
class Case:
    """One example: a parameter set, an initial state and a time span.

    Attributes
    ----------
    params : DiskParams
    t_end : float
    y0 : tuple of 4 floats or None
        ``None``: rest at ``x = L`` (the solver's default).
    t0 : float
    label : str
        Which corners of the strategy produced it (for reports).
    """

    params: DiskParams
    t_end: float
    y0: tuple | None = None
    t0: float = 0.0
    label: str = field(default="", compare=False)

    def solve(self, **kwargs) -> Solution:
        """``solve(params, t_end, y0, t0)`` with the exact solver."""
        from ..exact.solver import solve
        return solve(self.params, self.t_end, y0=self.y0, t0=self.t0, **kwargs)

    def y0_or_default(self) -> tuple:
        return (self.params.L, 0.0, 0.0, 0.0) if self.y0 is None else tuple(self.y0)

    def solve_call(self) -> str:
        """A ready-to-run Python snippet reproducing the case with :func:`solve`."""
        p = self.params
        fields = ", ".join(f"{n}={_fmt(getattr(p, n))}" for n in
                           ("m", "R", "k", "c", "L", "F", "omega", "mu_s", "mu_k", "I", "g"))
        y0 = "None" if self.y0 is None else "(" + ", ".join(_fmt(v) for v in self.y0) + ")"
        return ("from rollslip_analytic import DiskParams, solve\n"
                f"sol = solve(DiskParams({fields}), t_end={_fmt(self.t_end)}, y0={y0}, "
                f"t0={_fmt(self.t0)})")

    def __repr__(self) -> str:
        p = self.params
        return (f"Case({self.label}: m={p.m:.4g} R={p.R:.4g} I={p.I:.4g} k={p.k:.4g} c={p.c:.4g} "
                f"L={p.L:.4g} F={p.F:.4g} omega={p.omega:.6g} mu_s={p.mu_s:.4g} "
                f"mu_k={p.mu_k:.4g} g={p.g:.4g}; t0={self.t0:.6g} t_end={self.t_end:.6g} "
                f"y0={self.y0})")


# ============================================================================ strategies
if st is not None:
    def _logu(lo: float, hi: float):
        """Log-uniform floats in ``[lo, hi]``."""
        return st.floats(math.log(lo), math.log(hi)).map(math.exp)

    def _snapped(lo: float, hi: float, tiny: float = 1e-3):
        """Uniform floats in ``[lo, hi]`` with ``|u| < tiny`` snapped to 0 (hypothesis
        otherwise likes values such as 4e-193, a motion far below any solver's
        absolute tolerance; see the verification note on ``solve_ode``)."""
        return st.floats(lo, hi).map(lambda u: 0.0 if abs(u) < tiny else u)

    def _signed(strategy):
        return st.tuples(st.sampled_from((1.0, -1.0)), strategy).map(lambda t: t[0] * t[1])

    @st.composite
    def disk_params(draw, structure=None, L_ratio=(0.3, 300.0)):
        """``DiskParams`` covering the whole parameter space.

        * mass ``0.1..10``, radius ``0.05..2``, ``I/(m R^2)`` ``0.05..2`` or the
          uniform disk, stiffness ``0.1..100``, ``g`` 9.81 or ``1..20``;
        * damping: zero, light, moderate, over-damped, and near/at critical
          damping of either regime (rolling ``c = 2 sqrt(k m_eff)``, slip
          ``c = 2 sqrt(k m)``), relative offsets down to ``1e-12``;
        * friction: ``mu_k`` 0 or ``1e-3..0.5``; ``mu_s`` equal to ``mu_k``, just
          above it, anywhere up to 10, or exactly 10;
        * forcing: 0, or ``1e-3..100`` times the rolling limit
          ``mu_s m g/(1-gamma)`` (or of ``m g``), either sign;
        * frequency: 0, across a decade either side of, near (``1e-8..1e-2``
          relative) or at the rolling resonance ``sqrt(k/m_eff)`` or the slip
          resonance ``sqrt(k/m)``;
        * exact structures in binary arithmetic: critical damping and undamped
          resonance of either regime, exactly (``structure`` forces one);
        * spring rest length ``L`` = ``L_ratio`` (log-uniform) times the natural
          length scale ``max(|F|, mu_s m g)/k`` of the motion.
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
        ms_kind = draw(st.sampled_from(["equal", "near", "range", "range", "range", "ten"]))
        label.append(f"mu_s:{ms_kind}")
        if ms_kind == "equal":
            mu_s = mu_k
        elif ms_kind == "near":
            mu_s = mu_k * (1.0 + draw(_logu(1e-6, 1e-2)))
        elif ms_kind == "ten":
            mu_s = 10.0
        else:
            lo = max(mu_k, 1e-3)
            mu_s = min(10.0, max(mu_k, draw(_logu(lo, 10.0))))
        if mu_s == 0.0:   # frictionless contact: never roll; keep mu_s > 0 so the tie band is meaningful
            mu_s = 1e-3
        gamma = m * R * R / ((0.5 * m * R * R if I is None else I) + m * R * R)
        ref = (mu_s * m * g) / (1.0 - gamma)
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
        y_nat = max(abs(F), mu_s * m * g) / k
        L = draw(_logu(*L_ratio)) * y_nat
        p = DiskParams(m=m, R=R, k=k, c=c, L=L, F=F, omega=omega, mu_s=mu_s, mu_k=mu_k, I=I, g=g)
        return p, "/".join(label)

    @st.composite
    def initial_states(draw, params: DiskParams, t0: float = 0.0):
        """Initial states: rest (``None``), rolling (``theta' = x'/R``), slipping
        (``vc != 0``), or rolling on the friction threshold (``|P_r|`` at
        ``mu_s m g`` within ``0..1e-6`` relative, the tie rule's domain)."""
        p = params
        kind = draw(st.sampled_from(["rest", "rolling", "rolling", "slipping", "slipping", "tie"]))
        y_nat = max(abs(p.F), p.static_limit) / p.k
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
        s = draw(st.sampled_from((1.0, -1.0)))
        eps = draw(st.one_of(st.just(0.0), _signed(_logu(1e-12, 1e-6))))
        target = s * p.static_limit * (1.0 + eps) / p.one_minus_gamma   # required Q
        x0 = p.L + (p.F * math.sin(p.omega * t0) - p.c * v0 - target) / p.k
        return (x0, v0, th0, v0 / p.R), kind

    @st.composite
    def cases(draw, max_periods: float = 20.0, max_natural_periods: float = 60.0,
              structure=None, L_ratio=(0.3, 300.0)):
        """Whole examples: parameters, start time, initial state and horizon.

        The horizon is ``1..max_periods`` forcing periods (``2 pi/sqrt(k/m_eff)`` if
        ``omega = 0``), capped at ``max_natural_periods`` periods of the fastest
        time scale ``2 pi/max(omega, sqrt(k/m))`` to bound the cost.  The start time
        is 0, a fraction of a period, or up to ``1e4`` s (segment-local time).
        ``L_ratio`` is passed to :func:`disk_params`.
        """
        p, label = draw(disk_params(structure, L_ratio))
        t_kind = draw(st.sampled_from(["zero", "zero", "small", "large"]))
        T_f = p.period if p.omega > 0 else 2.0 * math.pi / p.w_roll
        if t_kind == "zero":
            t0 = 0.0
        elif t_kind == "small":
            t0 = draw(st.floats(0.0, 3.0)) * T_f
        else:
            t0 = draw(_logu(1.0, 1e4))
        y0, y_kind = draw(initial_states(p, t0))
        n = draw(st.floats(1.0, max_periods))
        T_fast = 2.0 * math.pi / max(p.omega, math.sqrt(p.k / p.m))
        span = min(n * T_f, max_natural_periods * T_fast)
        return Case(p, t0 + span, y0, t0, f"{label}/y0:{y_kind}/t0:{t_kind}")

    def numeric_cases():
        """Examples for the comparisons with the numerical solver: ``L`` at most 30
        times the motion's natural length scale.  ``solve_ode`` integrates ``x`` itself,
        so its error per step is ``rtol |x|`` with ``|x| ~ L``: for ``L`` hundreds of
        times the motion that alone accumulates to ~1e-8 of the motion over a few
        hundred segments (the exact solver is checked at large ``L`` by every other
        property)."""
        return cases(L_ratio=(0.3, 30.0))
else:  # pragma: no cover
    disk_params = initial_states = cases = numeric_cases = None


# ============================================================================ failures and outcomes
class PropertyFailure(AssertionError):
    """A property does not hold for an example.

    Attributes
    ----------
    prop : str
        Property name.
    error : float
        The offending error (in the property's own relative unit).
    tol : float
        The tolerance it exceeded.
    """

    def __init__(self, prop: str, message: str, error: float = float("nan"),
                 tol: float = float("nan")):
        super().__init__(f"[{prop}] {message}")
        self.prop = prop
        self.error = error
        self.tol = tol


@dataclass
class Outcome:
    """Result of one property check on one example.

    Attributes
    ----------
    error : float
        Worst relative error of the property's kind seen in the example.
    tol : float
        The property's tolerance for ``error``.
    notes : dict
        Counters (e.g. segments compared, ties allowed), summed in reports.
    maxima : dict
        Worst values of secondary errors (e.g. the end-state error of
        ``exact_events``), maximised in reports.
    """

    error: float
    tol: float
    notes: dict = field(default_factory=dict)
    maxima: dict = field(default_factory=dict)


def _fail(prop: str, message: str, error: float = float("nan"), tol: float = float("nan")):
    raise PropertyFailure(prop, message, error, tol)


# ============================================================================ helpers
#: Time scale ``T_c = 2 pi / max(omega, sqrt(k/m_eff))``.
_tc = time_scale


def _rate_max(p: DiskParams) -> float:
    """Fastest rate of any regime: forcing, slip natural frequency, viscous decay c/m."""
    return max(p.omega, math.sqrt(p.k / p.m), p.c / p.m)


def _time_err(p: DiskParams, ta: float, tb: float) -> float:
    """``|ta - tb| / max(|ta|, |tb|, T_c)``."""
    return abs(ta - tb) / max(abs(ta), abs(tb), _tc(p))


#: Differences below this many ulps of the stored numbers are representation, not error.
ULP_DISCOUNT = 16
_EPS = float(np.finfo(float).eps)


def _t_allow(p: DiskParams, t: float) -> float:
    """Relative state change over ``ULP_DISCOUNT`` ulps of the absolute time ``t``,
    ``ULP_DISCOUNT eps |t| rate_max``: the float64 resolution of a state evaluated at
    a large absolute time (the forcing phase ``omega t`` carries that rounding)."""
    return ULP_DISCOUNT * _EPS * abs(t) * _rate_max(p)


def _state_err(ya, yb, S, allow: float = 0.0, discount: bool = True) -> float:
    """``max_i (|ya_i - yb_i| - ULP_DISCOUNT ulp - allow S_i) / S_i`` (at least 0): the
    relative state error, after discounting the float64 representation limit of the
    stored numbers (``x`` is a number near ``L``, whose ulps may exceed a
    motion-relative tolerance when ``L`` is large) and ``allow`` (relative; e.g.
    :func:`_t_allow`)."""
    a = np.asarray(ya, dtype=float)
    b = np.asarray(yb, dtype=float)
    S = np.asarray(S, dtype=float)
    d = np.abs(a - b) - allow * S
    if discount:
        d -= ULP_DISCOUNT * _EPS * np.maximum(np.abs(a), np.abs(b))
    return float(np.max(np.maximum(d, 0.0) / S))


def _scales(p: DiskParams, *state_sets) -> np.ndarray:
    from .highprec import state_scales
    cols = [np.asarray(s, dtype=float).reshape(4, -1) for s in state_sets]
    return state_scales(p, np.concatenate(cols, axis=1))


def _dense_samples(seg, n: int = 64) -> np.ndarray:
    """The segment's dense output at ``n + 1`` equally spaced times, ends included."""
    tt = seg.t_start + (seg.t_end - seg.t_start) * (np.arange(n + 1) / n)
    tt[-1] = seg.t_end
    return seg.dense(tt)


def _sol_scales(sol: Solution) -> np.ndarray:
    """State scales over a whole run (every segment's dense output sampled)."""
    cols = [np.array(s.y_start)[:, None] for s in sol.segments]
    cols += [np.array(s.y_end)[:, None] for s in sol.segments]
    cols += [_dense_samples(s) for s in sol.segments]
    return _scales(sol.params, np.concatenate(cols, axis=1))


_GL_N = 10
_GL_X, _GL_W = np.polynomial.legendre.leggauss(_GL_N)


def _panels(p: DiskParams, t_a: float, t_b: float):
    """Gauss-Legendre nodes and weights on ``[t_a, t_b]``, split into panels of length
    at most ``1 / rate_max`` (``_GL_N`` nodes each): exact to roundoff for the
    exponential-trigonometric integrands of the ledger."""
    dur = t_b - t_a
    if dur <= 0.0:
        return np.empty(0), np.empty(0), np.array([t_a, t_b])
    n = max(1, int(math.ceil(dur * _rate_max(p))))
    edges = t_a + dur * np.arange(n + 1) / n
    edges[-1] = t_b
    h = np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    nodes = (mid[:, None] + 0.5 * h[:, None] * _GL_X[None, :]).ravel()
    weights = (0.5 * h[:, None] * _GL_W[None, :]).ravel()
    return nodes, weights, edges


def _acc(p: DiskParams, regime: Regime, t, x, v):
    """``x''`` of a regime (MODEL.md section 3), elementwise."""
    Q = p.F * np.sin(p.omega * np.asarray(t, dtype=float)) - p.c * v - p.k * (x - p.L)
    if regime is Regime.ROLL:
        return Q / p.m_eff
    return (Q - regime.sign * p.kinetic_force) / p.m


def _theta_acc(p: DiskParams, regime: Regime, xdd):
    if regime is Regime.ROLL:
        return xdd / p.R
    return np.full(np.shape(xdd), regime.sign * p.kinetic_force * p.R / p.I)


def _rolling_force_rate(p: DiskParams, t, x, v):
    """``dP_r/dt`` under the rolling dynamics."""
    acc = _acc(p, Regime.ROLL, t, x, v)
    return p.one_minus_gamma * (p.F * p.omega * np.cos(p.omega * np.asarray(t, dtype=float))
                                - p.c * acc - p.k * v)


def _shift_state(p: DiskParams, regime: Regime, t_from: float, y, t_to: float) -> np.ndarray:
    """State ``y`` at ``t_from`` moved to ``t_to`` to first order along the regime's
    vector field, ``y + f(t, y) (t_to - t_from)``.  Two solutions that switch at
    slightly different times (within the time tolerance) are compared at the same
    instant this way; the second-order remainder is ``~|y''| dt^2``, negligible."""
    y = np.asarray(y, dtype=float)
    dt = t_to - t_from
    if dt == 0.0:
        return y
    xdd = float(_acc(p, regime, t_from, y[0], y[1]))
    thdd = float(_theta_acc(p, regime, xdd))
    return y + dt * np.array([y[1], xdd, y[3], thdd])


def _energy(p: DiskParams, Y) -> np.ndarray:
    """Kinetic plus spring energy ``m x'^2/2 + I theta'^2/2 + k (x-L)^2/2``."""
    Y = np.asarray(Y, dtype=float)
    return 0.5 * p.m * Y[1] ** 2 + 0.5 * p.I * Y[3] ** 2 + 0.5 * p.k * (Y[0] - p.L) ** 2


def _perturbed_y0(case: Case, sol: Solution, delta: float) -> tuple:
    """The initial state moved by ``delta`` (relative to the state scales) in ``x`` and
    ``x'``, keeping the contact velocity ``vc0`` (so the initial regime is kept)."""
    y = np.array(sol.segments[0].y_start, dtype=float)
    S = _sol_scales(sol)
    p = case.params
    dx, dv = delta * S[0], -0.6 * delta * S[1]
    return (y[0] + dx, y[1] + dv, y[2], y[3] + dv / p.R)


def reproducible_prefix(case: Case, sol: Solution | None = None,
                        deltas=PERTURBATIONS, amp_max: float = AMP_MAX):
    """Number of leading segments of the exact run over which the motion is reproducible.

    The exact solver is run again from the initial state moved by each ``delta``
    (relative to the state scales; :func:`_perturbed_y0`).  Segment ``i`` is in the
    prefix if every segment up to it has the same regime in all runs and the
    difference at its end (state over the run's scales, switch time over
    ``max(|t|, T_c)``) is at most ``amp_max * delta`` for every ``delta``.

    Returns
    -------
    n : int
        Length of the prefix (0..n_segments).
    amp : list of float
        Largest amplification of the perturbations at the end of each segment of
        the prefix.
    """
    from ..exact.solver import solve
    if sol is None:
        sol = case.solve()
    p = case.params
    S = _sol_scales(sol)
    n = len(sol.segments)
    amps = [0.0] * n
    for delta in deltas:
        try:
            pert = solve(p, case.t_end, y0=_perturbed_y0(case, sol, delta), t0=case.t0)
        except Exception:  # noqa: BLE001 - a failure here is found by the other checks
            return 0, []
        k = 0
        for a, b in zip(sol.segments[:n], pert.segments):
            if a.regime is not b.regime:
                break
            yb = _shift_state(p, b.regime, b.t_end, b.y_end, a.t_end)
            err = max(_state_err(a.y_end, yb, S, discount=False),
                      _time_err(p, a.t_end, b.t_end))
            amp = err / delta
            if amp > amp_max:
                break
            if (a.end_reason is EndReason.T_END) != (b.end_reason is EndReason.T_END):
                break
            amps[k] = max(amps[k], amp)
            k += 1
        n = k
    return n, amps[:n]


# ---------------------------------------------------------------------------- mp adjudication
def _band_scale(p: DiskParams, regime: Regime, S) -> float:
    """What the tie band is relative to: ``mu_s m g`` for rolling (the documented
    TIE_BAND), the velocity scale for the ``vc = 0`` threshold of a slip."""
    return p.static_limit if regime is Regime.ROLL else float(S[1])


def _mp_sup(hp, a: float, b: float, n: int = 24):
    """Largest value of the mp exit function on ``[a, b]`` (sampled, then refined at
    the best sample by Newton on ``f'``); returns ``(t, f)`` as floats."""
    import mpmath
    if b < a:
        a, b = b, a
    ts = [a + (b - a) * i / n for i in range(n + 1)]
    vals = [hp.exit_function(t)[0] for t in ts]
    i = max(range(len(ts)), key=lambda j: vals[j])
    t_best, f_best = ts[i], vals[i]
    if 0 < i < n:
        with mpmath.workdps(hp.work_dps):
            t = mpmath.mpf(t_best)
            h = mpmath.mpf(b - a) / n
            for _ in range(40):
                d1 = hp.exit_function(t)[1]
                eps = h * mpmath.mpf(10) ** -12
                d2 = (hp.exit_function(t + eps)[1] - hp.exit_function(t - eps)[1]) / (2 * eps)
                if d2 == 0:
                    break
                step = d1 / d2
                t_new = t - step
                if not (a <= t_new <= b):
                    break
                t = t_new
                if abs(step) < h * mpmath.mpf(10) ** -25:
                    break
            f = hp.exit_function(t)[0]
            if f > f_best:
                t_best, f_best = float(t), f
    return float(t_best), float(f_best)


@dataclass
class _EventVerdict:
    ok: bool
    kind: str      # "match", "ill-conditioned", "tie", "numeric-arming", or a failure kind
    message: str = ""
    time_error: float = 0.0


def _adjudicate_event(p: DiskParams, regime: Regime, t_start: float, y_start, t_a: float,
                      a_is_event: bool, t_b: float, b_is_event: bool, S,
                      names=("analytic", "numeric"), tol_t: float = 1e-8) -> _EventVerdict:
    """Decide whether two solvers' different exit times of the same regime from the same
    start state are acceptable.  The mpmath twin (started from ``(t_start, y_start)``)
    is the referee.

    Acceptable: (1) the two times are within ``tol_t``; (2) *ill-conditioned*: both
    are events and the exact exit function stays within the tie band of 0 between
    them (a near-tangent crossing, whose time no float64 solver can pin down); (3)
    *tie*: the earlier event is an overshoot of at most the tie band, which the other
    solver was entitled to miss; (4) *numeric-arming*: the numerical solver (``names``
    entry ``"numeric"``) missed a real crossing whose whole excursion began at the
    segment start with the exit function at 0 and lasted less than one of its scan
    sub-intervals, which its documented arming rule cannot see (module docstring of
    :mod:`rollslip_analytic.numeric`, "No event may fire at the start").
    Anything else (a missed real crossing or an event that is not a root) fails.
    """
    from .highprec import HPSegment
    terr = _time_err(p, t_a, t_b)
    if terr <= tol_t and a_is_event == b_is_event:
        return _EventVerdict(True, "match", time_error=terr)
    band = TIE_BAND * _band_scale(p, regime, S)
    hp = HPSegment(p, regime, t_start, y_start)
    # every reported event must be a root of the exact exit function (to the band)
    for t, is_ev, who in ((t_a, a_is_event, names[0]), (t_b, b_is_event, names[1])):
        if is_ev:
            f = float(hp.exit_function(t)[0])
            if abs(f) > band:
                return _EventVerdict(False, "false-event",
                                     f"{who} ends {regime.value} at t={t!r} where the exact exit "
                                     f"function is {f:.3e} (tie band {band:.3e})", terr)
    (t1, e1, w1), (t2, e2, w2) = sorted(((t_a, a_is_event, names[0]), (t_b, b_is_event, names[1])))
    if not e1:   # the earlier end is a horizon: nothing to adjudicate (cannot happen)
        return _EventVerdict(False, "horizon", f"{w1} ends at the horizon before {w2}'s event", terr)
    t_sup, f_sup = _mp_sup(hp, t1, t2)
    if e2 and f_sup <= band:
        return _EventVerdict(True, "ill-conditioned", time_error=terr)
    if f_sup <= band:
        return _EventVerdict(True, "tie", time_error=terr)
    # the exact exit function exceeds the band between the two ends: the later solver
    # (w2) missed a real crossing at about t1 -- unless it is the numeric arming case
    if w2 == "numeric":
        from .numeric import SUBSTEPS_PER_PERIOD
        dt_cap = 2.0 * math.pi / max(p.omega, math.sqrt(p.k / p.m)) / SUBSTEPS_PER_PERIOD
        f0 = float(hp.exit_function(t_start)[0])
        if abs(f0) <= band and t1 - t_start <= dt_cap:
            return _EventVerdict(True, "numeric-arming", time_error=terr)
    return _EventVerdict(False, "missed-crossing",
                         f"{w2} misses the exit of {regime.value} that {w1} finds at t={t1!r}: "
                         f"the exact exit function reaches {f_sup:.3e} at t={t_sup!r} "
                         f"(tie band {band:.3e}); {w2} ends at t={t2!r}", terr)


def switch_is_tie(p: DiskParams, t: float, y) -> bool:
    """Whether the stick/reversal decision at a slip end at ``(t, y)`` is a tie:
    ``| |P_r| - mu_s m g | <= TIE_BAND mu_s m g`` (the documented tie band)."""
    apr = abs(float(rolling_force(p, t, y[0], y[1])))
    lim = p.static_limit
    return abs(apr - lim) <= TIE_BAND * lim * (1.0 + 1e-6)


def _slip_end_is_tie(p: DiskParams, seg) -> bool:
    """Whether a solver's slip segment ends in a tie of the stick/reversal decision, by
    that solver's own state (:func:`switch_is_tie`) or, failing that, by the exact
    continuation of its own segment start: the mpmath twin from ``(t_start,
    y_start)`` of the segment, its exact slip end near ``t_end``, and ``|P_r|`` there.
    The second reading removes the solver's integration error inside the segment
    (for the numerical solver it can exceed the tie band, e.g. ``|P_r|`` formed
    from a displacement much smaller than ``x``) while keeping its own view of the
    motion up to the segment start."""
    if switch_is_tie(p, seg.t_end, seg.y_end):
        return True
    from .highprec import hp_event_time, HPSegment
    hp = HPSegment(p, seg.regime, seg.t_start, seg.y_start)
    root = hp_event_time(p, hp, t_guess=seg.t_end)
    if not root.converged:
        return False
    y = [float(v) for v in hp.state(root.t)]
    return switch_is_tie(p, float(root.t), y)


# ---------------------------------------------------------------------------- run comparison
@dataclass
class _Frame:
    """How to read a second run in the frame of the reference run."""

    params: DiskParams
    regime: Callable = staticmethod(lambda r: r)
    time: Callable = staticmethod(lambda t: t)
    state: Callable = staticmethod(lambda y: np.asarray(y, dtype=float))


def compare_runs(prop: str, ref: Solution, other: Solution, n_prefix: int, frame: _Frame,
                 tol_state: float, tol_time: float, names=("analytic", "other")):
    """Compare two runs segment by segment over the first ``n_prefix`` segments of ``ref``.

    ``other`` is read through ``frame`` (regime, time and state maps into the frame of
    ``ref``).  Regimes must agree; switch times must agree to ``tol_time``
    (``|dt| / max(|t|, T_c)``) and end states to ``tol_state`` (component-wise over
    the run's state scales, :func:`rollslip_analytic.highprec.state_scales`).  A
    disagreement ends the comparison without failing only if it is a tie of both runs
    (a stick/reversal decision within the tie band at the switch, see
    :func:`switch_is_tie`) or an event the mpmath referee accepts
    (:func:`_adjudicate_event`); otherwise :class:`PropertyFailure` is raised.

    Returns
    -------
    dict
        ``compared`` (segments), ``state_error``, ``time_error`` (worst seen) and
        ``stop`` (why the comparison stopped early, or ``""``).
    """
    p = ref.params
    S = _sol_scales(ref)
    worst_s = worst_t = 0.0
    out = {"compared": 0, "state_error": 0.0, "time_error": 0.0, "stop": ""}
    osegs = other.segments
    for i in range(min(n_prefix, len(ref.segments))):
        a = ref.segments[i]
        if i >= len(osegs):
            _fail(prop, f"{names[1]} has only {len(osegs)} segments, {names[0]} has a segment "
                        f"{i} ({a.regime.value} from t={a.t_start!r})")
        b = osegs[i]
        rb = frame.regime(b.regime)
        if rb is not a.regime:
            if i == 0:
                yb0 = b.y_start
                tie = switch_is_tie(p, a.t_start, a.y_start) and \
                    switch_is_tie(frame.params, b.t_start, yb0)
            else:
                prev_a, prev_b = ref.segments[i - 1], osegs[i - 1]
                tie = prev_a.regime.is_slip and prev_b.regime.is_slip and \
                    _slip_end_is_tie(p, prev_a) and _slip_end_is_tie(frame.params, prev_b)
            if tie:
                out["stop"] = f"tie at switch {i}"
                break
            _fail(prop, f"segment {i}: {names[0]} is in {a.regime.value}, {names[1]} in "
                        f"{rb.value} (from t={a.t_start!r}); not a tie of the switching rule")
        a_ev = a.end_reason is not EndReason.T_END
        b_ev = b.end_reason is not EndReason.T_END
        tb = frame.time(b.t_end)
        terr = _time_err(p, a.t_end, tb)
        if a_ev != b_ev or terr > tol_time:
            v = _adjudicate_event(p, a.regime, a.t_start, a.y_start, a.t_end, a_ev, tb, b_ev,
                                  S, names=names, tol_t=tol_time)
            if not v.ok:
                _fail(prop, f"segment {i} ({a.regime.value} from t={a.t_start!r}): {v.message}",
                      terr, tol_time)
            out["stop"] = f"{v.kind} at segment {i}"
            break
        worst_t = max(worst_t, terr)
        yb = _shift_state(p, a.regime, tb, frame.state(b.y_end), a.t_end)
        serr = _state_err(a.y_end, yb, S, _t_allow(p, a.t_end))
        if serr > tol_state:
            _fail(prop, f"segment {i} ({a.regime.value}, t={a.t_start!r}..{a.t_end!r}): end states "
                        f"differ by {serr:.3e} (relative, tolerance {tol_state:.1e}): "
                        f"{names[0]} {a.y_end}, {names[1]} {tuple(float(v) for v in yb)} "
                        f"(moved from its switch time {tb!r})",
                  serr, tol_state)
        worst_s = max(worst_s, serr)
        out["compared"] = i + 1
        if not a_ev:
            break
    out["state_error"], out["time_error"] = worst_s, worst_t
    return out


# ============================================================================ the properties
#: Segment-wise and trajectory agreement with the numerical solver: relative 1e-8
#: (states over the motion's scales, times over max(|t|, T_c)) at rtol 1e-12.  The
#: numerical error is ~1e-11 per segment, so this leaves a factor of >100.
TOL_NUMERIC = 1e-8
#: Largest step of the numerical solver, as a fraction of ``1/rate_max`` (the fastest
#: rate of the problem, including the viscous decay ``c/m``).  Without a step cap DOP853
#: takes steps of ``h lambda ~ 2`` on overdamped slips, where its error estimate fails:
#: it then ends a 40 s slip 1e-7 (relative) off at rtol 1e-12 (see the verification note).
NUMERIC_MAX_STEP = 0.25


def _numeric_max_step(p: DiskParams) -> float:
    return NUMERIC_MAX_STEP / _rate_max(p)


#: mpmath confirmation of float64 event times: relative 1e-12 (over max(|t|, T_c)).
TOL_EVENT_TIME = 1e-12
#: Backward error of an ill-conditioned (near-tangent) event: the exact exit function
#: at the float64 time, relative to the size of its terms.
TOL_EVENT_RESIDUAL = 1e-12
#: mpmath confirmation of float64 states (end states and interior points): relative
#: 1e-11 over the state scales (the closed form is accurate to ~1e3 ulps).
TOL_STATE_MP = 1e-11
#: Integral-form ODE residual of a segment's dense output, relative to the scales.
TOL_ODE_RESIDUAL = 1e-11
#: Physics checks: continuity and rolling constraint to 1e-12 of the scales (a few
#: thousand ulps); the friction cone and the slip sign to the tie band plus 1e-12.
TOL_PHYSICS = 1e-12
#: Energy ledger: 1e-9 relative to the largest term of the ledger.
TOL_ENERGY = 1e-9
#: Symmetries: relative 1e-9 (float rounding of the transformed inputs, amplified by at
#: most AMP_MAX inside the reproducible prefix, is ~1e-13).
TOL_SYMMETRY = 1e-9
#: The exactness properties confirm at most this many segments per example (evenly
#: spread over the run, first and last included) to bound the mpmath cost.
MP_SEGMENTS = 12


def _pick_segments(sol: Solution, n: int = MP_SEGMENTS) -> list:
    segs = sol.segments
    if len(segs) <= n:
        return list(range(len(segs)))
    return sorted(set(int(round(v)) for v in np.linspace(0, len(segs) - 1, n)))


def _segment_scales(p: DiskParams, seg, n: int = 64) -> np.ndarray:
    """State scales of one segment (its ends and ``n + 1`` dense samples)."""
    return _scales(p, np.array(seg.y_start), np.array(seg.y_end), _dense_samples(seg, n))


def check_segment_agreement(case: Case) -> Outcome:
    """Every exact segment versus :func:`~rollslip_analytic.numeric.integrate_segment`
    started from the same state in the same regime (DOP853, rtol 1e-12, steps of at
    most ``NUMERIC_MAX_STEP / rate_max``): same exit
    time (``TOL_NUMERIC`` over ``max(|t|, T_c)``), same end state (``TOL_NUMERIC``
    component-wise over the segment's state scales) and the same continuation
    (stick / reversal / slip direction).  Where the exit times differ, the mpmath
    referee (:func:`_adjudicate_event`) decides; an ill-conditioned event is then
    compared through the mpmath state at the numerical end time."""
    from .numeric import integrate_segment
    from .highprec import HPSegment
    from ..exact.solver import next_regime
    prop = "segment_agreement"
    p = case.params
    sol = case.solve()
    worst = 0.0
    notes = {"segments": 0}
    maxima = {"time": 0.0, "state": 0.0}
    for i, a in enumerate(sol.segments):
        b = integrate_segment(p, a.regime, a.t_start, a.y_start, case.t_end, rtol=1e-12,
                              max_step=_numeric_max_step(p))
        S = _segment_scales(p, a)
        a_ev = a.end_reason is not EndReason.T_END
        b_ev = b.end_reason is not EndReason.T_END
        v = _adjudicate_event(p, a.regime, a.t_start, a.y_start, a.t_end, a_ev, b.t_end, b_ev,
                              S, names=("analytic", "numeric"), tol_t=TOL_NUMERIC)
        if not v.ok:
            _fail(prop, f"segment {i} ({a.regime.value} from t={a.t_start!r}): {v.message}",
                  v.time_error, TOL_NUMERIC)
        notes["segments"] += 1
        yb = b.y_end
        if v.kind == "match":
            worst = max(worst, v.time_error)
            maxima["time"] = max(maxima["time"], v.time_error)
            ya = a.y_end
            yb = _shift_state(p, b.regime, b.t_end, b.y_end, a.t_end)
        elif v.kind == "ill-conditioned":
            notes["ill-conditioned"] = notes.get("ill-conditioned", 0) + 1
            ya = tuple(float(u) for u in HPSegment(p, a.regime, a.t_start, a.y_start).state(b.t_end))
        else:
            notes[v.kind] = notes.get(v.kind, 0) + 1
            continue
        serr = _state_err(ya, yb, S, _t_allow(p, b.t_end))
        if serr > TOL_NUMERIC:
            _fail(prop, f"segment {i} ({a.regime.value}, t={a.t_start!r}..{a.t_end!r}): end states "
                        f"differ by {serr:.3e} > {TOL_NUMERIC:.0e}: analytic {ya}, numeric "
                        f"{tuple(float(v) for v in yb)} (at the analytic end time)",
                  serr, TOL_NUMERIC)
        worst = max(worst, serr)
        maxima["state"] = max(maxima["state"], serr)
        if v.kind == "match" and a_ev:
            nxt_a = next_regime(p, a.regime, a.t_end, a.y_end)[0]
            nxt_b = b.dense.next_regime
            if nxt_a is not nxt_b and not (a.regime.is_slip and _slip_end_is_tie(p, a)
                                           and _slip_end_is_tie(p, b)):
                _fail(prop, f"segment {i} ({a.regime.value}) ends at t={a.t_end!r}: analytic "
                            f"continues in {nxt_a.value}, numeric in {nxt_b.value}; not a tie")
    return Outcome(worst, TOL_NUMERIC, notes, maxima)


def check_trajectory_agreement(case: Case) -> Outcome:
    """Whole runs of :func:`~rollslip_analytic.solve` and
    :func:`~rollslip_analytic.numeric.solve_ode` (DOP853, rtol 1e-12, capped steps) over the
    reproducible prefix (:func:`reproducible_prefix`): the same regime sequence, the
    same switch times and states (``TOL_NUMERIC``).  A mismatch ends the comparison
    only if both solutions put it within the tie band (or the mpmath referee accepts
    the event, see :func:`compare_runs`); otherwise the property fails."""
    from .numeric import solve_ode
    prop = "trajectory_agreement"
    p = case.params
    sol = case.solve()
    n, amps = reproducible_prefix(case, sol)
    notes = {"prefix": n, "segments": len(sol.segments)}
    if n == 0:
        return Outcome(0.0, TOL_NUMERIC, notes)
    t_stop = min(case.t_end, sol.segments[n - 1].t_end + 0.25 * _tc(p))
    num = solve_ode(p, t_stop, y0=case.y0, t0=case.t0, rtol=1e-12, max_step=_numeric_max_step(p))
    res = compare_runs(prop, sol, num, n, _Frame(p), TOL_NUMERIC, TOL_NUMERIC,
                       names=("analytic", "numeric"))
    notes["compared"] = res["compared"]
    if res["stop"]:
        notes["stop:" + res["stop"].split(" ")[0]] = 1
    return Outcome(max(res["state_error"], res["time_error"]), TOL_NUMERIC, notes,
                   {"time": res["time_error"], "state": res["state_error"]})


def check_exact_events(case: Case) -> Outcome:
    """Float64 event times and end states confirmed in mpmath
    (:func:`~rollslip_analytic.highprec.confirm_segment`, 40 digits) for up to
    ``MP_SEGMENTS`` segments: event time within ``TOL_EVENT_TIME`` (relative to
    ``max(|t|, T_c)``) of the mpmath root, or, for an ill-conditioned near-tangent
    event, a backward error (exact exit function at the float64 time over the size of
    its terms) below ``TOL_EVENT_RESIDUAL``; end state (at the float64 time) within
    ``TOL_STATE_MP`` of the mpmath state."""
    from .highprec import confirm_segment
    prop = "exact_events"
    p = case.params
    sol = case.solve()
    worst = 0.0
    notes = {"segments": 0}
    maxima = {"end_state": 0.0, "event_residual": 0.0}
    for i in _pick_segments(sol):
        seg = sol.segments[i]
        S = _segment_scales(p, seg)
        rep = confirm_segment(p, seg, scales=S)
        notes["segments"] += 1
        e_state = max(0.0, rep.end_state_error - _t_allow(p, seg.t_end))
        if e_state > TOL_STATE_MP:
            _fail(prop, f"segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): float64 "
                        f"end state differs from mpmath by {rep.end_state_error:.3e} "
                        f"(per component {rep.end_state_errors})", e_state, TOL_STATE_MP)
        maxima["end_state"] = max(maxima["end_state"], e_state)
        if rep.event is None:
            continue
        # backward error net of the time resolution (|f'| times ulps of t)
        e_res = max(0.0, rep.event_residual - _t_allow(p, seg.t_end))
        maxima["event_residual"] = max(maxima["event_residual"], e_res)
        if rep.event.converged and rep.event_time_error <= TOL_EVENT_TIME:
            worst = max(worst, rep.event_time_error)
            continue
        # ill-conditioned: the float64 time must be a root of the exact exit function
        if e_res <= TOL_EVENT_RESIDUAL:
            notes["ill-conditioned"] = notes.get("ill-conditioned", 0) + 1
            continue
        _fail(prop, f"segment {i} ({seg.regime.value}) ends at t={seg.t_end!r} ({seg.end_reason.value}): "
                    f"mpmath event time {rep.event.t if rep.event.converged else 'not found'}, "
                    f"relative time error {rep.event_time_error:.3e}, exact exit function there "
                    f"{rep.event_residual:.3e} of its terms",
              rep.event_time_error, TOL_EVENT_TIME)
    return Outcome(worst, TOL_EVENT_TIME, notes, maxima)


def check_exact_ode(case: Case) -> Outcome:
    """Each segment's float64 dense output satisfies its ODE (up to ``MP_SEGMENTS``
    segments).  The residual is checked in integral form, in mpmath, on every
    Gauss-Legendre panel ``[a, b]`` of the segment (:func:`_panels`):
    ``x(b) - x(a) - int x'``, ``x'(b) - x'(a) - int x''(t, x, x')``,
    ``theta(b) - theta(a) - int theta'`` and ``theta'(b) - theta'(a) - int theta''``,
    with ``x''``, ``theta''`` from the regime's ODE evaluated exactly on the float64
    samples and the sums in mpmath; each relative to the segment's state scales,
    tolerance ``TOL_ODE_RESIDUAL``.  Interior points are also compared with the
    mpmath twin (``TOL_STATE_MP``)."""
    import mpmath
    from .highprec import HPSegment
    prop = "exact_ode"
    p = case.params
    sol = case.solve()
    worst = 0.0
    notes = {"segments": 0, "panels": 0}
    maxima = {"pointwise_vs_mp": 0.0}
    mp = mpmath.mpf
    with mpmath.workdps(40):
        F, om, c, k, L = mp(p.F), mp(p.omega), mp(p.c), mp(p.k), mp(p.L)
        m, m_eff = mp(p.m), mp(p.m) + mp(p.I) / (mp(p.R) ** 2)
        fk = mp(p.mu_k) * mp(p.m) * mp(p.g)
        th_acc_slip = fk * mp(p.R) / mp(p.I)
        R = mp(p.R)
    for i in _pick_segments(sol):
        seg = sol.segments[i]
        if seg.t_end <= seg.t_start:
            continue
        S = _segment_scales(p, seg)
        nodes, weights, edges = _panels(p, seg.t_start, seg.t_end)
        Yn = seg.dense(nodes)
        Ye = seg.dense(edges)
        s = seg.regime.sign
        with mpmath.workdps(40):
            npan = len(edges) - 1
            worst_seg = 0.0
            for j in range(npan):
                sl = slice(j * _GL_N, (j + 1) * _GL_N)
                ix = iv = ith = ithd = mp(0)
                for tt, ww, x, v, th, thd in zip(nodes[sl], weights[sl], Yn[0, sl], Yn[1, sl],
                                                 Yn[2, sl], Yn[3, sl]):
                    w_ = mp(ww)
                    Q = F * mpmath.sin(om * mp(tt)) - c * mp(v) - k * (mp(x) - L)
                    if s == 0:
                        acc = Q / m_eff
                        tacc = acc / R
                    else:
                        acc = (Q - s * fk) / m
                        tacc = s * th_acc_slip
                    ix += w_ * mp(v)
                    iv += w_ * acc
                    ith += w_ * mp(thd)
                    ithd += w_ * tacc
                d = [mp(Ye[r, j + 1]) - mp(Ye[r, j]) for r in range(4)]
                # discount the float64 resolution of the samples: ULP_DISCOUNT ulps of
                # the end values and the time-rounding allowance at both ends
                al = 2.0 * _t_allow(p, seg.t_end)
                res = [max(0.0, float(abs(d[r] - ig)) - ULP_DISCOUNT * _EPS *
                           (abs(Ye[r, j]) + abs(Ye[r, j + 1]))) / S[r] - al
                       for r, ig in enumerate((ix, iv, ith, ithd))]
                worst_seg = max(worst_seg, max(res))
            notes["panels"] += npan
        tol_res = TOL_ODE_RESIDUAL
        if worst_seg > tol_res:
            _fail(prop, f"segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): ODE "
                        f"residual {worst_seg:.3e} of the state scales", worst_seg, tol_res)
        worst = max(worst, worst_seg)
        # interior points against the mpmath twin
        hp = HPSegment(p, seg.regime, seg.t_start, seg.y_start)
        tt = seg.t_start + (seg.t_end - seg.t_start) * np.array([0.13, 0.37, 0.61, 0.89])
        Yd = seg.dense(tt)
        for j, t in enumerate(tt):
            ym = hp.state(float(t))
            e = max(max(0.0, abs(float(mp(Yd[r, j]) - ym[r])) - ULP_DISCOUNT * _EPS * abs(Yd[r, j]))
                    / S[r] for r in range(4)) - _t_allow(p, float(t))
            tol_pt = TOL_STATE_MP
            if e > tol_pt:
                _fail(prop, f"segment {i} ({seg.regime.value}): dense output at t={float(t)!r} differs "
                            f"from the mpmath twin by {e:.3e} of the scales", e, tol_pt)
            maxima["pointwise_vs_mp"] = max(maxima["pointwise_vs_mp"], e)
        notes["segments"] += 1
    return Outcome(worst, TOL_ODE_RESIDUAL, notes, maxima)


# ---------------------------------------------------------------------------- physics
def _sample(p: DiskParams, seg):
    """Gauss-Legendre nodes plus panel edges of a segment, sorted: ``(t, Y)``."""
    nodes, _w, edges = _panels(p, seg.t_start, seg.t_end)
    t = np.unique(np.concatenate([nodes, edges]))
    return t, seg.dense(t)


def _refine_extrema(fun_d, t, d, want: str):
    """Times of the local maxima (``want="max"``: ``d`` goes + to -) or minima of a
    function whose derivative ``d`` is sampled at ``t``; ``fun_d(t)`` evaluates the
    derivative.  Located with brentq inside each sign-change bracket."""
    from scipy.optimize import brentq
    if want == "max":
        idx = np.nonzero((d[:-1] > 0.0) & (d[1:] < 0.0))[0]
    else:
        idx = np.nonzero((d[:-1] < 0.0) & (d[1:] > 0.0))[0]
    out = []
    for i in idx:
        try:
            out.append(brentq(fun_d, t[i], t[i + 1], xtol=1e-15 * max(1.0, abs(t[i])), rtol=4 * _EPS))
        except ValueError:
            continue
    return np.array(out)


def check_continuity(case: Case) -> Outcome:
    """Continuity at switches: consecutive segments share the switch time exactly and
    the state ``(x, x', theta, theta')`` to ``TOL_PHYSICS`` of the run's scales
    (``theta'`` may change by the located ``vc`` residue only), each segment's dense
    output reproduces its recorded end points, the first segment starts from ``y0``
    (``theta'`` aside for a rolling start, where the solver sets ``x'/R``) at ``t0``,
    and the last ends at ``t_end``."""
    prop = "continuity"
    p = case.params
    sol = case.solve()
    S = _sol_scales(sol)
    worst = 0.0
    first, last = sol.segments[0], sol.segments[-1]
    if first.t_start != case.t0 or last.t_end != case.t_end:
        _fail(prop, f"run covers [{first.t_start!r}, {last.t_end!r}], asked [{case.t0!r}, {case.t_end!r}]")
    y0 = np.array(case.y0_or_default())
    ys = np.array(first.y_start)
    if first.regime is Regime.ROLL:
        y0[3] = ys[3]
        rc = abs(ys[3] - ys[1] / p.R) / S[3]
        worst = max(worst, rc)
        if rc > TOL_PHYSICS:
            _fail(prop, f"rolling start with theta_dot={ys[3]!r} != x_dot/R={ys[1] / p.R!r}", rc, TOL_PHYSICS)
    e = _state_err(y0, ys, S, _t_allow(p, case.t0))
    worst = max(worst, e)
    if e > TOL_PHYSICS:
        _fail(prop, f"first segment starts at {tuple(ys)}, y0 = {tuple(y0)} ({e:.3e})", e, TOL_PHYSICS)
    for i, seg in enumerate(sol.segments):
        ends = seg.dense(np.array([seg.t_start, seg.t_end]))
        for j, (rec, name) in enumerate(((seg.y_start, "start"), (seg.y_end, "end"))):
            e = _state_err(ends[:, j], rec, S, _t_allow(p, seg.t_end))
            worst = max(worst, e)
            if e > TOL_PHYSICS:
                _fail(prop, f"segment {i} ({seg.regime.value}): dense output at its {name} "
                            f"{tuple(ends[:, j])} != recorded {rec} ({e:.3e})", e, TOL_PHYSICS)
    for i, (a, b) in enumerate(zip(sol.segments[:-1], sol.segments[1:])):
        if a.t_end != b.t_start:
            _fail(prop, f"gap between segments {i} and {i + 1}: {a.t_end!r} != {b.t_start!r}")
        e = _state_err(a.y_end, b.y_start, S, _t_allow(p, a.t_end))
        worst = max(worst, e)
        if e > TOL_PHYSICS:
            _fail(prop, f"state jumps at switch {i + 1} (t={a.t_end!r}, {a.regime.value} -> "
                        f"{b.regime.value}): {a.y_end} -> {b.y_start} ({e:.3e})", e, TOL_PHYSICS)
    return Outcome(worst, TOL_PHYSICS, {"switches": len(sol.segments) - 1})


def check_rolling_constraint(case: Case) -> Outcome:
    """On every rolling segment, at its Gauss-Legendre nodes and ends:
    ``|vc| = |x' - R theta'| <= TOL_PHYSICS S_v`` and
    ``|theta - theta_s - (x - x_s)/R| <= TOL_PHYSICS S_theta`` (after discounting
    ``ULP_DISCOUNT`` ulps of the stored numbers)."""
    prop = "rolling_constraint"
    p = case.params
    sol = case.solve()
    S = _sol_scales(sol)
    worst = 0.0
    n = 0
    for i, seg in enumerate(sol.segments):
        if seg.regime is not Regime.ROLL:
            continue
        n += 1
        t, Y = _sample(p, seg)
        vc = Y[1] - p.R * Y[3]
        allow = ULP_DISCOUNT * _EPS * (np.abs(Y[1]) + p.R * np.abs(Y[3]))
        e1 = float(np.max(np.maximum(np.abs(vc) - allow, 0.0))) / S[1]
        x_s, th_s = seg.y_start[0], seg.y_start[2]
        dth = Y[2] - th_s - (Y[0] - x_s) / p.R
        allow = ULP_DISCOUNT * _EPS * (np.abs(Y[2]) + abs(th_s) + (np.abs(Y[0]) + abs(x_s)) / p.R)
        e2 = float(np.max(np.maximum(np.abs(dth) - allow, 0.0))) / S[2]
        e = max(e1, e2)
        worst = max(worst, e)
        if e > TOL_PHYSICS:
            j = int(np.argmax(np.abs(vc))) if e1 >= e2 else int(np.argmax(np.abs(dth)))
            _fail(prop, f"rolling segment {i} (t={seg.t_start!r}..{seg.t_end!r}) violates the rolling "
                        f"constraint at t={t[j]!r}: vc={vc[j]:.3e}, theta drift {dth[j]:.3e} "
                        f"(relative {e:.3e})", e, TOL_PHYSICS)
    return Outcome(worst, TOL_PHYSICS, {"rolling_segments": n})


def check_friction_bound(case: Case) -> Outcome:
    """While rolling, ``|P_r| <= mu_s m g``: at every Gauss-Legendre node and every
    local maximum of ``|P_r|`` (located with brentq on ``dP_r/dt`` from the dense
    output), ``|P_r| <= mu_s m g (1 + TIE_BAND) + TOL_PHYSICS S_P``, ``S_P`` the size
    of the force terms.  A skipped grazing slip onset shows up here.  The reported
    error is ``max(0, |P_r|/(mu_s m g) - 1)``."""
    prop = "friction_bound"
    p = case.params
    sol = case.solve()
    lim = p.static_limit
    S = _sol_scales(sol)
    worst = 0.0
    omg = p.one_minus_gamma
    for i, seg in enumerate(sol.segments):
        if seg.regime is not Regime.ROLL:
            continue
        t, Y = _sample(p, seg)
        Pr = rolling_force(p, t, Y[0], Y[1])
        dP = _rolling_force_rate(p, t, Y[0], Y[1])

        def dfun(tt):
            y = seg.dense(np.array([tt]))[:, 0]
            return float(_rolling_force_rate(p, tt, y[0], y[1]))

        tm = _refine_extrema(dfun, t, dP, "max")
        tn = _refine_extrema(dfun, t, dP, "min")
        te = np.concatenate([tm, tn])
        if te.size:
            Ye = seg.dense(te)
            Pr = np.concatenate([Pr, rolling_force(p, te, Ye[0], Ye[1])])
            t = np.concatenate([t, te])
        S_P = lim + omg * (abs(p.F) + p.c * S[1] + p.k * S[0])
        excess = np.abs(Pr) - lim * (1.0 + TIE_BAND) - (TOL_PHYSICS + _t_allow(p, seg.t_end)) * S_P
        j = int(np.argmax(np.abs(Pr)))
        rel = max(0.0, float(abs(Pr[j]) / lim - 1.0)) if lim > 0 else 0.0
        worst = max(worst, rel)
        if np.max(excess) > 0.0:
            k = int(np.argmax(excess))
            _fail(prop, f"rolling segment {i} (t={seg.t_start!r}..{seg.t_end!r}): |P_r| = "
                        f"{abs(Pr[k]):.12g} > mu_s m g = {lim:.12g} at t={t[k]!r} (relative excess "
                        f"{abs(Pr[k]) / lim - 1:.3e}): a slip onset was skipped", rel, TIE_BAND)
    return Outcome(worst, TIE_BAND, {})


def check_slip_sign(case: Case) -> Outcome:
    """While slipping in direction ``s``, ``s vc >= 0``: at every Gauss-Legendre node and
    every local minimum of ``s vc`` (brentq on ``vc' = x'' - R theta''``),
    ``s vc >= -(TOL_PHYSICS S_v + ULP_DISCOUNT ulps)``.  The reported error is the
    most negative ``s vc`` over ``S_v``."""
    prop = "slip_sign"
    p = case.params
    sol = case.solve()
    S = _sol_scales(sol)
    worst = 0.0
    for i, seg in enumerate(sol.segments):
        if not seg.regime.is_slip:
            continue
        s = seg.regime.sign
        t, Y = _sample(p, seg)

        def dvc(tt, Yt=None):
            y = seg.dense(np.atleast_1d(tt)) if Yt is None else Yt
            xdd = _acc(p, seg.regime, tt, y[0], y[1])
            return s * (xdd - p.R * _theta_acc(p, seg.regime, xdd))

        d = dvc(t, Y)
        tm = _refine_extrema(lambda tt: float(dvc(tt)[0]), t, d, "min")
        if tm.size:
            Ym = seg.dense(tm)
            t = np.concatenate([t, tm])
            Y = np.concatenate([Y, Ym], axis=1)
        svc = s * (Y[1] - p.R * Y[3])
        allow = ULP_DISCOUNT * _EPS * (np.abs(Y[1]) + p.R * np.abs(Y[3]))
        bad = -svc - allow - _t_allow(p, seg.t_end) * S[1]
        rel = max(0.0, float(np.max(bad)) / S[1])
        worst = max(worst, rel)
        if rel > TOL_PHYSICS:
            k = int(np.argmax(bad))
            _fail(prop, f"slip segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): "
                        f"vc = {svc[k] * s:.3e} has the wrong sign at t={t[k]!r} "
                        f"(relative {rel:.3e})", rel, TOL_PHYSICS)
    return Outcome(worst, TOL_PHYSICS, {})


def _ledger(p: DiskParams, seg):
    """Energy ledger of one segment by Gauss-Legendre quadrature of its dense output.

    Returns ``(dE, work, visc, fric, gross, tres, abs_work)``: the change of kinetic
    plus spring energy between the recorded end states, the forcing work
    ``int F sin(omega t) x'``, the viscous dissipation ``int c x'^2``, the contact
    dissipation ``int P vc``, the gross size
    ``max(E_start, E_end, int|F sin x'|, int c x'^2, int|P vc|)``, the time-resolution
    allowance ``tres`` and ``int|F sin x'|``.

    The quadrature nodes are absolute times, each rounded to float64 (half an ulp of
    ``t``), so every integrand is sampled up to that far from its node: ``tres`` is
    the quadrature of the integrands' rates times one ulp of the node times.  It
    matters for short segments late in a run (a 7e-4 s slip at t = 9e3 s: 2.7e-9 of
    its friction work, with ``vc'`` ~ 11 m/s^2); no dense output evaluated at float64
    absolute times can resolve the integrals better."""
    nodes, w, _ = _panels(p, seg.t_start, seg.t_end)
    E0 = float(_energy(p, np.array(seg.y_start)))
    E1 = float(_energy(p, np.array(seg.y_end)))
    if nodes.size == 0:
        return E1 - E0, 0.0, 0.0, 0.0, max(E0, E1), 0.0, 0.0
    Y = seg.dense(nodes)
    wt = p.omega * nodes
    sn = np.sin(wt)
    fw = p.F * sn * Y[1]
    cv = p.c * Y[1] ** 2
    vc = Y[1] - p.R * Y[3]
    xdd = _acc(p, seg.regime, nodes, Y[0], Y[1])
    vcd = xdd - p.R * _theta_acc(p, seg.regime, xdd)
    if seg.regime is Regime.ROLL:
        P = rolling_force(p, nodes, Y[0], Y[1])
        Pd = _rolling_force_rate(p, nodes, Y[0], Y[1])
    else:
        P = np.full(nodes.shape, seg.regime.sign * p.kinetic_force)
        Pd = 0.0
    pv = P * vc
    rates = (np.abs(p.F * (p.omega * np.cos(wt) * Y[1] + sn * xdd))
             + np.abs(2.0 * p.c * Y[1] * xdd) + np.abs(Pd * vc + P * vcd))
    tres = float(w @ (rates * np.spacing(np.abs(nodes))))
    work, visc, fric = float(w @ fw), float(w @ cv), float(w @ pv)
    abs_work = float(w @ np.abs(fw))
    gross = max(E0, E1, abs_work, visc, float(w @ np.abs(pv)))
    return E1 - E0, work, visc, fric, gross, tres, abs_work


def check_energy_segment(case: Case) -> Outcome:
    """Energy ledger per segment: ``dE = W_F - D_c - D_f`` (kinetic
    ``m x'^2/2 + I theta'^2/2`` plus spring ``k (x-L)^2/2``; forcing work, viscous and
    contact dissipation by Gauss-Legendre quadrature of the dense output, see
    :func:`_ledger`) to ``TOL_ENERGY`` relative to the largest term of the ledger."""
    prop = "energy_segment"
    p = case.params
    sol = case.solve()
    worst = 0.0
    for i, seg in enumerate(sol.segments):
        dE, W, Dc, Df, gross, tres, _ = _ledger(p, seg)
        if gross == 0.0:
            continue
        e = max(abs(dE - (W - Dc - Df)) - tres, 0.0) / gross
        worst = max(worst, e)
        if e > TOL_ENERGY:
            _fail(prop, f"segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): "
                        f"dE={dE:.12g} but W_F - D_c - D_f = {W:.12g} - {Dc:.12g} - {Df:.12g} = "
                        f"{W - Dc - Df:.12g} (relative {e:.3e}, beyond the time-resolution "
                        f"allowance {tres:.3e})", e, TOL_ENERGY)
    return Outcome(worst, TOL_ENERGY, {"segments": len(sol.segments)})


def check_energy_run(case: Case) -> Outcome:
    """Energy ledger over the whole run: ``E(t_end) - E(t0)`` equals the summed forcing
    work minus viscous and contact dissipation of all segments, to ``TOL_ENERGY``
    relative to the largest term (energies at the breakpoints, gross flows); the
    switches must not create or destroy energy."""
    prop = "energy_run"
    p = case.params
    sol = case.solve()
    W = Dc = Df = 0.0
    gross = 0.0
    gw = 0.0
    tres = 0.0
    for seg in sol.segments:
        _dE, w, dc, df, g, tr, aw = _ledger(p, seg)
        tres += tr
        W += w
        Dc += dc
        Df += df
        gross = max(gross, g)
        gw += aw
    gross = max(gross, gw, Dc, abs(Df))
    E0 = float(_energy(p, np.array(sol.segments[0].y_start)))
    E1 = float(_energy(p, np.array(sol.segments[-1].y_end)))
    if gross == 0.0:
        return Outcome(0.0, TOL_ENERGY, {})
    e = max(abs((E1 - E0) - (W - Dc - Df)) - tres, 0.0) / gross
    if e > TOL_ENERGY:
        _fail(prop, f"E(t_end) - E(t0) = {E1 - E0:.12g} but W_F - D_c - D_f = {W - Dc - Df:.12g} "
                    f"(relative {e:.3e}, beyond the time-resolution allowance {tres:.3e}) over "
                    f"{len(sol.segments)} segments", e, TOL_ENERGY)
    return Outcome(e, TOL_ENERGY, {"segments": len(sol.segments)})


# ---------------------------------------------------------------------------- symmetries
_MIRROR = {Regime.ROLL: Regime.ROLL, Regime.SLIP_POS: Regime.SLIP_NEG,
           Regime.SLIP_NEG: Regime.SLIP_POS}


def _symmetry(prop: str, case: Case, other_case: Case, frame: _Frame, name: str) -> Outcome:
    sol = case.solve()
    n, _amps = reproducible_prefix(case, sol)
    notes = {"prefix": n, "segments": len(sol.segments)}
    if n == 0:
        return Outcome(0.0, TOL_SYMMETRY, notes)
    other = other_case.solve()
    res = compare_runs(prop, sol, other, n, frame, TOL_SYMMETRY, TOL_SYMMETRY,
                       names=("original", name))
    notes["compared"] = res["compared"]
    if res["stop"]:
        notes["stop:" + res["stop"].split(" ")[0]] = 1
    return Outcome(max(res["state_error"], res["time_error"]), TOL_SYMMETRY, notes)


def check_mirror(case: Case) -> Outcome:
    """Mirror symmetry: ``x - L -> -(x - L)``, ``theta -> -theta``, ``F -> -F`` gives the
    mirrored motion with slip+ and slip- swapped: same switch times and mirrored
    states to ``TOL_SYMMETRY`` over the reproducible prefix."""
    p = case.params
    L = p.L
    q = p.replace(F=-p.F)
    y0 = None if case.y0 is None else (2.0 * L - case.y0[0], -case.y0[1], -case.y0[2], -case.y0[3])
    other = Case(q, case.t_end, y0, case.t0, case.label)
    frame = _Frame(q, regime=lambda r: _MIRROR[r],
                   state=lambda y: np.array([2.0 * L - y[0], -y[1], -y[2], -y[3]]))
    return _symmetry("mirror", case, other, frame, "mirrored")


def check_time_shift(case: Case) -> Outcome:
    """Time-shift symmetry: starting one forcing period later (``t0 + T``, same state,
    ``t_end + T``) gives the same motion shifted by ``T`` (``omega = 0``: any shift,
    ``T = T_c``), to ``TOL_SYMMETRY`` over the reproducible prefix."""
    p = case.params
    T = p.period if p.omega > 0 else _tc(p)
    other = Case(p, case.t_end + T, case.y0, case.t0 + T, case.label)
    frame = _Frame(p, time=lambda t: t - T)
    return _symmetry("time_shift", case, other, frame, "shifted")


#: Factors (mass, length, time) of the dimensional-scaling symmetry.
SCALE_FACTORS = ((3.7, 0.29, 1.9), (0.41, 5.3, 0.23))


def scaled_case(case: Case, lam_m: float, lam_L: float, lam_T: float) -> Case:
    """The case in other units: mass x ``lam_m``, length x ``lam_L``, time x ``lam_T``.

    All nondimensional groups (``alpha, beta, gamma, a, d, l, f_m, w_f``, ``mu_s``,
    ``mu_k``) are unchanged, so the nondimensional trajectory ``u = x/L - 1``,
    ``theta`` versus ``tau = w_n t`` is the same."""
    p = case.params
    lm, lL, lT = lam_m, lam_L, lam_T
    q = DiskParams(m=p.m * lm, R=p.R * lL, I=p.I * lm * lL * lL, k=p.k * lm / (lT * lT),
                   c=p.c * lm / lT, L=p.L * lL, F=p.F * lm * lL / (lT * lT), omega=p.omega / lT,
                   g=p.g * lL / (lT * lT), mu_s=p.mu_s, mu_k=p.mu_k)
    y0 = None if case.y0 is None else (case.y0[0] * lL, case.y0[1] * lL / lT, case.y0[2],
                                       case.y0[3] / lT)
    return Case(q, case.t_end * lT, y0, case.t0 * lT, case.label)


def check_scaling(case: Case) -> Outcome:
    """Dimensional scaling: the case in other units (:func:`scaled_case`, factors
    :data:`SCALE_FACTORS`) has the same nondimensional trajectory: switch times
    ``t/lam_T`` and states ``(x/lam_L, x' lam_T/lam_L, theta, theta' lam_T)`` equal to
    ``TOL_SYMMETRY`` over the reproducible prefix."""
    worst = None
    for lm, lL, lT in SCALE_FACTORS:
        other = scaled_case(case, lm, lL, lT)
        frame = _Frame(other.params, time=lambda t, lT=lT: t / lT,
                       state=lambda y, lL=lL, lT=lT: np.array([y[0] / lL, y[1] * lT / lL, y[2],
                                                                y[3] * lT]))
        out = _symmetry("scaling", case, other, frame, "scaled")
        if worst is None or out.error > worst.error:
            worst = out
    return worst


# ============================================================================ registry
@dataclass(frozen=True)
class Property:
    """A registered property.

    Attributes
    ----------
    name : str
    check : callable
        ``check(case) -> Outcome``; raises :class:`PropertyFailure`.
    strategy : callable
        ``strategy() -> SearchStrategy`` of :class:`Case`.
    tol : float
        Tolerance of the reported error.
    """

    name: str
    check: Callable
    strategy: Callable
    tol: float

    @property
    def doc(self) -> str:
        return (self.check.__doc__ or "").strip().split("\n\n")[0]


PROPERTIES = {pr.name: pr for pr in (
    Property("segment_agreement", check_segment_agreement, lambda: numeric_cases(), TOL_NUMERIC),
    Property("trajectory_agreement", check_trajectory_agreement, lambda: numeric_cases(),
             TOL_NUMERIC),
    Property("exact_events", check_exact_events, lambda: cases(), TOL_EVENT_TIME),
    Property("exact_ode", check_exact_ode, lambda: cases(), TOL_ODE_RESIDUAL),
    Property("continuity", check_continuity, lambda: cases(), TOL_PHYSICS),
    Property("rolling_constraint", check_rolling_constraint, lambda: cases(), TOL_PHYSICS),
    Property("friction_bound", check_friction_bound, lambda: cases(), TIE_BAND),
    Property("slip_sign", check_slip_sign, lambda: cases(), TOL_PHYSICS),
    Property("energy_segment", check_energy_segment, lambda: cases(), TOL_ENERGY),
    Property("energy_run", check_energy_run, lambda: cases(), TOL_ENERGY),
    Property("mirror", check_mirror, lambda: cases(), TOL_SYMMETRY),
    Property("time_shift", check_time_shift, lambda: cases(), TOL_SYMMETRY),
    Property("scaling", check_scaling, lambda: cases(), TOL_SYMMETRY),
)}


def property_names() -> list:
    """Names of the registered properties, in order."""
    return list(PROPERTIES)
