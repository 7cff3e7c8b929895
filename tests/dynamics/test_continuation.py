"""Pseudo-arclength continuation of periodic orbits (rollslip_analytic.dynamics.continuation)."""

from __future__ import annotations

import cmath
import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import find_periodic_orbit, mirror_state
from rollslip_analytic.dynamics.continuation import LOCATE_TOL, Branch, continue_orbit
from rollslip_analytic.dynamics.periodicity import scaled_distance


# ---------------------------------------------------------------------- closed forms
def _linear_steady_state(p: DiskParams, t: float) -> np.ndarray:
    """The forced response of ``m_eff y'' + c y' + k y = F sin(omega t)``, ``y = x - L``,
    as ``(x, x', theta')`` at ``t`` (rolling: ``theta' = x'/R``)."""
    H = p.F / complex(p.k - p.m_eff * p.omega ** 2, p.c * p.omega)
    e = cmath.exp(1j * p.omega * t)
    y, v = (H * e).imag, (1j * p.omega * H * e).imag
    return np.array([p.L + y, v, v / p.R])


def _rolling_multipliers(p: DiskParams) -> list[complex]:
    rate = p.c / (2 * p.m_eff)
    wd = math.sqrt(p.k / p.m_eff - rate ** 2)
    return sorted([cmath.exp((-rate + s * 1j * wd) * p.period) for s in (1, -1)],
                  key=lambda z: z.imag)


def _grazing_margin(p: DiskParams) -> float:
    """``max |P_r| - mu_s m g`` of the linear response: ``P_r = (1 - gamma) m_eff y''``,
    so ``max |P_r| = (1 - gamma) m_eff omega^2 |H|``."""
    H = p.F / abs(complex(p.k - p.m_eff * p.omega ** 2, p.c * p.omega))
    return p.one_minus_gamma * p.m_eff * p.omega ** 2 * H - p.static_limit


def _closed_form_graze(base: DiskParams, param: str, lo: float, hi: float) -> float:
    return brentq(lambda v: _grazing_margin(base.replace(**{param: v})), lo, hi,
                  xtol=1e-15, rtol=4 * np.finfo(float).eps)


def _check_rolling_branch(br: Branch, sel: np.ndarray) -> None:
    for i in np.flatnonzero(sel):
        p = br.params_at(i)
        # 1e-10: a converged point has a scaled residual <= 1e-12; the rolling map is
        # affine with condition 1/|1 - mu| <= ~130 for these weakly damped orbits
        np.testing.assert_allclose(br.z[i], _linear_steady_state(p, br.phase * p.period),
                                   rtol=0, atol=1e-10)
        # 1e-12: the multipliers are eigenvalues of products of closed-form matrices
        got = sorted(br.multipliers[i], key=lambda z: z.imag)
        np.testing.assert_allclose(got, _rolling_multipliers(p), rtol=0, atol=1e-12)
        assert br.sequences[i] == ("roll",) and br.slips_per_period[i] == 0.0
        assert br.stable[i]


# ---------------------------------------------------------------------- arguments
@pytest.fixture(scope="module")
def rolling_orbit():
    return find_periodic_orbit(DiskParams.thesis(omega=0.80, mu_s=10.0))


@pytest.mark.parametrize("kwargs, name", [
    (dict(param="omegaa", stop=0.9), "param"),
    (dict(param=3, stop=0.9), "param"),
    (dict(param="omega", stop=0.80), "stop"),
    (dict(param="omega", stop=float("nan")), "stop"),
    (dict(param="mu_s", stop=0.001), "stop"),          # below mu_k: not a valid mu_s
    (dict(param="omega", stop=0.9, max_step=0.0), "max_step"),
    (dict(param="omega", stop=0.9, max_step=-1e-3), "max_step"),
    (dict(param="omega", stop=0.9, max_points=1), "max_points"),
    (dict(param="omega", stop=0.9, transient_periods=0), "transient_periods"),
])
def test_bad_arguments_are_named(rolling_orbit, kwargs, name):
    with pytest.raises(ValueError, match=name):
        continue_orbit(rolling_orbit, **kwargs)


def test_orbit_must_be_a_periodic_orbit():
    with pytest.raises(ValueError, match="orbit"):
        continue_orbit(np.array([1.0, 0.0, 0.0]), "omega", 0.9)


# ---------------------------------------------------------------------- rolling branches
def test_pure_rolling_branch_reaches_stop(rolling_orbit):
    """mu_s = 10 never slips: a branch in the damping c ends at ``stop`` on the linear
    response, without events."""
    br = continue_orbit(rolling_orbit, "c", 0.006, max_step=5e-4)
    assert isinstance(br, Branch) and br.param == "c"
    assert br.events == [(0.006, "end")] and br.values[-1] == 0.006
    assert np.all(np.diff(br.values) > 0) and len(br) >= 7
    _check_rolling_branch(br, np.ones(len(br), bool))
    assert np.all(br.pieces == 0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        br.values = br.values                    # type: ignore[misc]
    assert not br.values.flags.writeable
    # the orbit at a branch point, shot again, is the branch point (1e-12: rounding)
    assert scaled_distance(br.params_at(3), br.orbit(3).z, br.z[3]) < 1e-12


@pytest.mark.parametrize("start, stop, bracket", [(0.78, 0.86, (0.78, 0.8164)),
                                                  (0.86, 0.78, (0.8166, 0.86))])
def test_rolling_branch_in_omega_ends_at_the_closed_form_graze(start, stop, bracket):
    """At mu_s = 0.01 the rolling orbit exists outside a band around the rolling
    resonance; continued toward it the branch is the linear response and ends where
    ``max |P_r| = mu_s m g``."""
    base = DiskParams.thesis(omega=start, mu_s=0.01)
    br = continue_orbit(find_periodic_orbit(base), "omega", stop)
    kinds = [k for _, k in br.events]
    assert kinds == ["grazing", "end"]
    _check_rolling_branch(br, np.ones(len(br), bool))
    expected = _closed_form_graze(base, "omega", *bracket)
    # 1e-9: the bisection bracket is LOCATE_TOL = 1e-10 wide; the exact solver decides
    # roll or slip on |P_r| to rounding (~1e-16 relative, i.e. ~1e-18 in omega here)
    assert abs(br.events[0][0] - expected) < 1e-9
    assert LOCATE_TOL <= 1e-9
    # the last point is within the bracket of the graze and still just rolls
    assert abs(br.values[-1] - expected) < 1e-9
    assert _grazing_margin(br.params_at(len(br) - 1)) < 0.0
    # a finite slip starts at once past it: the rolling orbit does not persist
    assert "does not persist" in br.notes[0] and "end" not in br.notes[0][:3]


def test_rolling_branch_in_forcing_amplitude_ends_at_the_closed_form_graze():
    base = DiskParams.thesis(omega=0.80, mu_s=0.01)
    br = continue_orbit(find_periodic_orbit(base), "F", 0.02, jump=False)
    assert [k for _, k in br.events] == ["grazing", "end"]
    assert br.events[0][0] == br.events[1][0]
    _check_rolling_branch(br, np.ones(len(br), bool))
    expected = _closed_form_graze(base, "F", 0.003, 0.02)
    # 1e-9 absolute in F [N], as above (the response is linear in F)
    assert abs(br.events[0][0] - expected) < 1e-9
    assert np.all(np.diff(br.values) > 0)


# ---------------------------------------------------------------------- roll-slip, mu_s = 0.004
@pytest.fixture(scope="module")
def branch_004():
    o = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004))
    return continue_orbit(o, "omega", 0.86)


def _event(br: Branch, kind: str) -> float:
    vals = [v for v, k in br.events if k == kind]
    assert len(vals) == 1, br.events
    return vals[0]


def test_004_fold_confirmed_by_the_multipliers(branch_004):
    br = branch_004
    w_fold = _event(br, "fold")
    first = br.pieces == 0
    v = br.values[first]
    i = int(np.argmax(v))                      # the turning point of the branch
    assert 0 < i < int(first.sum()) - 1
    # the event lies between the two points around the turn (the quadratic vertex)
    assert v[i - 1] <= w_fold + 1e-12 and max(v[i], v[i + 1]) <= w_fold + 1e-9
    # a real multiplier through +1: the one nearest to 1 is real and < 1 before, > 1
    # after the turn
    def near_one(m):
        return m[np.argmin(np.abs(m - 1.0))]
    before, after = near_one(br.multipliers[i - 1]), near_one(br.multipliers[i + 1])
    assert before.imag == 0.0 and after.imag == 0.0
    assert before.real < 1.0 < after.real
    assert br.stable[i - 1] and not br.stable[i + 1]
    assert all(br.stable[:i]) and not any(br.stable[i + 1:int(first.sum())])


def test_004_period_doubling_confirmed_by_the_multipliers(branch_004):
    br = branch_004
    w_pd = _event(br, "period_doubling")
    first = np.flatnonzero(br.pieces == 0)
    neg = [min(m.real for m in br.multipliers[j] if m.imag == 0.0) for j in first]
    j = next(n for n in range(1, len(neg)) if neg[n] < -1.0)
    # a real multiplier through -1 between points j-1 and j, the event between them
    assert neg[j - 1] > -1.0 > neg[j]
    lo, hi = sorted((br.values[first[j - 1]], br.values[first[j]]))
    assert lo <= w_pd <= hi


def test_004_branch_grazes_and_jumps_to_the_rolling_orbit(branch_004):
    """The unstable roll-slip branch past the fold ends where its slip onset becomes
    tangential (the unstable multiplier grows without bound); the motion then lands on
    the rolling orbit, which coexists with the stable roll-slip orbit up to the fold."""
    br = branch_004
    w_g = _event(br, "grazing")
    w_fold = _event(br, "fold")
    last0 = int(np.flatnonzero(br.pieces == 0)[-1])
    assert abs(br.multipliers[last0][0]) > 1e3
    assert abs(br.values[last0] - w_g) < 1e-8
    assert "jumps" in br.notes[[k for _, k in br.events].index("grazing")]
    rolling = br.pieces == 1
    assert rolling.sum() >= 10 and br.events[-1] == (0.86, "end")
    _check_rolling_branch(br, rolling)
    # coexistence: the rolling orbit exists above its closed-form graze, the stable
    # roll-slip orbit up to the fold, and w_g lies between them
    base = DiskParams.thesis(omega=0.83, mu_s=0.004)
    w_roll = _closed_form_graze(base, "omega", 0.8166, 0.86)
    assert w_roll < w_g < w_fold
    w = 0.5 * (w_roll + w_g)
    p = base.replace(omega=w)
    i = int(np.argmin(np.where(br.stable & (br.pieces == 0), np.abs(br.values - w), np.inf)))
    rs = find_periodic_orbit(p, z0=br.z[i])
    ro = find_periodic_orbit(p, z0=_linear_steady_state(p, 0.0))
    assert rs.stable and rs.slips_per_period == 1.0
    assert ro.stable and ro.regime_sequence == ("roll",)
    assert scaled_distance(p, rs.z, ro.z) > 1e-2


@pytest.mark.slow
def test_004_grazing_values_do_not_depend_on_the_section():
    """The same orbits seen at the section phase 0.36: the graze of the unstable branch
    (a tangential onset, located by the zero of the onset rate) and the PD/fold agree;
    the section crosses the slip's start on the way down (the sequence seen from the
    section changes, the orbit does not: no event)."""
    base = DiskParams.thesis(omega=0.815, mu_s=0.004)
    o0, o36 = (find_periodic_orbit(base, phase=ph) for ph in (0.0, 0.36))
    up0, up36 = (continue_orbit(o, "omega", 0.83) for o in (o0, o36))
    # 1e-9: tangential onsets are placed by the onset-rate secant (measured 5e-12 apart
    # here, 1.1e-10 on the way down)
    assert abs(_event(up0, "grazing") - _event(up36, "grazing")) < 1e-9
    # 1e-9: folds and period doublings are refined on the branch to an arclength
    # bracket of 1e-11 (measured 1e-16 apart)
    for kind in ("fold", "period_doubling"):
        assert abs(_event(up0, kind) - _event(up36, kind)) < 1e-9
    down0, down36 = (continue_orbit(o, "omega", 0.80) for o in (o0, o36))
    for kind in ("grazing", "period_doubling"):
        assert abs(_event(down0, kind) - _event(down36, kind)) < 1e-9
    seqs = set(down36.sequences[: int(np.sum(down36.pieces == 0))])
    assert {("roll", "slip-", "roll"), ("slip-", "roll", "slip-")} <= seqs
    assert [k for _, k in down36.events] == [k for _, k in down0.events]


def test_sequence_change_at_the_section_is_crossed_and_checked_by_shooting():
    """Phase 0.36: at omega ~0.81388 the slip's start passes the section, the section
    point goes from rolling (2-D map) to slipping (3-D map).  Points on both sides
    agree with orbits shot from the end of a transient from rest."""
    base = DiskParams.thesis(omega=0.815, mu_s=0.004)
    br = continue_orbit(find_periodic_orbit(base, phase=0.36), "omega", 0.8130,
                        max_step=2e-4)
    assert br.events == [(0.8130, "end")] and np.all(br.pieces == 0)
    change = [i for i in range(1, len(br)) if br.sequences[i] != br.sequences[i - 1]]
    assert change
    i = change[0]
    assert br.sequences[i - 1] == ("roll", "slip-", "roll")
    assert br.sequences[-1] == ("slip-", "roll", "slip-")
    for j in (max(i - 3, 0), len(br) - 1):      # one point on each side
        p = br.params_at(j)
        shot = find_periodic_orbit(p, phase=0.36, transient_periods=600)
        # the run from rest may settle on the orbit or on its mirror image
        d = min(scaled_distance(p, shot.z, br.z[j]),
                scaled_distance(p, shot.mirror_partner().z, br.z[j]))
        # 1e-10: two converged exact orbits (residual <= 1e-11 times ~10 conditioning)
        assert d < 1e-10
        assert shot.manifold == ("roll" if j < i else "slip")
        assert shot.stable == bool(br.stable[j]) and shot.slips_per_period == 1.0


def test_max_points_ends_the_branch(rolling_orbit):
    br = continue_orbit(rolling_orbit, "omega", 0.9, max_points=3)
    assert len(br) == 3 and br.events[-1][1] == "end" and "max_points" in br.notes[-1]
    assert br.values[0] == 0.80 and np.all(np.diff(br.values) > 0)


def test_continuous_regime_change_at_mu_s_equal_mu_k_checked_by_shooting():
    """With mu_s = mu_k a slip starts with zero contact acceleration and grows from zero
    length: past the rolling orbit's graze the orbit persists, with two short slips per
    period.  The branch crosses the change at the closed-form graze, and points on either
    side are the orbits shot from the end of a transient from rest."""
    base = DiskParams.thesis(omega=0.80, mu_s=0.003, F=0.001)
    br = continue_orbit(find_periodic_orbit(base), "F", 0.006)
    assert [k for _, k in br.events] == ["grazing", "end"]
    assert "continues" in br.notes[0] and np.all(br.pieces == 0)
    # 1e-9 absolute in F [N]: the bisection bracket is 1e-10 wide (measured 7e-12 off)
    assert abs(br.events[0][0] - _closed_form_graze(base, "F", 0.002, 0.006)) < 1e-9
    rolling = np.array([s == ("roll",) for s in br.sequences])
    i = int(np.argmin(rolling))                  # the first point past the graze
    assert rolling[:i].all() and not rolling[i:].any()
    _check_rolling_branch(br, rolling)
    assert set(br.sequences[i:]) == {("roll", "slip-", "roll", "slip+", "roll")}
    assert np.all(br.slips_per_period[i:] == 2.0) and br.stable.all()
    # the orbit moves continuously through the change: the multipliers on the two
    # sides of it differ by O(step) (1e-6: the bracket is 1e-10 wide)
    np.testing.assert_allclose(np.sort_complex(br.multipliers[i]),
                               np.sort_complex(br.multipliers[i - 1]), rtol=0, atol=1e-6)
    assert scaled_distance(br.params_at(i), br.z[i], br.z[i - 1]) < 1e-6
    for j in (i - 3, len(br) - 1):             # one point on each side
        p = br.params_at(j)
        shot = find_periodic_orbit(p, transient_periods=600)
        # 1e-10: two converged exact orbits (residual <= 1e-11, conditioning ~10)
        assert scaled_distance(p, shot.z, br.z[j]) < 1e-10
        assert shot.regime_sequence == br.sequences[j]
