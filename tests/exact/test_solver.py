"""The exact solver end to end: thesis cases, switching rules, physics, bad input."""

import math

import numpy as np
import pytest

from rollslip_analytic import (DiskParams, EndReason, EventSearchError, Regime,
                               SegmentLimitError, solve)
from rollslip_analytic.model.switching import TIE_BAND
from rollslip_analytic.model.regimes import linear_coefficients, rolling_force
from rollslip_analytic.exact import solver as solver_mod
from rollslip_analytic.exact.closed_form import ClosedForm
from rollslip_analytic.model.switching import initial_regime


def dense_times(seg, n=200):
    """Interior sample times of a segment (ends excluded: the force jumps there)."""
    return seg.t_start + (seg.t_end - seg.t_start) * (np.arange(1, n + 1) / (n + 1))


def check_physics(sol, n=200):
    """Continuity at switches, rolling constraint, friction cone, slip direction."""
    p = sol.params
    thr = p.static_limit
    for a, b in zip(sol.segments[:-1], sol.segments[1:]):
        assert a.t_end == b.t_start
        ya, yb = np.array(a.y_end), np.array(b.y_start)
        scale = np.maximum(np.abs(ya), 1e-3)
        # x, x', theta continuous to roundoff; theta' changes by the located vc/R only
        # (the switch sets vc = 0 exactly), which is roundoff of the velocity scale
        assert np.all(np.abs(ya[:3] - yb[:3]) <= 1e-12 * scale[:3])
        assert abs(ya[3] - yb[3]) <= 1e-9 * max(abs(ya[1]) / p.R, 1e-3)
    for seg in sol.segments:
        tt = dense_times(seg, n)
        y = seg.dense(tt)
        if seg.regime is Regime.ROLL:
            # rolling constraint theta' = x'/R: the closed form sets it exactly
            assert np.all(y[3] == y[1] / p.R)
            P = rolling_force(p, tt, y[0], y[1])
            # |P| <= mu_s m g inside a rolling segment; 1e-12 relative covers the rounding
            # of P_r (its terms are of the threshold's size)
            assert np.max(np.abs(P)) <= thr * (1 + 1e-12)
        else:
            vc = y[1] - p.R * y[3]
            assert np.all(np.sign(vc) == seg.regime.sign)


def test_thesis_periodic_roll_slip_case():
    """omega 0.815, mu_s 0.004: settles into a periodic roll-slip with two switches per
    forcing period (one roll, one slip; ~2800 segments over 1400 periods).  The slip is
    always in the same direction (slip-), so theta drifts; the independent ODE solver
    reproduces this segment by segment (tests/test_numeric.py and the property suite)."""
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    sol = solve(p, 1400 * p.period)
    assert 2700 <= sol.n_segments <= 2900
    late = [s for s in sol.segments if s.t_start > 1000 * p.period]
    slips = [s for s in late if s.regime.is_slip]
    periods = (sol.t_end - 1000 * p.period) / p.period
    assert abs(len(slips) / periods - 1.0) < 0.01
    assert abs(len(late) / periods - 2.0) < 0.01
    # periodic: slip durations in the last 100 periods agree to 1e-6 s
    durs = np.array([s.duration for s in slips[-100:]])
    assert np.ptp(durs) < 1e-6
    # the physics along this run (and the irregular and edge cases once tested here) is
    # checked for both solvers in tests/test_invariants.py


def test_undamped_resonance_grows_until_it_slips():
    # c = 0 at the rolling resonance: the amplitude grows linearly, so it must slip
    p = DiskParams.thesis(c=0.0, omega=math.sqrt(2 / 3), mu_s=0.01)
    sol = solve(p, 300.0)
    assert sol.segments[0].end_reason is EndReason.SLIP_ONSET


def test_zero_forcing_at_rest_stays_at_rest():
    p = DiskParams.thesis(F=0.0)
    sol = solve(p, 100.0)
    assert sol.n_segments == 1
    assert np.all(sol(np.linspace(0, 100, 11)) == np.array([[p.L], [0.0], [0.0], [0.0]]))


def test_free_decay_rolling_matches_linear_theory():
    # F = 0, huge mu_s: pure rolling; x - L = Re(c e^{r t}), r roots of the rolling ODE
    p = DiskParams.thesis(F=0.0, mu_s=10.0, c=0.2)
    sol = solve(p, 60.0, y0=(p.L + 0.1, 0.0, 0.0, 0.0))
    co = linear_coefficients(p, Regime.ROLL)
    r1, r2 = np.roots([1, co.p, co.q])
    c2 = (0.0 - r1 * 0.1) / (r2 - r1)
    c1 = 0.1 - c2
    t = np.linspace(0, 60, 601)
    exact = (c1 * np.exp(r1 * t) + c2 * np.exp(r2 * t)).real
    assert sol.n_segments == 1
    assert np.max(np.abs(sol(t)[0] - p.L - exact)) <= 1e-14    # absolute, amplitude 0.1


def test_steady_rolling_amplitude():
    # large mu_s and c so the transient decays: amplitude F/m_eff/sqrt((q-w^2)^2+(p w)^2)
    p = DiskParams.thesis(omega=0.83, mu_s=10.0, c=0.3)
    sol = solve(p, 400 * p.period)
    co = linear_coefficients(p, Regime.ROLL)
    amp = co.A / math.hypot(co.q - p.omega ** 2, co.p * p.omega)
    t = np.linspace(sol.t_end - 5 * p.period, sol.t_end, 20001)
    x = sol(t)[0] - p.L
    # transient e^{-p t/2} at t = 3000 s is ~1e-130; sampling error of the peak ~1e-8
    assert np.max(np.abs(x)) == pytest.approx(amp, rel=1e-7)


def test_initial_slip_direction_and_start_on_boundary():
    p = DiskParams.thesis(omega=0.815, mu_s=0.01)
    # vc0 = x' - R theta' > 0: slip+ first, whatever the force
    sol = solve(p, 50.0, y0=(p.L, 0.1, 0.0, 0.0))
    assert sol.segments[0].regime is Regime.SLIP_POS
    sol = solve(p, 50.0, y0=(p.L, -0.1, 0.0, 0.0))
    assert sol.segments[0].regime is Regime.SLIP_NEG
    # a start exactly on the boundary |P_r| = mu_s m g with vc = 0: the tie rule.
    # P_r = (1-gamma) (F sin(w t) - c x' - k (x - L)); choose x so that P_r = -thr
    thr = p.static_limit
    x_edge = p.L + thr / (p.one_minus_gamma * p.k)
    y0 = (x_edge, 0.0, 0.0, 0.0)
    assert abs(abs(rolling_force(p, 0.0, x_edge, 0.0)) - thr) <= 1e-15
    # at t = 0 the force is growing toward +x, so |P_r| (P_r < 0) moves inward: roll
    assert initial_regime(p, 0.0, y0) is Regime.ROLL
    sol = solve(p, 50.0, y0=y0)
    assert sol.segments[0].regime is Regime.ROLL and sol.segments[0].duration > 1.0
    # mirrored start: P_r = +thr while dP_r/dt > 0 (outward): slip+ at once
    y0m = (2 * p.L - x_edge, 0.0, 0.0, 0.0)
    assert initial_regime(p, 0.0, y0m) is Regime.SLIP_POS
    check_physics(solve(p, 50.0, y0=y0m))
    # just outside the band: slip regardless of direction
    x_out = p.L + thr * (1 + 10 * TIE_BAND) / (p.one_minus_gamma * p.k)
    assert initial_regime(p, 0.0, (x_out, 0.0, 0.0, 0.0)) is Regime.SLIP_NEG


def test_reversal_happens_and_is_consistent():
    p = DiskParams.thesis(F=2.0, omega=2.0, mu_s=0.02, mu_k=0.01)
    sol = solve(p, 100.0)
    rev = [s for s in sol.segments if s.end_reason is EndReason.REVERSAL]
    assert len(rev) > 5
    idx = [i for i, s in enumerate(sol.segments) if s.end_reason is EndReason.REVERSAL]
    for i in idx:
        a, b = sol.segments[i], sol.segments[i + 1]
        assert a.regime.is_slip and b.regime.sign == -a.regime.sign
        # a reversal needs |P_r| > mu_s m g at vc = 0
        assert abs(rolling_force(p, a.t_end, a.y_end[0], a.y_end[1])) > p.static_limit
    check_physics(sol)


def test_long_horizon_strong_damping_no_overflow():
    # 1e5 s at c = 3: absolute-time exponentials (thesis eqs. 29-48) would need
    # exp(p t_s / 2) = exp(1.5e5) at the late segment starts; local time cannot overflow
    p = DiskParams.thesis(c=3.0, F=1.0, mu_s=0.05)
    sol = solve(p, 1e5)
    t = np.linspace(0, 1e5, 100_001)
    assert np.all(np.isfinite(sol(t))) and np.all(np.isfinite(sol.contact_force(t)))
    # a slipping run whose segments start near t = 1e5 (p/2 = 1.5 in slip)
    q = DiskParams.thesis(c=3.0, F=10.0, mu_s=0.05, mu_k=0.03)
    sol = solve(q, 1e5, t0=1e5 - 300.0)
    assert sol.n_segments > 50 and sol.segments[-1].t_start > 1e5 - 10
    t = np.linspace(sol.t0, sol.t_end, 30_001)
    assert np.all(np.isfinite(sol(t))) and np.all(np.isfinite(sol.power(t)))
    check_physics(sol)


def test_segment_guard():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    with pytest.raises(SegmentLimitError, match=r"max_segments=10 .* t=.* state"):
        solve(p, 1400 * p.period, max_segments=10)


def test_refine_methods_agree():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    a = solve(p, 100 * p.period)
    b = solve(p, 100 * p.period, refine="brentq")
    ta, tb = a.breakpoints, b.breakpoints
    assert len(ta) == len(tb)
    # both refine to 4 eps |t|; they may land on adjacent points of that tolerance
    assert np.max(np.abs(ta - tb) / np.maximum(ta, 1.0)) <= 2e-14


@pytest.mark.parametrize("kwargs,match", [
    (dict(t_end=math.nan), "t_end"), (dict(t_end=math.inf), "t_end"), (dict(t_end=0.0), "t_end"),
    (dict(t_end=-1.0), "t_end"), (dict(t_end="ten"), "t_end"),
    (dict(t_end=10.0, t0=math.nan), "t0"), (dict(t_end=10.0, t0=20.0), "t_end"),
    (dict(t_end=10.0, y0=(1.0, 0.0, 0.0)), "y0"), (dict(t_end=10.0, y0=(1.0, 0.0, 0.0, math.nan)), "y0"),
    (dict(t_end=10.0, y0="rest"), "y0"), (dict(t_end=10.0, y0=[[1, 0], [0, 0]]), "y0"),
    (dict(t_end=10.0, refine="secant"), "refine"), (dict(t_end=10.0, max_segments=0), "max_segments"),
])
def test_bad_input_is_rejected_with_its_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        solve(DiskParams.thesis(), **kwargs)


def test_params_must_be_diskparams():
    with pytest.raises(ValueError, match="params"):
        solve({"m": 1.0}, 10.0)


def test_t0_shifts_the_forcing_phase_and_is_respected():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    sol = solve(p, 130.0, t0=30.0)
    assert sol.t0 == 30.0 and sol.segments[0].t_start == 30.0
    # at rest at x = L at t0 = 30: the rolling force there is (1-gamma) F sin(30 w)
    assert sol.contact_force(30.0) == pytest.approx(
        p.one_minus_gamma * p.F * math.sin(30 * p.omega), rel=1e-14)


def test_segment_end_state_is_the_dense_output_at_its_end_time():
    # the recorded end of every segment is a float64 absolute time; its end state must be
    # the state at exactly that time (t_end - t_start in local time, as the dense output
    # computes it), not at the unrounded root half an ulp of t away.  Late in a run (t ~ 1e4
    # s, ulp 1.8e-12 s) the difference was up to 7.8e-13 of the velocity scale.  What is
    # left is the rounding of the vectorised path against the scalar one (numpy's sin/cos,
    # sums of terms larger than x'): observed 4.3e-15 of the scale, bound 2e-14.
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    sol = solve(p, 1400 * p.period, t0=0.0)
    late = [s for s in sol.segments if s.t_start > 5000.0]
    assert late
    S = np.max(np.abs(np.array([s.y_end for s in late])), axis=0)
    S[0] = max(S[0], 1.0)
    for s in late:
        y = s.dense(np.array([s.t_end]))[:, 0]
        assert np.all(np.abs(y - np.array(s.y_end)) <= 2e-14 * S), (s.t_end, y - np.array(s.y_end))


def test_frictionless_rest_is_one_rolling_segment_without_a_scan():
    # mu_s = 0, omega = 0, at rest at x = L: P_r = 0 identically, no exit to look for
    p = DiskParams.thesis(mu_s=0.0, mu_k=0.0, omega=0.0)
    sol = solve(p, 1e4)
    assert sol.regimes == (Regime.ROLL,) and sol.segments[0].end_reason is EndReason.T_END
    assert sol.segments[0].y_end == (p.L, 0.0, 0.0, 0.0) and sol.stats["n_eval"] == 0
