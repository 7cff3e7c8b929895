"""The referee's excuses, tested on their own with constructed inputs.

The property suite excuses a disagreement between two solutions only for a tie at
the tie band, an ill-conditioned (near-tangent) exit judged by the mpmath twin, a
"numeric-arming" onset at a segment start, and beyond the reproducible horizon.
Each excuse is tested here on inputs built by hand (a frictional oscillator whose
rolling force peaks at a chosen multiple of ``mu_s m g``), positively and
negatively; then every negative test is run against deliberately lenient referees
(mutants) and at least one must fail for each: a referee that excuses too much
cannot pass this file.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, Regime, solve
from rollslip_analytic.check.numeric import SUBSTEPS_PER_PERIOD
from rollslip_analytic.check.properties import Method, PropertyFailure, referee, tolerances
from rollslip_analytic.check.properties.cases import Case
from rollslip_analytic.check.properties.horizon import reproducible_prefix
from rollslip_analytic.check.properties.measures import sol_scales
from rollslip_analytic.check.properties.referee import Frame
from rollslip_analytic.model.switching import TIE_BAND
from rollslip_analytic.solution import EndReason

#: Undamped, unforced, rolling: ``x - L = (v0/w) sin(w t)``, ``P_r = -(1/3) k (x - L)``
#: (``1 - gamma = 1/3`` for the uniform disk), so ``|P_r|`` peaks at ``(1/3) k |v0|/w``
#: at ``t* = pi/(2w)``.
P = DiskParams(m=1.0, R=1.0, k=1.0, c=0.0, L=1.0, F=0.0, omega=0.0, mu_s=0.1, mu_k=0.05, I=0.5)
W = P.w_roll
T_STAR = math.pi / (2.0 * W)
LIM = P.static_limit
S = np.array([1.0, 1.0, 1.0, 1.0])   # state scales (only S[1] matters, for slips)
METHOD = Method(solve)


def _peak_start(delta: float):
    """Rolling start at ``x = L`` whose ``|P_r|`` peaks at ``(1 + delta) mu_s m g``."""
    v0 = -3.0 * W * LIM * (1.0 + delta) / P.k
    return (P.L, v0, 0.0, v0 / P.R)


def _roots(delta: float):
    """The two crossings of ``|P_r| = mu_s m g`` around the peak (``delta > 0``)."""
    a = math.asin(1.0 / (1.0 + delta)) / W
    return a, math.pi / W - a


def _judge(delta, t_a, a_ev, t_b, b_ev, names=("analytic", "numeric"), y0=None, t0=0.0):
    y0 = _peak_start(delta) if y0 is None else y0
    return referee.adjudicate_event(P, Regime.ROLL, t0, y0, t_a, a_ev, t_b, b_ev, S, names=names,
                            tol_t=1e-8)


# ---------------------------------------------------------------------------- tie band
def test_switch_is_tie_inside_the_band():
    for d in (0.0, 0.5 * TIE_BAND, -0.5 * TIE_BAND):
        y = (P.L - 3.0 * LIM * (1.0 + d) / P.k, 0.0, 0.0, 0.0)
        assert referee.switch_is_tie(P, 0.0, y), d


def test_switch_is_not_a_tie_outside_the_band():
    """Negative: 3 bands away from mu_s m g on either side is a decision, not a tie."""
    for d in (3.0 * TIE_BAND, -3.0 * TIE_BAND, 0.5):
        y = (P.L - 3.0 * LIM * (1.0 + d) / P.k, 0.0, 0.0, 0.0)
        assert not referee.switch_is_tie(P, 0.0, y), d


# ---------------------------------------------------------------------------- exit events
def test_matching_exits_are_a_match():
    t1, _ = _roots(1e-6)
    v = _judge(1e-6, t1, True, t1 * (1 + 1e-12), True)
    assert v.ok and v.kind == "match"


def test_grazing_touch_inside_the_band_is_a_tie():
    """The peak overshoots by 0.3 band: one solver stops there, the other need not."""
    v = _judge(0.3 * TIE_BAND, T_STAR, True, 2.0 * T_STAR, False)
    assert v.ok and v.kind == "tie", v


def test_near_tangent_exit_is_ill_conditioned():
    """Both stop near a peak within the band, 1e-6 of a period apart: both are roots."""
    v = _judge(0.3 * TIE_BAND, T_STAR * (1 - 1e-6), True, T_STAR * (1 + 1e-6), True)
    assert v.ok and v.kind == "ill-conditioned", v


def test_missed_real_crossing_fails():
    """Negative: the overshoot is 1e-6 (a thousand bands); missing it is a failure."""
    t1, _ = _roots(1e-6)
    v = _judge(1e-6, t1, True, 2.0 * T_STAR, False)
    assert not v.ok and v.kind == "missed-crossing", v


def test_two_roots_of_a_real_excursion_are_not_ill_conditioned():
    """Negative: the two crossings of a real excursion are both roots, but the exit
    function leaves the band between them: the later one missed the first."""
    t1, t2 = _roots(1e-6)
    v = _judge(1e-6, t1, True, t2, True)
    assert not v.ok and v.kind == "missed-crossing", v


def test_event_that_is_not_a_root_fails():
    """Negative: an exit reported halfway up, where |P_r| is 30 % below the limit."""
    v = _judge(1e-6, 0.5 * T_STAR, True, 2.0 * T_STAR, False)
    assert not v.ok and v.kind == "false-event", v


def test_horizon_before_the_other_event_fails():
    """Negative (the horizon rule): a run that ends at its horizon before the other
    run's real exit cannot excuse the difference."""
    t1, _ = _roots(1e-6)
    v = _judge(1e-6, 0.5 * t1, False, t1, True)
    assert not v.ok and v.kind == "horizon", v


# ---------------------------------------------------------------------------- numeric arming
def _arming_start():
    """Rolling at the limit (``P_r = mu_s m g``), moving outward: the exit function
    starts at 0 and rises at once."""
    return (P.L - 3.0 * LIM / P.k, -0.3, 0.0, -0.3)


def test_numeric_may_miss_an_onset_at_the_segment_start():
    y0 = _arming_start()
    v = _judge(0.0, 1e-12, True, 2.0 * T_STAR, False, y0=y0)
    assert v.ok and v.kind == "numeric-arming", v


def test_only_the_numeric_solver_has_the_arming_excuse():
    """Negative: the same miss by any other solver is a missed crossing."""
    y0 = _arming_start()
    v = _judge(0.0, 1e-12, True, 2.0 * T_STAR, False, names=("analytic", "other"), y0=y0)
    assert not v.ok and v.kind == "missed-crossing", v


def test_arming_needs_the_exit_function_at_zero_at_the_start():
    """Negative: starting 1e-6 inside the cone, the onset is a real crossing that the
    numerical solver's arming rule does see."""
    x0 = P.L - 3.0 * LIM * (1.0 - 1e-6) / P.k
    y0 = (x0, -0.3, 0.0, -0.3)
    t1 = 1e-6 * LIM / (P.one_minus_gamma * P.k * 0.3)   # first-order root
    from rollslip_analytic.check.highprec import hp_event_time
    t1 = float(hp_event_time(P, Regime.ROLL, 0.0, y0, t_guess=t1).t)
    dt_cap = 2.0 * math.pi / math.sqrt(P.k / P.m) / SUBSTEPS_PER_PERIOD
    assert t1 < dt_cap
    v = _judge(0.0, t1, True, 2.0 * T_STAR, False, y0=y0)
    assert not v.ok and v.kind == "missed-crossing", v


# ---------------------------------------------------------------------------- run comparison
def _slip_then_roll():
    """A run that starts slipping (vc0 > 0) and sticks well inside the cone."""
    p = DiskParams(m=1.0, R=1.0, k=1.0, c=0.2, L=1.0, F=0.0, omega=0.0, mu_s=0.5, mu_k=0.3,
                   I=0.5)
    sol = solve(p, 6.0, y0=(1.0, 0.5, 0.0, 0.0))
    assert sol.segments[0].regime is Regime.SLIP_POS and sol.segments[1].regime is Regime.ROLL
    return sol


def test_a_run_agrees_with_itself():
    sol = _slip_then_roll()
    out = referee.compare_runs("t", sol, sol, len(sol.segments), Frame(sol.params), 1e-12, 1e-12)
    assert out["compared"] == len(sol.segments) and out["stop"] == ""


def test_slip_end_is_tie_reads_the_state_at_the_end():
    sol = _slip_then_roll()
    seg = sol.segments[0]
    assert not referee.slip_end_is_tie(sol.params, seg)   # sticks at |P_r| far below the limit
    p = sol.params
    y_tie = (p.L - p.static_limit / (p.one_minus_gamma * p.k), 0.0, 0.0, 0.0)
    fake = type("Seg", (), dict(regime=seg.regime, t_start=seg.t_start, y_start=seg.y_start,
                                t_end=0.0, y_end=y_tie))()
    assert referee.slip_end_is_tie(p, fake)


def test_different_first_regime_fails_unless_a_tie():
    """Negative: the same run read with slip+ and slip- swapped differs in its first
    segment, which starts far from the tie band."""
    sol = _slip_then_roll()
    mirror = {Regime.ROLL: Regime.ROLL, Regime.SLIP_POS: Regime.SLIP_NEG,
              Regime.SLIP_NEG: Regime.SLIP_POS}
    with pytest.raises(PropertyFailure, match="not a tie"):
        referee.compare_runs("t", sol, sol, 2, Frame(sol.params, regime=lambda r: mirror[r]), 1e-9, 1e-9)


def test_different_continuation_after_a_slip_fails_unless_a_tie():
    """Negative: after a slip that sticks well inside the cone, the other run 'slips
    on': not a tie of the stick/reversal decision."""
    sol = _slip_then_roll()
    frame = Frame(sol.params, regime=lambda r: Regime.SLIP_POS if r is Regime.ROLL else r)
    with pytest.raises(PropertyFailure, match="not a tie"):
        referee.compare_runs("t", sol, sol, 2, frame, 1e-9, 1e-9)


def test_shifted_switch_time_fails():
    """Negative: the other run's switch 1e-6 (relative) late is not a root."""
    sol = _slip_then_roll()
    frame = Frame(sol.params, time=lambda t: t * (1.0 + 1e-6) + 1e-6)
    with pytest.raises(PropertyFailure):
        referee.compare_runs("t", sol, sol, 2, frame, 1e-9, 1e-9)


# ---------------------------------------------------------------------------- the horizon
_SENS_CASE = Case(DiskParams(m=1.0, R=1.0, k=1.0, c=0.05, L=1.0, F=0.0, omega=0.0, mu_s=0.5,
                             mu_k=0.3, I=0.5), 30.0, (1.0, 0.5, 0.0, 0.0))


def _jumpy_solve(params, t_end, y0=None, t0=0.0):
    """A 'method' whose runs from a perturbed start are 1e-3 off (amplification 1e6)."""
    if y0 is not None and y0 != _SENS_CASE.y0:
        y0 = (y0[0] + 1e-3, y0[1], y0[2], y0[3])
    return solve(params, t_end, y0=y0, t0=t0)


def test_reproducible_prefix_of_a_stable_run_is_whole():
    sol = METHOD.run(_SENS_CASE)
    n, amps = reproducible_prefix(_SENS_CASE, METHOD, sol)
    assert n == len(sol.segments) and max(amps) <= tolerances.AMP_MAX


def test_reproducible_prefix_ends_where_perturbations_grow():
    """Negative: a method that amplifies a 1e-9 perturbation a millionfold has no
    reproducible prefix, so nothing is compared beyond the first segment."""
    n, _ = reproducible_prefix(_SENS_CASE, Method(_jumpy_solve))
    assert n == 0


def test_the_perturbation_keeps_the_contact_velocity():
    sol = METHOD.run(_SENS_CASE)
    from rollslip_analytic.check.properties.horizon import perturbed_y0
    y = perturbed_y0(_SENS_CASE, sol, 1e-9)
    vc0 = _SENS_CASE.y0[1] - _SENS_CASE.y0[3]
    assert abs((y[1] - y[3]) - vc0) <= 1e-15 and y[0] != _SENS_CASE.y0[0]
    assert np.all(np.isfinite(sol_scales(sol)))


# ---------------------------------------------------------------------------- mutants
NEGATIVE_TESTS = [
    test_switch_is_not_a_tie_outside_the_band,
    test_missed_real_crossing_fails,
    test_two_roots_of_a_real_excursion_are_not_ill_conditioned,
    test_event_that_is_not_a_root_fails,
    test_horizon_before_the_other_event_fails,
    test_only_the_numeric_solver_has_the_arming_excuse,
    test_arming_needs_the_exit_function_at_zero_at_the_start,
    test_different_first_regime_fails_unless_a_tie,
    test_different_continuation_after_a_slip_fails_unless_a_tie,
    test_shifted_switch_time_fails,
    test_reproducible_prefix_ends_where_perturbations_grow,
]


def _always_tie(*args, **kwargs):
    return True


def _accept(*args, **kwargs):
    return referee.EventVerdict(True, "tie")


def _flat_sup(hp, a, b, n=24):
    return float(a), -math.inf


def _arming_for_all(p, regime, t_start, y_start, t_a, a_ev, t_b, b_ev, S, names=("a", "b"),
                    tol_t=1e-8):
    return _REAL_ADJUDICATE(p, regime, t_start, y_start, t_a, a_ev, t_b, b_ev, S,
                            names=(names[0], "numeric"), tol_t=tol_t)


_REAL_ADJUDICATE = referee.adjudicate_event


def _sampled_sup(hp, a, b, n=24):
    """The referee's sup before this file: samples, refined only from an interior
    best sample.  It misses an excursion narrower than the sampling next to an end
    (``test_missed_real_crossing_fails`` found it)."""
    ts = [a + (b - a) * i / n for i in range(n + 1)]
    vals = [float(hp.exit_function(t)[0]) for t in ts]
    i = int(np.argmax(vals))
    return ts[i], vals[i]

#: Lenient referees: (module, attribute, replacement).  The tests above call the
#: referee through its module, so a replacement reaches them as it reaches the suite.
MUTANTS = {
    "switch_is_tie always true": (referee, "switch_is_tie", _always_tie),
    "slip_end_is_tie always true": (referee, "slip_end_is_tie", _always_tie),
    "adjudication always accepts": (referee, "adjudicate_event", _accept),
    "exit function never leaves the band": (referee, "mp_sup", _flat_sup),
    "sup from samples only (the old referee)": (referee, "mp_sup", _sampled_sup),
    "tie band 1e-3 instead of 1e-9": (referee, "TIE_BAND", 1e-3),
    "arming excuse for every solver": (referee, "adjudicate_event", _arming_for_all),
    "amplification limit infinite": (tolerances, "AMP_MAX", math.inf),
}


def _killers():
    """Names of the negative tests that fail (are 'killed') as things stand."""
    failed = []
    for test in NEGATIVE_TESTS:
        try:
            test()
        except (AssertionError, pytest.fail.Exception):
            failed.append(test.__name__)
    return failed


@pytest.mark.parametrize("mutant", sorted(MUTANTS))
def test_a_lenient_referee_is_caught(mutant, monkeypatch):
    """With the mutant in place at least one negative test fails; without, none does."""
    module, name, value = MUTANTS[mutant]
    with monkeypatch.context() as m:
        m.setattr(module, name, value)
        killed = _killers()
    assert killed, f"the mutant '{mutant}' survived every negative test"
    assert _killers() == []
