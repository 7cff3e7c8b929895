"""The strategies reach the corners the switching rules care about.

Releases exactly on the friction limit (including ``c = 0``, ``F = 0``,
``mu_s == mu_k``), ``mu_s = mu_k = 0`` and initial contact velocities just beyond
the rulebook's zero (``docs/model.md``, section 6).  A corner that fails for a
reason outside the suite goes into ``PENDING_CORNERS``
(``rollslip_analytic/check/properties/strategies.py``) with a strict-xfail fixed
example here, so the day its fix lands this file says so; none is pending now.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings

from rollslip_analytic import DiskParams, Regime, solve
from rollslip_analytic.check import properties as P
from rollslip_analytic.check.properties import strategies as S
from rollslip_analytic.model import forces
from rollslip_analytic.model.switching import EPS, VC_ZERO_ULPS, initial_regime, vc_is_zero

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")
METHOD = P.Method(solve)


def _draw_ci(strategy, examples=None):
    """The examples the ``ci`` profile (40, derandomized) draws, or ``examples`` of
    them with the same settings, whatever profile the run has loaded (a random
    profile's first draws may hold no corner at all)."""
    seen = []

    @given(strategy)
    def collect(case):
        seen.append(case)

    ci = settings.get_profile("ci")
    collect = settings(ci, max_examples=examples or ci.max_examples)(collect)
    collect()
    return seen


@pytest.mark.parametrize("changes", [{}, {"c": 0.0}, {"F": 0.0}, {"mu_k": 0.3},
                                     {"c": 0.0, "F": 0.0, "mu_k": 0.3}])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_release_on_limit_is_on_the_limit(changes, sign):
    p = DiskParams(m=1.3, R=0.7, k=2.9, c=0.4, L=3.1, F=0.8, omega=1.7, mu_s=0.3, mu_k=0.1,
                   I=0.2).replace(**changes)
    t0 = 2.5
    y0 = P.strategies.release_on_limit(p, t0, sign)
    Pr = forces.rolling_force(p, t0, y0[0], 0.0)
    assert y0[1:] == (0.0, 0.0, 0.0)
    # as exact as float64 allows: within one ulp-step of x of the limit
    step = (1.0 - 0.0) * p.one_minus_gamma * p.k * math.ulp(y0[0])
    assert abs(sign * Pr - p.static_limit) <= step + 2 * EPS * p.static_limit


def test_tiny_contact_velocity_is_beyond_the_rulebooks_zero():
    p = DiskParams(m=1.0, R=0.3, k=1.0, c=0.1, L=1.0, F=0.5, omega=0.7, mu_s=0.4, mu_k=0.2)
    for r in (2 * VC_ZERO_ULPS * EPS, -2 * VC_ZERO_ULPS * EPS, 1e-13, -1e-12):
        y = S._tiny_vc_state(p, 1.0, 0.37, 0.0, r)
        vc = y[1] - p.R * y[3]
        rel = abs(vc) / max(abs(y[1]), p.R * abs(y[3]))
        assert not vc_is_zero(p, y[1], y[3]), r
        assert rel <= 1.1e-12 and math.copysign(1.0, vc) == math.copysign(1.0, r), (r, rel)
        assert initial_regime(p, 0.0, y).sign == (1 if r > 0 else -1)


def _is_limit(case) -> bool:
    return case.label.endswith("y0:limit/t0:zero") or "/y0:limit/" in case.label


def test_ci_profile_reaches_the_limit_release():
    """The ci profile's 40 derandomized examples include a release on the limit, and
    200 examples include several, some with c = 0, F = 0 or mu_s == mu_k (1 in 6 of
    the draws; the first examples hypothesis draws are its simplest, so 40 see few)."""
    assert any(_is_limit(c) for c in _draw_ci(S.cases()))
    limit = [c for c in _draw_ci(S.cases(), examples=200) if _is_limit(c)]
    assert len(limit) >= 3, len(limit)
    assert any(c.params.F == 0.0 or c.params.c == 0.0 or c.params.mu_s == c.params.mu_k
               for c in limit)


def test_strategies_reach_the_pending_corners_when_enabled(monkeypatch):
    """Enabled, the pending corners come up in 200 examples (a derandomized run of 40
    may or may not meet them: they are 1 in 4 of their draws)."""
    monkeypatch.setattr(S, "PENDING_CORNERS", frozenset())
    seen = _draw_ci(S.cases(), examples=200)
    labels = [c.label for c in seen]
    frictionless = [c for c in seen if "mu_s:zero" in c.label]
    assert len(frictionless) >= 2 and all(c.params.mu_s == c.params.mu_k == 0.0
                                          for c in frictionless)
    assert sum("y0:vc_tiny" in lab for lab in labels) >= 2


def test_pending_corners_are_not_drawn_by_default():
    assert S.PENDING_CORNERS <= {"mu_s_zero", "vc_tiny"}
    seen = _draw_ci(S.cases())
    for c in seen:
        if "mu_s_zero" in S.PENDING_CORNERS:
            assert "mu_s:zero" not in c.label
        if "vc_tiny" in S.PENDING_CORNERS:
            assert "vc_tiny" not in c.label


# ---------------------------------------------------------------------------- fixed examples
def _limit_case(**changes):
    p = DiskParams(m=1.0, R=1.0, k=1.6487212707001282, c=0.3, L=0.8052538365004472, F=0.4,
                   omega=0.9, mu_s=0.1353352832366127, mu_k=0.05, I=0.5, g=9.81).replace(**changes)
    return P.Case(p, 12.0, S.release_on_limit(p, 0.0, 1.0), 0.0, label="limit")


@pytest.mark.parametrize("changes", [{}, {"c": 0.0, "F": 0.0, "mu_k": 0.1353352832366127},
                                     {"c": 0.0, "mu_k": 0.1353352832366127}],
                         ids=["generic", "c0-F0-equal", "c0-equal"])
@pytest.mark.parametrize("name", P.property_names())
def test_release_on_the_limit_holds_every_property(name, changes):
    P.PROPERTIES[name].check(_limit_case(**changes), METHOD)


#: Found by the mu_s = 0 corner: released at rest at x = L with omega = 0 (equilibrium,
#: P_r = 0 = mu_s m g); both solvers chattered instead of resting until the rulebook's
#: frictionless rule (roll only where P_r vanishes identically: here, for ever).
FRICTIONLESS_REST = P.Case(DiskParams(m=1.0, R=1.0, k=1.0, c=0.0, L=0.5087217860263683,
                                      F=0.5087217860263683, omega=0.0, mu_s=0.0, mu_k=0.0,
                                      I=0.5, g=16.95739286754561), 7.6952989809711845)


def test_frictionless_release_at_rest():
    P.check_continuity(FRICTIONLESS_REST, METHOD)
    sol = METHOD.run(FRICTIONLESS_REST)
    assert sol.regimes == (Regime.ROLL,) and sol.segments[0].y_end == (
        FRICTIONLESS_REST.params.L, 0.0, 0.0, 0.0)


#: Found by the vc_tiny corner: vc0 = 1e-12 of its terms; the rulebook and the exact
#: solver start slip+, solve_ode started slip- until it used the rulebook.
TINY_VC = P.Case(DiskParams(m=1.0, R=0.3329830460993666, k=1.2490690577762746,
                            c=17.306989325769475, L=93.03550076438493, F=1.9528447301443566,
                            omega=0.17328582830045633, mu_s=1.0, mu_k=0.035028926857748464,
                            I=0.11098864215594123, g=9.81), 185.6548083254062,
                 (84.46200142509997, 6.205148562549586, 0.912545186497228, 18.635028525439708))


def test_tiny_vc_case_is_a_slip_by_the_rulebook():
    assert initial_regime(TINY_VC.params, TINY_VC.t0, TINY_VC.y0).sign == 1
    assert METHOD.run(TINY_VC).segments[0].regime.sign == 1


def test_tiny_contact_velocity_agrees_with_the_numerical_solver():
    P.check_trajectory_agreement(TINY_VC, METHOD)


#: Found by the dev profile once mu_s = 0 was drawn: unforced, damped, frictionless,
#: released at x = 2L: it slips for ever with reversals while the amplitude decays to
#: 1e-9 L, where the velocity scale w |x - L| held the solvers to 1e-25 m/s (segment
#: agreement failed at 1.1e-8 on a 7e-17 m/s difference).  The velocity scale now
#: goes with the position scale's floor (check/scales.py).
FRICTIONLESS_DECAY = P.Case(DiskParams(m=1.0, R=1.0, k=1.0, c=1.0, L=0.0981, F=0.0, omega=0.0,
                                       mu_s=0.0, mu_k=0.0, I=0.5, g=9.81),
                            38.476494904855926, (0.1962, 0.0, 0.0, 0.0), 0.0,
                            label="frictionless decay")


@pytest.mark.parametrize("name", P.property_names())
def test_frictionless_decay_holds_every_property(name):
    P.PROPERTIES[name].check(FRICTIONLESS_DECAY, METHOD)
