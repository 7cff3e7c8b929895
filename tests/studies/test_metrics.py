"""Steady-state metrics: known answers, convergence of the quadrature, the energy
balance, window arguments, and the thesis's two time-series cases.

Runtime: a few seconds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, Regime, solve
from rollslip_analytic.studies.metrics import METRIC_NAMES, SteadyStateMetrics, steady_state_metrics

from studies_helpers import SQRT2, rolling_amplitude, run


def _slip_amplitude(p):
    """Steady amplitude of m y'' + c y' + k y = F sin(omega t) (frictionless slip)."""
    return p.F / math.hypot(p.k - p.m * p.omega ** 2, p.c * p.omega)


# ====================================================================== known answers
@pytest.mark.parametrize("omega", [0.7, 0.8165, 0.83, 1.0])
def test_pure_rolling_rms_is_linear_amplitude_over_sqrt2(omega):
    # mu_s = 100 can never slip; c = 0.3 decays the transient as exp(-c t / (2 m_eff)) =
    # exp(-0.1 t), i.e. by exp(-600) or more before period 1000, so the window holds a pure
    # sinusoid and its RMS over a whole number of periods is exactly X / sqrt(2).
    p = DiskParams.thesis(omega=omega, mu_s=100.0, c=0.3)
    sol = run(p)
    assert sol.n_segments == 1 and sol.segments[0].regime is Regime.ROLL
    m = steady_state_metrics(sol)
    # 1e-12: the closed form and the window ends carry ~1e-16 relative rounding; the
    # quadrature nodes sit at absolute times ~1e4 s whose ulp (2e-12 s) shifts the samples,
    # a ~1e-14 relative effect on the mean of a smooth integrand.
    assert m.rms_displacement == pytest.approx(rolling_amplitude(p) / SQRT2, rel=1e-12)
    assert m.slip_fraction == 0.0
    assert m.slips_per_period == 0.0
    assert m.rms_slip_velocity == 0.0
    assert m.rms_power == 0.0 and m.mean_power == 0.0
    # theta = theta0 + (x - x0)/R while rolling and x is periodic: the drift is rounding,
    # |x(t1) - x(t0)| / R / (t1 - t0) with |x| ~ 1 m, i.e. ~1e-16 / 3000 s.
    assert abs(m.theta_drift) < 1e-15


@pytest.mark.parametrize("omega", [0.7, 0.9, 1.3])
def test_frictionless_slip_known_answers(omega):
    # mu_s = mu_k = 0: no friction, so theta' stays 0 and vc = x'; rolling is never possible
    # (|P_r| > 0 = mu_s m g) and every zero of x' is a reversal, two per period.  x is the
    # linear oscillator m y'' + c y' + k y = F sin, settled (c = 0.05: exp(-0.025 t), t > 4800 s).
    p = DiskParams.thesis(omega=omega, mu_s=0.0, mu_k=0.0, c=0.05)
    m = steady_state_metrics(run(p))
    X = _slip_amplitude(p)
    # 1e-11: ~2800 events located to a few ulps of t ~ 1e4 s each (~1e-12 s) and the node
    # rounding above; observed deviations are ~1e-13.
    assert m.rms_displacement == pytest.approx(X / SQRT2, rel=1e-11)
    assert m.rms_slip_velocity == pytest.approx(omega * X / SQRT2, rel=1e-11)
    assert m.slip_fraction == 1.0
    # two reversals per period; the count over 400 periods is exact, the window length in
    # periods carries the rounding of (1400 - 1000) T.
    assert m.slips_per_period == pytest.approx(2.0, rel=1e-12)
    assert m.rms_power == 0.0 and m.mean_power == 0.0
    # theta' = 0 up to the slip updates: each reversal sets theta' = x'/R at the located
    # root, where x' = x'' * (root error <= 4 eps t) ~ omega^2 X 4 eps t; the mean over the
    # window is at most that (observed 1e-14, about a twentieth of it)
    assert abs(m.theta_drift) < omega ** 2 * X * 4 * 2.2e-16 * m.t_end / p.R


def _energy_balance(sol, a, b, per_period=4000):
    """Mean contact power from the energy balance, by fine trapezoid integration of the
    input and damper powers (an independent route to mean_power):
    <P vc> = <F sin(omega t) x'> - <c x'^2> - (E(b) - E(a)) / (b - a)."""
    p = sol.params
    n = int((b - a) / p.period * per_period) + 1
    t = np.union1d(np.linspace(a, b, n), sol.breakpoints[(sol.breakpoints > a) & (sol.breakpoints < b)])
    x, xd, th, thd = sol(t)
    f = p.F * np.sin(p.omega * t) * xd - p.c * xd ** 2
    work = np.trapezoid(f, t) if hasattr(np, "trapezoid") else np.trapz(f, t)

    def energy(y):
        return 0.5 * p.m * y[1] ** 2 + 0.5 * p.I * y[3] ** 2 + 0.5 * p.k * (y[0] - p.L) ** 2

    ya, yb = sol(a), sol(b)
    return (work - (energy(yb) - energy(ya))) / (b - a), (x, xd, th, thd, t)


@pytest.mark.parametrize("omega,mu_s", [(0.815, 0.004), (0.815, 0.01), (0.82, 0.006)])
def test_mean_power_matches_energy_balance_and_sampling(omega, mu_s):
    p = DiskParams.thesis(omega=omega, mu_s=mu_s)
    sol = run(p)
    m = steady_state_metrics(sol)
    assert m.mean_power > 0 and m.slip_fraction > 0
    balance, (x, xd, th, thd, t) = _energy_balance(sol, m.t_start, m.t_end)
    # The trapezoid rule with 4000 points per period has relative error ~(2 pi/4000)^2/12
    # ~ 2e-7 of the input power (~1e-4 W here), and the mean contact power is of the same
    # order: 1e-5 relative leaves a factor ~50 of margin.
    assert m.mean_power == pytest.approx(balance, rel=1e-5)
    # RMS of x - L and of vc by the same fine sampling; vc has kinks at slip ends, the
    # grid includes every breakpoint, so the same 1e-5 holds.
    trap = np.trapezoid if hasattr(np, "trapezoid") else np.trapz
    span = m.t_end - m.t_start
    rms_x = math.sqrt(trap((x - p.L) ** 2, t) / span)
    vc = sol.contact_velocity(t)
    rms_vc = math.sqrt(trap(vc ** 2, t) / span)
    assert m.rms_displacement == pytest.approx(rms_x, rel=1e-5)
    assert m.rms_slip_velocity == pytest.approx(rms_vc, rel=1e-5)
    # P vc = mu_k m g |vc| while slipping: RMS power is exactly mu_k m g times RMS vc.
    assert m.rms_power == pytest.approx(p.kinetic_force * m.rms_slip_velocity, rel=1e-13)


@pytest.mark.parametrize("omega,mu_s", [(0.815, 0.004), (0.815, 0.01), (0.8165, 10.0)])
def test_quadrature_is_converged(omega, mu_s):
    sol = run(DiskParams.thesis(omega=omega, mu_s=mu_s))
    ref = steady_state_metrics(sol)
    for kwargs in ({"nodes": 24}, {"max_piece": 0.0625}, {"nodes": 24, "max_piece": 0.0625}):
        alt = steady_state_metrics(sol, **kwargs)
        for name in ("rms_displacement", "rms_slip_velocity", "rms_power", "mean_power"):
            a, b = getattr(ref, name), getattr(alt, name)
            # the brief's convergence criterion: doubling the nodes (or halving the pieces)
            # changes nothing beyond 1e-10 relative; observed ~1e-13, node-rounding noise.
            assert abs(a - b) <= 1e-10 * abs(a), (name, kwargs, a, b)
        # the exact (non-quadrature) metrics do not depend on the rule at all
        assert alt.slip_fraction == ref.slip_fraction
        assert alt.slips_per_period == ref.slips_per_period
        assert alt.theta_drift == ref.theta_drift


def test_periodic_roll_slip_counts_one_slip_per_period():
    # omega = 0.815, mu_s = 0.004 settles on a periodic orbit with one slip- per forcing
    # period (no slip+: the orbit is offset by the kinetic friction; the numerical ODE
    # cross-check gives the same segment counts).
    sol = run(DiskParams.thesis(omega=0.815, mu_s=0.004))
    m = steady_state_metrics(sol)
    assert m.slips_per_period == pytest.approx(1.0, rel=1e-12)   # rounding of 400 T / T
    in_window = [s for s in sol.segments if s.regime.is_slip and m.t_start <= s.t_start < m.t_end]
    dur = sum(min(s.t_end, m.t_end) - max(s.t_start, m.t_start) for s in sol.segments
              if s.regime.is_slip and s.t_end > m.t_start)
    assert len(in_window) == 400
    assert m.slip_fraction == pytest.approx(dur / (m.t_end - m.t_start), rel=1e-14)
    th0, th1 = sol(np.array([m.t_start, m.t_end]))[2]
    assert m.theta_drift == pytest.approx((th1 - th0) / (m.t_end - m.t_start), rel=1e-14)


def test_window_arguments():
    p = DiskParams.thesis(omega=0.815, mu_s=0.01)
    sol = run(p)
    default = steady_state_metrics(sol)
    assert default.t_start == 1000 * p.period and default.t_end == sol.t_end
    explicit = steady_state_metrics(sol, 1000 * p.period, 1400 * p.period)
    assert explicit == default
    # periods= and mixed explicit / default ends
    later = steady_state_metrics(sol, periods=(1200, 1400))
    assert later.t_start == 1200 * p.period
    mixed = steady_state_metrics(sol, t_start=1200 * p.period)
    assert mixed == later
    assert isinstance(default, SteadyStateMetrics)
    assert set(default.to_dict()) == set(METRIC_NAMES)
    with pytest.raises(ValueError, match="outside"):
        steady_state_metrics(sol, periods=(1000, 1500))
    with pytest.raises(ValueError, match="t_start < t_end"):
        steady_state_metrics(sol, 5000.0, 4000.0)
    with pytest.raises(ValueError, match="nodes"):
        steady_state_metrics(sol, nodes=0)
    with pytest.raises(ValueError, match="max_piece"):
        steady_state_metrics(sol, max_piece=0.0)
    with pytest.raises(dataclass_frozen_error()):
        default.rms_power = 1.0


def dataclass_frozen_error():
    import dataclasses
    return dataclasses.FrozenInstanceError


def test_unforced_omega_zero_needs_explicit_window():
    p = DiskParams.thesis(omega=0.0, mu_s=0.01)
    sol = solve(p, 100.0, y0=(1.05, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="omega = 0"):
        steady_state_metrics(sol)
    m = steady_state_metrics(sol, 0.0, 100.0)
    assert math.isnan(m.slips_per_period) and m.rms_displacement > 0



def test_thesis_time_series_cases():
    # Fig. 3-1: omega = 0.83 rolls for all 1400 periods; Fig. 3-2: 0.815 roll-slips.
    roll = run(DiskParams.thesis(omega=0.83, mu_s=0.01))
    assert roll.n_segments == 1 and roll.segments[0].regime is Regime.ROLL
    m_roll = steady_state_metrics(roll)
    assert m_roll.slip_fraction == 0.0 and m_roll.rms_slip_velocity == 0.0
    rs = run(DiskParams.thesis(omega=0.815, mu_s=0.01))
    m_rs = steady_state_metrics(rs)
    assert 0 < m_rs.slip_fraction < 0.5 and m_rs.slips_per_period > 0
    assert m_rs.rms_slip_velocity > 0 and m_rs.mean_power > 0
    # erratum 7: the text's 0.8315 rad/s would roll
    assert run(DiskParams.thesis(omega=0.8315, mu_s=0.01)).n_segments == 1


def _loop_reference(sol, a, b, nodes=12, max_piece=0.125):
    """The metrics' integrals as a plain loop over segments, each evaluated with its own
    dense output (the algorithm before the vectorised one, kept as its reference)."""
    import math as _m
    from rollslip_analytic.model.regimes import Regime as _R
    p = sol.params
    h_max = max_piece * p.period
    x, w = np.polynomial.legendre.leggauss(nodes)
    xi, wi = 0.5 * (x + 1.0), 0.5 * w
    sums = {"y2": [], "vc2": [], "pw": [], "pw2": []}
    for seg in sol.segments:
        lo, hi = max(seg.t_start, a), min(seg.t_end, b)
        if hi <= lo:
            continue
        n = max(1, _m.ceil((hi - lo) / h_max))
        h = (hi - lo) / n
        tt = ((lo + h * np.arange(n))[:, None] + h * xi[None, :]).ravel()
        wt = np.tile(wi * h, n)
        y = seg.dense(tt)
        sums["y2"].append(float(np.sum(wt * (y[0] - p.L) ** 2)))
        if seg.regime is not _R.ROLL:
            vc = y[1] - p.R * y[3]
            pw = seg.regime.sign * p.kinetic_force * vc
            sums["vc2"].append(float(np.sum(wt * vc * vc)))
            sums["pw"].append(float(np.sum(wt * pw)))
            sums["pw2"].append(float(np.sum(wt * pw * pw)))
    span = b - a
    return {"rms_displacement": _m.sqrt(_m.fsum(sums["y2"]) / span),
            "rms_slip_velocity": _m.sqrt(_m.fsum(sums["vc2"]) / span),
            "rms_power": _m.sqrt(_m.fsum(sums["pw2"]) / span),
            "mean_power": _m.fsum(sums["pw"]) / span}


@pytest.mark.parametrize("omega, mu_s", [(0.815, 0.004), (0.815, 0.01), (0.83, 0.004)])
def test_vectorised_quadrature_equals_the_segment_loop(omega, mu_s):
    # the window's nodes are evaluated in one compiled call and summed per segment with
    # np.add.reduceat (sequential) instead of np.sum (pairwise) per segment: the same
    # integrals to rounding.  1e-12 relative: the sums have ~10^2 terms per segment of
    # one sign, so their rounding differs by ~1e-14 relative at most
    p = DiskParams.thesis(omega=omega, mu_s=mu_s)
    sol = solve(p, 1400 * p.period)
    got = steady_state_metrics(sol)
    ref = _loop_reference(sol, got.t_start, got.t_end)
    for name, value in ref.items():
        assert getattr(got, name) == pytest.approx(value, rel=1e-12, abs=1e-300), name
