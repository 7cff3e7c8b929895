"""The stroboscopic map's exact Jacobian against central differences of the exact
map, the structural multipliers, and the closed-form checks (pure rolling, pure
slip)."""

import cmath
import math

import numpy as np
import pytest

from rollslip_analytic.dynamics import poincare_map
from rollslip_analytic.model.forces import rolling_force

from dyn_cases import (PURE_SLIP, ROLLING, ROLLSLIP, fd_errors, manifold_basis,
                       section_point)

STEPS = (2e-4, 1e-4, 5e-5)


def _assert_second_order(errs, J):
    """Central differences converge to J at second order: the error falls by ~4 per
    halving of the step (3 to 5.5: the next term of the expansion), and the finest is
    a small fraction of |J| (a wrong matrix would leave an O(|J|) error)."""
    for a, b in zip(errs, errs[1:]):
        assert 3.0 < a / b < 5.5, errs
    assert errs[-1] < 1e-4 * np.abs(J).max(), errs


@pytest.mark.parametrize("phase,manifold", [(0.0, "roll"), (0.3, "roll"), (0.5, "slip")])
def test_roll_slip_orbit_jacobian_is_second_order_exact(phase, manifold):
    """The thesis's 0.815/0.004 orbit (one slip- per period), at two rolling sections
    (2-D map on the rolling manifold) and one inside the slip (3-D map)."""
    pm, z, n = section_point(ROLLSLIP, 300, phase)
    res = pm.jacobian(z, n)
    assert res.manifold == manifold
    assert "slip-" in res.regimes and "roll" in res.regimes
    assert res.J.shape == ((2, 2) if manifold == "roll" else (3, 3))
    np.testing.assert_allclose(res.z_next, z, atol=1e-12)   # a fixed point after 300 periods
    _assert_second_order(fd_errors(pm, z, n, res.J, manifold, STEPS), res.J)


def test_pure_slip_orbit_with_reversals_is_second_order_exact():
    pm, z, n = section_point(PURE_SLIP, 100, 0.0)
    res = pm.jacobian(z, n)
    assert res.manifold == "slip" and "roll" not in res.regimes
    assert res.solution.table.end_reason.tolist().count(2) == 2      # two reversals
    _assert_second_order(fd_errors(pm, z, n, res.J, "slip", STEPS), res.J)


def test_multipliers_agree_between_sections_of_one_orbit():
    """The maps at two phases of one orbit are conjugate: the 2-D map at a rolling
    section and the 3-D map inside the slip share the non-trivial multipliers; the
    3-D map adds the stick's exact 0.  1e-10: the orbit is converged to ~1e-14 after
    300 periods (|mu| < 0.91) and the matrices are products of a few exact factors."""
    pm0, z0, n = section_point(ROLLSLIP, 300, 0.0)
    pm5, z5, _ = section_point(ROLLSLIP, 300, 0.5)
    mu_roll = np.sort(np.linalg.eigvals(pm0.jacobian(z0, n).J).real)
    mu_slip = np.linalg.eigvals(pm5.jacobian(z5, n).J).real
    mu_slip = mu_slip[np.argsort(np.abs(mu_slip))]
    assert abs(mu_slip[0]) < 1e-14
    np.testing.assert_allclose(np.sort(mu_slip[1:]), mu_roll, rtol=1e-10)
    # the 3-D tangent at the rolling section: the same multipliers and 0
    M, _, rolling = pm0.tangent(z0, n)
    assert rolling
    mu3 = np.linalg.eigvals(M).real
    np.testing.assert_allclose(np.sort(mu3[np.abs(mu3) > 1e-12]), mu_roll, rtol=1e-10)


@pytest.mark.parametrize("phase", [0.3, 0.9])
def test_naive_3d_differences_at_a_rolling_fixed_point_do_not_converge(phase):
    """At these rolling section points mu_k m g < |P_r| < mu_s m g: a perturbation of
    theta' (off the rolling manifold) starts a slip that lasts a finite time as it
    shrinks, so the 3-D map is discontinuous and the naive difference quotient grows
    like 1/h (error doubling per halving), while differences along the manifold (the
    test above) converge at second order."""
    pm, z, n = section_point(ROLLSLIP, 300, phase)
    t = pm.t_section(n)
    P = abs(rolling_force(ROLLSLIP, t, z[0], z[1]))
    assert ROLLSLIP.kinetic_force < P < ROLLSLIP.static_limit
    M, _, rolling = pm.tangent(z, n)
    assert rolling
    e = np.array([0.0, 0.0, 1.0])
    errs = [np.abs((pm(z + h * e, n) - pm(z - h * e, n)) / (2 * h) - M[:, 2]).max()
            for h in STEPS]
    assert errs[0] > 1.0                       # no agreement at any step ...
    for a, b in zip(errs, errs[1:]):
        assert 1.7 < b / a < 2.3, errs         # ... and it grows like 1/h


@pytest.mark.parametrize("periods,phase", [(1, 0.0), (3, 0.3), (20, 0.75)])
def test_pure_rolling_multipliers_are_the_damped_rolling_pair(periods, phase):
    """Pure rolling: the map is affine on the rolling manifold and its multipliers are
    exp((-c/(2 m_eff) +- i Omega_d) kT); to 1e-12 (relative), the accuracy of the
    closed form's transition matrix."""
    p = ROLLING
    pm = poincare_map(p, periods=periods, phase=phase)
    z = np.array([p.L + 0.01, 0.02, 0.02 / p.R])
    res = pm.jacobian(z, 5)
    assert res.manifold == "roll" and res.regimes == ("roll",)
    me = p.m_eff
    wd = math.sqrt(p.k / me - p.c ** 2 / (4 * me ** 2))
    kT = periods * pm.period
    expected = [cmath.exp((-p.c / (2 * me) + s * 1j * wd) * kT) for s in (1, -1)]
    got = np.linalg.eigvals(res.J)
    got = got[np.argsort(-got.imag)]
    expected = sorted(expected, key=lambda c: -c.imag)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
    # an affine map: central differences are exact up to rounding (~1e-16 / h)
    fd = fd_errors(pm, z, 5, res.J, "roll", (1e-3,))[0]
    assert fd < 1e-9


def test_pure_slip_determinant_is_damping_times_reversal_factors():
    """det DP = exp(-c T / m) * prod over reversals of (|P_r| - Fk)/(|P_r| + Fk), the
    reversal factors computed here from the run's switch states; 1e-12 relative."""
    p = PURE_SLIP
    pm, z, n = section_point(p, 100, 0.0)
    res = pm.jacobian(z, n)
    tb = res.solution.table
    factor = math.exp(-p.c * pm.period / p.m)
    fk = p.kinetic_force
    for i in np.flatnonzero(tb.end_reason == 2):
        P = abs(rolling_force(p, float(tb.t_end[i]), tb.y_end[i][0], tb.y_end[i][1]))
        factor *= (P - fk) / (P + fk)
    assert factor < 0.9 * math.exp(-p.c * pm.period / p.m)     # the reversals count
    assert np.linalg.det(res.J) == pytest.approx(factor, rel=1e-12)


def test_basis_helper_matches_the_map_coordinates():
    np.testing.assert_array_equal(manifold_basis(ROLLING, "slip"), np.eye(3))
    assert manifold_basis(ROLLING, "roll")[2, 1] == 1.0 / ROLLING.R


def test_two_period_map_jacobian_is_the_chain_rule():
    """P^2 from section n is P from n+1 after P from n: its Jacobian (one run over two
    periods, 2-D at a rolling section) is the product of the two one-period Jacobians
    (1e-12 relative: the same exact factors, a segment split at the middle section)."""
    pm1, z, n = section_point(ROLLSLIP, 300, 0.3)
    pm2 = poincare_map(ROLLSLIP, periods=2, phase=0.3)
    a = pm1.jacobian(z, n)
    b = pm1.jacobian(a.z_next, n + 1)
    both = pm2.jacobian(z, n)
    assert both.regimes == ("roll", "slip-", "roll", "slip-", "roll")
    np.testing.assert_allclose(both.z_next, b.z_next, rtol=0, atol=1e-13)
    np.testing.assert_allclose(both.J, b.J @ a.J, rtol=0, atol=1e-12 * np.abs(both.J).max())


def _den_hartog_case(omega, I):
    from rollslip_analytic import DiskParams
    from rollslip_analytic.dynamics import reduce_state
    from dyn_cases import attractor_state
    p = DiskParams(m=1.0, R=0.5, k=1.0, c=0.0, L=1.0, F=0.1, omega=omega, mu_s=0.003,
                   mu_k=0.003, I=I, g=9.81)
    pm = poincare_map(p, phase=0.25)
    z = reduce_state(attractor_state(p, 400, 0.25))
    return p, pm, pm.jacobian(z, 400)


@pytest.mark.parametrize("omega", [0.7, 1.3])
def test_heavy_disk_is_den_hartogs_non_sticking_coulomb_oscillator(omega):
    """I >> m R^2, c = 0: the disk's spin hardly changes, so the centre is Den Hartog's
    undamped Coulomb oscillator, whose symmetric non-sticking orbit (two stops half a
    period apart, each multiplying the velocity perturbation by rho = a+/a- =
    (|P| - Fk)/(|P| + Fk)) has the multipliers mu = lambda^2 with
    lambda^2 - (1 + rho) cos(theta) lambda + rho = 0, theta = pi sqrt(k/m)/omega: a
    complex pair of modulus rho < 1 (stable).  The 3-D map adds a near-neutral spin
    direction (multiplier -> 1).  The deviations are O(m R^2 / I): 5 m R^2 / I allowed
    (measured 0.5 to 1.3 m R^2/I), and they shrink by more than 30 when I grows 100-fold."""
    devs = []
    for scale in (1e6, 1e8):
        p, pm, res = _den_hartog_case(omega, scale * 0.25)
        tb = res.solution.table
        assert res.regimes == ("slip+", "slip-", "slip+") or \
            res.regimes == ("slip-", "slip+", "slip-")
        stops = tb.t_end[np.flatnonzero(tb.end_reason == 2)]
        assert stops[1] - stops[0] == pytest.approx(pm.period / 2, rel=1e-5)   # symmetric
        i = int(np.flatnonzero(tb.end_reason == 2)[0])
        P = abs(rolling_force(p, float(tb.t_end[i]), tb.y_end[i][0], tb.y_end[i][1]))
        rho = (P - p.kinetic_force) / (P + p.kinetic_force)
        theta = math.pi * math.sqrt(p.k / p.m) / omega
        lam = np.roots([1.0, -(1.0 + rho) * math.cos(theta), rho])
        expected = np.sort_complex(lam ** 2)
        mu = np.linalg.eigvals(res.J)
        spin = int(np.argmin(np.abs(mu - 1.0)))
        got = np.sort_complex(np.delete(mu, spin))
        dev = max(np.abs(got - expected).max(), abs(mu[spin] - 1.0))
        assert dev < 5.0 / scale
        assert np.abs(got).max() < 1.0 and np.abs(got) == pytest.approx(rho, rel=5.0 / scale)
        devs.append(dev)
    assert devs[1] < devs[0] / 30
