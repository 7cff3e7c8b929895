"""Periodic orbits by Newton shooting (rollslip_analytic.dynamics.orbits)."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve, steady_state_metrics
from rollslip_analytic.dynamics import (PeriodicOrbit, ShootingError, detect_period,
                                        find_periodic_orbit, lyapunov_exponents, mirror_state,
                                        reduce_state)
from rollslip_analytic.dynamics import orbits as orbits_mod
from rollslip_analytic.dynamics.periodicity import SAME_POINT, scaled_distance
from rollslip_analytic.model.errors import SolverError
from rollslip_analytic.model.forces import rolling_force

#: The thesis case of a regular roll-slip response, and a pure-rolling one (mu_s
#: large: |P_r| never reaches the static limit).
THESIS_004 = DiskParams.thesis(omega=0.815, mu_s=0.004)
ROLLING = DiskParams.thesis(omega=0.815, mu_s=10.0)


@pytest.fixture(scope="module")
def orbit_004() -> PeriodicOrbit:
    return find_periodic_orbit(THESIS_004)


def _linear_steady_state(p: DiskParams, t: float) -> np.ndarray:
    """The forced response of ``m_eff y'' + c y' + k y = F sin(omega t)``, ``y = x - L``,
    as ``(x, x', theta')`` at time ``t`` (rolling: ``theta' = x'/R``)."""
    H = p.F / complex(p.k - p.m_eff * p.omega ** 2, p.c * p.omega)
    e = cmath.exp(1j * p.omega * t)
    y, v = (H * e).imag, (1j * p.omega * H * e).imag
    return np.array([p.L + y, v, v / p.R])


# ---------------------------------------------------------------------- pure rolling
@pytest.mark.parametrize("phase", [0.0, 0.37])
def test_pure_rolling_orbit_is_the_linear_steady_state(phase):
    o = find_periodic_orbit(ROLLING, phase=phase)
    T = ROLLING.period
    assert o.t0 == pytest.approx(phase * T, abs=0.0)
    # 1e-12: the orbit solves an affine fixed-point problem whose condition number is
    # 1/|1 - mu| ~ 72 (mu the rolling multiplier), times the map's rounding (~1e-15)
    np.testing.assert_allclose(o.z, _linear_steady_state(ROLLING, o.t0), rtol=0, atol=1e-12)
    assert o.manifold == "roll" and o.regime_sequence == ("roll",)
    assert o.periods == 1 and o.slips_per_period == 0.0 and o.structural == ()
    # the multipliers of the rolling linear system over one period, to 1e-12: the
    # exact Jacobian is a product of closed-form transition matrices
    p = ROLLING
    rate = p.c / (2 * p.m_eff)
    omega_d = math.sqrt(p.k / p.m_eff - rate ** 2)
    expected = [cmath.exp((-rate + 1j * omega_d) * T), cmath.exp((-rate - 1j * omega_d) * T)]
    assert len(o.multipliers) == 2
    got = sorted(o.multipliers, key=lambda z: z.imag)
    np.testing.assert_allclose(got, sorted(expected, key=lambda z: z.imag), rtol=0, atol=1e-12)
    assert o.stable
    # the linear steady state is odd under the half-period shift: a symmetric orbit
    assert o.symmetric and o.mirror_partner() is o
    assert o.residual <= orbits_mod.DEFAULT_TOL


def test_pure_rolling_period_20_reduces_to_period_1():
    o = find_periodic_orbit(ROLLING, periods=20)
    assert o.requested_periods == 20 and o.periods == 1
    np.testing.assert_allclose(o.z, _linear_steady_state(ROLLING, 0.0), rtol=0, atol=1e-12)
    assert o.points.shape == (1, 3) and o.solution.t_end == pytest.approx(ROLLING.period)


# ---------------------------------------------------------------------- thesis 0.815 / 0.004
def test_thesis_004_one_stable_period_1_orbit(orbit_004):
    o = orbit_004
    assert o.periods == 1 and o.requested_periods == 1
    assert o.stable and o.manifold == "roll"
    assert o.residual <= orbits_mod.DEFAULT_TOL
    # two real multipliers (measured 0.902589 and -0.104672), a stick in the period,
    # left out on the rolling section (2-D map): nothing structural to drop
    assert len(o.multipliers) == 2 and o.structural == ()
    assert np.all(np.abs(o.multipliers.imag) == 0.0)
    assert abs(o.multipliers[0]) >= abs(o.multipliers[1])
    assert o.multipliers[0].real == pytest.approx(0.902589, abs=1e-6)
    assert o.multipliers[1].real == pytest.approx(-0.104672, abs=1e-6)
    # one slip per period, the same count as the thesis's steady-state window of a
    # long run from rest
    assert o.regime_sequence == ("roll", "slip-", "roll")
    metrics = steady_state_metrics(solve(THESIS_004, 1400 * THESIS_004.period))
    assert o.slips_per_period == 1.0
    assert metrics.slips_per_period == pytest.approx(o.slips_per_period, rel=1e-12)


def test_thesis_004_run_from_the_orbit_returns_to_it(orbit_004):
    o = orbit_004
    T = THESIS_004.period
    sol = solve(THESIS_004, o.t0 + 50 * T, o.y0, o.t0)
    ts = o.t0 + T * np.arange(1, 51)
    Z = reduce_state(sol(ts).T)
    # 1e-12: a stable orbit (|mu| <= 0.91) keeps the rounding of each period (~1e-15)
    # from growing
    assert max(scaled_distance(THESIS_004, z, o.z) for z in Z) < 1e-12
    # and the long run from rest ends on it (the transient decays like 0.9026^n)
    end = solve(THESIS_004, 1400 * T, keep=1.0).y_end
    assert scaled_distance(THESIS_004, reduce_state(end), o.z) < 1e-10


def test_thesis_004_orbit_metrics_are_the_long_run_metrics(orbit_004):
    # the knee metrics (and the others) of one orbit period are those of the long run
    # from rest over the thesis's window, 400 orbit periods after a transient of 1000
    o = orbit_004
    assert o.periods == 1 and o.stable
    on_orbit = steady_state_metrics(o.solution, periods=(0, o.periods)).to_dict()
    run = steady_state_metrics(solve(THESIS_004, 1400 * THESIS_004.period),
                               periods=(1000, 1400)).to_dict()
    assert on_orbit.keys() == run.keys() and all(v != 0.0 for v in on_orbit.values())
    # 1e-10 relative: the transient is gone (0.9026^1000), the run's states agree with
    # the orbit to < 1e-10 scaled (test above; the section point is converged to
    # DEFAULT_TOL), the metrics move with the state by O(1) relative factors, and each
    # is converged to rounding (quadrature, switch times, Brent's peak to 1e-12 T);
    # measured 1.5e-13 at most (theta_drift; the knee metrics 1.1e-13 to 1.2e-13)
    for name, value in on_orbit.items():
        assert run[name] == pytest.approx(value, rel=1e-10), name


def test_knee_metrics_of_an_orbit_under_a_varying_load_and_a_slip_cut_by_the_section():
    """With a normal load at 2 omega (0.3 m g) the stable period-1 orbit at 0.815 / 0.004
    starts on a slip: the section cuts it.  The knee metrics of one orbit period are
    the long run's (same tolerance and reasons as above), but the slip count of
    ``steady_state_metrics`` counts segments starting in the window, so over the orbit's
    own solution the cut slip counts twice (3 against the orbit's 2)."""
    mg = THESIS_004.m * THESIS_004.g
    p = THESIS_004.replace(normal_harmonics=((2, 0.3 * mg, 0.5),))
    o = find_periodic_orbit(p)
    assert o.periods == 1 and o.stable and o.regime_sequence[0] == o.regime_sequence[-1] != "roll"
    on_orbit = steady_state_metrics(o.solution, periods=(0, o.periods))
    run = steady_state_metrics(solve(p, 1400 * p.period), periods=(1000, 1400))
    for name in ("sliding_rolling_ratio", "frictional_work", "wear_index", "peak_contact_force",
                 "rms_displacement", "mean_power", "slip_fraction"):
        assert getattr(run, name) == pytest.approx(getattr(on_orbit, name), rel=1e-10), name
    assert o.slips_per_period == 2.0 and run.slips_per_period == pytest.approx(2.0, rel=1e-12)
    assert on_orbit.slips_per_period == 3.0


def test_thesis_004_leading_multiplier_is_the_decay_rate_of_a_run(orbit_004):
    """An estimate of the leading multiplier that does not use the Jacobian: the ratio
    of successive distances to the orbit of a run started close to it."""
    o = orbit_004
    p = THESIS_004
    T = p.period
    z0 = o.z + np.array([1e-6, 0.0, 0.0])
    z0[2] = z0[1] / p.R                       # on the rolling manifold
    sol = solve(p, o.t0 + 40 * T, (z0[0], z0[1], 0.0, z0[2]), o.t0)
    Z = reduce_state(sol(o.t0 + T * np.arange(41)).T)
    d = np.array([(z - o.z)[0] for z in Z])
    ratio = d[31:] / d[30:-1]
    # 1e-5: the second multiplier's share decays like (0.105/0.903)^30 ~ 1e-28; what
    # is left is the map's curvature at distances ~1e-7 and rounding (1e-16 / 1e-7)
    np.testing.assert_allclose(ratio, o.multipliers[0].real, rtol=0, atol=1e-5)


def test_thesis_004_multipliers_agree_with_the_lyapunov_spectrum(orbit_004):
    """Two routes to the same numbers: the orbit's multipliers and the Lyapunov
    exponents of a run on it, ``log|mu| / T``, and ``-inf`` for the stick."""
    o, p = orbit_004, THESIS_004
    r = lyapunov_exponents(p, periods=2000, transient_periods=200, y0=o.y0)
    # 1e-9 s^-1: on a period-1 orbit the QR exponents over whole periods are the
    # logs of the multipliers up to the tangent vectors' alignment, which decays like
    # (|mu_2| / |mu_1|)^n ~ 0.116^200 (measured agreement 5e-16 and 3e-13)
    np.testing.assert_allclose(r.exponents[:2], np.log(np.abs(o.multipliers)) / p.period,
                               rtol=0, atol=1e-9)
    assert r.exponents[2] == -math.inf


def test_thesis_004_mirror_partner(orbit_004):
    o = orbit_004
    assert not o.symmetric            # one slip per period cannot be its own mirror
    q = o.mirror_partner()
    assert isinstance(q, PeriodicOrbit) and not q.symmetric
    np.testing.assert_allclose(q.z, o.mirror, rtol=0, atol=1e-12)
    assert q.residuals[0] < 1e-14     # the mirror point is already on the partner
    # the partner's section point slips: a 3-D map with the stick's structural 0
    assert q.manifold == "slip" and len(q.structural) == 1 and abs(q.structural[0]) < 1e-12
    # the mirror system has the same multipliers (1e-10: two exact Jacobians, on the
    # 2-D rolling manifold and in 3-D, agree to rounding times their conditioning)
    np.testing.assert_allclose(q.multipliers, o.multipliers, rtol=0, atol=1e-10)
    assert q.slips_per_period == o.slips_per_period
    flipped = {"roll": "roll", "slip+": "slip-", "slip-": "slip+"}
    assert set(q.regime_sequence) == {flipped[r] for r in o.regime_sequence}
    # the mirror of the mirror is the orbit
    assert o.contains(q.mirror) and not o.contains(q.z)
    assert scaled_distance(THESIS_004, mirror_state(THESIS_004, mirror_state(THESIS_004, o.z)),
                           o.z) == 0.0


def test_thesis_004_section_inside_the_slip(orbit_004):
    """The same orbit seen at a section inside its slip (phase 0.45; the slip lasts
    from 0.37 T to 0.60 T): a 3-D Newton problem, the same multipliers."""
    o = orbit_004
    T = THESIS_004.period
    q = find_periodic_orbit(THESIS_004, phase=0.45)
    assert q.manifold == "slip" and q.periods == 1 and q.stable
    assert q.regime_sequence == ("slip-", "roll", "slip-") and q.slips_per_period == 1.0
    # the stick's structural zero, left out
    assert len(q.structural) == 1 and abs(q.structural[0]) < 1e-12
    # Floquet multipliers do not depend on the section (1e-10: rounding of two exact
    # Jacobians times their conditioning)
    np.testing.assert_allclose(q.multipliers, o.multipliers, rtol=0, atol=1e-10)
    np.testing.assert_allclose(q.z, reduce_state(o.solution(0.45 * T)), rtol=0, atol=1e-12)


def test_mirror_partner_is_the_shifted_mirror_motion(orbit_004):
    """``symmetric`` and ``mirror`` mean what they say along the whole motion: the
    partner's state at ``t`` is the mirror of the orbit's at ``t + T/2``."""
    o, p = orbit_004, THESIS_004
    q = o.mirror_partner()
    T = p.period
    sol = solve(p, o.t0 + 2 * T, o.y0, o.t0)
    ts = o.t0 + np.linspace(0.0, T, 97)
    mine = np.array([mirror_state(p, z) for z in reduce_state(sol(ts + 0.5 * T).T)])
    theirs = reduce_state(q.solution(ts).T)
    # 1e-11: two exact runs of one period from states that agree to ~1e-15
    assert max(scaled_distance(p, a, b) for a, b in zip(mine, theirs)) < 1e-11


@pytest.mark.parametrize("dz", [(1e-3, -1e-3, -2e-3), (0.05, -0.05, -0.1), (0.1, 0.0, 0.0)])
def test_convergence_from_a_perturbed_start(orbit_004, dz):
    o = orbit_004
    q = find_periodic_orbit(THESIS_004, z0=o.z + np.array(dz))
    assert scaled_distance(THESIS_004, q.z, o.z) < 1e-12
    assert q.iterations >= 2
    # damped steps: every accepted iterate lowers the residual
    assert all(b < a for a, b in zip(q.residuals, q.residuals[1:]))
    assert q.residuals[0] > 1e-4 and q.residual <= orbits_mod.DEFAULT_TOL


def test_period_2_request_reduces_to_the_period_1_orbit(orbit_004):
    q = find_periodic_orbit(THESIS_004, periods=2)
    assert q.periods == 1 and q.requested_periods == 2
    assert scaled_distance(THESIS_004, q.z, orbit_004.z) < 1e-12


def test_pure_slip_orbit_keeps_all_three_multipliers():
    """A pure-slip orbit with two reversals per period (strong forcing, mu_s = mu_k):
    a 3-D section point, nothing structural, and the product of the multipliers is
    ``det DP = exp(-c T / m)`` times the reversal factors ``(|P_r| - Fk) / (|P_r| + Fk)``
    (``docs/model.md`` section 6 for the switches)."""
    p = DiskParams.thesis(omega=0.8, mu_s=0.003, F=0.3)
    o = find_periodic_orbit(p)
    assert o.manifold == "slip" and "roll" not in o.regime_sequence
    assert len(o.multipliers) == 3 and o.structural == () and o.stable
    assert o.symmetric and o.slips_per_period == 2.0
    tab = o.solution.table
    factor = math.exp(-p.c * p.period / p.m)
    for t, y in zip(tab.t_start[1:], tab.y_start[1:]):      # the two reversals
        P = abs(rolling_force(p, float(t), float(y[0]), float(y[1])))
        factor *= (P - p.kinetic_force) / (P + p.kinetic_force)
    assert len(tab.t_start) == 3
    # 1e-12: both sides are exact up to rounding
    assert np.prod(o.multipliers).real == pytest.approx(factor, rel=1e-12)
    assert abs(np.prod(o.multipliers).imag) < 1e-15


# ---------------------------------------------------------------------- failures
def test_failure_raises_with_the_residual_history(orbit_004):
    with pytest.raises(ShootingError) as info:
        find_periodic_orbit(THESIS_004, z0=orbit_004.z + np.array([0.1, 0.0, 0.0]),
                            max_iter=1)
    err = info.value
    assert isinstance(err, SolverError)
    assert len(err.residuals) == 2 and err.residuals[-1] < err.residuals[0]
    msg = str(err)
    assert "max_iter=1" in msg and "period-1" in msg
    assert f"{err.residuals[0]:.3e}" in msg and f"{err.residuals[1]:.3e}" in msg


def test_no_period_1_orbit_near_the_irregular_motion_raises():
    """At omega 0.815, mu_s 0.01 the damped Newton iteration from the transient stalls
    (measured: the residual creeps from 5.9e-3 to 5.4e-3, then no halving of the step
    lowers it): an error, not an orbit."""
    p = DiskParams.thesis(omega=0.815, mu_s=0.01)
    with pytest.raises(ShootingError, match="no decrease") as info:
        find_periodic_orbit(p)
    res = info.value.residuals
    assert len(res) >= 2 and min(res) > 1e-3
    assert f"{res[0]:.3e}" in str(info.value)


def test_a_singular_newton_matrix_raises(monkeypatch):
    """A map whose Jacobian has the multiplier 1 (here the identity): no Newton step."""
    real = orbits_mod.poincare_map

    class Neutral:
        def __init__(self, *args, **kwargs):
            self._pm = real(*args, **kwargs)
            self.periods, self.phase = self._pm.periods, self._pm.phase

        def __call__(self, z, n=0):
            return self._pm(z, n)

        def jacobian(self, z, n=0):
            return self._pm.jacobian(z, n)._replace(J=np.eye(2))

    monkeypatch.setattr(orbits_mod, "poincare_map", Neutral)
    with pytest.raises(ShootingError, match="singular J - I") as info:
        find_periodic_orbit(ROLLING)
    assert len(info.value.residuals) == 1


def test_transient_zero_starts_newton_at_rest():
    o = find_periodic_orbit(ROLLING, transient_periods=0)
    # from rest the residual is one period of the transient: the affine map's fixed
    # point is then one Newton step away
    assert o.residuals[0] > 1e-3 and o.residual <= orbits_mod.DEFAULT_TOL
    np.testing.assert_allclose(o.z, _linear_steady_state(ROLLING, 0.0), rtol=0, atol=1e-12)
    assert o.period == ROLLING.period


def _no_work(*args, **kwargs):
    raise AssertionError("work was done before the arguments were checked")


@pytest.mark.parametrize("kwargs,name", [
    ({"periods": 0}, "periods"), ({"periods": 1.5}, "periods"), ({"periods": True}, "periods"),
    ({"z0": [1.0, 0.0]}, "z0"), ({"z0": [1.0, float("nan"), 0.0]}, "z0"),
    ({"z0": "abc"}, "z0"), ({"z0": [1.0, [0.0, 1.0], 0.0]}, "z0"),
    ({"z0": [1.0, 0.0, 0.0, 0.0]}, "z0"),
    ({"transient_periods": -1}, "transient_periods"),
    ({"transient_periods": 2.5}, "transient_periods"),
    ({"phase": 1.0}, "phase"), ({"phase": -0.1}, "phase"), ({"phase": float("nan")}, "phase"),
    ({"phase": "0"}, "phase"), ({"tol": 0.0}, "tol"), ({"tol": -1e-9}, "tol"),
    ({"tol": float("inf")}, "tol"), ({"max_iter": 0}, "max_iter"),
    ({"max_iter": None}, "max_iter"),
])
def test_bad_arguments_raise_before_any_work(monkeypatch, kwargs, name):
    monkeypatch.setattr(orbits_mod, "solve", _no_work)
    monkeypatch.setattr(orbits_mod, "poincare_map", _no_work)
    with pytest.raises(ValueError, match=name):
        find_periodic_orbit(THESIS_004, **kwargs)


def test_bad_params_raise():
    with pytest.raises(ValueError, match="params"):
        find_periodic_orbit({"omega": 0.8})
    with pytest.raises(ValueError, match="omega"):
        find_periodic_orbit(THESIS_004.replace(omega=0.0))


# ---------------------------------------------------------------------- mu_s = 0.01
#: Periodic windows inside the irregular band at mu_s = 0.01 (measured: the
#: stroboscopic samples of 4000 periods from rest repeat with these periods, while
#: e.g. omega = 0.815 shows no period up to 20).
WINDOWS = [(0.8205, 7, 1, False), (0.8185, 9, 1, False), (0.82, 15, 2, True)]


@pytest.mark.parametrize("omega,k,slips,symmetric", WINDOWS)
def test_mu_001_window_found_from_rest_and_confirmed_by_shooting(omega, k, slips, symmetric):
    p = DiskParams.thesis(omega=omega, mu_s=0.01)
    k_run, z_end = detect_period(p, periods=4000, window=200)
    assert k_run == k
    # shooting from the default, shorter transient (200 periods): Newton has work to do
    o = find_periodic_orbit(p, periods=k)
    assert o.iterations >= 2 and o.residual <= orbits_mod.DEFAULT_TOL
    assert o.periods == k and o.stable and o.symmetric is symmetric
    assert o.slips_per_period == pytest.approx(slips / k, rel=1e-12)
    # the long run from rest ends on the orbit or, for an asymmetric one, possibly on
    # its mirror partner (also stable, same multipliers; measured at 0.8185: the
    # 200-period transient and the 4000-period run settle on different partners)
    if symmetric:
        assert o.contains(z_end, tol=1e-9)
    else:
        q = o.mirror_partner()
        assert q.stable and q.periods == k and not q.symmetric
        assert o.contains(z_end, tol=1e-9) or q.contains(z_end, tol=1e-9)
        # 1e-9: exact Jacobians of 7 to 15 periods, conditioned by near-grazing onsets
        np.testing.assert_allclose(np.abs(q.multipliers), np.abs(o.multipliers), atol=1e-9)


def test_period_18_request_reduces_to_the_period_9_window():
    p = DiskParams.thesis(omega=0.8185, mu_s=0.01)
    o9 = find_periodic_orbit(p, periods=9)
    o = find_periodic_orbit(p, periods=18, z0=o9.z)
    assert o.requested_periods == 18 and o.periods == 9 and o.points.shape == (9, 3)
    assert o9.contains(o.z, tol=1e-12)


def test_symmetric_window_is_symmetric_along_the_motion():
    """The symmetric period-15 window at omega 0.82: the mirror of the state half a
    period after the section is the state some whole number ``i`` of periods after it,
    at every time (not only at the section)."""
    p = DiskParams.thesis(omega=0.82, mu_s=0.01)
    o = find_periodic_orbit(p, periods=15)
    assert o.symmetric and o.mirror_partner() is o
    i = int(np.argmin([scaled_distance(p, o.mirror, pt) for pt in o.points]))
    T = p.period
    sol = solve(p, o.t0 + 31 * T, o.y0, o.t0)
    ts = o.t0 + np.linspace(0.0, 15 * T, 601)
    shifted = np.array([mirror_state(p, z) for z in reduce_state(sol(ts + 0.5 * T).T)])
    same = reduce_state(sol(ts + i * T).T)
    # 1e-9: 16 periods of a stable orbit from a state converged to ~1e-15
    assert max(scaled_distance(p, a, b) for a, b in zip(shifted, same)) < 1e-9


def test_mu_001_at_0815_has_no_short_period():
    k, _ = detect_period(DiskParams.thesis(omega=0.815, mu_s=0.01), periods=4000, window=200)
    assert k is None


def test_mu_001_scan_finds_windows_inside_the_irregular_band():
    """Scan omega in [0.80, 0.83] at mu_s = 0.01: pure rolling (period 1, no slip)
    outside a slipping band; inside it, irregular motion (no period up to 20 after
    4000 periods) with periodic windows, each a stable orbit confirmed by shooting."""
    rolling, irregular, windows = [], [], []
    for omega in np.round(np.arange(0.800, 0.8301, 0.0005), 5):
        p = DiskParams.thesis(omega=float(omega), mu_s=0.01)
        k, z = detect_period(p, periods=4000, window=200)
        if k is None:
            irregular.append(float(omega))
            continue
        o = find_periodic_orbit(p, periods=k, z0=z)
        assert o.periods == k and o.stable and o.contains(z, tol=1e-9)
        (windows if o.slips_per_period > 0 else rolling).append((float(omega), k))
    assert all(k == 1 for _, k in rolling)
    band = (min(irregular), max(irregular))
    inside = [(w, k) for w, k in windows if band[0] < w < band[1]]
    # measured: irregular from 0.8125 to 0.822, windows of period 9, 15, 7 and 13
    # inside it (0.8185, 0.82, 0.8205, 0.8215), period 6 at its upper edge
    assert len(irregular) >= 10 and len(inside) >= 2
    assert all(k > 1 for _, k in inside)
    assert all(not band[0] <= w <= band[1] for w, _ in rolling)


@pytest.mark.parametrize("kwargs,name", [
    ({"periods": 1}, "periods"), ({"periods": 100.0}, "periods"),
    ({"max_period": 0}, "max_period"), ({"window": 20}, "window"),
    ({"periods": 300, "window": 300}, "window"), ({"phase": 1.5}, "phase"),
    ({"tol": 0.0}, "tol"), ({"tol": "1e-8"}, "tol"),
])
def test_detect_period_bad_arguments_raise_before_any_work(monkeypatch, kwargs, name):
    from rollslip_analytic.dynamics import periodicity
    monkeypatch.setattr(periodicity, "solve", _no_work)
    with pytest.raises(ValueError, match=name):
        detect_period(THESIS_004, **kwargs)
    with pytest.raises(ValueError, match="omega"):
        detect_period(THESIS_004.replace(omega=0.0))


def test_detect_period_of_the_thesis_004_run(orbit_004):
    k, z = detect_period(THESIS_004, periods=1400, window=100)
    assert k == 1 and orbit_004.contains(z, tol=1e-10)
    assert not orbit_004.contains(orbit_004.mirror)
