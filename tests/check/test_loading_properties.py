"""The property suite under the general loading, without the exact kernel: the loading
strategies' validity, and the properties run with the numerical check ``solve_ode`` as
the method (the energy ledger with the work of F(t) and the friction mu_k N(t) |vc|,
the moving friction bound, the symmetries), plus wrong methods they must catch."""

from __future__ import annotations

import math

import pytest
from hypothesis import given

from rollslip_analytic import DiskParams
from rollslip_analytic.check import verify as V
from rollslip_analytic.check.numeric import solve_ode
from rollslip_analytic.check.properties import (LOADING_PROPERTIES, PROPERTIES, Case, Method,
                                                PropertyFailure, loading_cases,
                                                loading_numeric_cases, properties_for)
from rollslip_analytic.check.properties.loading import NORMAL_SWING_MAX
from rollslip_analytic.cli import verify as CV

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")

HARM = ((2, 0.05, 0.3), (3, 0.03, -1.0))
NORMAL = ((1, 3.0, 0.0), (2, 4.0, 0.7))
GAIT = DiskParams.thesis(omega=0.815, mu_s=0.01, F=0.15, F_mean=0.01, harmonics=HARM,
                         N_mean=9.0, normal_harmonics=NORMAL)
CASE = Case(GAIT, 6 * GAIT.period, None, 0.0, "gait")


def ode13(params, t_end, y0=None, t0=0.0):
    """solve_ode at rtol 1e-13 (module level: picklable)."""
    return solve_ode(params, t_end, y0=y0, t0=t0, rtol=1e-13)


ODE = Method(ode13, "ode")


@given(loading_cases())
def test_loading_strategy_draws_valid_loadings(case):
    p = case.params
    assert p.harmonics or p.normal_harmonics or p.F_mean != 0.0 or p.N_mean is not None \
        or "load:plain" in case.label
    swing = math.fsum(abs(b) for _, b, _ in p.normal_harmonics)
    # the drawn swing is at most 0.9 N_mean (plus the rounding of the weights' sum)
    assert swing <= NORMAL_SWING_MAX * p.normal_load * (1 + 1e-12)
    assert all(2 <= j <= 6 or (j == 1 and p.F == 0.0) for j, _, _ in p.harmonics)
    assert all(1 <= j <= 4 for j, _, _ in p.normal_harmonics)
    if p.omega == 0.0:
        assert not p.harmonics and not p.normal_harmonics
    if p.N_mean is not None:
        assert 0.5 * p.m * p.g * (1 - 1e-12) <= p.N_mean <= 2.0 * p.m * p.g * (1 + 1e-12)
    assert "/load:" in case.label
    # the reproduction snippet carries the loading fields: its parameters are these
    expr = case.solve_call().split("sol = solve(")[1].split(", t_end=")[0]
    assert eval(expr, {"DiskParams": DiskParams}) == p


@given(loading_numeric_cases())
def test_loading_numeric_cases_bound_the_spring_length(case):
    p = case.params
    mu_ref = p.mu_s if p.mu_s > 0 else 0.01
    y_nat = max(abs(p.F), mu_ref * p.m * p.g) / p.k
    limit = case.label.split("/limit:")[1].split("/")[0] if "/limit:" in case.label else ""
    if "F" in limit.split(","):
        # the "limit" corner sets F = 0 after L was drawn against the drawn F, at most
        # 100 times mu_s m g / (1 - gamma) (strategies.disk_params, "strong")
        y_nat = max(y_nat, 100.0 * mu_ref * p.m * p.g / (p.one_minus_gamma * p.k))
    assert p.L <= 30.0 * y_nat * (1 + 1e-9)          # drawn before the loading


def test_the_families_share_checks_and_tolerances():
    assert list(LOADING_PROPERTIES) == list(PROPERTIES)
    for name, pr in LOADING_PROPERTIES.items():
        assert pr.check is PROPERTIES[name].check and pr.tol == PROPERTIES[name].tol
    assert properties_for(False) is PROPERTIES and properties_for(True) is LOADING_PROPERTIES


@pytest.mark.parametrize("name", ["energy_segment", "energy_run", "friction_bound", "slip_sign",
                                  "continuity", "rolling_constraint", "mirror", "time_shift",
                                  "scaling", "exact_events"])
def test_properties_hold_for_the_ode_check_under_loading(name):
    """solve_ode (rtol 1e-13) on shear harmonics, a preload and N(t): the ledger closes
    to ~1e-12 of its terms (the integration's accuracy), far inside TOL_ENERGY, and the
    other checks hold at their tolerances."""
    out = LOADING_PROPERTIES[name].check(CASE, ODE)
    assert out.error <= LOADING_PROPERTIES[name].tol


def _constant_load(params, t_end, y0=None, t0=0.0):
    """A wrong method: it ignores the normal load's harmonics (friction mu_k N_mean)."""
    return ode13(params.replace(normal_harmonics=()), t_end, y0, t0)


def _no_harmonics(params, t_end, y0=None, t0=0.0):
    """A wrong method: it ignores the shear harmonics and the preload."""
    return ode13(params.replace(harmonics=(), F_mean=0.0), t_end, y0, t0)


@pytest.mark.parametrize("wrong, name", [(_constant_load, "energy_segment"),
                                         (_no_harmonics, "energy_segment"),
                                         (_constant_load, "friction_bound")])
def test_the_ledger_and_the_bound_catch_a_method_with_the_wrong_loading(wrong, name):
    with pytest.raises(PropertyFailure):
        LOADING_PROPERTIES[name].check(CASE, Method(wrong, "wrong"))


def test_verify_runs_the_loading_family_end_to_end_on_the_ode_check():
    rep = V.verify(examples=4, seed=1, properties=["energy_run", "friction_bound"],
                   progress=False, method=ode13, loading=True)
    assert rep.ok and rep.loading and "loading strategies" in rep.format()
    assert rep.to_dict()["loading"] is True
    assert all(st.examples == 4 for st in rep.properties.values())


def test_cli_flag_selects_the_loading_family(monkeypatch, capsys):
    seen = {}

    def fake_verify(**kwargs):
        seen.update(kwargs)
        return V.VerifyReport({}, kwargs["seed"], kwargs["examples"], None, 0.0,
                              kwargs["loading"])

    monkeypatch.setattr(CV, "verify", fake_verify)
    assert CV.main(["--loading", "--examples", "2", "--no-progress"]) == 0
    assert seen["loading"] is True and "loading strategies" in capsys.readouterr().out
    assert CV.main(["--examples", "2", "--no-progress"]) == 0
    assert seen["loading"] is False


@given(loading_cases())
def test_starts_on_the_limit_follow_the_moving_limit(case):
    from rollslip_analytic.model import forces
    if "+on_limit" not in case.label:
        return
    p = case.params
    x, v = case.y0[:2]
    lim = p.mu_s * forces.normal_load(p, case.t0)[0]
    pr = forces.rolling_force(p, case.t0, x, v)
    # within the drawn offset (<= 1e-6) plus the few ulps x can resolve
    assert abs(abs(pr) - lim) <= 1e-6 * lim + 1e-9 * (abs(pr) + lim)
    assert case.y0[3] == v / p.R


def _kernel_has_harmonics() -> bool:
    from rollslip_analytic import solve
    try:
        solve(GAIT, 0.1)
    except NotImplementedError:
        return False
    return True


@pytest.mark.parametrize("name", list(LOADING_PROPERTIES))
def test_loading_family_on_the_exact_kernel(name):
    """Every property on the loading strategies with the exact solver (10 examples
    each, ~0.1-1.4 s per property with the kernel of s5-kernel13); skipped until the
    exact kernel solves harmonics and N(t)."""
    from hypothesis import settings

    from rollslip_analytic import solve
    if not _kernel_has_harmonics():
        pytest.skip("the exact kernel does not solve harmonics yet")
    prop = LOADING_PROPERTIES[name]

    @settings(max_examples=10)
    @given(prop.strategy())
    def run(case):
        prop.check(case, Method(solve))

    run()


#: Counterexamples of ``rollslip verify --loading --examples 10000 --seed 2026`` (at
#: 1bce579), kept as fixed examples of every loading property.
LOADING_COUNTEREXAMPLES = {
    # `segment_agreement`, `trajectory_agreement` after 290 (EventSearchError): frictionless,
    # undamped, x' = F omega / k with vc0 one rounding off zero; after a slow reversal vc
    # stays inside its rounding (fixed by the Taylor start, exact/_start.py)
    "slow_frictionless_reversal": (
        DiskParams(m=1.0, R=1.0, k=1.0, c=0.0, L=0.2943, F=0.2943, omega=1.0, mu_s=0.0,
                   mu_k=0.0, I=0.5, g=9.81),
        6.283185307179586, (0.2943, 0.2943, 0.0, 0.2942999999999986)),
    # `energy_segment` after 9141: frictionless, undamped, one shear harmonic, L = 43.7 and a
    # motion of ~5e-6 m: the ledger (1.5e-11 J) differed by 1.8e-20 J, below the ulps of x
    # itself in the spring energy, which the allowance now counts
    "ledger_at_a_large_spring_length": (
        DiskParams(m=1.0, R=1.0, k=1.0, c=0.0, L=43.677992723888295, F=0.0,
                   omega=1.0067379469990854, mu_s=0.0, mu_k=0.0, I=0.5, g=9.81,
                   harmonics=((2, 0.00019829778018308532, 0.0),)),
        6.241132884588977, (43.677992723888295, 0.0, 0.0, 0.0)),
}


@pytest.mark.parametrize("name", list(LOADING_PROPERTIES))
@pytest.mark.parametrize("key", sorted(LOADING_COUNTEREXAMPLES))
def test_loading_counterexamples(key, name):
    from rollslip_analytic import solve
    p, t_end, y0 = LOADING_COUNTEREXAMPLES[key]
    LOADING_PROPERTIES[name].check(Case(p, t_end, y0, 0.0, key), Method(solve))
