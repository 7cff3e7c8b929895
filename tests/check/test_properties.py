"""Property-based verification of the exact solver (hypothesis).

Every property body lives in :mod:`rollslip_analytic.check.properties` (one copy, shared
with ``rollslip verify``); each test here draws examples from the same strategies
(re-exported by ``tests/strategies.py``) and calls it on the exact solver, injected as
``METHOD``.  Each check raises ``PropertyFailure`` with the error, its tolerance and what
was compared; the tolerances and what they are relative to are documented next to their
constants in ``rollslip_analytic/check/properties/tolerances.py``.  The number of examples comes from the
hypothesis profile (``tests/conftest.py``: ``ci`` 40 derandomized, ``thorough``
10,000), selected with ``HYPOTHESIS_PROFILE``.
"""

from __future__ import annotations


import pytest
from hypothesis import given

from rollslip_analytic import solve
from rollslip_analytic.check import properties as P
from strategies import cases, numeric_cases

#: The method under test, injected into every property.
METHOD = P.Method(solve)

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")


# ---------------------------------------------------------------------------- agreement
@given(numeric_cases())
def test_segment_agreement(case):
    """Each exact segment = integrate_segment from the same state (1e-8 relative)."""
    P.check_segment_agreement(case, METHOD)


@given(numeric_cases())
def test_trajectory_agreement(case):
    """Whole runs = solve_ode over the reproducible prefix (1e-8 relative; ties only)."""
    P.check_trajectory_agreement(case, METHOD)


# ---------------------------------------------------------------------------- exactness
@given(cases())
def test_exact_events(case):
    """Float64 event times = mpmath roots to 1e-12 relative; end states to 1e-11."""
    P.check_exact_events(case, METHOD)


@given(cases())
def test_exact_ode(case):
    """Dense output satisfies each segment's ODE (integral residual in mpmath)."""
    P.check_exact_ode(case, METHOD)


# ---------------------------------------------------------------------------- physics
@given(cases())
def test_continuity(case):
    """No jumps of (x, x', theta, theta') at switches; runs cover [t0, t_end]."""
    P.check_continuity(case, METHOD)


@given(cases())
def test_rolling_constraint(case):
    """vc = 0 and theta - theta_s = (x - x_s)/R on rolling segments."""
    P.check_rolling_constraint(case, METHOD)


@given(cases())
def test_friction_bound(case):
    """|P_r| <= mu_s m g while rolling, including at every local maximum."""
    P.check_friction_bound(case, METHOD)


@given(cases())
def test_slip_sign(case):
    """sign(vc) = s while slipping, including at every local minimum of s vc."""
    P.check_slip_sign(case, METHOD)


@given(cases())
def test_energy_segment(case):
    """Energy ledger per segment to 1e-9 of its largest term."""
    P.check_energy_segment(case, METHOD)


@given(cases())
def test_energy_run(case):
    """Energy ledger over the whole run to 1e-9 of its largest term."""
    P.check_energy_run(case, METHOD)


# ---------------------------------------------------------------------------- symmetries
@given(cases())
def test_mirror(case):
    """x - L -> -(x - L), theta -> -theta, F -> -F swaps slip+ and slip-."""
    P.check_mirror(case, METHOD)


@given(cases())
def test_time_shift(case):
    """Starting one forcing period later gives the same motion, shifted."""
    P.check_time_shift(case, METHOD)


@given(cases())
def test_scaling(case):
    """Equal nondimensional groups give the same nondimensional trajectory."""
    P.check_scaling(case, METHOD)


# ---------------------------------------------------------------------------- the suite itself
def test_every_registered_property_has_a_test():
    """One test per property of the registry (so verify and pytest check the same)."""
    names = {n[len("test_"):] for n in globals() if n.startswith("test_")}
    assert set(P.PROPERTIES) <= names


def test_failure_message_carries_a_runnable_counterexample():
    """Case.solve_call() is valid Python that reproduces the case."""
    from rollslip_analytic import DiskParams
    case = P.Case(DiskParams.thesis(omega=0.815, mu_s=0.004), 30.0, (1.0, 0.0, 0.0, 0.0), 0.0)
    ns = {}
    exec(case.solve_call(), ns)
    sol = ns["sol"]
    ref = METHOD.run(case)
    assert sol.regimes == ref.regimes and sol.t_end == 30.0


def test_highprec_twin_satisfies_its_ode():
    """The mpmath twin itself: ODE residual ~1e-30 in every damping case, including
    exact critical damping and exact undamped resonance (secular growth)."""
    from rollslip_analytic import DiskParams, Regime
    from rollslip_analytic.check.highprec import HPSegment
    cases_ = [
        (DiskParams.thesis(), Regime.ROLL),                                   # underdamped
        (DiskParams(m=1, R=1, k=1, c=2, L=1, F=0.3, omega=0.7, mu_s=0.5, mu_k=0.1), Regime.SLIP_POS),
        (DiskParams(m=1, R=1, k=1.5, c=3, L=1, F=0.3, omega=0.7, mu_s=0.5, mu_k=0.1), Regime.ROLL),
        (DiskParams(m=1, R=1, k=1, c=5, L=1, F=0.3, omega=0.7, mu_s=0.5, mu_k=0.1), Regime.SLIP_NEG),
        (DiskParams(m=1, R=1, k=1, c=0, L=1, F=0.3, omega=1.0, mu_s=0.5, mu_k=0.1), Regime.SLIP_NEG),
        (DiskParams(m=1, R=1, k=1.5, c=0, L=1, F=0.3, omega=1.0, mu_s=0.5, mu_k=0.1), Regime.ROLL),
    ]
    kinds = set()
    for p, r in cases_:
        hp = HPSegment(p, r, 2.0, (1.1, 0.2, 0.3, 0.1))
        kinds.add(hp.kind + ("/resonant" if hp.resonant else ""))
        for t in (2.0, 3.7, 11.0):
            res, scale = hp.residual(t)
            assert abs(res) <= 1e-28 * scale
        y = hp.state(2.0)
        assert abs(y[0] - 1.1) < 1e-35 and abs(y[1] - 0.2) < 1e-35
    assert {"underdamped", "critical", "overdamped", "underdamped/resonant"} <= kinds


# ---------------------------------------------------------------------------- found bugs
#: Counterexamples the suite has found, kept as fixed examples of every property
#: (hypothesis' own database is not kept between CI runs).
KNOWN_COUNTEREXAMPLES = {
    # seed 11, `scaling` (and `friction_bound` on replay): mu_s == mu_k with a slip
    # regime damped to within 1e-8 of critical; the exact solver ended a slip on a
    # rounding-level zero of vc and then rolled with |P_r| 0.5 % above mu_s m g
    "equal_friction_near_critical": dict(
        params=dict(m=1.0, R=1.0, k=1.6487212707001282, c=2.568050833375483,
                    L=12.268249239138502, F=20.22692347481831, omega=1.0484023625498398,
                    mu_s=0.36787944117144233, mu_k=0.36787944117144233, I=0.5, g=9.81),
        t_end=5.993104872348941, strict=True),
    # seed 0 (found while demonstrating a mutation, failing on the real code too): undamped,
    # unforced, mu_s == mu_k, released from rest exactly on the friction limit; |P_r|
    # touches the limit tangentially at each turning point.  The solver raised
    # EventSearchError at the tie; the touch is a tie, so ties are allowed here
    "equal_friction_tangent_touch": dict(
        params=dict(m=1.0, R=1.0, k=1.6487212707001282, c=0.0, L=0.8052538365004472, F=0.0,
                    omega=0.0, mu_s=0.1353352832366127, mu_k=0.1353352832366127, I=0.5,
                    g=9.81),
        t_end=5.993104872348941, y0=(-1.6105076730008947, 0.0, 0.0, 0.0), strict=False),
    # thorough pytest profile, `energy_segment` (1.8e-9): a 6.7e-4 s slip at t = 9182 s. The
    # end state was taken at the unrounded root, half an ulp of t away from the recorded end
    # time, and the ledger's quadrature nodes (absolute times) carry the same rounding; both
    # are accounted for now (solver: end state at t_end - t_start; ledger: allowance)
    "short_slip_late": dict(
        params=dict(m=1.0, R=1.0, k=1.0, c=0.0, L=3.6088973178918495, F=0.0, omega=0.0,
                    mu_s=0.36787944117144233, mu_k=0.36787944117144233, I=0.5, g=9.81),
        t_end=9189.69231658368, y0=(3.6088973178918495, 0.0, 0.0, -0.007304020854503036),
        t0=9181.99701760271, strict=True),
    # rollslip verify --examples 2000 --seed 2026 at 208c267, `scaling`: frictionless and
    # undamped, a slip reversal at t = 2 pi, exactly on the horizon; the scaled copy (units
    # 3.7, 0.29, 1.9) records it as a reversal a rounding before its horizon, the original
    # ends there.  An event on the horizon is a tie now (the referee's rule 5)
    "reversal_on_the_horizon": dict(
        params=dict(m=1.0, R=1.0, k=1.0, c=0.0, L=0.0981, F=0.001982977801830853, omega=1.0,
                    mu_s=0.0, mu_k=0.0, I=0.5, g=9.81),
        t_end=6.283185307179586, y0=(0.1962, 0.0, 0.0, 0.0), strict=False),
    # rollslip verify --examples 2000 --seed 2026 at 1bce579, `segment_agreement`
    # (ValueError from integrate_segment): undamped, mu_k = 0, reversals at multiples of
    # 2 pi; the one at 6 pi falls on the horizon to the last bit, so the run ends with a
    # zero-length slip+ segment at t_end, which the property tried to integrate
    "zero_length_segment_on_the_horizon": dict(
        params=dict(m=1.0, R=1.0, k=1.0, c=0.0, L=0.02943, F=0.02943, omega=1.0,
                    mu_s=0.001, mu_k=0.0, I=0.5, g=9.81),
        t_end=18.84955592153876, y0=(0.08829000000000001, 0.0073575, 0.0, 0.0073575),
        strict=False),
    # the same run, every property after 1412 examples (EventSearchError): frictionless,
    # undamped, vc0 = 4.4e-16; after a reversal at 4.4e-4 s vc stays inside its rounding for
    # ~4e-4 s and the scan met more than MAX_RESUME rounding-level zeros (fixed by the
    # Taylor start of exact/_start.py)
    "slow_frictionless_reversal": dict(
        params=dict(m=1.0, R=1.0, k=1.5, c=0.0, L=0.1962, F=0.2943, omega=1.0, mu_s=0.0,
                    mu_k=0.0, I=0.5, g=9.81),
        t_end=6.283185307179586, y0=(0.1962, 0.1962, 0.0, 0.19619999999999957),
        strict=False),
}


@pytest.mark.parametrize("name", P.property_names())
@pytest.mark.parametrize("key", sorted(KNOWN_COUNTEREXAMPLES))
def test_known_counterexamples(key, name):
    from rollslip_analytic import DiskParams
    spec = KNOWN_COUNTEREXAMPLES[key]
    case = P.Case(DiskParams(**spec["params"]), t_end=spec["t_end"], y0=spec.get("y0"),
                  t0=spec.get("t0", 0.0), label=key)
    out = P.PROPERTIES[name].check(case, METHOD)
    if spec["strict"]:
        # nothing excused: every segment compared (no tie, no ill-conditioned stop)
        assert not any(k.startswith("stop") or k in ("tie", "ill-conditioned")
                       for k in out.notes), out.notes


def test_frictionless_start_with_a_rounding_level_force_at_a_late_time():
    """rollslip verify --examples 2000 --seed 2026 at 89ac4e2, `scaling`: frictionless, from
    rest at t0 = 403 s with ``P_r`` = 1e-18: slip+ by the sign of dP_r/dt; in the frame
    scaled by (0.41, 5.3, 0.23) ``P_r`` = -1.01e-14 against an allowance of 9.9e-15, so it
    slipped the other way.  The allowance omitted the rounding of the phase ``omega t``
    (``|F'| |t| eps``, 1.7e-14 here); with it both frames read ``P_r`` as zero and take
    the direction from its rate."""
    from rollslip_analytic import DiskParams
    case = P.Case(DiskParams(m=1.0, R=1.0, k=1.0, c=5.43656365691809, L=0.0981,
                             F=-0.01465233422066236, omega=0.816496580927726, mu_s=0.0,
                             mu_k=0.0, I=0.5, g=9.81),
                  t_end=411.1240924737063, y0=(0.09147725058879741, 0.0, 0.0, 0.0),
                  t0=403.4287934927351, label="late_rounding_level_start")
    P.PROPERTIES["scaling"].check(case, METHOD)
