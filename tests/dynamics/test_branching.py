"""Branch points and branch switching (rollslip_analytic.dynamics.branching and the
``branch_point`` event of rollslip_analytic.dynamics.continuation)."""

from __future__ import annotations

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import (Branch, continue_orbit, find_periodic_orbit,
                                        poincare_map, switch_branch)
from rollslip_analytic.dynamics.continuation import EVENT_KINDS
from rollslip_analytic.dynamics.periodicity import scaled_distance

#: The symmetric period-11 orbit at mu_s = 0.01, omega = 0.8235 (two slips in 11
#: periods, one each way), the orbit the up sweep of docs/global_dynamics.md section 2
#: sits on there: its section point, shot from the final state of that sweep
#: (bifurcation_diagram, omega 0.80 -> 0.8235 in steps of 0.00025, 1000 periods each).
#: Newton converges from it in one or two steps.
P11_OMEGA, P11_Z = 0.8235, (0.7520913408418141, 0.08602628751205396, 0.17205257502410792)


def _kinds(br: Branch) -> list[str]:
    return [k for _, k in br.events]


def _event(br: Branch, kind: str) -> tuple[float, str]:
    ev = [e for e in br.events if e[1] == kind]
    assert len(ev) == 1, br.events
    return ev[0]


def _near(m: np.ndarray, target: float) -> complex:
    return complex(m[int(np.argmin(np.abs(m - target)))])


# ---------------------------------------------------------------------- period doubling
@pytest.fixture(scope="module")
def pd_case():
    """The stick-slip orbit at mu_s = 0.004 continued down through its period doubling
    (docs/global_dynamics.md: 0.8125372888), the period-2 orbit switched onto there and
    its branch continued back down through the period doubling."""
    o = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004))
    br = continue_orbit(o, "omega", 0.8124)
    pd = _event(br, "period_doubling")
    o2 = switch_branch(br, pd)
    b2 = continue_orbit(o2, "omega", 0.8124, max_step=2e-5)
    return br, pd[0], o2, b2


def _period1(br: Branch, p: DiskParams):
    j = int(np.argmin(np.abs(br.values - p.omega)))
    return find_periodic_orbit(p, 1, z0=br.z[j])


def test_pd_event_value(pd_case):
    _, w_pd, _, _ = pd_case
    # 1e-9: the period doubling is refined on the branch to an arclength bracket of 1e-11
    # (the page's value, from the continuation from 0.86 down on the mirror orbit)
    assert abs(w_pd - 0.8125372888) < 1e-9


def test_switch_at_pd_gives_a_period_two_orbit(pd_case):
    br, w_pd, o2, _ = pd_case
    assert o2.periods == 2 and o2.requested_periods == 2
    # the same segments twice: the period-1 orbit's sequence, doubled
    seq1 = br.sequences[0]
    assert o2.regime_sequence == seq1 + seq1[1:]
    # not a repeat of the period-1 orbit: its two section points are distinct, and
    # neither is the period-1 orbit at that omega (1e-4 scaled: 1e6 times the residual)
    d12 = scaled_distance(o2.params, o2.points[0], o2.points[1])
    assert d12 > 1e-4
    o1 = _period1(br, o2.params)
    assert min(scaled_distance(o2.params, pt, o1.z) for pt in o2.points) > 1e-5
    # subcritical: the period-2 orbit exists above the PD, where the period-1 orbit is
    # still stable, and it is unstable (a real multiplier just above +1)
    assert o2.params.omega > w_pd
    assert o1.stable and not o2.stable
    lead = o2.multipliers[0]
    assert lead.imag == 0.0 and lead.real > 1.0


def test_pd_branch_amplitude_grows_like_a_square_root(pd_case):
    """The distance d between the two section points of the period-2 orbit, squared,
    is proportional to omega - omega_PD near the PD (normal form of a period doubling):
    d^2 / (omega - omega_PD) is the same at every point of the branch above the PD."""
    _, w_pd, _, b2 = pd_case
    above = np.flatnonzero(b2.values > w_pd)
    assert above.size >= 4
    d = np.array([scaled_distance(b2.params_at(i), b2.z[i],
                                  poincare_map(b2.params_at(i))(b2.z[i])) for i in above])
    dw = b2.values[above] - w_pd
    assert np.all(np.diff(d) < 0) and np.all(np.diff(dw) < 0)   # shrinking toward the PD
    ratio = d ** 2 / dw
    # 1 %: the next normal-form term changes the ratio linearly in omega - omega_PD;
    # measured 0.2 % over these points (0.007761 to 0.007747)
    assert np.ptp(ratio) < 0.01 * ratio.mean()
    # and the ratio's trend is that linear term: monotone in omega - omega_PD
    assert np.all(np.diff(ratio) < 0) or np.all(np.diff(ratio) > 0)
    # the zero of d^2, extrapolated linearly from the two points nearest the PD, is
    # the PD: 1e-7, the quadratic term's size there (the ratio's slope, ~0.6 per unit
    # omega, times dw1 * dw2 / ratio ~ 1.5e-8)
    (w1, w2), (q1, q2) = b2.values[above[-2:]], d[-2:] ** 2
    w0 = w2 - q2 * (w1 - w2) / (q1 - q2)
    assert abs(w0 - w_pd) < 1e-7


def test_pd_branch_multipliers(pd_case):
    """On the period-2 branch the multiplier born at +1 moves away from +1 twice as fast
    as the period-1 orbit's squared multiplier (exchange of stability at a pitchfork of
    the doubled map, to leading order in the amplitude); the other multiplier tends to
    the square of the period-1 orbit's other one."""
    br, w_pd, _, b2 = pd_case
    above = np.flatnonzero(b2.values > w_pd)
    ratios, gaps = [], []
    for i in above:
        m1 = _period1(br, b2.params_at(i)).multipliers
        m2 = b2.multipliers[i]
        assert np.all(m2.imag == 0.0) and m2[0].real > 1.0
        ratios.append((m2[0].real - 1.0) / (1.0 - _near(m1, -1.0).real ** 2))
        gaps.append(abs(m2[1].real - _near(m1, 1.0).real ** 2))
    ratios, gaps = np.array(ratios), np.array(gaps)
    # toward the PD (the last points) the ratio falls toward 2 (measured 2.40 ... 2.09:
    # the correction is linear in the amplitude) and the gap closes
    assert np.all(np.diff(ratios) < 0) and np.all(np.diff(gaps) < 0)
    assert 2.0 < ratios[-1] < 2.2
    assert gaps[-1] < 1e-2


def test_pd_branch_continued_back_through_the_pd(pd_case):
    """Continued down, the period-2 branch reaches the PD and goes on as the period-1
    orbit counted twice: below the PD its points are the period-1 orbits (a fixed
    point of P^2 too), with the squared multipliers."""
    br, w_pd, _, b2 = pd_case
    assert b2.events == [(0.8124, "end")]
    below = np.flatnonzero(b2.values < w_pd)
    assert below.size >= 3
    for i in below:
        p = b2.params_at(i)
        o1 = _period1(br, p)
        # 1e-9: two converged orbits, the doubled one conditioned by 1/|mu^2 - 1| (>= 70
        # here: mu^2 - 1 >= 0.014) times the residual tolerance 1e-12 (measured 6e-15)
        assert scaled_distance(p, o1.z, b2.z[i]) < 1e-9
        # 1e-8: the same conditioning on the eigenvalues
        np.testing.assert_allclose(np.sort_complex(b2.multipliers[i]),
                                   np.sort_complex(o1.multipliers ** 2), rtol=0, atol=1e-8)


# ---------------------------------------------------------------------- branch point
@pytest.fixture(scope="module")
def bp_case():
    """The symmetric period-11 orbit at mu_s = 0.01 continued down from 0.8235: a real
    multiplier crosses +1 near 0.8232 while omega keeps decreasing along the branch."""
    o = find_periodic_orbit(DiskParams.thesis(omega=P11_OMEGA, mu_s=0.01), 11, z0=P11_Z)
    assert o.periods == 11 and o.symmetric and o.stable
    return continue_orbit(o, "omega", 0.8225, max_step=2e-4)


def test_branch_point_is_an_event_kind():
    assert "branch_point" in EVENT_KINDS and "fold" in EVENT_KINDS


def test_branch_point_not_a_fold(bp_case):
    br = bp_case
    assert _kinds(br) == ["branch_point", "end"]
    w_bp = br.events[0][0]
    # no fold: omega decreases monotonically along the branch through the point
    assert np.all(np.diff(br.values) < 0)
    i = int(np.flatnonzero(br.values > w_bp)[-1])      # the last point above it
    before, after = _near(br.multipliers[i], 1.0), _near(br.multipliers[i + 1], 1.0)
    assert before.imag == 0.0 and after.imag == 0.0
    assert before.real < 1.0 < after.real
    assert br.stable[i] and not br.stable[i + 1]
    # the orbit stays its own mirror image on both sides (a symmetry-breaking pitchfork)
    assert br.orbit(i).symmetric and br.orbit(i + 1).symmetric
    # 1e-6: the page's value (docs/global_dynamics.md section 2)
    assert abs(w_bp - 0.8232393893) < 1e-6


def test_branch_point_located_by_the_multipliers(bp_case):
    """Shot at fixed omega 1e-7 on either side of the event, the symmetric orbit's
    multiplier is below 1 above and above 1 below it; the zero of mu - 1 interpolated
    between them is the event's value."""
    br = bp_case
    w_bp = br.events[0][0]
    i = int(np.flatnonzero(br.values > w_bp)[-1])
    f = {}
    for dw in (1e-7, -1e-7):   # 1e-7: mu - 1 ~ 1.5e-4 there, far above its error
        o = find_periodic_orbit(br.base.replace(omega=w_bp + dw), 11, z0=br.z[i])
        # (closer than ~1e-8 above the point the mirror pair of asymmetric orbits is
        # within Newton's reach: check that this is the symmetric one)
        assert o.symmetric
        f[dw] = _near(o.multipliers, 1.0).real - 1.0
    assert f[1e-7] < 0.0 < f[-1e-7]
    root = w_bp + 1e-7 - 2e-7 * f[1e-7] / (f[1e-7] - f[-1e-7])
    # 1e-9: the event is refined by regula falsi until the corrector fails next to the
    # singular point (measured 1e-11 from this root); the interpolation's own error is
    # the curvature of mu(omega) over 2e-7 (~1e-12)
    assert abs(root - w_bp) < 1e-9


def test_switch_at_branch_point_gives_the_mirror_pair(bp_case):
    br = bp_case
    bp = br.events[0]
    o1, o2 = switch_branch(br, bp, side=1), switch_branch(br, 0, side=-1)
    for o in (o1, o2):
        assert o.periods == 11 and not o.symmetric
        # subcritical: the asymmetric orbits exist above the point, where the symmetric
        # one is stable; they are unstable
        assert o.params.omega > bp[0] and not o.stable
        sym = find_periodic_orbit(o.params, 11, z0=br.z[0])
        assert sym.symmetric and sym.stable
        # 1e-4 scaled: well apart (measured 7e-4 at the default step 1e-3)
        assert scaled_distance(o.params, o.z, sym.z) > 1e-4
        # exchange of stability: mu - 1 about twice 1 - mu of the symmetric orbit
        # (measured 1.8 at this distance from the point)
        r = (o.multipliers[0].real - 1.0) / (1.0 - _near(sym.multipliers, 1.0).real)
        assert 1.5 < r < 2.5
    # the two sides are mirror images: o2 shot at o1's omega is o1's mirror partner
    twin = find_periodic_orbit(o1.params, 11, z0=o2.z)
    # 1e-9: two converged orbits (residual 1e-11, conditioning ~1/(mu - 1) ~ 200); the
    # section point is one of the partner's 11
    assert o1.mirror_partner().contains(twin.z, tol=1e-9)
    assert not o1.contains(twin.z, tol=1e-4)


# ---------------------------------------------------------------------- arguments
@pytest.mark.parametrize("kwargs, name", [
    (dict(event=5), "event"),
    (dict(event=(0.8, "branch_point")), "event"),
    (dict(event=-1), "event"),        # the end event: not a bifurcation
    (dict(event=0, step=0.0), "step"),
    (dict(event=0, step=float("nan")), "step"),
    (dict(event=0, side=0), "side"),
    (dict(event=0, side=True), "side"),
])
def test_bad_arguments_are_named(bp_case, kwargs, name):
    with pytest.raises(ValueError, match=name):
        switch_branch(bp_case, **kwargs)


def test_branch_must_be_a_branch():
    with pytest.raises(ValueError, match="branch"):
        switch_branch([(0.8, "period_doubling")], 0)


def test_switch_at_the_pd_next_to_the_fold():
    """The other period doubling of the mu_s = 0.004 stick-slip orbit, 3e-6 below its
    fold (0.8293117): the branch turns within the default step, which therefore reaches
    beyond the local period-2 branch and is retried shorter; the period-2 orbits found
    with two shorter steps lie on one square-root branch below the PD."""
    o = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004))
    br = continue_orbit(o, "omega", 0.83)
    pd = _event(br, "period_doubling")
    # 1e-9: refined on the branch to an arclength bracket of 1e-11 (the page's value)
    assert abs(pd[0] - 0.8293086454) < 1e-9
    o2 = switch_branch(br, pd)
    assert o2.periods == 2 and not o2.stable
    # 1e-5: local (the period-1 branch turns 3e-6 away; measured 4e-7)
    assert -1e-5 < o2.params.omega - pd[0] < 0.0
    ratios = []
    for step in (1e-4, 2.5e-5):
        q = switch_branch(br, pd, step=step)
        dw = q.params.omega - pd[0]
        d = scaled_distance(q.params, q.points[0], q.points[1])
        assert q.periods == 2 and dw < 0.0
        ratios.append(d * d / -dw)
    # 5 %: the next normal-form order over a factor 16 in omega - omega_PD (measured
    # 0.15 %: 0.06745 and 0.06755)
    assert abs(ratios[0] / ratios[1] - 1.0) < 0.05
