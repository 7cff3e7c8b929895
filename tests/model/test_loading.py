"""The loading fields of DiskParams (F_mean, harmonics, N_mean, normal_harmonics), the
loading's force functions and the rulebook's moving friction limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.model import forces, packed, rules, switching
from rollslip_analytic.model.load_terms import MAX_HARMONICS
from rollslip_analytic.model.regimes import Regime

BASE = DiskParams.thesis(omega=0.815, mu_s=0.004)
GAIT = BASE.replace(F_mean=0.0005, harmonics=[(3, 0.0007, 0.4), (2, 0.001, -1.1)],
                    N_mean=9.0, normal_harmonics=[(2, 1.5, 0.3), (1, 0.8, 0.0)])


# ------------------------------------------------------------------ validation
@pytest.mark.parametrize("changes, words", [
    (dict(harmonics=[(1, 0.001, 0.0)]), "j=1 term and F=0.003"),
    (dict(harmonics=[(0, 0.001, 0.0)]), "harmonics[0]: the harmonic number j must be >= 1"),
    (dict(harmonics=[(2.0, 0.001, 0.0)]), "must be an integer >= 1, got 2.0"),
    (dict(harmonics=[(True, 0.001, 0.0)]), "got True (bool)"),
    (dict(harmonics=[(2, 0.001, 0.0), (2, 0.002, 0.0)]), "harmonic j=2 is given twice"),
    (dict(harmonics=[(2, math.nan, 0.0)]), "harmonics[0] amplitude must be finite"),
    (dict(harmonics=[(2, 0.001)]), "harmonics[0] must be a triple"),
    (dict(harmonics="2,1,0"), "harmonics must be a sequence"),
    (dict(normal_harmonics=[(2, 1.0, math.inf)]), "normal_harmonics[0] phase must be finite"),
    (dict(N_mean=0.0), "N_mean must be > 0, got 0.0"),
    (dict(N_mean="9"), "N_mean must be a real number"),
    (dict(F_mean=math.nan), "F_mean must be finite"),
    (dict(N_mean=2.0, normal_harmonics=[(1, 1.5, 0.0), (2, 1.0, 0.0)]),
     "must stay positive; with N_mean=2.0"),
    (dict(normal_harmonics=[(1, 9.81, 0.0)]), "it is 0.0 at omega t"),
    (dict(harmonics=[(j, 1e-4, 0.0) for j in range(2, MAX_HARMONICS + 3)]), "at most 16"),
    (dict(omega=0.0, harmonics=[(2, 0.001, 0.0)]), "need omega > 0"),
])
def test_bad_loading_is_refused_naming_the_field(changes, words):
    with pytest.raises(ValueError) as err:
        BASE.replace(**changes)
    assert words in str(err.value)


def test_a_positive_load_whose_swing_exceeds_its_mean_is_accepted():
    # 2 + sin(u) - sin(2u) stays above 0.24 although sum |B_j| = 2 = N_mean; and a
    # load that dips to +0.01 at one phase (u = -pi/2) is proved positive on a grid
    for nh in ([(1, 1.0, 0.0), (2, -1.0, 0.0)], [(1, 1.0, 0.0), (2, 0.99, math.pi / 2)]):
        p = BASE.replace(N_mean=2.0, normal_harmonics=nh)
        u = np.linspace(0.0, 2 * math.pi, 200_001)
        assert np.min(2.0 + sum(b * np.sin(j * u + ps) for j, b, ps in nh)) > 0.0
        assert p.varying_load
    # 2 + sin(u) + cos(2u) touches 0 exactly at u = -pi/2: refused
    with pytest.raises(ValueError, match="must stay positive|within rounding of zero"):
        BASE.replace(N_mean=2.0, normal_harmonics=[(1, 1.0, 0.0), (2, 1.0, math.pi / 2)])


def test_loading_is_normalised_and_round_trips():
    assert GAIT.harmonics == ((2, 0.001, -1.1), (3, 0.0007, 0.4))      # sorted by j
    assert GAIT.normal_harmonics == ((1, 0.8, 0.0), (2, 1.5, 0.3))
    assert not GAIT.single_harmonic and GAIT.varying_load
    assert DiskParams.from_dict(GAIT.to_dict()) == GAIT
    assert GAIT.replace(c=0.004).harmonics == GAIT.harmonics
    assert hash(GAIT) == hash(DiskParams.from_dict(GAIT.to_dict()))
    # the single-harmonic model's dict is what it always was
    assert set(BASE.to_dict()) == set(BASE.to_dict()) - {"F_mean", "harmonics"}
    assert BASE.single_harmonic and not BASE.varying_load and BASE.N_mean is None
    assert BASE.normal_load == BASE.m * BASE.g
    assert GAIT.static_limit == GAIT.mu_s * 9.0 and GAIT.kinetic_force == GAIT.mu_k * 9.0
    # j = 1 in place of F
    assert BASE.replace(F=0.0, harmonics=[(1, 0.003, 0.2)]).harmonics == ((1, 0.003, 0.2),)


def test_packed_vector_layout():
    P = packed.params_vector(GAIT)
    assert P[packed.N_FH] == 2 and P[packed.N_NH] == 2 and P[packed.N_MEAN] == 9.0
    assert P[packed.F_MEAN] == 0.0005
    assert tuple(P[packed.shear_term(1):packed.shear_term(1) + 3]) == (3.0, 0.0007, 0.4)
    o = packed.normal_term(P, 1)
    assert tuple(P[o:o + 5]) == (2.0, 1.5, 0.3, math.sin(0.3), math.cos(0.3))
    assert P.size == packed.HARM + 4 * packed.TERM
    P0 = packed.params_vector(BASE)
    assert P0.size == packed.HARM and P0[packed.N_FH] == 0 and P0[packed.N_NH] == 0


# ------------------------------------------------------------------ the force functions
def _direct_shear(p: DiskParams, t: float) -> float:
    f = p.F_mean + p.F * math.sin(p.omega * t)
    return f + sum(a * math.sin(j * p.omega * t + ph) for j, a, ph in p.harmonics)


def test_shear_and_normal_load_values_and_rates():
    t = np.linspace(0.0, 3 * GAIT.period, 41)
    for tt in t:
        f, fd, fdd, f3 = forces.shear_forcing(GAIT, tt)
        # the sum as written in the docs; rounding of a few terms of size 1e-3
        assert f == pytest.approx(_direct_shear(GAIT, tt), abs=1e-15)
        n, nd, ndd = forces.normal_load(GAIT, tt)
        direct = 9.0 + sum(b * math.sin(j * GAIT.omega * tt + ps)
                           for j, b, ps in GAIT.normal_harmonics)
        assert n == pytest.approx(direct, abs=1e-13) and n > 0.0
        # rates against central differences: truncation h^2/6 |a^(n+3)| <= h^2/6 *
        # sum |A_j| (j omega)^(n+3), doubled, plus rounding 4 eps |a^(n)| / h
        h = 1e-4
        fp, fm = forces.shear_forcing(GAIT, tt + h), forces.shear_forcing(GAIT, tt - h)
        npl, nmi = forces.normal_load(GAIT, tt + h), forces.normal_load(GAIT, tt - h)
        terms = [(GAIT.F, 1)] + [(a, j) for j, a, _ in GAIT.harmonics]
        nterms = [(b, j) for j, b, _ in GAIT.normal_harmonics]

        def tol(ts, n, size):
            trunc = h * h / 3 * sum(abs(a) * (j * GAIT.omega) ** (n + 3) for a, j in ts)
            return trunc + 4 * 2.2e-16 * size / h

        for order, (got, hi, lo) in enumerate(zip((fd, fdd, f3), fp, fm)):
            assert got == pytest.approx((hi - lo) / (2 * h), abs=tol(terms, order, 0.01))
        for order, (got, hi, lo) in enumerate(zip((nd, ndd), npl, nmi)):
            assert got == pytest.approx((hi - lo) / (2 * h), abs=tol(nterms, order, 12.0))
        assert forces.kinetic_friction(GAIT, tt) == GAIT.mu_k * n


def test_compiled_loading_equals_the_interpreted_one_bit_for_bit():
    P = packed.params_vector(GAIT)
    for tt in np.linspace(0.0, 2 * GAIT.period, 17):
        assert rules.shear_rates(P, tt) == forces.shear_forcing(GAIT, tt)
        n, nd, ndd = forces.normal_load(GAIT, tt)
        assert rules.threshold_rates(P, tt) == (GAIT.mu_s * n, GAIT.mu_s * nd, GAIT.mu_s * ndd)
    P0 = packed.params_vector(BASE)
    for tt in (0.0, 1.3, 77.7):
        # the single-harmonic forcing exactly as the rulebook always computed it
        w = BASE.omega
        fs = BASE.F * math.sin(w * tt)
        assert rules.shear_rates(P0, tt)[:3] == (fs, BASE.F * w * math.cos(w * tt), -fs * (w * w))
        assert rules.threshold_rates(P0, tt) == (BASE.static_limit, 0.0, 0.0)
        assert forces.kinetic_friction(BASE, tt) == BASE.kinetic_force


# ------------------------------------------------------------------ the moving friction limit
def test_tie_rule_compares_the_rate_with_the_limits_rate():
    # |P_r| falling but the limit falling faster: the gap grows, so it slips
    assert switching.tie_decision(0.05, -0.01, -0.02) is Regime.SLIP_POS
    assert switching.tie_decision(-0.05, 0.01, -0.02) is Regime.SLIP_NEG
    # |P_r| rising slower than the limit: rolls
    assert switching.tie_decision(0.05, 0.01, 0.02) is Regime.ROLL
    # a constant limit: the old rule (signs only)
    assert switching.tie_decision(0.05, 1e-300, 0.0) is Regime.SLIP_POS
    assert switching.tie_decision(0.05, -1e-300) is Regime.ROLL
    assert switching.tie_decision(0.0, 0.0) is Regime.ROLL


def test_contact_decision_uses_the_limit_at_that_instant():
    p = BASE.replace(N_mean=9.81, normal_harmonics=[(1, 4.0, 0.0)])
    # find a rolling state with |P_r| between the lowest and the highest limit
    t_lo = 1.5 * math.pi / p.omega          # N(t) = 9.81 - 4 there
    t_hi = 0.5 * math.pi / p.omega          # N(t) = 9.81 + 4
    x = p.L - 0.05 / (p.one_minus_gamma * p.k)      # P_r = 0.05 with F sin = 0 ... approx
    for t, expect in ((t_lo, Regime.SLIP_POS), (t_hi, Regime.ROLL)):
        Pr = forces.rolling_force(p, t, x, 0.0)
        lim = p.mu_s * forces.normal_load(p, t)[0]
        assert (abs(Pr) > lim) == (expect is not Regime.ROLL)
        assert switching.contact_decision(p, t, x, 0.0) is expect


def test_constant_normal_load_is_the_model_with_g_replaced():
    T = BASE.period
    a = solve(BASE.replace(N_mean=9.0), 60 * T)
    b = solve(BASE.replace(g=9.0), 60 * T)
    assert len(a.segments) == len(b.segments)
    assert [s.regime for s in a.segments] == [s.regime for s in b.segments]
    ta = np.array([s.t_end for s in a.segments])
    tb = np.array([s.t_end for s in b.segments])
    # mu_k N / m against mu_k (N / m): one rounding apart; a stable periodic orbit
    # keeps the switch times within a few ulps of t ~ 460 s (1e-13 s)
    assert np.max(np.abs(ta - tb)) <= 1e-11


def test_a_preload_is_the_model_with_the_spring_length_shifted():
    T = BASE.period
    shift = 0.0004 / BASE.k
    a = solve(BASE.replace(F_mean=0.0004), 60 * T, y0=(BASE.L + shift, 0.0, 0.0, 0.0))
    b = solve(BASE.replace(L=BASE.L + shift), 60 * T)
    assert [s.regime for s in a.segments] == [s.regime for s in b.segments]
    ta = np.array([s.t_end for s in a.segments])
    tb = np.array([s.t_end for s in b.segments])
    # F_mean - k (x - L) against -k (x - L'): a rounding of the spring force per step
    assert np.max(np.abs(ta - tb)) <= 1e-11
    ya, yb = a(a.t_end), b(b.t_end)
    assert np.max(np.abs(np.asarray(ya) - np.asarray(yb))) <= 1e-11


def test_exact_solver_solves_harmonics_and_a_varying_load():
    # (the kernel refused them until issue 13's exact kernel; tests/exact/test_harmonics*.py
    # check its accuracy)
    sol = solve(GAIT, 10.0)
    assert sol.t_end == 10.0 and sol.n_segments >= 1
