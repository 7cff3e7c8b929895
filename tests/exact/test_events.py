"""Event location: adversarial near-grazing cases and the accuracy of located events.

The guarantee (rollslip_analytic.exact.events): every scan step is proven free of
crossings by Taylor bounds, so an overshoot of the threshold is found however
thin it is, as long as it exceeds the float64 evaluation error (~1e-16 of the
threshold).  These tests build exit functions whose extremum lies a chosen
relative distance delta above or below the threshold and check both sides.
"""

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from rollslip_analytic import ClosedForm, DiskParams, EndReason, EventSearchError, Regime, solve
from rollslip_analytic.exact.events import ScanStats, find_exit
from rollslip_analytic.model.regimes import linear_coefficients, rolling_force

DELTAS = [1e-3, 1e-6, 1e-8, 1e-10]
PHASES = [0.0, 0.13, 0.29, 0.41, 0.58, 0.77, 0.93]


def steady_rolling(omega=0.7, delta=0.0, t0=0.0, c=0.02):
    """Parameters and start state whose rolling force is the pure sinusoid
    P_r = P_amp sin(omega t + psi), with mu_s m g = P_amp (1 - delta)."""
    base = DiskParams.thesis(omega=omega, mu_s=10.0, c=c, mu_k=0.0)
    co = linear_coefficients(base, Regime.ROLL)
    Z = complex(co.q - omega ** 2, co.p * omega)
    e = complex(math.cos(omega * t0), math.sin(omega * t0))
    y = co.A * (e / Z).imag
    v = co.A * omega * (e / Z).real
    p_amp = base.one_minus_gamma * base.m_eff * omega ** 2 * co.A / abs(Z)
    mu_s = p_amp * (1 - delta) / (base.m * base.g)
    params = base.replace(mu_s=mu_s)
    return params, (params.L + y, v, 0.0, v / params.R), p_amp


@pytest.mark.parametrize("delta", DELTAS)
@pytest.mark.parametrize("phase", PHASES)
def test_thin_overshoot_of_slip_threshold_is_found(delta, phase):
    p, y0, p_amp = steady_rolling(delta=delta)
    t0 = phase * p.period
    p, y0, p_amp = steady_rolling(delta=delta, t0=t0)
    sol = solve(p, t0 + 3 * p.period, y0=y0, t0=t0)
    first = sol.segments[0]
    assert first.regime is Regime.ROLL
    assert first.end_reason is EndReason.SLIP_ONSET
    # the first peak of |P_r| comes within half a period
    assert first.t_end - t0 <= 0.5 * p.period * (1 + 1e-9)
    # the located time is where |P_r| = mu_s m g: the relative residual is roundoff
    # (a few ulps of the terms of P_r, amplified by nothing: we compare values)
    P = sol.contact_force(first.t_end, side="left")
    assert abs(abs(P) - p.static_limit) <= 1e-13 * p.static_limit


@pytest.mark.parametrize("delta", DELTAS)
@pytest.mark.parametrize("phase", PHASES)
def test_near_miss_does_not_slip(delta, phase):
    t0 = phase * 9.0
    p, y0, _ = steady_rolling(delta=-delta, t0=t0)
    sol = solve(p, t0 + 20 * p.period, y0=y0, t0=t0)
    assert sol.n_segments == 1 and sol.segments[0].regime is Regime.ROLL


@pytest.mark.parametrize("refine", ["newton", "brentq"])
def test_event_time_matches_closed_form_crossing(refine):
    # P_r = P_amp sin(w t + psi) with psi known: the crossing time has a formula.
    # delta = 1e-2 keeps the crossing well-conditioned (slope ~ sqrt(2 delta) P_amp w),
    # so the time is accurate to roundoff: 1e-12 relative to t leaves a margin
    p, y0, p_amp = steady_rolling(delta=1e-2)
    sol = solve(p, 2 * p.period, y0=y0, refine=refine)
    co = linear_coefficients(p, Regime.ROLL)
    Z = complex(co.q - p.omega ** 2, co.p * p.omega)
    # P_r = (I/R^2) y'' = -(I/R^2) w^2 A Im(e^{iwt}/Z) = P_amp sin(w t + psi)
    psi = math.atan2((-1 / Z).imag, (-1 / Z).real)
    # |P_r| grows through the threshold where sin(w t + psi) = +-mu_s m g / P_amp
    # moving outward: phase angles asin(r) and pi + asin(r)
    phase = math.asin(p.static_limit / p_amp)
    cands = []
    for k in range(-1, 3):
        for ph in (phase, math.pi + phase):
            t = (ph - psi + 2 * math.pi * k) / p.omega
            if t > 0:
                cands.append(t)
    t_exact = min(cands)
    assert sol.segments[0].t_end == pytest.approx(t_exact, rel=1e-12)


def _slip_case(vc_gap):
    """A slip+ segment whose s*vc has an interior minimum of vc_gap (relative to its
    scale) above 0 (vc_gap > 0) or below 0 (< 0).  Found by bisection on theta_dot0."""
    p = DiskParams.thesis(omega=0.9, mu_s=0.05, F=0.4, c=0.05)
    x0, xd0 = p.L + 0.02, 0.05

    def min_vc(thd0):
        cf = ClosedForm(p, Regime.SLIP_POS, 0.0, (x0, xd0, 0.0, thd0))
        ss = np.linspace(0.05, 12.0, 12001)
        vc = cf(ss)[1] - p.R * cf(ss)[3]
        interior = np.flatnonzero((vc[1:-1] < vc[:-2]) & (vc[1:-1] < vc[2:])) + 1
        assert interior.size, "the design needs an interior local minimum of vc"
        i = int(interior[0])

        def f(s):
            st = cf(np.array([s]))
            return float(st[1, 0] - p.R * st[3, 0])
        res = minimize_scalar(f, bounds=(ss[i - 1], ss[i + 1]), method="bounded",
                              options={"xatol": 1e-12})
        return res.fun, res.x, cf
    lo, hi = -1.0, 1.0               # theta_dot0: larger -> smaller vc
    # find theta_dot0 where the interior minimum of vc is exactly 0
    vlo = min_vc(lo)[0]
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (min_vc(mid)[0] > 0) == (vlo > 0):
            lo = mid
        else:
            hi = mid
    thd0 = 0.5 * (lo + hi)
    scale = abs(xd0) + p.R * abs(thd0)
    # shift theta_dot0 so that the minimum sits vc_gap * scale away from 0
    thd = thd0 - vc_gap * scale / p.R
    m, s_min, cf = min_vc(thd)
    return p, (x0, xd0, 0.0, thd), m, s_min, scale


@pytest.mark.parametrize("gap", [1e-4, 1e-7, 1e-9])
def test_slip_end_grazing(gap):
    # interior minimum of vc just above 0: the slip goes on past it
    p, y0, m, s_min, scale = _slip_case(gap)
    assert 0 < m < 10 * gap * scale
    cf = ClosedForm(p, Regime.SLIP_POS, 0.0, y0)
    sig = find_exit(cf, 2 * s_min, p.static_limit, stats=ScanStats())
    assert sig is None or sig > s_min
    # just below 0: the slip must end before the minimum
    p, y0, m, s_min, scale = _slip_case(-gap)
    assert -10 * gap * scale < m < 0
    cf = ClosedForm(p, Regime.SLIP_POS, 0.0, y0)
    sig = find_exit(cf, 2 * s_min, p.static_limit, stats=ScanStats())
    assert sig is not None and sig < s_min
    v, _ = cf.exit_scalar(sig)
    assert abs(v) <= 1e-12 * scale      # located on vc = 0 to roundoff of the scale


def test_slip_never_ends_at_its_own_start():
    # roll -> slip at the threshold with mu_s == mu_k: vc' = 0 at the start, the slip
    # grows quadratically; the event function starts at exactly 0 and must not fire
    p = DiskParams.thesis(omega=0.815, mu_s=0.004, mu_k=0.004)
    sol = solve(p, 300 * p.period)
    slips = [s for s in sol.segments if s.regime.is_slip]
    assert slips
    assert min(s.duration for s in slips) > 1e-3 * p.period


# A case found by the property suite (seed 11, `scaling`): mu_s == mu_k with the slip
# regime damped to within 1e-8 of critical.  Before the fix the slip- that starts at
# t = 2.9757 "ended" after 8e-9 s on a rounding-level zero of vc (the near-critical
# analytic-signal bounds were ~1e8 times too loose, so the start step was 8e-9 s), the
# tie rule was overridden into a roll with |P_r| above mu_s m g and rising, and the
# rolling start step (which then accepted a positive slope) let |P_r| exceed the limit
# by 0.5 % for 2.5 s.
EQUAL_FRICTION_NEAR_CRITICAL = dict(
    m=1.0, R=1.0, k=1.6487212707001282, c=2.568050833375483, L=12.268249239138502,
    F=20.22692347481831, omega=1.0484023625498398, mu_s=0.36787944117144233,
    mu_k=0.36787944117144233, I=0.5, g=9.81)


def _check_equal_friction_case(sol):
    p = sol.params
    assert [s.regime for s in sol.segments] == [Regime.ROLL, Regime.SLIP_NEG, Regime.ROLL,
                                                Regime.SLIP_POS]
    # the slip is a real one (the scan located vc = 0 after 0.27 s, not at roundoff)
    assert sol.segments[1].duration > 0.2
    for seg in sol.segments:
        t = seg.t_start + seg.duration * np.linspace(0.0, 1.0, 2001)[1:-1]
        y = seg.dense(t)
        if seg.regime is Regime.ROLL:
            P = np.abs(rolling_force(p, t, y[0], y[1]))
            # 1e-12: rounding of P_r, whose terms are ~5x the threshold here
            assert P.max() <= p.static_limit * (1 + 1e-12)
        else:
            assert np.all(np.sign(y[1] - p.R * y[3]) == seg.regime.sign)


@pytest.mark.parametrize("refine", ["newton", "brentq"])
def test_equal_friction_slip_near_critical_damping(refine):
    p = DiskParams(**EQUAL_FRICTION_NEAR_CRITICAL)
    _check_equal_friction_case(solve(p, 5.993104872348941, refine=refine))


def test_start_step_rejects_a_real_outward_slope():
    from rollslip_analytic.exact.taylor import start_step as _start_step
    # a rolling start within the tie band with |P_r| moving outward at 0.41 N/s: no
    # interval can be proven free (the regime must be left at once)
    assert _start_step(0.41, -4.5, 5.1, 5.8, 0.73, 1e-15) == 0.0
    # a slope of rounding size (slip onset with mu_s == mu_k) is passed over
    assert _start_step(1e-16, -1.23, 18.1, 27.9, 0.73, 1e-15) > 0.1
    # and a negative slope proves an interval of its own
    assert _start_step(-0.5, 1.0, 2.0, 3.0, 0.73, 0.0) > 0.0


# ------------------------------------------------------------------ faults say where and why
# Every raise of the event search is exercised here or, where it needs fault injection
# into the compiled kernel (the faults cannot happen in a healthy run), in
# tests/exact/test_faults_nojit.py; each test checks the type and that the message names
# the segment (regime, start time, start state) and the reason.

def _assert_names_segment(msg, regime, t_start, state):
    assert f"in a {regime} segment that started at t={t_start!r} from state {tuple(state)!r}" in msg


def test_state_scale_beyond_float64_is_named():
    # F = 1e300 N: A = F/m_eff = 6.67e299 m/s^2 in the first (rolling) segment from rest;
    # the scan would square it.  Before: 200000 stalled scan points, then "no progress".
    from rollslip_analytic.exact.events import SCALE_LIMIT
    p = DiskParams.thesis(F=1e300)
    with pytest.raises(EventSearchError) as info:
        solve(p, 10.0)
    msg = str(info.value)
    assert "state/force scale 6.67e+299" in msg and "overflows float64" in msg
    assert f"{SCALE_LIMIT:.0e}" in msg
    _assert_names_segment(msg, "roll", 0.0, (p.L, 0.0, 0.0, 0.0))
    # a slip segment of the same parameters, called directly: the scale is A = F/m
    cf = ClosedForm(p, Regime.SLIP_NEG, 2.5, (p.L, 0.0, 0.0, 0.0))
    with pytest.raises(EventSearchError, match=r"state/force scale 1e\+300 .* slip- segment "
                                               r"that started at t=2\.5"):
        find_exit(cf, 1.0, p.static_limit)
    # the largest scale the scan handles still runs
    assert solve(DiskParams.thesis(F=1e152), 3.0).n_segments >= 1



@pytest.mark.parametrize("regime", [Regime.ROLL, Regime.SLIP_POS])
def test_nan_closed_form_in_scan(regime):
    # the segment's closed form evaluates to NaN after its start (fault injected into this
    # one object's evaluation core): the scan stops with a FloatingPointError at the first
    # NaN step instead of stepping by NaN until its iteration cap.  Rolling next to
    # resonance, where no envelope skip passes over the whole span without evaluating
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    if regime is Regime.ROLL:
        p = p.replace(c=1e-9, omega=math.sqrt(2 / 3) * (1 - 1e-8))
    # (the slip at vc = 10 m/s lasts 170 s: no crossing is proven from the start state)
    y0 = (p.L, 0.0, 0.0, -10.0 / p.R) if regime is Regime.SLIP_POS else (p.L + 0.01, 0.0, 0.0, 0.0)
    cf = ClosedForm(p, regime, 7.0, y0)
    # (the record's homogeneous coefficients: the start state is exact, every later value NaN)
    from rollslip_analytic.exact import layout
    cf._cf[layout.CF_AL0] = math.nan
    with pytest.raises(FloatingPointError) as info:
        find_exit(cf, 100.0, p.static_limit)
    msg = str(info.value)
    assert "the event scan met a non-finite value: the proven step is nan at t=" in msg
    _assert_names_segment(msg, regime.value, 7.0, y0)


def test_touch_in_rounding_noise_is_refined_by_bisection():
    """Found by the property suite (release on the limit, c = 0, F = 0): |P_r| returns
    to mu_s m g tangentially at t = 2T, where the exit function is rounding noise over
    a 1.6e-9 s band and Halley stalled (EventSearchError after 100 iterations).  The
    refinement bisects after ``_HALLEY_ITERS`` steps; the rulebook then calls the root a
    tangential touch and the disk rolls through the whole span, in both solvers."""
    from rollslip_analytic import solve_ode
    p = DiskParams(m=1.0, R=1.0, k=1.0, c=0.0, L=4367.799272388829, F=0.0,
                   omega=0.8165336498151514, mu_s=1.0, mu_k=0.0, I=0.5, g=9.81)
    y0 = (4338.369272388829, 0.0, 0.0, 0.0)
    for method in (solve, solve_ode):
        sol = method(p, 23.084848892395264, y0)
        assert [s.regime for s in sol.segments] == [Regime.ROLL], method.__name__
