"""Lyapunov exponents from the exact tangent dynamics, cross-checked against the map's
multipliers on periodic orbits, the rolling decay rate, the switch determinants and a
two-trajectory estimate."""

import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.dynamics import LyapunovResult, lyapunov_exponents
from rollslip_analytic.model.forces import rolling_force

from dyn_cases import (CHAOS, PURE_SLIP, ROLLING, ROLLSLIP, attractor_state, section_point,
                       two_trajectory_exponent)


def test_periodic_roll_slip_orbit_exponents_are_log_multipliers():
    """0.815/0.004: the exponents are log|mu|/T of the map's multipliers (the 2-D map
    at the rolling section) and -inf (the stick).  The tangent basis is aligned during
    the transient, so after 1000 + 2000 periods the agreement is at the level of the
    orbit's convergence (|mu| <= 0.903 per period): 1e-8 s^-1 allowed, measured 1e-11."""
    pm, z, n = section_point(ROLLSLIP, 1000, 0.0)
    mu = np.linalg.eigvals(pm.jacobian(z, n).J)
    expected = np.sort(np.log(np.abs(mu)) / pm.period)[::-1]
    res = lyapunov_exponents(ROLLSLIP, periods=2000, transient_periods=1000)
    assert isinstance(res, LyapunovResult)
    assert res.exponents[2] == -math.inf and res.stderr[2] == 0.0
    np.testing.assert_allclose(res.exponents[:2], expected, rtol=0, atol=1e-8)
    assert np.all(res.stderr[:2] < 1e-8)
    assert res.collapsed_periods == 2000          # a stick in every period
    assert res.running.shape == (2000, 3) and res.periods == 2000


def test_pure_rolling_exponents_are_the_rolling_decay_rate():
    """Pure rolling: both finite exponents tend to -c/(2 m_eff) (a complex pair of
    multipliers of modulus exp(-c T/(2 m_eff))), the third is -inf (the projection onto
    the rolling manifold at every section).  Their sum is log|det| per time, exactly
    -c/m_eff (1e-10 relative); each one differs from the rate by a bounded oscillation
    of log|v_n| over the run, at most log(cond) / (N T) with cond ~ 3 for the rolling
    eigenvectors in (x, v, W): 2e-5 s^-1 allowed for N = 10^4.  Without the
    projection, rounding would feed the neutral off-manifold direction."""
    p = ROLLING
    res = lyapunov_exponents(p, periods=10_000, transient_periods=10)
    rate = -p.c / (2 * p.m_eff)
    assert res.exponents[2] == -math.inf
    assert res.exponents[0] + res.exponents[1] == pytest.approx(2 * rate, rel=1e-10)
    np.testing.assert_allclose(res.exponents[:2], rate, rtol=0, atol=2e-5)


def test_without_the_rolling_projection_a_neutral_direction_takes_over(monkeypatch):
    """The pitfall the rolling-section projection removes: the rolling transition
    matrix keeps the off-manifold component (vc) with multiplier 1, so without the
    projection the largest 'exponent' of a pure roll is ~0 instead of -c/(2 m_eff)
    (measured: 1.2e-5 after 2000 periods, against the true 1e-3, approaching 0 like
    1/(N T)): 5e-5 allowed, 5 % of the true rate."""
    from rollslip_analytic.dynamics import lyapunov as ly
    monkeypatch.setattr(ly, "saltation_slip_roll", lambda params: np.eye(3))
    res = ly.lyapunov_exponents(ROLLING, periods=2000, transient_periods=10)
    assert abs(res.exponents[0]) < 5e-5


def test_result_is_frozen():
    res = lyapunov_exponents(ROLLSLIP, periods=4, transient_periods=0)
    with pytest.raises(Exception):
        res.periods = 5
    with pytest.raises(ValueError):
        res.exponents[0] = 0.0


def test_pure_slip_spectrum_matches_multipliers_and_determinants():
    """A pure-slip periodic orbit (two reversals per period): three finite exponents.
    Its multipliers are a real one and a complex pair.  The real one's exponent is
    log|mu|/T to 1e-8 s^-1 (orbit converged after 100 periods, basis aligned); the
    pair's two exponents oscillate about log|mu|/T by at most log(cond)/(N T)
    (cond < 10 for these eigenvectors: 1e-4 s^-1 allowed at N = 4000), and their sum
    is exact (1e-10 relative).  The sum of all three is -c/m plus the time average of
    log det S over the reversals (1e-10 relative: the same logs in another order)."""
    p = PURE_SLIP
    pm, z, n = section_point(p, 100, 0.0)
    res_map = pm.jacobian(z, n)
    mu = np.linalg.eigvals(res_map.J)
    real = mu[np.abs(mu.imag) == 0.0].real
    pair = mu[mu.imag != 0.0]
    assert real.size == 1 and pair.size == 2
    lam_real = math.log(abs(real[0])) / pm.period
    lam_pair = math.log(abs(pair[0])) / pm.period
    N = 4000
    res = lyapunov_exponents(p, periods=N, transient_periods=100)
    e = res.exponents
    assert np.all(np.isfinite(e)) and res.collapsed_periods == 0
    j = int(np.argmin(np.abs(e - lam_real)))
    others = np.delete(e, j)
    assert e[j] == pytest.approx(lam_real, abs=1e-8)
    assert others.sum() == pytest.approx(2 * lam_pair, rel=1e-10)
    np.testing.assert_allclose(others, lam_pair, rtol=0, atol=math.log(10) / (N * pm.period))
    tb = res_map.solution.table
    fk = p.kinetic_force
    logdet = 0.0
    for i in np.flatnonzero(tb.end_reason == 2):
        P = abs(rolling_force(p, float(tb.t_end[i]), tb.y_end[i][0], tb.y_end[i][1]))
        logdet += math.log((P - fk) / (P + fk))
    assert e.sum() == pytest.approx(-p.c / p.m + logdet / pm.period, rel=1e-10)


def test_chaotic_case_largest_exponent_agrees_with_two_trajectories():
    """0.815/0.01: the largest exponent from the tangent dynamics and from a reference
    and a perturbed run (separation 1e-9, renormalised every period) agree within
    three combined standard errors (batch means).  The two estimates follow different
    realisations of the chaotic trajectory (a chain of one-period runs and one long
    run part after ~100 periods by rounding), so they agree statistically, not bit by
    bit.  The exponent is positive by many standard errors."""
    p = CHAOS
    y = attractor_state(p, 500, 0.0)
    N, skip = 2000, 50
    res = lyapunov_exponents(p, periods=N, transient_periods=skip, y0=y)
    _, logs = two_trajectory_exponent(p, y, 0.0, N + skip, d0=1e-9)
    logs = logs[skip:]
    lam2 = logs.sum() / (N * p.period)
    batch = logs.reshape(20, -1).sum(axis=1) / (N / 20 * p.period)
    se2 = batch.std(ddof=1) / math.sqrt(20)
    assert res.exponents[0] > 5 * res.stderr[0] > 0.0
    assert abs(res.exponents[0] - lam2) < 3 * math.hypot(res.stderr[0], se2)
    assert res.exponents[2] == -math.inf


def test_running_estimate_ends_at_the_exponents():
    res = lyapunov_exponents(CHAOS, periods=200, transient_periods=20, batches=10)
    assert res.batches == 10
    last = res.running[-1]
    np.testing.assert_array_equal(np.sort(last)[::-1], res.exponents)
    assert res.t_end == pytest.approx(220 * CHAOS.period, rel=1e-15)
    assert res.largest == res.exponents[0]
    assert res.sum_finite == pytest.approx(res.exponents[:2].sum(), rel=1e-15)


@pytest.mark.parametrize("kw,name", [({"periods": 1}, "periods"), ({"periods": 2.0}, "periods"),
                                     ({"transient_periods": -1}, "transient_periods"),
                                     ({"batches": 1}, "batches"), ({"batches": 30, "periods": 20},
                                                                   "batches"),
                                     ({"phase": 1.0}, "phase"), ({"y0": (1.0, 0.0)}, "y0")])
def test_bad_arguments_are_refused_by_name(kw, name):
    with pytest.raises(ValueError, match=name):
        lyapunov_exponents(ROLLSLIP, **kw)


def test_omega_zero_is_refused():
    with pytest.raises(ValueError, match="omega"):
        lyapunov_exponents(ROLLSLIP.replace(omega=0.0))


def test_stderr_shrinks_with_the_run_length():
    """0.815/0.01 from rest: the batch-means standard error of the largest exponent
    falls like 1/sqrt(periods) (measured 4.8e-4 at 2000 periods, 2.2e-4 at 8000); a
    factor below 0.75 is asked for a fourfold run (0.5 expected), and the two
    estimates agree within their combined uncertainty (the first run is the start of
    the second)."""
    short = lyapunov_exponents(CHAOS, periods=2000, transient_periods=500)
    long = lyapunov_exponents(CHAOS, periods=8000, transient_periods=500)
    assert long.stderr[0] < 0.75 * short.stderr[0]
    assert abs(long.exponents[0] - short.exponents[0]) < 3 * math.hypot(short.stderr[0],
                                                                        long.stderr[0])
    np.testing.assert_array_equal(long.running[:2000], short.running)


def test_phase_moves_the_sections_not_the_spectrum():
    """The periodic orbit's exponents do not depend on where the section is (1e-8 s^-1,
    as above)."""
    a = lyapunov_exponents(ROLLSLIP, periods=500, transient_periods=1000)
    b = lyapunov_exponents(ROLLSLIP, periods=500, transient_periods=1000, phase=0.5)
    np.testing.assert_allclose(b.exponents[:2], a.exponents[:2], rtol=0, atol=1e-8)
    assert b.t_end == pytest.approx(1500.5 * ROLLSLIP.period, rel=1e-15)


def test_renormalising_inside_periods_changes_nothing(monkeypatch):
    """The extra QR steps taken when the basis grows large inside a period (here forced
    after every switch by a limit of 0) leave the exponents unchanged: 1e-12 s^-1, the
    rounding of a few more 3x3 factorisations summed over the run."""
    from rollslip_analytic.dynamics import lyapunov as ly
    ref = lyapunov_exponents(CHAOS, periods=300, transient_periods=50)
    monkeypatch.setattr(ly, "_GROWTH_LIMIT", 0.0)
    got = ly.lyapunov_exponents(CHAOS, periods=300, transient_periods=50)
    np.testing.assert_allclose(got.exponents[:2], ref.exponents[:2], rtol=0, atol=1e-12)
    assert got.exponents[2] == -math.inf
