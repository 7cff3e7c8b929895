"""The knee metrics of steady_state_metrics: sliding-rolling ratio, frictional work per
cycle, Archard wear index, peak contact force."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import trapezoid

from rollslip_analytic import DiskParams, solve, steady_state_metrics
from rollslip_analytic.model import forces

P4 = DiskParams.thesis(omega=0.815, mu_s=0.004)     # one slip- per period
ROLL = DiskParams.thesis(omega=0.815, mu_s=10.0)    # rolls for ever


@pytest.fixture(scope="module")
def stick_slip():
    sol = solve(P4, 300 * P4.period)
    return sol, steady_state_metrics(sol, periods=(200, 300))


def test_friction_work_and_wear_are_the_slip_integrals(stick_slip):
    sol, m = stick_slip
    # mean power <mu_k N |vc|> times the period: the same quadrature sums (rounding)
    assert m.frictional_work == pytest.approx(m.mean_power * P4.period, rel=1e-14)
    # a constant normal load: wear = N int |vc| = frictional work / mu_k
    assert m.wear_index == pytest.approx(m.frictional_work / P4.mu_k, rel=1e-14)
    # against a fine trapezoid of |vc| and |R theta'| on the solution: 1e6 points over
    # 100 periods, h = T/1e4; its error ~ h^2/12 int |vc''| plus the corners at the sticks,
    # measured 7.6e-6 relative at h = T/1e3, so ~1e-7 here
    t = np.linspace(200 * P4.period, 300 * P4.period, 1_000_001)
    y = sol(t)
    vc = np.abs(y[1] - P4.R * y[3])
    slid = trapezoid(vc, t) / 100
    rolled = trapezoid(np.abs(P4.R * y[3]), t) / 100
    assert m.wear_index == pytest.approx(P4.normal_load * slid, rel=1e-6)
    assert m.sliding_rolling_ratio == pytest.approx(slid / rolled, rel=1e-6)
    assert 0.0 < m.sliding_rolling_ratio < 1.0


def test_peak_contact_force_is_the_static_limit_where_it_slips(stick_slip):
    _, m = stick_slip
    # slips start where |P_r| reaches mu_s m g; the rolling force never exceeds it
    assert m.peak_contact_force == pytest.approx(P4.static_limit, rel=1e-12)


def test_pure_rolling_has_no_sliding_and_its_peak_is_the_largest_rolling_force():
    sol = solve(ROLL, 300 * ROLL.period)
    m = steady_state_metrics(sol, periods=(200, 300))
    assert m.sliding_rolling_ratio == 0.0 and m.wear_index == 0.0
    assert m.frictional_work == 0.0
    t = np.linspace(200 * ROLL.period, 300 * ROLL.period, 200_001)
    y = sol(t)
    grid = np.max(np.abs(forces.rolling_force_array(ROLL, t, y[0], y[1])))
    # a lower bound refined by Brent: at least the grid's maximum, and above it only by
    # what a grid of h = T/2000 can miss near a smooth maximum, |P''| h^2 / 8 < 1e-8 rel
    assert m.peak_contact_force >= grid * (1 - 1e-15)
    assert m.peak_contact_force == pytest.approx(grid, rel=1e-8)


def test_a_preload_moves_no_metric_of_the_motion_relative_to_the_shifted_spring():
    # F_mean is the spring length shifted by F_mean / k (test_loading.py): every knee
    # metric of the motion is the same to rounding, the displacement RMS aside
    shift = 0.0004
    a = solve(P4.replace(F_mean=shift), 120 * P4.period, y0=(P4.L + shift / P4.k, 0, 0, 0))
    b = solve(P4.replace(L=P4.L + shift / P4.k), 120 * P4.period)
    ma = steady_state_metrics(a, periods=(60, 120))
    mb = steady_state_metrics(b, periods=(60, 120))
    for name in ("sliding_rolling_ratio", "frictional_work", "wear_index",
                 "peak_contact_force", "slip_fraction"):
        # the two runs' switch times agree to 1e-11 s (test_loading.py); the metrics
        # follow to about that, relative
        assert getattr(ma, name) == pytest.approx(getattr(mb, name), rel=1e-9), name
