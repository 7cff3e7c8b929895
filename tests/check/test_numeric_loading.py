"""The numerical check ``solve_ode`` under the general loading: shear harmonics, a
preload and a varying normal load ``N(t)`` (the slip's friction ``s mu_k N(t)`` and
the rolling exit on the moving limit ``mu_s N(t)``).

References are written inline: the equations of motion of ``docs/model.md``
(section 3) with the loading of section 1, integrated by ``scipy.integrate.solve_ivp``
at ``rtol = 1e-13`` with none of the package's force functions; and the two exact
identities of a constant normal load and of a preload.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from rollslip_analytic.check.numeric import default_atol, integrate_segment, solve_ode
from rollslip_analytic.check.ode_events import scan_dt_cap, SUBSTEPS_PER_PERIOD
from rollslip_analytic.model import forces
from rollslip_analytic.model.params import DiskParams
from rollslip_analytic.model.regimes import Regime
from rollslip_analytic.solution import EndReason

HARM = ((2, 0.05, 0.3), (3, 0.03, -1.0))
NORMAL = ((1, 3.0, 0.0), (2, 4.0, 0.7))
#: strong forcing (50x the thesis's) so that slips come within a few periods
GAIT = DiskParams.thesis(omega=0.815, mu_s=0.01, F=0.15, F_mean=0.01, harmonics=HARM,
                         N_mean=9.0, normal_harmonics=NORMAL)


# ------------------------------------------------------------------ the inline reference
def _shear(p, t):
    """F(t) and F'(t), written here from docs/model.md section 1."""
    w = p.omega
    f = p.F_mean + p.F * math.sin(w * t)
    fd = p.F * w * math.cos(w * t)
    for j, a, ph in p.harmonics:
        f += a * math.sin(j * w * t + ph)
        fd += a * j * w * math.cos(j * w * t + ph)
    return f, fd


def _normal(p, t):
    """N(t) and N'(t)."""
    n = p.m * p.g if p.N_mean is None else p.N_mean
    nd = 0.0
    for j, b, ps in p.normal_harmonics:
        n += b * math.sin(j * p.omega * t + ps)
        nd += b * j * p.omega * math.cos(j * p.omega * t + ps)
    return n, nd


def _reference(p, regime, t0, y0, t1):
    """One regime integrated by solve_ivp (DOP853, rtol 1e-13) with its own right-hand side."""
    I, R, m = p.I, p.R, p.m
    m_eff = m + I / R ** 2

    def rhs(t, y):
        x, v, _, w = y
        q = _shear(p, t)[0] - p.c * v - p.k * (x - p.L)
        if regime is Regime.ROLL:
            return [v, q / m_eff, w, q / m_eff / R]
        fr = regime.sign * p.mu_k * _normal(p, t)[0]
        return [v, (q - fr) / m, w, fr * R / I]

    return solve_ivp(rhs, (t0, t1), y0, method="DOP853", rtol=1e-13, atol=1e-16,
                     dense_output=True).sol


def test_the_guard_is_gone_a_varying_load_runs():
    sol = solve_ode(GAIT, 12 * GAIT.period)
    assert sol.n_segments > 5
    assert {s.regime for s in sol.segments} == {Regime.ROLL, Regime.SLIP_POS, Regime.SLIP_NEG}


def test_a_slip_under_a_varying_load_matches_an_inline_integration():
    p = GAIT
    T = p.period
    y0 = (p.L + 0.02, 0.3, 0.1, -0.4)          # slipping forward, vc = 0.5 m/s
    seg = integrate_segment(p, Regime.SLIP_POS, 0.2, y0, 0.2 + 5 * T, atol=1e-16)
    assert seg.end_reason in (EndReason.STICK, EndReason.REVERSAL)
    ref = _reference(p, Regime.SLIP_POS, 0.2, y0, seg.t_end + 1.0)
    t_ref = brentq(lambda t: ref(t)[1] - p.R * ref(t)[3], seg.t_start + 1e-6, seg.t_end + 0.5,
                   xtol=1e-15)
    # both integrate to rtol ~1e-13: the event time of a transversal crossing
    # (|vc'| ~ 1 m/s^2) agrees to ~1e-11 s
    assert seg.t_end == pytest.approx(t_ref, abs=1e-10)
    tt = np.linspace(seg.t_start, seg.t_end, 9)
    # states to 1e-10 of their size (x ~ 1 m, velocities ~ 0.5 m/s): a few hundred rtol
    assert np.max(np.abs(seg.dense(tt) - ref(tt))) <= 1e-10


def test_a_roll_ends_on_the_moving_limit_of_an_inline_integration():
    p = GAIT
    y0 = (p.L, 0.0, 0.0, 0.0)
    seg = integrate_segment(p, Regime.ROLL, 0.0, y0, 20 * p.period, atol=1e-16)
    assert seg.end_reason is EndReason.SLIP_ONSET
    ref = _reference(p, Regime.ROLL, 0.0, y0, seg.t_end + 1.0)
    omg = p.I / (p.I + p.m * p.R ** 2)

    def gap(t):
        x, v = ref(t)[:2]
        pr = omg * (_shear(p, t)[0] - p.c * v - p.k * (x - p.L))
        return abs(pr) - p.mu_s * _normal(p, t)[0]

    # the reference gap changes sign across the located onset: within 1e-9 s of it
    assert gap(seg.t_end - 1e-9) < 0.0 < gap(seg.t_end + 1e-9)
    x, v = seg.y_end[:2]
    pr = forces.rolling_force(p, seg.t_end, x, v)
    # the gap closed on the moving limit, not on the mean one (mu_s N_mean)
    lim = p.mu_s * forces.normal_load(p, seg.t_end)[0]
    assert abs(abs(pr) - lim) <= 1e-10 * lim
    assert abs(lim - p.static_limit) > 1e-3 * p.static_limit


def test_slip_onset_while_the_rolling_force_falls():
    """A rest at a turning point (|P_r| at its peak, falling after) with the limit
    falling faster: the slip starts while |P_r| falls, as the moving rule says."""
    p0 = DiskParams.thesis(omega=0.815, mu_s=0.01, F=0.0, c=0.0, N_mean=9.81,
                           normal_harmonics=((1, 3.0, 0.0),))
    t0 = 0.0                                   # N(t) = 9.81 + 3 sin(omega t): rising at t0
    t0 = math.pi / p0.omega                    # ... falling at its fastest here
    pr_target = 0.98 * p0.mu_s * forces.normal_load(p0, t0)[0]
    x0 = p0.L - pr_target / (p0.one_minus_gamma * p0.k)
    sol = solve_ode(p0, t0 + 2.0, (x0, 0.0, 0.0, 0.0), t0)
    first = sol.segments[0]
    assert first.regime is Regime.ROLL and first.end_reason is EndReason.SLIP_ONSET
    x, v = first.y_end[:2]
    pr, dpr = forces.rolling_force_and_rate(p0, first.t_end, x, v)
    n, nd, _ = forces.normal_load(p0, first.t_end)
    assert pr > 0.0 and dpr < 0.0              # |P_r| falling at the onset ...
    assert dpr - p0.mu_s * nd > 0.0            # ... the gap opening
    assert abs(pr - p0.mu_s * n) <= 1e-11 * pr     # brentq on the gap, rtol-level state
    assert sol.segments[1].regime is Regime.SLIP_POS


def test_a_thin_dip_of_the_limit_is_found_by_the_scan_on_the_gap():
    """The limit's 8th harmonic dips below a slowly falling |P_r| for ~3e-4 s: the
    integrator's steps (set by the rolling dynamics, which do not see N(t)) straddle
    it; the grazing scan, on the gap itself, finds it."""
    w = 0.815
    base = DiskParams.thesis(omega=w, mu_s=0.01, F=0.0, c=0.0)
    x0 = base.L - 0.02 / (base.one_minus_gamma * base.k)     # P_r = 0.02 N at rest
    B = 0.5
    quarter = 2 * math.pi / (8 * w) / 4
    t_min = 2 * math.pi / (8 * w)              # N(t) = N_mean - B cos(8 w t): a minimum
    t0 = t_min - quarter                       # start at rest (|P_r| at its peak), N = N_mean
    ref = _reference(base, Regime.ROLL, t0, (x0, 0.0, 0.0, 0.0), t0 + 2.0)
    omg, k8 = base.one_minus_gamma, 8 * w

    def gap_rate(t):       # d/dt (P_r(t) + mu_s B cos(8 w t)): N_mean drops out
        return -omg * base.k * ref(t)[1] - base.mu_s * B * k8 * math.sin(k8 * t)

    t_star = brentq(gap_rate, t_min - 0.5 * quarter, t_min + 0.5 * quarter, xtol=1e-15)
    x = ref(t_star)[0]
    pr_star = omg * (-base.k * (x - base.L))
    # the gap's largest value 1e-7 relative above 0: an overshoot of ~2e-9 N lasting
    # ~2 sqrt(2e-9 / 0.2) ~ 3e-4 s
    n_mean = (pr_star + base.mu_s * B * math.cos(k8 * t_star)) / base.mu_s / (1 + 1e-7)
    p = base.replace(N_mean=n_mean, normal_harmonics=((8, B, -math.pi / 2),))
    y_start = (x0, 0.0, 0.0, 0.0)
    assert p.mu_s * forces.normal_load(p, t0)[0] > forces.rolling_force(p, t0, x0, 0.0)
    found = integrate_segment(p, Regime.ROLL, t0, y_start, t0 + 2.0, max_step=1.0)
    assert found.end_reason is EndReason.SLIP_ONSET and found.dense.hidden_crossing
    # the onset is the overshoot's start, ~1.5e-4 s before the gap's maximum
    assert t_star - 1e-3 < found.t_end < t_star
    naive = integrate_segment(p, Regime.ROLL, t0, y_start, t0 + 2.0, max_step=1.0,
                              detect_grazing=False)
    assert naive.end_reason is EndReason.T_END     # the step ends never see the dip


def test_constant_normal_load_equals_the_model_with_g_replaced():
    base = DiskParams.thesis(omega=0.815, mu_s=0.004)
    T = base.period
    a = solve_ode(base.replace(N_mean=9.0), 60 * T)
    b = solve_ode(base.replace(g=9.0), 60 * T, atol=a.stats["atol"])
    assert [s.regime for s in a.segments] == [s.regime for s in b.segments]
    assert a.n_segments > 20
    ta = np.array([s.t_end for s in a.segments])
    tb = np.array([s.t_end for s in b.segments])
    # mu_s N_mean against mu_s (m (N_mean/m)): an ulp of the limit apart, and both
    # integrations at rtol 1e-12 over a stable periodic roll-slip: switch times at t ~ 460 s
    # agree to ~1e-9 s (the integration's error, not the ulp, sets this)
    assert np.max(np.abs(ta - tb)) <= 1e-8


def test_a_preload_equals_the_model_with_the_spring_length_shifted():
    base = DiskParams.thesis(omega=0.815, mu_s=0.004)
    T = base.period
    f0 = 0.0004
    shift = f0 / base.k
    y0 = (base.L + shift, 0.0, 0.0, 0.0)
    a = solve_ode(base.replace(F_mean=f0), 60 * T, y0=y0)
    b = solve_ode(base.replace(L=base.L + shift), 60 * T, y0=y0, atol=a.stats["atol"])
    assert [s.regime for s in a.segments] == [s.regime for s in b.segments]
    ta = np.array([s.t_end for s in a.segments])
    tb = np.array([s.t_end for s in b.segments])
    # F_mean - k (x - L) against -k (x - L'): one rounding of the spring force per
    # evaluation, the same right-hand side otherwise; the integrator's steps then differ
    # by rounding, so the two agree to the integration accuracy (rtol 1e-12)
    assert np.max(np.abs(ta - tb)) <= 1e-8
    assert np.max(np.abs(np.asarray(a(a.t_end)) - np.asarray(b(b.t_end)))) <= 1e-9


def test_scales_account_for_all_the_loading():
    base = DiskParams.thesis(omega=0.815, mu_s=0.004)
    y0 = (base.L, 0.0, 0.0, 0.0)
    big = base.replace(F=0.0, harmonics=((1, 0.003, 0.0), (5, 0.2, 0.0)), F_mean=-0.1,
                       N_mean=20.0, normal_harmonics=((2, 15.0, 0.0),))
    # Y = max((|F| + |F_mean| + sum|A_j|)/k, mu_k (N_mean + sum|B_j|)/k, ...)
    Y = max(0.303 / big.k, big.mu_k * 35.0 / big.k)
    assert default_atol(big, y0, 1e-12)[0] == pytest.approx(1e-12 * Y, rel=1e-12)
    # the grazing grid follows the highest harmonic (5 omega > sqrt(k/m) here)
    assert scan_dt_cap(big) == pytest.approx(2 * math.pi / (5 * big.omega) / SUBSTEPS_PER_PERIOD)
    # the single-harmonic model: unchanged, bit for bit
    assert scan_dt_cap(base) == 2.0 * math.pi / max(base.omega, base.w_n) / SUBSTEPS_PER_PERIOD
    w = max(base.omega, base.w_roll)
    Y0 = max(abs(base.F) / base.k, base.kinetic_force / base.k, 1e-9 * base.L)
    assert np.array_equal(default_atol(base, y0, 1e-12),
                          1e-12 * np.array([Y0, w * Y0, Y0 / base.R, w * Y0 / base.R]))


@pytest.mark.parametrize("params", [GAIT, DiskParams.thesis(omega=0.815, mu_s=0.01, F=0.15,
                                                             F_mean=0.02)],
                         ids=["gait", "preload"])
def test_the_plain_loop_takes_the_loading_too(params):
    """The benchmark's plain solve_ivp loop: the preload once (it is in Q, not again in
    the slip's constant) and the friction mu_k N(t), the limit mu_s N(t)."""
    from rollslip_analytic.check.plain_ivp import plain_solve_ivp
    ref = solve_ode(params, 4 * params.period, rtol=1e-12)
    run = plain_solve_ivp(params, 4 * params.period, "DOP853", 1e-12)
    n = min(8, ref.n_segments - 1)
    assert [s.regime for s in ref.segments[:n + 1]] == run.regimes[:n + 1]
    # no grazing in these transversal switches: the two loops agree to the
    # integration accuracy (rtol 1e-12 over a few periods: ~1e-10 s)
    assert np.max(np.abs(np.array([s.t_end for s in ref.segments[:n]])
                         - run.switch_times[:n])) <= 1e-8


def test_a_normal_load_at_the_forcing_frequency_ratchets_the_angle():
    """N(t) at omega: the slips of one direction happen under a heavier load than the
    other's, so theta drifts, and flipping the load's phase reverses the drift."""
    base = DiskParams.thesis(omega=0.815, mu_s=0.01, F=0.15)
    T = base.period
    drift = {}
    for psi in (-math.pi / 2, math.pi / 2):
        p = base.replace(normal_harmonics=((1, 6.0, psi),))
        sol = solve_ode(p, 30 * T)
        drift[psi] = sol(sol.t_end)[2]
    plain = solve_ode(base, 30 * T)
    d0 = plain(plain.t_end)[2]
    # measured: -52.3 and +58.4 rad against -9.5 rad under the constant load (the
    # transient's own drift); the ratchet is several times that, in opposite senses
    assert drift[-math.pi / 2] < 4 * d0 < 0.0 < drift[math.pi / 2]
    assert drift[math.pi / 2] - d0 > 4 * abs(d0)
