"""One rulebook, one contract: the corner cases where the two solvers used to disagree.

Both solvers (the exact ``solve`` and the numerical ``solve_ode``) decide regimes only
through :mod:`rollslip_analytic.model.switching`; their independence lies in the
integration and event location.  Each corner case below once gave different regime
sequences (or zero-length segments) in the two solvers; every test runs against both
and asserts the same regimes, the same end reasons, no zero-length segment and end
reasons used only as documented.

:data:`CORNER_CASES` is a module-level list of named cases (``RulebookCase``) so that
other suites (e.g. the property strategies) can draw them as fixed examples.
"""

from __future__ import annotations

import math
import re
from typing import NamedTuple

import numpy as np
import pytest

from rollslip_analytic import DiskParams, EndReason, Regime, solve
from rollslip_analytic.check.numeric import solve_ode
from rollslip_analytic.model import switching
from rollslip_analytic.model.errors import EventSearchError, SegmentLimitError
from rollslip_analytic.model.forces import rolling_force, rolling_force_and_rate
from rollslip_analytic.solution import DenseOutput

EPS = float(np.finfo(float).eps)
SOLVERS = [pytest.param(solve, id="solve"), pytest.param(solve_ode, id="solve_ode")]


class RulebookCase(NamedTuple):
    """A named run: ``solver(params, t_end, y0=y0, t0=t0)``.  ``n_segments`` is the
    segment count the rulebook gives (both solvers), ``None`` where only the agreement
    of the two solvers is asserted."""

    name: str
    params: DiskParams
    y0: tuple | None
    t_end: float
    t0: float = 0.0
    n_segments: int | None = None


def _vc0_case(name: str, rel: float, n: int) -> RulebookCase:
    # thesis case released rolling at x' = 0.3 with theta' = x'/R (1 + rel): vc0 = -rel x'
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    return RulebookCase(name, p, (p.L, 0.3, 0.0, 0.3 / p.R * (1 + rel)), 30.0, n_segments=n)


def _tie_back_case(rel: float, vc0: float) -> RulebookCase:
    # mu_s == mu_k, at rest (x' = 0) with P_r = mu_s m g (1 - rel) rising (outward) and a
    # tiny real vc0 > 0: slip+ whose vc falls to 0 inside the tie band with P_r moving
    # outward in the slip's own direction, a tie that points back into the same slip
    p = DiskParams.thesis(omega=0.815, mu_s=0.004, mu_k=0.004)
    x = p.L - p.static_limit * (1 - rel) / (p.one_minus_gamma * p.k)
    return RulebookCase(f"tie back into slip+ (rel {rel:g}, vc0 {vc0:g})", p,
                        (x, 0.0, 0.0, -vc0 / p.R), 30.0, n_segments=16)


def _thin_lobe_case(omega: float, t0: float, n: int) -> RulebookCase:
    p = DiskParams.thesis(omega=omega, mu_s=0.02, mu_k=0.02)
    x = p.L + (p.F * math.sin(omega * t0) - p.static_limit / p.one_minus_gamma) / p.k
    return RulebookCase(f"thin first lobe of vc (omega {omega}, t0 {t0})", p, (x, 0.0, 0.0, 0.0),
                        t0 + 20.0, t0=t0, n_segments=n)


def _touch_case(k: float, m: float, R: float, I: float | None, sign: int,
                ulps: int) -> RulebookCase:
    # c = F = 0, mu_s == mu_k, released at rest with |P_r(0)| = mu_s m g (to `ulps` ulps
    # of x0): |P_r| touches the limit tangentially at every turning point; rolls for ever
    kw = dict(c=0.0, F=0.0, mu_s=0.004, mu_k=0.004, k=k, m=m, R=R)
    if I is not None:
        kw["I"] = I
    p = DiskParams.thesis(**kw)
    x0 = p.L - sign * p.static_limit / (p.one_minus_gamma * p.k)
    x0 += ulps * math.ulp(x0)
    return RulebookCase(f"tangential touch k={k} m={m} R={R} I={I} P_r0 sign {sign:+d} "
                        f"x0 {ulps:+d} ulp", p, (x0, 0.0, 0.0, 0.0), 60.0, n_segments=1)


def _frictionless_rolling_release(t0: float, v: float, n: int) -> RulebookCase:
    # mu_s = mu_k = 0, released rolling with x' = v where P_r(t0) = 0 (x from Q = 0)
    p = DiskParams.thesis(mu_s=0.0, mu_k=0.0)
    x = p.L + (p.F * math.sin(p.omega * t0) - p.c * v) / p.k
    return RulebookCase(f"mu_s = 0 forced, released rolling at P_r = 0 (t0 {t0}, x' {v})", p,
                        (x, v, 0.0, v / p.R), t0 + 59.0, t0=t0, n_segments=n)


#: The corner cases (see the module docstring).  Segment counts before this rulebook
#: (exact / numeric) are in the comments; after it both solvers give ``n_segments``.
CORNER_CASES: list[RulebookCase] = [
    # "vc = 0" tolerance (VC_ZERO_ULPS = 4 ulps of the terms): 1e-14 relative is ~45 ulps,
    # a real tiny slip (3.4e-14 s) before rolling.  Before: exact 9, numeric 8 (its own
    # 1e-12 relative tolerance called it zero).
    _vc0_case("vc0 1e-14 relative (45 ulps)", 1e-14, 9),
    _vc0_case("vc0 2 ulps", 2 * EPS, 8),               # before: 8 / 8
    _vc0_case("vc0 4 ulps", 4 * EPS, 9),               # before: 9 / 8
    _vc0_case("vc0 8 ulps", 8 * EPS, 9),               # before: 9 / 8
    _vc0_case("vc0 100 ulps", 100 * EPS, 9),           # before: 9 / 8
    _vc0_case("vc0 1e-13 relative", 1e-13, 9),         # before: 9 / 8
    _vc0_case("vc0 1e-12 relative", 1e-12, 9),         # before: 9 / 9
    # mu_s = mu_k = 0 from rest: P_r = 0 is inside the (zero-width) tie band, the tie rule
    # slips in direction sign(dP_r/dt).  Before: exact 54 with a zero-length roll [0, 0]
    # first (the band was tested after "below"), numeric 53.
    RulebookCase("mu_s = mu_k = 0 from rest", DiskParams.thesis(mu_s=0.0, mu_k=0.0), None,
                 200.0, n_segments=53),
    # ties pointing back into the same slip.  Before: exact 16, numeric 17 (its slip+
    # ended after ~1e-12 s with SLIP_ONSET, the roll -> slip reason, and slipped on).
    _tie_back_case(5e-10, 1e-22),
    _tie_back_case(5e-10, 1e-20),
    _tie_back_case(1e-10, 1e-22),
    _tie_back_case(1e-10, 1e-20),
    # a slip the tie rule starts from rest on the limit (mu_s == mu_k, P_r = mu_s m g to
    # 1 ulp, rising): s vc has a thin first lobe (~4e-10 m/s over a few ms) before the
    # stick.  Before: exact 12 / 6, numeric 1 (its slip event was never armed: slip+ with
    # vc < 0 for the whole run).
    _thin_lobe_case(0.815, 1.0, 12),
    _thin_lobe_case(2.0, 2.5, 6),
] + [
    # tangential touches.  Before (60 s): exact 1 to 45 segments depending on the case
    # (slips of ~1e-7 s with |vc| < 1e-21 at the touches, once 2 zero-length ones),
    # numeric 2 to 8 (a slip at the first or a later touch).
    _touch_case(k, m, R, I, sign, ulps)
    for (k, m, R, I) in [(1.5, 1.0, 0.5, None), (2.7, 1.3, 0.31, None), (0.8, 2.0, 0.2, 0.01),
                         (5.0, 0.7, 0.4, 0.2), (1.0, 1.0, 1.0, 0.5)]
    for sign in (1, -1)
    for ulps in (0, 1, -1)
] + [
    # frictionless contact (mu_s = mu_k = 0): rolling only where P_r vanishes identically.
    # Released at rest at x = L with omega = 0 (F sin(0) = 0): rests for ever, one roll.
    # Before: exact EventSearchError (9 zero-length segments at t = 0), numeric
    # SegmentLimitError (10122 tiny rolls by t = 0.01).
    RulebookCase("mu_s = 0 at rest, omega = 0 (found by the property suite)",
                 DiskParams(m=1.0, R=1.0, k=1.0, c=0.0, L=0.5087217860263683,
                            F=0.5087217860263683, omega=0.0, mu_s=0.0, mu_k=0.0, I=0.5,
                            g=16.95739286754561), None, 7.6952989809711845, n_segments=1),
    # ... and with F = 0 and a non-zero omega
    RulebookCase("mu_s = 0 at rest, F = 0", DiskParams.thesis(mu_s=0.0, mu_k=0.0, F=0.0),
                 None, 50.0, n_segments=1),
    # released away from the equilibrium, unforced: slips, reversing at every turning
    # point of x (vc = x' there, P_r != 0): 10 half periods of the slip oscillation in 30 s
    RulebookCase("mu_s = 0 released 20 % beyond L, F = 0",
                 DiskParams.thesis(mu_s=0.0, mu_k=0.0, F=0.0),
                 (1.2 * DiskParams.thesis().L, 0.0, 0.0, 0.0), 30.0, n_segments=10),
    # forced, from rest at x = L, omega t0 = 2 pi in float64: P_r is a rounding residue
    # (no sign) and dP_r/dt decides, slip+; P_r crosses zero again and again after it,
    # every switch a reversal.  Before: chatter (slip- on the residue's sign, ended at once).
    RulebookCase("mu_s = 0 forced, at rest where F sin(omega t0) is a residue",
                 DiskParams(m=1.0, R=1.0, k=1.0, c=0.0, L=0.0981, F=0.016068235554754354,
                            omega=0.816496580927726, mu_s=0.0, mu_k=0.0, I=0.5, g=9.81),
                 None, 15.390597961942369, t0=7.6952989809711845, n_segments=3),
    # forced, released rolling (vc0 = 0) at t0 = 1 where P_r = 0 (to a residue) and falls:
    # slip-, then P_r crosses zero again and again (7 slips, each ending in a reversal)
    _frictionless_rolling_release(1.0, 0.02, n=7),
    # unforced, moving with P_r = c x' + k (x - L) = 0 to rounding: dP_r/dt < 0 decides
    RulebookCase("mu_s = 0 unforced, moving at P_r = 0 (found by the property suite)",
                 DiskParams(m=1.0, R=1.0, k=1.0, c=0.03663127777746836, L=0.0981, F=0.0,
                            omega=0.0, mu_s=0.0, mu_k=0.0, I=0.5, g=9.81),
                 (0.09516589638878294, 0.08009831458900993, 0.0, 0.08009831458900993),
                 15.390597961942369, t0=7.6952989809711845, n_segments=1),
]

_ALLOWED_END = {
    Regime.ROLL: {EndReason.SLIP_ONSET, EndReason.T_END},
    Regime.SLIP_POS: {EndReason.STICK, EndReason.REVERSAL, EndReason.T_END},
    Regime.SLIP_NEG: {EndReason.STICK, EndReason.REVERSAL, EndReason.T_END},
}


def _check_well_formed(sol):
    for i, seg in enumerate(sol.segments):
        assert seg.t_end > seg.t_start, f"zero-length segment {i}: {seg}"
        assert seg.end_reason in _ALLOWED_END[seg.regime], f"segment {i}: {seg}"
        assert (seg.end_reason is EndReason.T_END) == (i == sol.n_segments - 1)
    for a, b in zip(sol.segments[:-1], sol.segments[1:]):
        assert a.regime is not b.regime       # a switch changes the regime


class _Runs:
    """Both solvers' solutions of each corner case, computed when first asked for
    (so a quick run that deselects the slow cases never computes them)."""

    def __init__(self):
        self._cache = {}

    def __getitem__(self, name):
        if name not in self._cache:
            c = _BY_NAME[name]
            self._cache[name] = (solve(c.params, c.t_end, y0=c.y0, t0=c.t0),
                                 solve_ode(c.params, c.t_end, y0=c.y0, t0=c.t0))
        return self._cache[name]


_BY_NAME = {c.name: c for c in CORNER_CASES}


@pytest.fixture(scope="module")
def runs():
    """Both solvers' solutions of the corner cases, computed once each, on demand."""
    return _Runs()


def _case_params():
    """The corner cases as parameters; of the 30 tangential-touch releases (whose
    solve_ode runs take 0.2-2.3 s each) all but the first 4 are marked slow, so the
    quick subset still sees touches of both signs."""
    out, touches = [], 0
    for c in CORNER_CASES:
        touch = c.name.startswith("tangential touch")
        touches += touch
        slow = touch and touches > 4
        out.append(pytest.param(c, id=c.name, marks=[pytest.mark.slow] if slow else []))
    return out


@pytest.mark.parametrize("case", _case_params())
@pytest.mark.parametrize("which", [0, 1], ids=["solve", "solve_ode"])
def test_corner_case_is_well_formed_and_counted(runs, case, which):
    sol = runs[case.name][which]
    _check_well_formed(sol)
    if case.n_segments is not None:
        assert sol.n_segments == case.n_segments
    if case.name.startswith("tangential touch"):
        assert sol.regimes == (Regime.ROLL,)


@pytest.mark.parametrize("case", _case_params())
def test_corner_case_same_sequence_in_both_solvers(runs, case):
    a, b = runs[case.name]
    assert a.regimes == b.regimes
    assert [s.end_reason for s in a.segments] == [s.end_reason for s in b.segments]
    # the switching times agree too: rtol 1e-12 integration, events located to ~1e-9 s
    # over these spans (the touch runs have none; the others a few dozen switches)
    assert np.allclose(a.switch_times, b.switch_times, rtol=0.0, atol=1e-6)


def test_vc0_45_ulps_is_a_real_slip_by_the_rule():
    case = CORNER_CASES[0]
    p, y = case.params, case.y0
    ulps = abs(y[1] - p.R * y[3]) / (EPS * max(abs(y[1]), p.R * abs(y[3])))
    assert 30 < ulps < 60 and not switching.vc_is_zero(p, y[1], y[3])
    sol = solve(p, case.t_end, y0=y)
    assert sol.segments[0].regime is Regime.SLIP_NEG and sol.segments[0].duration < 1e-12


# ---------------------------------------------------------------------- one contract
_BAD_INPUT = [
    ("params", ({"m": 1.0}, 10.0), {}),
    ("t_end nan", (None, math.nan), {}),
    ("t_end <= t0", (None, 10.0), dict(t0=20.0)),
    ("t0 inf", (None, 10.0), dict(t0=math.inf)),
    ("y0 short", (None, 10.0), dict(y0=(1.0, 0.0, 0.0))),
    ("y0 nan", (None, 10.0), dict(y0=(1.0, 0.0, math.nan, 0.0))),
    ("y0 text", (None, 10.0), dict(y0="rest")),
    ("max_segments 0", (None, 10.0), dict(max_segments=0)),
    ("max_segments bool", (None, 10.0), dict(max_segments=True)),
    ("max_segments float", (None, 10.0), dict(max_segments=2.5)),
]


def _call(solver, args, kwargs):
    params = DiskParams.thesis() if args[0] is None else args[0]
    return solver(params, *args[1:], **kwargs)


@pytest.mark.parametrize("name,args,kwargs", _BAD_INPUT, ids=[b[0] for b in _BAD_INPUT])
def test_same_fault_same_error_in_both_solvers(name, args, kwargs):
    errors = []
    for solver in (solve, solve_ode):
        with pytest.raises(ValueError) as info:
            _call(solver, args, kwargs)
        errors.append((type(info.value), str(info.value)))
    assert errors[0] == errors[1]
    assert name.split()[0] in errors[0][1]           # the message names the argument


_LIMIT = re.compile(r"more than max_segments=(\d+) segments: stopped at t=(\S+) in regime "
                    r"(\S+) with state \(")


@pytest.mark.parametrize("solver", SOLVERS)
def test_segment_limit_error_same_type_and_message(solver):
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    with pytest.raises(SegmentLimitError) as info:
        solver(p, 200 * p.period, max_segments=3)
    m = _LIMIT.match(str(info.value))
    assert m, str(info.value)
    assert m.group(1) == "3"
    ref = solve(p, 200 * p.period)
    # stopped where the 4th segment would start, in its regime
    assert float(m.group(2)) == pytest.approx(ref.segments[3].t_start, abs=1e-6)
    assert m.group(3) == ref.segments[3].regime.value


@pytest.mark.parametrize("solver", SOLVERS)
def test_default_max_segments_comes_from_model_inputs(solver, monkeypatch):
    import rollslip_analytic.check.numeric as numeric_mod
    import rollslip_analytic.exact.solver as solver_mod
    for mod in (solver_mod, numeric_mod):
        monkeypatch.setattr(mod, "default_max_segments", lambda params, span: 2)
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    with pytest.raises(SegmentLimitError, match=r"max_segments=2 segments"):
        solver(p, 200 * p.period)


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("y0", [None, (1.2, 0.0, 0.0, 0.0), (1.0, 0.1, 0.0, 0.0),
                                (1.0, 0.0, 0.0, 0.1), (0.99, -0.02, 0.0, -0.04)])
def test_initial_regime_is_the_rulebooks(solver, y0):
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    y = (p.L, 0.0, 0.0, 0.0) if y0 is None else y0
    sol = solver(p, 5.0, y0=y0)
    assert sol.segments[0].regime is switching.initial_regime(p, 0.0, y)


@pytest.mark.parametrize("solver", SOLVERS)
def test_dense_output_is_a_dense_output(solver):
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    sol = solver(p, 30.0)
    for seg in sol.segments:
        assert isinstance(seg.dense, DenseOutput)
        assert seg.dense(seg.t_start).shape == (4,)
        assert seg.dense(np.array([seg.t_start, seg.t_end])).shape == (4, 2)


# ---------------------------------------------------------------------- the rules themselves
def test_grazing_overshoot_is_no_tangential_touch():
    # a parabolic peak of |P_r| 1e-10 above the limit (the grazing tests' thinnest), seen
    # at its crossing: rate sqrt(2 d |P''|) is far above what a touch allows
    p = DiskParams.thesis(c=0.0, F=0.0, mu_s=0.004, mu_k=0.004)
    thr = p.static_limit
    amp = thr * (1 + 1e-10) / (p.one_minus_gamma * p.k)        # amplitude of x - L
    w = p.w_roll
    # rolling x - L = -amp cos(w t): P_r = (1-gamma) k amp cos(w t) reaches thr (rising)
    # at t = -t_c; F = 0, so the state is what matters, not the time
    t_c = math.acos(1 / (1 + 1e-10)) / w
    x, v = p.L - amp * math.cos(w * t_c), -amp * w * math.sin(w * t_c)
    assert abs(rolling_force(p, 0.0, x, v)) == pytest.approx(thr, rel=1e-14)
    assert not switching.is_tangential_touch(p, 0.0, x, v)
    assert not switching.is_tangential_touch(p, 0.0, x, v, rel=switching.touch_rel(1e-12))
    # an overshoot of 1e-14 of the limit is still no touch in exact arithmetic
    t_c = math.acos(1 / (1 + 1e-12)) / w
    amp = thr * (1 + 1e-12) / (p.one_minus_gamma * p.k)
    x, v = p.L - amp * math.cos(w * t_c), -amp * w * math.sin(w * t_c)
    assert not switching.is_tangential_touch(p, 0.0, x, v)
    # at the peak itself of a touch (rate 0, curvature inward) it is one
    x0 = p.L - thr / (p.one_minus_gamma * p.k)
    assert switching.is_tangential_touch(p, 0.0, x0, 0.0)
    # curvature outward (|P_r| at a minimum, here P_r = 0 at x = L): never a touch
    assert not switching.is_tangential_touch(p, 0.0, p.L, 0.0)


def test_tie_rule_at_zero_force_and_band_first():
    assert switching.tie_decision(0.0, 1.0) is Regime.SLIP_POS
    assert switching.tie_decision(0.0, -1.0) is Regime.SLIP_NEG
    assert switching.tie_decision(0.0, 0.0) is Regime.ROLL
    p = DiskParams.thesis(mu_s=0.0, mu_k=0.0)
    P, dP = rolling_force_and_rate(p, 0.0, p.L, 0.0)
    assert P == 0.0 and dP > 0.0
    assert switching.contact_decision(p, 0.0, p.L, 0.0) is Regime.SLIP_POS


def test_next_regime_end_reasons_are_documented_ones():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    thr = p.static_limit
    x_out = p.L - 2 * thr / (p.one_minus_gamma * p.k)           # P_r = +2 thr
    assert switching.next_regime(p, Regime.ROLL, 0.0, (x_out, 0.0, 0.0, 0.0)) == \
        (Regime.SLIP_POS, EndReason.SLIP_ONSET)
    # a slip s ending above the limit reverses; below it sticks
    assert switching.next_regime(p, Regime.SLIP_NEG, 0.0, (x_out, 0.0, 0.0, 0.0)) == \
        (Regime.SLIP_POS, EndReason.REVERSAL)
    assert switching.next_regime(p, Regime.SLIP_NEG, 0.0, (p.L, 0.0, 0.0, 0.0)) == \
        (Regime.ROLL, EndReason.STICK)
    # ... and one ending where slip s itself continues is no end
    assert switching.next_regime(p, Regime.SLIP_POS, 0.0, (x_out, 0.0, 0.0, 0.0)) == \
        (Regime.SLIP_POS, None)
    new, reason, y = switching.after_event(p, Regime.SLIP_NEG, 0.0, (p.L, 0.1, 1.0, 0.3))
    assert (new, reason) == (Regime.ROLL, EndReason.STICK) and y == (p.L, 0.1, 1.0, 0.1 / p.R)


def test_rule_constants_are_named_with_their_values():
    assert switching.VC_ZERO_ULPS == 4.0 and switching.TIE_BAND == 1e-9
    assert switching.TOUCH_ULPS == 16.0 and switching.touch_rel() == 16.0 * EPS
    assert switching.touch_rel(1e-12) == switching.TOUCH_RTOL_FACTOR * 1e-12
    assert switching.touch_rel(1e-20) == 16.0 * EPS       # never below exact arithmetic


# ---------------------------------------------------------------------- frictionless contact
_FREE = DiskParams(m=1.0, R=1.0, k=4.0, c=0.0, L=1.0, F=2.0, omega=0.5, mu_s=0.0, mu_k=0.0,
                   I=0.5)


def test_frictionless_rule_rolls_only_where_the_rolling_force_vanishes_identically():
    p = _FREE
    # forced: at rest at x = L, P_r = 0 and dP_r/dt = (1 - gamma) F omega > 0
    assert switching.contact_decision(p, 0.0, p.L, 0.0) is Regime.SLIP_POS
    # unforced (F = 0, or omega = 0): the equilibrium rolls for ever, and only it
    for q in (p.replace(F=0.0), p.replace(omega=0.0)):
        assert switching.contact_decision(q, 3.0, q.L, 0.0) is Regime.ROLL
        assert switching.frictionless_rest(q, 3.0, q.L, 0.0)
        # P_r < 0 beyond L; at L but moving, dP_r/dt = -(1 - gamma) k x' decides
        assert switching.contact_decision(q, 3.0, q.L * (1 + 1e-9), 0.0) is Regime.SLIP_NEG
        assert switching.contact_decision(q, 3.0, q.L, -1e-9) is Regime.SLIP_POS
        assert not switching.frictionless_rest(q, 3.0, q.L, -1e-9)
    # a zero friction cone only: the same state with mu_s > 0 is no frictionless rest
    assert not switching.frictionless_rest(p.replace(F=0.0, mu_s=0.1), 3.0, p.L, 0.0)
    # next_regime of a roll goes the same way (never a tangential touch at mu_s = 0)
    assert switching.next_regime(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0)) == \
        (Regime.SLIP_POS, EndReason.SLIP_ONSET)
    assert switching.slip_onset_regime(p.replace(F=0.0), 0.0, p.L, 0.0) is Regime.SLIP_POS


def test_frictionless_rule_takes_the_first_non_zero_derivative():
    p = _FREE
    # x' = F omega / k, x = L at t = 0 (c = 0): P_r = dP_r = d2P_r = 0 exactly, and
    # d3P_r/dt3 = -(1 - gamma) F omega^3 < 0 decides: slip-
    v = p.F * p.omega / p.k
    assert rolling_force_and_rate(p, 0.0, p.L, v) == (0.0, 0.0)
    assert switching.contact_decision(p, 0.0, p.L, v) is Regime.SLIP_NEG
    assert switching.contact_decision(p.replace(F=-p.F), 0.0, p.L, -v) is Regime.SLIP_POS
    # a rounding residue of P_r has no sign: F sin(omega t) at omega t = 2 pi in float64
    t = 2.0 * math.pi / p.omega
    P, dP = rolling_force_and_rate(p, t, p.L, 0.0)
    assert P < 0.0 < dP and abs(P) < 1e-14
    assert switching.contact_decision(p, t, p.L, 0.0) is Regime.SLIP_POS


def test_frictionless_quartic_slip_start_numeric_solver():
    # vc of that slip- starts with a zero of order 4 (vc' ~ Q = 0, vc'' ~ Q' = 0,
    # vc''' ~ Q'' = 0): the numerical solver follows it, no zero-length segment
    p, v = _FREE, _FREE.F * _FREE.omega / _FREE.k
    sol = solve_ode(p, 30.0, y0=(p.L, v, 0.0, v / p.R))
    _check_well_formed(sol)
    assert sol.segments[0].regime is Regime.SLIP_NEG


def test_frictionless_quartic_slip_start_is_proven_from_the_fourth_derivative():
    """Found by ``rollslip verify --examples 10000`` (benchmarks/results/verify_10000): a
    frictionless start at vc = 0 with x' = F omega / k, where the applied force and its
    first two derivatives vanish, so vc of the slip grows like t^4.  The start step proved
    a first interval from vc' or vc'' only; the slip ended at once, the forced end made it a
    roll the zero friction cone could not hold, and the scan stalled.  The slip start is
    now proven from the first non-vanishing derivative; both solvers agree."""
    p = DiskParams(m=1.0, R=1.0, k=1.5, c=0.0, L=0.1962, F=0.2943, omega=1.0, mu_s=0.0,
                   mu_k=0.0, I=0.5, g=9.81)
    y0 = (0.1962, 0.1962, 0.0, 0.1962)
    a = solve(p, 6.283185307179586, y0)
    b = solve_ode(p, 6.283185307179586, y0, rtol=1e-12)
    assert a.regimes == b.regimes == (Regime.SLIP_NEG, Regime.SLIP_POS)
    # the reversal time to the numerical solver's accuracy (rtol 1e-12 over ~6 s: measured
    # 1e-13-level differences; 1e-9 leaves room for its event location)
    assert a.switch_times[0] == pytest.approx(b.switch_times[0], abs=1e-9)


@pytest.mark.xfail(strict=True, raises=EventSearchError,
                   reason="exact solver: the start of this undamped frictionless run is proven "
                          "(fourth derivative of vc), but at its reversals vc vanishes to high "
                          "order again and the scan meets more than MAX_RESUME rounding-level "
                          "zeros of vc (t = 12.57 s)")
def test_frictionless_quartic_slip_start_exact_solver():
    p, v = _FREE, _FREE.F * _FREE.omega / _FREE.k
    a = solve(p, 30.0, y0=(p.L, v, 0.0, v / p.R))
    b = solve_ode(p, 30.0, y0=(p.L, v, 0.0, v / p.R))
    assert a.regimes == b.regimes


def test_frictionless_slow_reversal_clears_the_rounding_of_vc():
    """rollslip verify --examples 2000 --seed 2026 at 1bce579 (every property after 1412
    examples): undamped, frictionless, ``x' = F omega / k`` and ``vc0 = 4.4e-16`` (one
    rounding of ``theta'``).  ``vc`` falls like ``F t^4 / 24`` and reverses at 4.2e-4 s;
    after the reversal ``g = -s vc`` has a real rate (-3.7e-12) but the interval the start
    step proves from it (3e-7 s) ends with ``g`` at 1e-18, inside its rounding (1.5e-15),
    and the scan met more than MAX_RESUME rounding-level zeros of ``vc``.  The Taylor start
    (``exact/_start.taylor_start``) proves an interval past the rounding."""
    p = DiskParams(m=1.0, R=1.0, k=1.5, c=0.0, L=0.1962, F=0.2943, omega=1.0, mu_s=0.0,
                   mu_k=0.0, I=0.5)
    y0 = (0.1962, 0.1962, 0.0, 0.19619999999999957)
    a = solve(p, 6.283185307179586, y0=y0)
    b = solve_ode(p, 6.283185307179586, y0=y0)
    assert a.regimes == b.regimes == (Regime.SLIP_POS, Regime.SLIP_NEG, Regime.SLIP_POS)
    # the slow reversal is ill-conditioned (vc ~ F t^4 / 24 against a 4.4e-16 offset: a
    # rounding of vc moves it by ~1e-5 s), the late one is not (vc' = O(F) there):
    # agreement to the numerical solver's event accuracy, 1e-8 s
    assert a.switch_times[1] == pytest.approx(b.switch_times[1], abs=1e-8)


@pytest.mark.parametrize("c,L,omega,F_mean", [
    (1.16015625, 0.0981, 0.0, 0.0014652334220662362),
    (1.15859382716239, 0.7248664033050969, 0.816496580927726, 0.01082669195367555),
    (1.5, 5.35607851825145, 0.0, 0.0014652334220662362),
], ids=["omega0", "F0", "large_L"])
def test_frictionless_preload_settling_on_its_equilibrium(c, L, omega, F_mean):
    """Found by ``rollslip verify --loading --examples 10000`` (benchmarks/results/
    verify_loading at 2ccad2b): frictionless, unforced, with a preload, the damped motion
    settles on its equilibrium x = L + F_mean/k and a slip ends there with x' ~ -1e-16.
    The frictionless rule read that residue as motion (dP_r/dt beyond an allowance that
    knew only the rate's own terms) and chattered.  It now compares dP_r/dt with what a
    rounding-level disturbance of the rest produces (P_r's error times the rolling
    motion's fastest rate), so the disk rests, and the run equals the one with the
    spring's rest length shifted by F_mean/k instead (same regimes and switch times
    while the motion is well above rounding)."""
    p = DiskParams(m=1.0, R=1.0, k=1.0, c=c, L=L, F=0.0, omega=omega, mu_s=0.0, mu_k=0.0,
                   I=0.5, g=9.81, F_mean=F_mean)
    t_end = 61.562391847769476
    sol = solve(p, t_end)
    assert sol.t_end == t_end
    last = sol.segments[-1]
    assert last.regime is Regime.ROLL and last.end_reason is EndReason.T_END
    # at rest on the equilibrium to rounding: 16 ulps of x, and a velocity below that
    x_eq = p.L + p.F_mean / p.k
    y = sol(t_end)
    assert abs(y[0] - x_eq) <= 16 * np.spacing(x_eq) + 1e-12 * abs(F_mean / p.k)
    assert abs(y[1]) <= 1e-14
    shifted = solve(DiskParams(m=1.0, R=1.0, k=1.0, c=c, L=x_eq, F=0.0, omega=omega, mu_s=0.0,
                               mu_k=0.0, I=0.5, g=9.81),
                    t_end, y0=(p.L, 0.0, 0.0, 0.0))
    # the slips decay like exp(-c t / 2m); a switch time is a zero of vc, resolved to
    # (rounding / velocity amplitude) of the period: compare the switches while the
    # amplitude is above 1e-6 of its start (1e-10 relative timing, 1e-9 s asserted)
    t_cmp = 2.0 * p.m * math.log(1e6) / c
    a = [t for t in sol.switch_times if t < t_cmp]
    b = [t for t in shifted.switch_times if t < t_cmp]
    assert len(a) == len(b) >= 3
    assert sol.regimes[:len(a) + 1] == shifted.regimes[:len(a) + 1]
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)


def _touch_release():
    """c = F = 0, mu_s == mu_k, at rest with |P_r(0)| = mu_s m g: tangential touches of
    the friction limit at every turning point (each one a no-end event, passed over)."""
    p = DiskParams.thesis(c=0.0, F=0.0, mu_s=0.004, mu_k=0.004)
    return p, (p.L - p.static_limit / (p.one_minus_gamma * p.k), 0.0, 0.0, 0.0)


@pytest.mark.parametrize("method,module,name", [
    (solve, "rollslip_analytic.exact.solver", "_MAX_RESUME"),
    (solve_ode, "rollslip_analytic.check.ode_segment", "MAX_RESUME"),
], ids=["solve", "solve_ode"])
def test_resume_cap_raises_with_time_and_regime(monkeypatch, method, module, name):
    """The touch run passes a no-end event at every turning point (one segment); with
    the cap on no-end events in a row lowered to 0 the first one is too many, and both
    solvers say so in the same words, with the segment's start and the last event."""
    import importlib
    p, y0 = _touch_release()
    assert method(p, 20.0, y0=y0).n_segments == 1
    monkeypatch.setattr(importlib.import_module(module), name, 0)
    with pytest.raises(EventSearchError,
                       match=r"^a roll segment that started at t=0\.0 from \(.*\) met more than 0 "
                             r"rounding-level zeros of vc or tangential touches in a row; last at "
                             r"t=\d"):
        method(p, 20.0, y0=y0)
