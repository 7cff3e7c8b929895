"""Tests of the independent numerical solver ``rollslip_analytic.check.numeric``.

Every tolerance carries a one-line reason.  Reference values are either textbook
formulas written inline (free and forced linear oscillators), exact symmetries
of the model, or a tiny fixed-step RK4 event loop written inline below; nothing
here uses the closed-form solver.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest
from scipy.integrate import OdeSolution

from rollslip_analytic.model.params import DiskParams
from rollslip_analytic.model.switching import TIE_BAND
from rollslip_analytic.model.regimes import Regime, linear_coefficients, rolling_force
from rollslip_analytic.solution import EndReason, Solution
from rollslip_analytic.check import ode_segment
from rollslip_analytic.check.numeric import integrate_segment, solve_ode
from rollslip_analytic.model.errors import EventSearchError, IntegrationError, SegmentLimitError
from rollslip_analytic.model.forces import rolling_force_rate
from rollslip_analytic.model.switching import after_event, initial_regime



def vc_of(p, Y):
    return Y[1] - p.R * Y[3]


def pr_of(p, t, Y):
    return rolling_force(p, t, Y[0], Y[1])


@pytest.fixture(scope="module")
def thesis_run():
    """omega = 0.815, mu_s = 0.004 over 50 forcing periods (about 0.3 s)."""
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    return p, solve_ode(p, 50 * p.period, rtol=1e-11)


@pytest.fixture(scope="module")
def irregular_run():
    """omega = 0.815, mu_s = 0.01 (irregular roll-slip) over 150 periods."""
    p = DiskParams.thesis(omega=0.815, mu_s=0.01)
    return p, solve_ode(p, 150 * p.period, rtol=1e-11)


# ============================================================================ validation
P_VALID = DiskParams.thesis(omega=0.815, mu_s=0.004)


@pytest.mark.parametrize("kwargs, name", [
    (dict(t_end=float("nan")), "t_end"),
    (dict(t_end=float("inf")), "t_end"),
    (dict(t_end=0.0), "t_end"),
    (dict(t_end=-1.0), "t_end"),
    (dict(t_end="abc"), "t_end"),
    (dict(t_end=10.0, t0=float("nan")), "t0"),
    (dict(t_end=10.0, t0=float("-inf")), "t0"),
    (dict(t_end=10.0, t0=20.0), "t_end"),
    (dict(t_end=10.0, y0=(1.0, 0.0, 0.0)), "y0"),
    (dict(t_end=10.0, y0=(1.0, 0.0, 0.0, 0.0, 0.0)), "y0"),
    (dict(t_end=10.0, y0=(1.0, float("nan"), 0.0, 0.0)), "y0"),
    (dict(t_end=10.0, y0=(1.0, 0.0, float("inf"), 0.0)), "y0"),
    (dict(t_end=10.0, y0=("a", 0.0, 0.0, 0.0)), "y0"),
    (dict(t_end=10.0, y0=[[1.0, 0.0], [0.0, 0.0]]), "y0"),
    (dict(t_end=10.0, method="Euler"), "method"),
    (dict(t_end=10.0, method="dop853"), "method"),
    (dict(t_end=10.0, rtol=0.0), "rtol"),
    (dict(t_end=10.0, rtol=-1e-8), "rtol"),
    (dict(t_end=10.0, rtol=float("nan")), "rtol"),
    (dict(t_end=10.0, atol=0.0), "atol"),
    (dict(t_end=10.0, atol=-1e-12), "atol"),
    (dict(t_end=10.0, atol=[1e-12, 1e-12, 0.0, 1e-12]), "atol"),
    (dict(t_end=10.0, atol=[1e-12, 1e-12]), "atol"),
    (dict(t_end=10.0, max_segments=0), "max_segments"),
    (dict(t_end=10.0, max_step=0.0), "max_step"),
    (dict(t_end=10.0, max_step=-1.0), "max_step"),
])
def test_solve_ode_rejects_bad_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        solve_ode(P_VALID, **kwargs)


def test_validation_happens_before_any_work():
    # a bad last argument with an enormous horizon must fail at once, not after integrating
    import time
    t = time.perf_counter()
    with pytest.raises(ValueError, match="atol"):
        solve_ode(P_VALID, 1e9, atol=-1.0)
    assert time.perf_counter() - t < 0.5   # generous: validation is microseconds


def test_solve_ode_rejects_non_params():
    # the one contract of both solvers (model.inputs.check_params): ValueError
    with pytest.raises(ValueError, match="params"):
        solve_ode({"m": 1.0}, 10.0)


@pytest.mark.parametrize("args, kwargs, name", [
    (("glide", 0.0, (1, 0, 0, 0), 1.0), {}, "regime"),
    (("roll", float("nan"), (1, 0, 0, 0), 1.0), {}, "t_start"),
    (("roll", 0.0, (1, 0, 0), 1.0), {}, "y_start"),
    (("roll", 0.0, (1, 0, 0, 0), 0.0), {}, "t_max"),
    (("roll", 0.0, (1, 0, 0, 0), float("inf")), {}, "t_max"),
    (("roll", 0.0, (1, 0, 0, 0), 1.0), {"method": "Foo"}, "method"),
    (("roll", 0.0, (1, 0, 0, 0), 1.0), {"rtol": 0}, "rtol"),
    (("roll", 0.0, (1, 0, 0, 0), 1.0), {"atol": -1}, "atol"),
])
def test_integrate_segment_rejects_bad_arguments(args, kwargs, name):
    with pytest.raises(ValueError, match=name):
        integrate_segment(P_VALID, *args, **kwargs)


def test_rhs_agrees_with_shared_linear_coefficients():
    # cross-check regimes.linear_coefficients (shared with the exact solver) against our own
    # dimensional equations: both must give the same x'' and theta''
    p = DiskParams.thesis(omega=0.815, mu_s=0.004, c=0.07)
    C = ode_segment._const(p)
    rng = np.random.default_rng(1)
    for regime in Regime:
        f = ode_segment._rhs(C, regime)
        lc = linear_coefficients(p, regime)
        for _ in range(5):
            t = rng.uniform(0, 100)
            y = np.array([p.L + rng.normal(0, 0.1), rng.normal(0, 0.1), rng.normal(), rng.normal()])
            d = f(t, y)
            yy = y[0] - p.L
            acc = lc.A * math.sin(lc.omega * t) + lc.C - lc.p * y[1] - lc.q * yy
            assert d[1] == pytest.approx(acc, rel=1e-13, abs=1e-16)  # same formula, rearranged
            th = acc / p.R if regime is Regime.ROLL else lc.theta_acc
            assert d[3] == pytest.approx(th, rel=1e-13, abs=1e-16)   # same formula, rearranged


# ============================================================================ linear regimes
@pytest.mark.parametrize("c", [0.0, 0.05, 0.9])
def test_free_decay_while_rolling_matches_exact_linear_solution(c):
    p = DiskParams(m=1.0, R=0.5, k=1.0, c=c, L=1.0, F=0.0, omega=0.8, mu_s=100.0, mu_k=0.003)
    x0, v0 = 0.1, -0.02
    t_end = 60.0
    sol = solve_ode(p, t_end, y0=(p.L + x0, v0, 0.3, v0 / p.R), rtol=1e-12)
    assert sol.n_segments == 1 and sol.segments[0].regime is Regime.ROLL
    pp, q = c / p.m_eff, p.k / p.m_eff
    Om = math.sqrt(q - pp * pp / 4)          # underdamped in all three cases
    B = (v0 + pp / 2 * x0) / Om
    t = np.linspace(0, t_end, 3001)
    exact = np.exp(-pp * t / 2) * (x0 * np.cos(Om * t) + B * np.sin(Om * t))
    Y = sol(t)
    err = np.max(np.abs(Y[0] - p.L - exact))
    assert err < 1e-10 * x0        # rtol 1e-12 per step, ~10 oscillations: measured ~1e-11
    # rolling kinematics: theta follows x exactly
    assert np.max(np.abs(Y[2] - 0.3 - (Y[0] - Y[0][0]) / p.R)) < 1e-11  # rounding of 4 integrals


def test_steady_rolling_amplitude():
    p = DiskParams.thesis(omega=0.83, mu_s=10.0, c=0.1)
    T = p.period
    t_end = 120 * T                                   # decay exp(-c t/(2 m_eff)) ~ e^-33
    sol = solve_ode(p, t_end, rtol=1e-12)
    assert sol.regimes == (Regime.ROLL,)
    w = p.omega
    pp, q = p.c / p.m_eff, p.k / p.m_eff
    amp_exact = p.F / p.m_eff / math.sqrt((q - w * w) ** 2 + (pp * w) ** 2)
    t = np.linspace(t_end - 10 * T, t_end, 4001)
    y = sol(t)[0] - p.L
    M = np.column_stack([np.sin(w * t), np.cos(w * t)])
    (a, b), *_ = np.linalg.lstsq(M, y, rcond=None)
    amp = math.hypot(a, b)
    assert amp == pytest.approx(amp_exact, rel=1e-9)  # transient e^-33; integration ~1e-12
    # phase: x - L lags the force by atan2(p w, q - w^2)
    phase = math.atan2(-b, a)
    assert phase == pytest.approx(math.atan2(pp * w, q - w * w), abs=1e-9)  # same reasons


def test_slip_equations_theta_dot_linear_in_time():
    # during slip theta'' = s mu_k m g R / I exactly, so theta_dot is linear in t
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    y0 = (p.L + 0.01, 0.05, 0.0, 0.0)          # vc0 = 0.05 > 0: slip+
    seg = integrate_segment(p, "slip+", 0.0, y0, 50.0)
    t = np.linspace(seg.t_start, seg.t_end, 101)
    Y = seg(t)
    slope = p.mu_k * p.m * p.g * p.R / p.I
    assert np.max(np.abs(Y[3] - slope * t)) < 1e-12   # RK is exact for constant theta''


# ============================================================================ invariants on runs
def _dense_times(seg, n=300):
    return np.linspace(seg.t_start, seg.t_end, n)


def test_solution_shape_and_stats(thesis_run):
    p, sol = thesis_run
    assert isinstance(sol, Solution) and sol.method == "ode:DOP853"
    for key in ("nfev", "n_steps", "n_hidden_crossings", "wall_time", "n_segments"):
        assert key in sol.stats
    assert sol.stats["n_segments"] == sol.n_segments
    seg = sol.segments[1]
    assert isinstance(seg.dense.ode_solution, OdeSolution)
    out = seg.dense(np.linspace(seg.t_start, seg.t_end, 7))
    assert out.shape == (4, 7)
    with pytest.raises(ValueError):
        seg.dense(np.array([seg.t_end + 1.0]))
    assert sol(sol.t_end).shape == (4,)


def test_integrate_segment_reproduces_solve_ode_segments(thesis_run):
    # the segment-by-segment comparison entry point: same inputs, same segment
    p, sol = thesis_run
    atol = np.array(sol.stats["atol"])
    for seg in sol.segments[:6]:
        again = integrate_segment(p, seg.regime, seg.t_start, seg.y_start, sol.t_end,
                                  rtol=sol.stats["rtol"], atol=atol)
        assert again.end_reason is seg.end_reason
        assert again.t_end == seg.t_end and again.y_end == seg.y_end   # deterministic


def test_other_method_runs_and_agrees():
    # RK45 must reach the same first slip onset (the same physics, another integrator)
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    a = solve_ode(p, 120.0, rtol=1e-11)
    b = solve_ode(p, 120.0, rtol=1e-10, method="RK45")
    assert b.method == "ode:RK45"
    assert [s.regime for s in a.segments] == [s.regime for s in b.segments]
    assert a.segments[0].t_end == pytest.approx(b.segments[0].t_end, abs=1e-5)  # RK45 at 1e-10


# ============================================================================ switching rules
def _boundary_state(p, t0, v, sign=1.0, rel=0.0):
    """vc = 0 and P_r(t0) = sign * lim * (1 + rel) for the given x_dot = v."""
    target = sign * p.static_limit * (1 + rel) / p.one_minus_gamma
    x = p.L + (p.F * math.sin(p.omega * t0) - p.c * v - target) / p.k
    return (x, v, 0.0, v / p.R)


def test_initial_regime_rules():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    assert initial_regime(p, 0.0, (p.L, 0.0, 0.0, 0.0)) is Regime.ROLL
    assert initial_regime(p, 0.0, (p.L, 0.1, 0.0, 0.0)) is Regime.SLIP_POS    # vc0 > 0
    assert initial_regime(p, 0.0, (p.L, 0.0, 0.0, 0.1)) is Regime.SLIP_NEG    # vc0 < 0
    # vc0 within VC_ZERO_ULPS = 4 ulps of its terms counts as zero; 1e-14 relative (~45
    # ulps) is a real, tiny slip velocity (the one rule, model.switching.vc_is_zero)
    v = 0.3
    eps = np.finfo(float).eps
    assert initial_regime(p, 0.0, (p.L, v, 0.0, v / p.R * (1 + 2 * eps))) is Regime.ROLL
    assert initial_regime(p, 0.0, (p.L, v, 0.0, v / p.R * (1 + 1e-14))) is Regime.SLIP_NEG
    assert initial_regime(p, 0.0, (p.L, v, 0.0, v / p.R * (1 + 1e-9))) is Regime.SLIP_NEG
    # clearly beyond the static limit at vc = 0: slip in direction sign(P_r)
    assert initial_regime(p, 0.0, _boundary_state(p, 0.0, 0.0, +1, 1e-6)) is Regime.SLIP_POS
    assert initial_regime(p, 0.0, _boundary_state(p, 0.0, 0.0, -1, 1e-6)) is Regime.SLIP_NEG
    assert initial_regime(p, 0.0, _boundary_state(p, 0.0, 0.0, -1, -1e-6)) is Regime.ROLL


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_start_exactly_on_the_boundary(sign):
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    lim = p.static_limit
    # P_r = sign*lim exactly (to rounding: inside the tie band); x_dot chooses the motion
    for v, outward in [(-sign * 0.02, True), (sign * 0.02, False)]:
        y0 = _boundary_state(p, 0.0, v, sign)
        pr0 = float(rolling_force(p, 0.0, y0[0], y0[1]))
        assert abs(abs(pr0) - lim) <= TIE_BAND * lim
        dpr = float(rolling_force_rate(p, 0.0, y0[0], y0[1]))
        assert (np.sign(pr0) * dpr > 0) == outward
        sol = solve_ode(p, 30.0, y0=y0, rtol=1e-12)
        first = sol.segments[0]
        assert first.t_end - first.t_start > 0.05    # never fires at its own start
        if outward:
            assert first.regime is Regime.slip(int(sign))
            t = np.linspace(first.t_start, first.t_end, 50)[1:-1]
            assert np.all(sign * vc_of(p, first(t)) > 0)
        else:
            assert first.regime is Regime.ROLL
            t = np.linspace(first.t_start, first.t_end, 200)
            assert np.max(np.abs(pr_of(p, t, first(t)))) <= lim * (1 + TIE_BAND)


def test_slip_end_rules_of_the_rulebook():
    # what follows a slip end (model.switching.after_event, used by solve_ode)
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    lim = p.static_limit
    # below the band: stick, theta_dot reset to x_dot/R exactly
    y = _boundary_state(p, 0.0, 0.02, +1, -0.5)
    y = (y[0], y[1], 1.0, y[1] / p.R + 1e-17)
    nxt, reason, yn = after_event(p, Regime.SLIP_POS, 0.0, y)
    assert reason is EndReason.STICK and nxt is Regime.ROLL and yn[3] == yn[1] / p.R
    # above the band: reversal, slip -s
    y = _boundary_state(p, 0.0, 0.02, -1, 1e-6)
    nxt, reason, _ = after_event(p, Regime.SLIP_POS, 0.0, y)
    assert reason is EndReason.REVERSAL and nxt is Regime.SLIP_NEG
    # inside the band: outward -> slip sign(P_r); inward -> stick
    y_out = _boundary_state(p, 0.0, +0.02, -1)      # P_r = -lim, x_dot > 0: |P_r| growing
    assert np.sign(float(rolling_force_rate(p, 0.0, y_out[0], y_out[1]))) < 0
    nxt, reason, _ = after_event(p, Regime.SLIP_POS, 0.0, y_out)
    assert reason is EndReason.REVERSAL and nxt is Regime.SLIP_NEG
    y_in = _boundary_state(p, 0.0, -0.02, -1)
    nxt, reason, _ = after_event(p, Regime.SLIP_POS, 0.0, y_in)
    assert reason is EndReason.STICK and nxt is Regime.ROLL
    assert abs(float(rolling_force(p, 0.0, y_in[0], y_in[1]))) > lim * (1 - TIE_BAND)
    # inside the band, outward in the slip's own direction: no end (the slip goes on)
    nxt, reason, y_same = after_event(p, Regime.SLIP_NEG, 0.0, y_out)
    assert reason is None and nxt is Regime.SLIP_NEG and y_same == y_out


def test_initial_slip_and_reversal_never_fire_at_start():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    lim = p.static_limit
    # slip+ with a small vc0 while P_r is strongly negative: slip+ ends quickly, |P_r| > lim
    # there, so a reversal follows and the new slip- starts at vc = 0
    x = p.L + 0.2
    y0 = (x, 0.0, 0.0, -2e-3 / p.R)                # vc0 = +2e-3
    assert abs(float(rolling_force(p, 0.0, x, 0.0))) > 1.5 * lim
    sol = solve_ode(p, 20.0, y0=y0, rtol=1e-12)
    s0, s1 = sol.segments[0], sol.segments[1]
    assert s0.regime is Regime.SLIP_POS and s0.end_reason is EndReason.REVERSAL
    vcdot = (float(rolling_force(p, 0.0, x, 0.0)) - p.kinetic_force) / (p.m * p.one_minus_gamma)
    assert s0.duration == pytest.approx(2e-3 / -vcdot, rel=1e-3)  # vc' ~ constant over 7 ms
    assert s1.regime is Regime.SLIP_NEG and s1.duration > 0.1
    t = np.linspace(s1.t_start, s1.t_end, 100)[1:-1]
    assert np.all(vc_of(p, s1(t)) < 0)
    # the same segment integrated on its own does not fire at its start either
    seg = integrate_segment(p, "slip-", s1.t_start, s1.y_start, 20.0)
    assert seg.t_end == pytest.approx(s1.t_end, rel=1e-9, abs=1e-9)  # same call, same result


def test_mu_s_equal_mu_k():
    # slips start with vc' = 0 and grow quadratically; nothing may fire at the start
    p = DiskParams.thesis(omega=0.815, mu_s=0.003)
    assert p.mu_s == p.mu_k
    sol = solve_ode(p, 40 * p.period, rtol=1e-11)
    slips = [s for s in sol.segments if s.regime.is_slip]
    assert len(slips) >= 10
    for seg in slips:
        assert seg.duration > 0.05                   # a real slip, not a zero-length artefact
        s = seg.regime.sign
        t = np.linspace(seg.t_start, seg.t_end, 60)[1:-1]
        vc = vc_of(p, seg(t))
        assert np.all(s * vc > 0)
    # quadratic start: vc(t_s + h) ~ h^2 for small h (vc' = 0 at onset)
    seg = slips[0]
    h = np.array([1e-3, 2e-3])
    vc = np.abs(vc_of(p, seg(seg.t_start + h)))
    assert vc[1] / vc[0] == pytest.approx(4.0, rel=0.02)   # next order term ~ h^3 / h^2 = h


@pytest.mark.parametrize("rel", [-1e-13, 0.0, 1e-13])
def test_mu_s_equal_mu_k_slip_start_with_rounding_slope(rel):
    # with mu_s == mu_k a slip starts at vc = 0 with vc' = (P_r - mu_k m g)/(m (1-gamma)),
    # zero up to rounding; a slightly wrong-signed vc' (rel < 0) must not end it at its start
    p = DiskParams.thesis(omega=0.815, mu_s=0.003)
    v = -0.02                                         # P_r > 0 and x_dot < 0: |P_r| growing
    x = p.L + (-p.c * v - p.kinetic_force * (1 + rel) / p.one_minus_gamma) / p.k
    assert float(rolling_force_rate(p, 0.0, x, v)) > 0
    seg = integrate_segment(p, "slip+", 0.0, (x, v, 0.0, v / p.R), 30.0)
    assert seg.duration == pytest.approx(1.08224, rel=1e-4)   # same slip for all three rel
    assert seg.end_reason is EndReason.STICK


@pytest.mark.parametrize("regime, sign, v, dvc", [
    ("roll", +1, 0.02, 0.0), ("roll", -1, -0.02, 0.0),
    ("slip+", -1, 0.0, 0.0), ("slip-", +1, 0.0, 0.0),
    ("slip+", -1, 0.02, 4e-18), ("slip-", +1, 0.02, -4e-18)])
def test_integrate_segment_never_fires_at_its_start(regime, sign, v, dvc):
    # start states sitting on (or past) the exit threshold: |P_r| = lim (1 + 1e-7) moving
    # inward for rolling; vc = 0, or s*vc = 4e-18 (~1 ulp of x_dot: zero by
    # model.switching.vc_is_zero, VC_ZERO_ULPS = 4), with vc' of the wrong
    # sign for a slip.  The documented arming rule: an exit function not strictly before
    # its threshold at the start is armed only once it has been strictly before it, so the
    # segment cannot end at t_start.
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    rel = 1e-7 if regime == "roll" else 1.0
    y0 = _boundary_state(p, 0.0, v, sign, rel)
    y0 = (y0[0], y0[1], y0[2], (y0[1] - dvc) / p.R)
    assert abs(vc_of(p, y0) - dvc) < 1e-17
    seg = integrate_segment(p, regime, 0.0, y0, 5.0)
    assert seg.t_end > 0.5                                 # far from the start point
    if regime == "roll":
        assert float(rolling_force_rate(p, 0.0, y0[0], y0[1])) * sign < 0   # inward
        t = np.linspace(0.01, seg.t_end, 100)[:-1]          # (it may end at the other side)
        assert np.all(np.abs(pr_of(p, t, seg(t))) < p.static_limit)          # then inside


def test_max_segments_guard():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    with pytest.raises(SegmentLimitError, match=r"max_segments=3 segments: stopped at t=.* in "
                                                r"regime .* with state"):
        solve_ode(p, 50 * p.period, max_segments=3, rtol=1e-9)


def test_solver_failure_is_reported(monkeypatch):
    from scipy.integrate import solve_ivp as real

    def failing(*args, **kwargs):
        res = real(*args, **kwargs)
        res.status = -1
        res.message = "Required step size is less than spacing between numbers."
        return res

    monkeypatch.setattr(ode_segment, "solve_ivp", failing)
    with pytest.raises(IntegrationError, match=r"roll segment that started at t=.* near t=.*step size"):
        solve_ode(P_VALID, 5.0)

    def nan_state(*args, **kwargs):
        res = real(*args, **kwargs)
        res.y[1, -1] = np.nan
        return res

    monkeypatch.setattr(ode_segment, "solve_ivp", nan_state)
    with pytest.raises(FloatingPointError, match=r"non-finite state .* at t=.* in a roll segment"):
        solve_ode(P_VALID, 5.0)


# ============================================================================ grazing
@pytest.fixture(scope="module")
def grazing_case():
    """mu_s tuned so that the transient beat's largest |P_r| exceeds mu_s m g by 1e-6."""
    from scipy.optimize import brentq

    p0 = DiskParams.thesis(omega=0.83, mu_s=10.0)
    t_w = 300.0                                    # contains the first beat maximum (~221 s)
    seg = solve_ode(p0, t_w, rtol=1e-13).segments[0]
    t = np.linspace(0, t_w, 100001)
    pr = np.abs(pr_of(p0, t, seg(t)))
    i = int(np.argmax(pr))

    def dpr(tt):
        y = seg(tt)
        return float(rolling_force_rate(p0, tt, y[0], y[1]))

    t_peak = brentq(dpr, t[i - 1], t[i + 1], xtol=1e-14)
    y = seg(t_peak)
    p_max = abs(float(rolling_force(p0, t_peak, y[0], y[1])))
    p = p0.replace(mu_s=p_max / (p0.m * p0.g) / (1 + 1e-6))
    return p, t_w, t_peak


def test_grazing_onset_found_only_with_detection(grazing_case):
    p, t_w, t_peak = grazing_case
    T = p.period
    for max_step in (None, T / 4):
        found = solve_ode(p, t_w, rtol=1e-12, max_step=max_step)
        first = found.segments[0]
        assert first.end_reason is EndReason.SLIP_ONSET
        assert first.dense.hidden_crossing and found.stats["n_hidden_crossings"] >= 1
        # onset where |P_r| first reaches the threshold: t_peak - sqrt(2e-6 / (P''/P))
        assert t_peak - 5e-3 < first.t_end < t_peak                      # ~1.7 ms before the peak
        y = first.y_end
        assert abs(float(rolling_force(p, first.t_end, y[0], y[1]))) == pytest.approx(
            p.static_limit, rel=1e-11)                                   # brentq on P_r
        assert found.segments[1].regime.is_slip
        naive = solve_ode(p, t_w, rtol=1e-12, max_step=max_step, detect_grazing=False)
        assert naive.n_segments == 1 and naive.regimes == (Regime.ROLL,)   # onset missed
        t = np.linspace(0, t_w, 200001)
        assert np.max(np.abs(pr_of(p, t, naive(t)))) > p.static_limit   # ... and it was there


def test_grazing_via_integrate_segment(grazing_case):
    p, t_w, t_peak = grazing_case
    y0 = (p.L, 0.0, 0.0, 0.0)
    seg = integrate_segment(p, Regime.ROLL, 0.0, y0, t_w, max_step=p.period / 4)
    assert seg.end_reason is EndReason.SLIP_ONSET and seg.dense.hidden_crossing
    assert seg.dense.next_regime.is_slip
    naive = integrate_segment(p, Regime.ROLL, 0.0, y0, t_w, max_step=p.period / 4,
                              detect_grazing=False)
    assert naive.end_reason is EndReason.T_END and naive.t_end == t_w


def test_hidden_crossings_matter_on_the_thesis_case():
    # at rtol 1e-10 the steps (~T/25) straddle the ~0.36 s onset overshoots of the settled
    # motion: the scan recovers them and agrees with rtol 1e-12; the naive loop diverges
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    t_end = 60 * p.period
    ref = solve_ode(p, t_end, rtol=1e-12)
    scan = solve_ode(p, t_end, rtol=1e-10)
    naive = solve_ode(p, t_end, rtol=1e-10, detect_grazing=False)
    assert scan.stats["n_hidden_crossings"] > 5
    assert scan.regimes == ref.regimes
    assert np.max(np.abs(scan.switch_times - ref.switch_times)) < 1e-6   # rtol 1e-10, 60 periods
    assert naive.regimes != ref.regimes


# ============================================================================ thesis case
def _rk4_event_loop(p, t_end, h):
    """Crude independent reference: fixed-step RK4, switches detected at step ends."""
    m, R, k, c, L, F, om, I = p.m, p.R, p.k, p.c, p.L, p.F, p.omega, p.I
    omg, lim, fk, me = p.one_minus_gamma, p.static_limit, p.kinetic_force, p.m_eff

    def f(t, y, s):
        Q = F * math.sin(om * t) - c * y[1] - k * (y[0] - L)
        if s == 0:
            a = Q / me
            return (y[1], a, y[3], a / R)
        return (y[1], (Q - s * fk) / m, y[3], s * fk * R / I)

    t, y, s, log = 0.0, (L, 0.0, 0.0, 0.0), 0, []
    for _ in range(int(t_end / h)):
        k1 = f(t, y, s)
        k2 = f(t + h / 2, tuple(a + h / 2 * b for a, b in zip(y, k1)), s)
        k3 = f(t + h / 2, tuple(a + h / 2 * b for a, b in zip(y, k2)), s)
        k4 = f(t + h, tuple(a + h * b for a, b in zip(y, k3)), s)
        y = tuple(a + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
                  for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4))
        t += h
        Pr = omg * (F * math.sin(om * t) - c * y[1] - k * (y[0] - L))
        if s == 0 and abs(Pr) >= lim:
            s = 1 if Pr > 0 else -1
            log.append((t, s))
        elif s != 0 and s * (y[1] - R * y[3]) <= 0:
            s = 0 if abs(Pr) <= lim else -s
            if s == 0:
                y = (y[0], y[1], y[2], y[1] / R)
            log.append((t, s))
    return log


def test_thesis_case_periodic_roll_slip(thesis_run):
    p, sol = thesis_run
    T = p.period
    segs = sol.segments
    starts = np.array([s.t_start for s in segs])
    slips = [s for s in segs if s.regime.is_slip]
    assert len(slips) > 30
    # after settling (last 30 periods): one roll + one slip per forcing period, periodic
    late = [s for s in slips if s.t_start > 20 * T]
    assert len(late) == pytest.approx(30, abs=1)                      # one slip per period
    dev = np.abs(np.diff([s.t_start for s in late]) - T)
    assert np.all(np.diff(dev) < 0)               # slip-to-slip interval converges monotonically
    assert dev[-1] < 5e-4 * T                     # ... to T: a period-T orbit (1400-T runs: 1e-12)
    # all settled slips in one direction from this start (rest at x = L, t0 = 0) ...
    assert {s.regime for s in late} == {Regime.SLIP_NEG}
    assert starts[0] == 0.0


def test_thesis_case_mirror_symmetry(thesis_run):
    # the model is invariant under (x - L, theta, t) -> (-(x - L), -theta, t + T/2): starting
    # at rest half a period later must give the mirrored motion, slips in the other direction
    p, sol = thesis_run
    T = p.period
    mir = solve_ode(p, 50 * T + T / 2, t0=T / 2, rtol=1e-11)
    assert [s.regime.sign for s in mir.segments] == [-s.regime.sign for s in sol.segments]
    assert np.max(np.abs(mir.switch_times - T / 2 - sol.switch_times)) < 1e-7  # rtol 1e-11
    t = np.linspace(1.0, 50 * T - 1.0, 2001)
    a, b = sol(t), mir(t + T / 2)
    assert np.max(np.abs((a[0] - p.L) + (b[0] - p.L))) < 1e-8        # rtol 1e-11, 50 periods
    assert np.max(np.abs(a[2] + b[2])) < 1e-6                         # theta keeps slip errors


def test_thesis_case_matches_crude_rk4_event_loop(thesis_run):
    # an independent fixed-step RK4 (h = T/1000) with step-end switching: same sequence of
    # regimes and switching times to within a few steps over the first 25 periods
    p, sol = thesis_run
    T = p.period
    h = T / 1000
    log = _rk4_event_loop(p, 25 * T, h)
    ours = [(s.t_start, s.regime.sign) for s in sol.segments[1:] if s.t_start < 25 * T - 2 * h]
    assert len(log) == len(ours) > 10
    for (t_r, s_r), (t_o, s_o) in zip(log, ours):
        assert s_r == s_o
        assert abs(t_r - t_o) < 3 * h           # step-end detection delays by < 1 step (+ drift)


# ============================================================================ guards
def test_chatter_guard_raises_with_time_and_regime(monkeypatch):
    # fault injection: every segment has zero length, alternating roll and slip+
    from rollslip_analytic.check import numeric as numeric_mod
    from rollslip_analytic.check.ode_segment import OdeSegmentDense
    from rollslip_analytic.solution import Segment

    def zero_length(params, regime, t, y, *args, **kwargs):
        nxt = Regime.SLIP_POS if regime is Regime.ROLL else Regime.ROLL
        reason = EndReason.SLIP_ONSET if regime is Regime.ROLL else EndReason.STICK
        dense = OdeSegmentDense(None, t, t, nfev=0, njev=0, nlu=0, n_steps=0,
                                hidden_crossing=False, next_regime=nxt, y_next=y)
        return Segment(regime, t, t, y, y, reason, dense)

    monkeypatch.setattr(numeric_mod, "integrate_regime", zero_length)
    with pytest.raises(EventSearchError,
                       match=r"^the switching rules chatter: 9 zero-length segments in a row at "
                             r"t=0\.0, last regime (roll|slip\+), state \("):
        solve_ode(P_VALID, 10.0)


def test_non_finite_dense_output_names_time_regime_and_state(monkeypatch):
    from rollslip_analytic.check import ode_events

    real = ode_events.scan_for_crossing

    def poisoned(sol, *args, **kwargs):
        class Bad:
            ts = sol.ts

            def __call__(self, t):
                y = np.array(sol(t), dtype=float)
                y[1, ...] = np.nan
                return y
        return real(Bad(), *args, **kwargs)

    monkeypatch.setattr(ode_segment, "scan_for_crossing", poisoned)
    with pytest.raises(FloatingPointError,
                       match=r"^non-finite state \(.*nan.*\) at t=.* in a roll segment that "
                             r"started at t=0\.0 from \("):
        solve_ode(P_VALID, 5.0)


def test_frictionless_rest_rolls_to_the_horizon_without_exit_events():
    # mu_s = 0, F = 0, at rest at x = L: P_r = 0 identically; before the rulebook's
    # frictionless rule solve_ode made 10122 tiny rolling segments in 0.01 s
    p = DiskParams.thesis(mu_s=0.0, mu_k=0.0, F=0.0)
    seg = integrate_segment(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0), 500.0)
    assert seg.end_reason is EndReason.T_END and seg.t_end == 500.0
    assert seg.y_end == (p.L, 0.0, 0.0, 0.0)
    sol = solve_ode(p, 500.0)
    assert sol.regimes == (Regime.ROLL,) and sol.segments[0].y_end == (p.L, 0.0, 0.0, 0.0)
    # away from it the same call slips at once: released at rest beyond L, slip-
    assert solve_ode(p, 5.0, y0=(1.1 * p.L, 0.0, 0.0, 0.0)).segments[0].regime is Regime.SLIP_NEG
