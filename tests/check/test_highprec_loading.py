"""The mpmath twin (``check/highprec.py``, ``check/hp_segment.py``) under the general
loading: shear harmonics, a preload and a varying normal load.

References: the twin's own ODE residual (mpmath differentiation of its closed form),
an inline ``solve_ivp`` integration of the equations of ``docs/model.md`` section 3
written here, and ``solve_ode`` (independent of the twin: scipy event location).
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rollslip_analytic.check.highprec import (HPSegment, confirm_segment, hp_event_time,
                                              hp_forcing_terms)
from rollslip_analytic.check.numeric import integrate_segment, solve_ode
from rollslip_analytic.model.params import DiskParams
from rollslip_analytic.model.regimes import Regime

HARM = ((2, 0.05, 0.3), (3, 0.03, -1.0))
NORMAL = ((1, 3.0, 0.0), (2, 4.0, 0.7))
GAIT = DiskParams.thesis(omega=0.815, mu_s=0.01, F=0.15, F_mean=0.01, harmonics=HARM,
                         N_mean=9.0, normal_harmonics=NORMAL)
STARTS = {Regime.ROLL: (GAIT.L, 0.0, 0.0, 0.0),
          Regime.SLIP_POS: (GAIT.L + 0.02, 0.3, 0.1, -0.4),
          Regime.SLIP_NEG: (GAIT.L - 0.01, -0.2, 0.0, 0.3)}


def _inline(p, regime, t0, y0, t1):
    """The regime's equations written here, by solve_ivp at rtol 1e-13."""
    def shear(t):
        return p.F_mean + p.F * math.sin(p.omega * t) + sum(
            a * math.sin(j * p.omega * t + ph) for j, a, ph in p.harmonics)

    def normal(t):
        return p.N_mean + sum(b * math.sin(j * p.omega * t + ps) for j, b, ps in
                              p.normal_harmonics)

    m_eff = p.m + p.I / p.R ** 2

    def rhs(t, y):
        q = shear(t) - p.c * y[1] - p.k * (y[0] - p.L)
        if regime is Regime.ROLL:
            return [y[1], q / m_eff, y[3], q / m_eff / p.R]
        fr = regime.sign * p.mu_k * normal(t)
        return [y[1], (q - fr) / p.m, y[3], fr * p.R / p.I]

    return solve_ivp(rhs, (t0, t1), y0, method="DOP853", rtol=1e-13, atol=1e-16,
                     dense_output=True).sol


@pytest.mark.parametrize("regime", list(STARTS))
def test_twin_matches_an_inline_integration(regime):
    y0 = STARTS[regime]
    hp = HPSegment(GAIT, regime, 0.3, y0)
    ref = _inline(GAIT, regime, 0.3, y0, 6.0)
    for t in np.linspace(0.3, 6.0, 7):
        got = np.array([float(v) for v in hp.state(t)])
        # the inline integration is good to ~1e-12 of the state (rtol 1e-13, 6 s)
        assert np.max(np.abs(got - ref(t))) <= 1e-11


@pytest.mark.parametrize("regime", list(STARTS))
def test_twin_residual_and_angle_under_the_loading(regime):
    hp = HPSegment(GAIT, regime, 0.3, STARTS[regime])
    for t in (0.9, 2.7, 5.1):
        r, scale = hp.residual(t)
        # numerical differentiation at 50 digits: ~1e-40 of the terms
        assert abs(r) <= mpmath.mpf(10) ** -35 * scale
    if regime is not Regime.ROLL:
        # theta'' = s mu_k N(t) R / I and theta' = d theta/dt, by central differences of
        # the twin (step 1e-15 s at ~50 digits: truncation ~1e-30, rounding ~1e-35)
        with mpmath.workdps(hp.work_dps):
            t = mpmath.mpf(2.7)
            h = mpmath.mpf(10) ** -15
            thdd = (hp.state(t + h)[3] - hp.state(t - h)[3]) / (2 * h)
            n = GAIT.N_mean + sum(b * mpmath.sin(j * GAIT.omega * t + ps)
                                  for j, b, ps in NORMAL)
            want = regime.sign * GAIT.mu_k * n * GAIT.R / GAIT.I
            assert abs(thdd - want) <= 1e-25 * abs(want)
            thd = (hp.state(t + h)[2] - hp.state(t - h)[2]) / (2 * h)
            assert abs(thd - hp.state(t)[3]) <= 1e-25


def test_forcing_terms_of_each_regime():
    C, terms, th_mean, th_terms = hp_forcing_terms(GAIT, Regime.SLIP_NEG)
    # F, the two shear harmonics, the two friction harmonics (+ mu_k B_j / m for s = -1)
    assert len(terms) == 5 and len(th_terms) == 2
    assert float(C) == pytest.approx((0.01 + GAIT.mu_k * 9.0) / GAIT.m, rel=1e-15)
    assert float(terms[3][0]) == pytest.approx(GAIT.mu_k * 3.0 / GAIT.m, rel=1e-15)
    assert float(th_mean) == pytest.approx(-GAIT.mu_k * 9.0 * GAIT.R / GAIT.I, rel=1e-15)
    C, terms, _, th_terms = hp_forcing_terms(GAIT, Regime.ROLL)
    assert len(terms) == 3 and not th_terms
    assert float(C) == pytest.approx(0.01 / GAIT.m_eff, rel=1e-15)


def test_a_harmonic_at_exact_resonance_is_secular():
    """c = 0 and the 2nd harmonic at the rolling frequency, exactly in binary: that
    term alone takes the secular particular part; the residual stays at the working
    precision and the amplitude grows linearly."""
    m_eff = 1.5                                  # m = 1, uniform disk
    p = DiskParams(m=1.0, R=0.5, k=1.5 * 4.0, c=0.0, L=1.0, F=0.0, omega=1.0, mu_s=0.5,
                   mu_k=0.3, harmonics=((2, 0.01, 0.0),))
    assert p.k / m_eff == 4.0                     # (2 omega)^2 exactly
    hp = HPSegment(p, Regime.ROLL, 0.0, (1.0, 0.0, 0.0, 0.0))
    assert hp.resonant
    for t in (1.0, 7.0, 40.0):
        r, scale = hp.residual(t)
        assert abs(r) <= mpmath.mpf(10) ** -35 * scale
    # secular growth: the envelope at t ~ 100 s is ~ A t / (2 * 2 omega m_eff)
    amp = max(abs(float(hp.state(t)[0]) - 1.0) for t in np.linspace(99.0, 101.0, 81))
    assert amp == pytest.approx(0.01 * 100.0 / (4.0 * m_eff), rel=0.05)


def test_events_on_the_moving_limit_confirmed_in_mpmath():
    sol = solve_ode(GAIT, 8 * GAIT.period, rtol=1e-13)
    rolls = [s for s in sol.segments[:-1] if s.regime is Regime.ROLL]
    slips = [s for s in sol.segments[:-1] if s.regime.is_slip]
    assert rolls and slips
    for seg in rolls + slips:
        rep = confirm_segment(GAIT, seg)
        assert rep.event.converged
        # solve_ode at rtol 1e-13: event times to ~1e-13 relative, states to ~1e-12
        assert rep.event_time_error <= 1e-11
        assert rep.end_state_error <= 1e-10
    # the rolling exit function is the gap to mu_s N(t): zero at the mpmath onset
    seg = rolls[0]
    root = hp_event_time(GAIT, seg)
    hp = HPSegment(GAIT, Regime.ROLL, seg.t_start, seg.y_start)
    with mpmath.workdps(hp.work_dps):
        pr = hp.rolling_force(root.t)
        n = GAIT.N_mean + sum(b * mpmath.sin(j * GAIT.omega * root.t + ps)
                              for j, b, ps in NORMAL)
        assert abs(abs(pr) - GAIT.mu_s * n) <= mpmath.mpf(10) ** -30


def test_constant_load_twin_is_unchanged():
    """The single-harmonic model: one forcing term, the slip's C = -s mu_k g exactly
    as formed before the loading (not mu_k (m g) / m)."""
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    C, terms, th_mean, th_terms = hp_forcing_terms(p, Regime.SLIP_POS)
    assert len(terms) == 1 and not th_terms
    with mpmath.workdps(40):
        assert C == -mpmath.mpf(p.mu_k) * mpmath.mpf(p.g)
    seg = integrate_segment(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0), 30.0)
    hp = HPSegment(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0))
    assert abs(float(hp.state(30.0)[0]) - seg.y_end[0]) <= 1e-11


def test_constant_normal_load_twin_equals_the_twin_with_g_replaced():
    """``N_mean`` alone: the slip's mean friction -s mu_k N_mean / m in the x equation
    as in the theta equation (the twin's C took mu_k g before the loading fields)."""
    p = DiskParams.thesis(omega=0.815, mu_s=0.004, N_mean=7.0)
    q = p.replace(N_mean=None, g=7.0 / p.m)
    y0 = (p.L + 0.01, 0.2, 0.0, -0.1)
    a = HPSegment(p, Regime.SLIP_POS, 0.0, y0)
    b = HPSegment(q, Regime.SLIP_POS, 0.0, y0)
    for t in (1.0, 4.0):
        # 7.0 / m and m g are exact here (m = 1): the two agree to the working precision
        assert max(abs(u - v) for u, v in zip(a.state(t), b.state(t))) <= 1e-35
