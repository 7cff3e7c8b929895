"""The invariants every solution must satisfy, for both solvers, in one place.

Each check runs over the two implementations (``solve``, ``solve_ode`` at its
default ``rtol = 1e-12``) and a set of named cases chosen to reach every branch
of the model: the thesis periodic roll-slip (1400 forcing periods for the exact
solver), irregular roll-slip and pure rolling (1400 periods) runs, overdamped,
critically damped and undamped resonant motion (at the rolling and at the slip
frequency), ``mu_s == mu_k``, no friction at all (slip reversals only), strong
forcing (many reversals), a static load released from rest, a start with
``vc0 != 0``, a start outside the friction cone and a start exactly on it (the
tie rule).  ``solve_ode`` is also run at ``rtol = 1e-11`` on the two thesis
roll-slip cases.  Forces, contact velocity and the tie band come from the
package's model (``model.forces``, ``model.switching``); nothing is re-derived
here.  A last check asks the two solvers to agree with each other on every case.

Samples: every segment at ``max(300, 200 per shortest period)`` points, ends
included, and the pure rolling run densely (400 001 points over the whole run).

A parametrisation that exposes a known solver defect goes into ``KNOWN`` (a
strict xfail with its reason), never into a looser tolerance.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, EndReason, Regime, solve, solve_ode
from rollslip_analytic.model.forces import contact_velocity_array, rolling_force_array
from rollslip_analytic.model.switching import EPS, TIE_BAND

#: solve_ode's relative tolerance here: its default, the tightest routinely used setting.
ODE_RTOL = 1e-12

SOLVERS = {
    "solve": lambda p, t_end, **kw: solve(p, t_end, **kw),
    "solve_ode": lambda p, t_end, **kw: solve_ode(p, t_end, rtol=ODE_RTOL, **kw),
    # a looser setting, as used by tests/check/test_numeric.py's thesis runs
    "solve_ode_rtol1e-11": lambda p, t_end, **kw: solve_ode(p, t_end, rtol=1e-11, **kw),
}
#: the two implementations compared everywhere; the other entries run some cases only
MAIN = ("solve", "solve_ode")
#: (solver, case) pairs run beside MAIN x CASES
EXTRA = (("solve_ode_rtol1e-11", "thesis_roll_slip"), ("solve_ode_rtol1e-11", "irregular"))

_SQ15 = math.sqrt(1.5)          # m_eff = 1.5 for the thesis disk
_T815 = 2 * math.pi / 0.815     # forcing periods [s] of the thesis cases
_T83 = 2 * math.pi / 0.83
#: name -> (DiskParams.thesis overrides, t_end [s] or {solver: t_end}, y0 or None (rest at x = L)).
#: A solver missing from a t_end dict uses the "solve_ode" entry.  The numerical solver
#: runs shorter horizons where a long one would cost seconds (1400 periods: ~10 s).
CASES = {
    "thesis_roll_slip": (dict(omega=0.815, mu_s=0.004),
                         {"solve": 1400 * _T815, "solve_ode": 50 * _T815}, None),
    "irregular": (dict(omega=0.815, mu_s=0.01),
                  {"solve": 400 * _T815, "solve_ode": 150 * _T815}, None),
    "pure_rolling": (dict(omega=0.83, mu_s=0.01), {"solve": 1400 * _T83, "solve_ode": 230.0}, None),
    "overdamped": (dict(c=5.0, F=10.0, omega=2.0, mu_s=0.05, mu_k=0.02), 60.0, None),
    "overdamped_rolling": (dict(c=5.0, F=3.0, mu_s=0.05, mu_k=0.02), 200.0, None),
    "undamped_resonance": (dict(c=0.0, omega=math.sqrt(2 / 3), mu_s=0.01), 300.0, None),
    "undamped_resonance_low_mu": (dict(c=0.0, omega=math.sqrt(2 / 3), mu_s=0.004), 200.0, None),
    "undamped_slip_resonance": (dict(c=0.0, omega=1.0, mu_s=0.004), 200.0, None),
    "critically_damped": (dict(c=2 * _SQ15, F=2.0, mu_s=0.02), 100.0, None),
    "critically_damped_rolling": (dict(c=2 * _SQ15, F=0.5, mu_s=0.02), 200.0, None),
    "mu_s_eq_mu_k": (dict(mu_s=0.004, mu_k=0.004), 200.0, None),
    "frictionless": (dict(mu_s=0.0, mu_k=0.0), 200.0, None),
    "strong_forcing_reversals": (dict(F=2.0, omega=2.0, mu_s=0.02, mu_k=0.01), 200.0, None),
    "static_load": (dict(omega=0.0, F=0.0), 200.0, "static"),        # no forcing
    "vc0_nonzero": (dict(omega=0.815, mu_s=0.01), 60.0, "vc0"),
    "above_friction_limit": (dict(omega=0.815, mu_s=0.01), 60.0, "outside"),
    "tie_start_outward": (dict(omega=0.815, mu_s=0.01), 60.0, "edge"),
}
#: cases without a rolling segment (by design)
NO_ROLL = {"frictionless", "vc0_nonzero", "above_friction_limit"}

#: (solver, case) parametrisations known to fail; each is strict, so a fix shows.
KNOWN = {}


def _t_end(solver: str, case: str) -> float:
    t_end = CASES[case][1]
    if isinstance(t_end, dict):
        return t_end.get(solver, t_end["solve_ode"])
    return t_end


def _params_y0(case):
    over, _, start = CASES[case]
    p = DiskParams.thesis(**over)
    if start == "vc0":
        y0 = (p.L, 0.1, 0.0, 0.0)                  # vc0 = +0.1 m/s: slip+ first
    elif start == "outside":
        y0 = (p.L + 0.5, 0.0, 0.0, 0.0)            # |P_r| = 0.167 N > mu_s m g = 0.098 N
    elif start == "edge":
        # |P_r| = mu_s m g exactly (to rounding) at vc = 0 with P_r > 0 growing: the
        # tie rule starts a slip+ at once
        y0 = (p.L - p.static_limit / (p.one_minus_gamma * p.k), 0.0, 0.0, 0.0)
    elif start == "static":
        y0 = (p.L + 0.3, 0.0, 0.0, 0.0)            # |P_r| = 0.1 N > mu_s m g: slip- first
    else:
        y0 = None
    return p, y0


@functools.lru_cache(maxsize=None)
def run(solver: str, case: str):
    p, y0 = _params_y0(case)
    return SOLVERS[solver](p, _t_end(solver, case), y0=y0)


#: every (solver, case) pair the per-run checks cover
PARAMS_PAIRS = [(s, c) for s in MAIN for c in CASES] + list(EXTRA)


def _params_list():
    out = []
    for solver, case in PARAMS_PAIRS:
        marks = ()
        if (solver, case) in KNOWN:
            marks = (pytest.mark.xfail(strict=True, reason=KNOWN[(solver, case)]),)
        out.append(pytest.param(solver, case, id=f"{solver}-{case}", marks=marks))
    return out


PARAMS = _params_list()
solver_case = pytest.mark.parametrize("solver,case", PARAMS)


def _velocity_scale(sol) -> float:
    """``max |x'|, R |theta'|`` over the segment ends (at least 1e-6 m/s)."""
    ys = np.array([s.y_end for s in sol.segments] + [sol.segments[0].y_start])
    return max(float(np.max(np.abs(ys[:, 1]))), sol.params.R * float(np.max(np.abs(ys[:, 3]))), 1e-6)


def _dense(sol, seg, per_period: int = 200, at_least: int = 300) -> np.ndarray:
    """Sample times over a segment, ends included: ``per_period`` per shortest
    period, and at least ``at_least`` however short the segment."""
    p = sol.params
    T = 2 * math.pi / max(p.omega, p.w_roll)
    n = max(at_least, int(math.ceil(per_period * (seg.t_end - seg.t_start) / T)) + 1)
    return np.linspace(seg.t_start, seg.t_end, n)


# ------------------------------------------------------------------ structure
@solver_case
def test_segments_tile_the_span_in_order(solver, case):
    sol = run(solver, case)
    segs = sol.segments
    assert segs[0].t_start == sol.t0 and segs[-1].t_end == sol.t_end
    for a, b in zip(segs[:-1], segs[1:]):
        assert a.t_end == b.t_start                      # exact: the next segment starts there
    for s in segs:
        assert s.t_end > s.t_start, f"zero-length {s.regime.value} segment at t={s.t_start!r}"
        assert np.all(np.isfinite(s.y_start)) and np.all(np.isfinite(s.y_end))


@solver_case
def test_end_reasons_agree_with_the_next_regime(solver, case):
    sol = run(solver, case)
    segs = sol.segments
    assert segs[-1].end_reason is EndReason.T_END
    for a, b in zip(segs[:-1], segs[1:]):
        assert a.end_reason is not EndReason.T_END       # T_END only on the last segment
        if a.end_reason is EndReason.SLIP_ONSET:
            assert a.regime is Regime.ROLL and b.regime.is_slip
        elif a.end_reason is EndReason.STICK:
            assert a.regime.is_slip and b.regime is Regime.ROLL
        else:
            assert a.end_reason is EndReason.REVERSAL
            assert a.regime.is_slip and b.regime.sign == -a.regime.sign


@solver_case
def test_switches_obey_the_rulebook(solver, case):
    """At each switch the state says what the rules say (docs/model.md section 6).

    * Slip onset: ``|P_r| = mu_s m g``, with the slip in the direction
      ``sign(P_r)``.  Both solvers locate it to ~1e-15 relative (a bracketing
      root finder to a few ulps of ``t``; measured worst 1.2e-13 relative, late in
      the 1400-period run where ``eps t`` is largest), so 1e-12 relative is kept
      (10x margin); the tie band (1e-9) is the rulebook's own allowance and is
      asserted as the outer bound.
    * Stick and reversal: ``|P_r| <= mu_s m g`` at a stick and ``>=`` at a
      reversal, up to the tie band (inside it the tie rule decides, so either side
      is allowed there); and the slip really ended at ``vc = 0``: the located
      ``|vc|`` is at most 2e-12 of the velocity scale (the event time is good
      to a few ulps of ``t``, <= 2.4e-12 s here, times ``|dvc/dt|``; measured
      worst 6.0e-13 of the scale, late in the 1400-period run).
    * After a stick the rolling constraint holds exactly: ``theta' = x'/R``.
    """
    sol = run(solver, case)
    p = sol.params
    lim = p.static_limit
    V = _velocity_scale(sol)
    for a, b in zip(sol.segments[:-1], sol.segments[1:]):
        t = a.t_end
        P = float(rolling_force_array(p, t, a.y_end[0], a.y_end[1]))
        if a.end_reason is EndReason.SLIP_ONSET:
            assert abs(abs(P) / lim - 1.0) <= TIE_BAND, f"onset at t={t!r}: |P_r|/lim={abs(P) / lim!r}"
            assert abs(abs(P) / lim - 1.0) <= 1e-12, f"onset at t={t!r}: |P_r|/lim={abs(P) / lim!r}"
            assert b.regime.sign == (1 if P > 0 else -1)
            continue
        vc = float(contact_velocity_array(p, a.y_end[1], a.y_end[3]))
        assert abs(vc) <= 2e-12 * V, f"{a.regime.value} ends at t={t!r} with vc={vc!r}"
        if a.end_reason is EndReason.STICK:
            assert abs(P) <= lim * (1 + TIE_BAND)
            assert b.y_start[3] == b.y_start[1] / p.R, f"stick at t={t!r}: theta' != x'/R"
        elif a.end_reason is EndReason.REVERSAL:
            assert abs(P) >= lim * (1 - TIE_BAND)


# ------------------------------------------------------------------ continuity
def _state_scales(sol) -> np.ndarray:
    """Per-component scales of a run: ``max |y|`` over the segment ends, at least
    1 m for ``x``, 1 rad for ``theta`` and 1e-6 m/s for the speeds."""
    ends = np.array([s.y_end for s in sol.segments])
    S = np.max(np.abs(ends), axis=0)
    return np.maximum(S, [1.0, 1e-6, 1.0, 1e-6 / sol.params.R])


def _evaluation_bound(solver: str, sol, y_ref: np.ndarray) -> np.ndarray:
    """How far a dense output evaluated at a segment's end may be from the stored
    end state: the closed form recomputes its formula through the vectorised path,
    2e-14 of the run's scales (measured worst 4.8e-15, theta late in the
    1400-period run); scipy's interpolant evaluated at its own end returns the
    step's state, 4 eps of the value (measured: exactly equal)."""
    if solver == "solve":
        return 2e-14 * _state_scales(sol)
    floor = np.array([1.0, 1e-6, 1.0, 1e-6 / sol.params.R])
    return 4 * EPS * np.maximum(np.abs(y_ref), floor[:, None] if y_ref.ndim == 2 else floor)


@solver_case
def test_state_is_continuous_at_every_breakpoint(solver, case):
    """``x, x', theta`` carry over exactly (both solvers start the next segment
    from the stored end state); ``theta'`` may be reset to ``x'/R`` (a switch is
    at ``vc = 0``), which changes it by the located ``vc/R``: ``R |dtheta'|`` at
    most 2e-12 of the velocity scale (as for ``vc`` at a slip's end in
    test_switches_obey_the_rulebook; measured worst 6.0e-13), and at most 1e-9
    of the local ``max(|x'|/R, 1e-3 rad/s)`` (for a switch at small speed;
    measured worst 6e-13 of it).  Through ``Solution``, left and right limits
    at the switch times differ in ``x, x', theta`` only by the evaluation of the
    left segment's dense output at its end (``_evaluation_bound``)."""
    sol = run(solver, case)
    p = sol.params
    V = _velocity_scale(sol)
    for a, b in zip(sol.segments[:-1], sol.segments[1:]):
        ya, yb = np.array(a.y_end), np.array(b.y_start)
        assert np.all(ya[:3] == yb[:3]), f"t={a.t_end!r}: {ya} -> {yb}"
        assert p.R * abs(ya[3] - yb[3]) <= 2e-12 * V, f"t={a.t_end!r}: {ya[3]!r} -> {yb[3]!r}"
        assert abs(ya[3] - yb[3]) <= 1e-9 * max(abs(ya[1]) / p.R, 1e-3)
    tb = sol.switch_times
    if tb.size:
        left, right = sol(tb, side="left"), sol(tb, side="right")
        bound = _evaluation_bound(solver, sol, right)
        if bound.ndim == 1:
            bound = bound[:, None]
        err = np.abs(left - right)
        assert np.all(err[:3] <= bound[:3]), np.max(err[:3] / bound[:3], axis=1)
        assert np.max(np.abs(p.R * (left[3] - right[3]))) <= 2e-12 * V


@solver_case
def test_stored_end_state_is_the_dense_output_at_the_end_time(solver, case):
    """Each segment's ``y_end`` is its dense output at ``t_end`` to the rounding
    of evaluating it (``_evaluation_bound``)."""
    sol = run(solver, case)
    for s in sol.segments:
        y_end = np.array(s.y_end)
        err = np.abs(s(np.array([s.t_end]))[:, 0] - y_end)
        bound = _evaluation_bound(solver, sol, y_end)
        assert np.all(err <= bound), (s.regime.value, s.t_end, err / bound)


# ------------------------------------------------------------------ physics inside segments
@solver_case
def test_rolling_segments_keep_vc_zero_inside_the_friction_cone(solver, case):
    """Rolling: ``vc = x' - R theta' = 0`` and ``|P_r| <= mu_s m g (1 + 1e-12)``,
    sampled densely (module docstring), ends included.

    * The exact closed form sets ``theta' = x'/R``: asserted bit for bit.  The ODE
      integrates ``theta'' = x''/R``, so ``vc`` may drift by the integrator's
      rounding: at most 1e-11 of ``max(|x'|, 1e-3 m/s)`` over the segment
      (rounding over ~1e4 steps; measured 0: ``theta'`` follows ``x'/R``).
    * The cone: the terms of ``P_r`` are of the limit's size, so its rounding is a
      few ulps of the limit, and a segment's end at a located onset is within
      ~1e-15 relative of it: 1e-12 relative (measured worst 1.1e-13 above
      the limit, at a segment's located end).
      ``|P_r|`` beyond it would be a missed or late slip onset.
    """
    sol = run(solver, case)
    p = sol.params
    lim = p.static_limit
    n_roll = 0
    for seg in sol.segments:
        if seg.regime is not Regime.ROLL:
            continue
        n_roll += 1
        t = _dense(sol, seg)
        y = seg(t)
        if solver == "solve":
            assert np.all(y[3] == y[1] / p.R), f"roll segment at t={seg.t_start!r}: theta' != x'/R"
        else:
            vc = contact_velocity_array(p, y[1], y[3])
            v_here = max(float(np.max(np.abs(y[1]))), 1e-3)
            assert np.max(np.abs(vc)) <= 1e-11 * v_here, f"roll segment at t={seg.t_start!r}"
        P = rolling_force_array(p, t, y[0], y[1])
        worst = float(np.max(np.abs(P)))
        assert worst <= lim * (1 + 1e-12), (
            f"roll segment [{seg.t_start!r}, {seg.t_end!r}]: |P_r|/lim = {worst / lim!r} at "
            f"t={t[np.argmax(np.abs(P))]!r}")
    if case not in NO_ROLL:
        assert n_roll >= 1


@pytest.mark.parametrize("solver", list(MAIN))
def test_pure_rolling_run_stays_strictly_inside_the_cone_densely(solver):
    """The pure rolling run (one segment, 1400 forcing periods for ``solve``)
    sampled at 400 001 instants, vectorised through ``Solution``: the contact
    force stays strictly below ``mu_s m g`` and the disk rolls (``vc = 0``: exact
    for the closed form, 1e-11 of the speed scale for the ODE as above)."""
    sol = run(solver, "pure_rolling")
    p = sol.params
    t = np.linspace(sol.t0, sol.t_end, 400_001)
    assert np.max(np.abs(sol.contact_force(t))) < p.static_limit
    y = sol(t)
    vc = contact_velocity_array(p, y[1], y[3])
    tol = 0.0 if solver == "solve" else 1e-11 * max(float(np.max(np.abs(y[1]))), 1e-3)
    assert np.max(np.abs(vc)) <= tol


@solver_case
def test_slip_segments_slide_in_their_direction(solver, case):
    """Slip ``s``: ``vc`` has the sign ``s`` inside the segment.

    * Strictly, away from its ends (where ``vc`` starts/returns to 0: 2 % of the
      duration is left out at each end, so rounding at the ends cannot flip it).
    * At every interior sample, ends excluded: strictly for the closed form
      (measured: never otherwise); for the ODE ``s vc > -(1e-12 max|vc| + 1e-15
      m/s)``, the rounding of ``vc`` near the zero ends of a smooth hump.
    """
    sol = run(solver, case)
    p = sol.params
    for seg in sol.segments:
        if not seg.regime.is_slip:
            continue
        d = seg.t_end - seg.t_start
        t_all = _dense(sol, seg)[1:-1]
        y = seg(t_all)
        vc_all = contact_velocity_array(p, y[1], y[3])
        s = seg.regime.sign
        where = f"{seg.regime.value} segment [{seg.t_start!r}, {seg.t_end!r}]"
        if solver == "solve":
            wrong = np.flatnonzero(np.sign(vc_all) != s)
        else:
            wrong = np.flatnonzero(s * vc_all <= -(1e-12 * np.max(np.abs(vc_all)) + 1e-15))
        assert wrong.size == 0, f"{where}: vc={vc_all[wrong[0]]!r} at t={t_all[wrong[0]]!r}"
        inner = (t_all >= seg.t_start + 0.02 * d) & (t_all <= seg.t_end - 0.02 * d)
        t, vc = t_all[inner], vc_all[inner]
        wrong = np.flatnonzero(np.sign(vc) != s)
        assert wrong.size == 0, f"{where}: vc={vc[wrong[0]]!r} at t={t[wrong[0]]!r}"


# ------------------------------------------------------------------ the Solution contract
@solver_case
def test_breakpoint_rule_and_span(solver, case):
    """Right limit by default, left with side="left"; at t0 and t_end the only
    existing limit; outside [t0, t_end] a ValueError."""
    sol = run(solver, case)
    segs = sol.segments
    for i, ts in enumerate(sol.switch_times):
        assert sol.regime_at(ts) is segs[i + 1].regime
        assert sol.regime_at(ts, side="left") is segs[i].regime
        assert sol.segment_index(ts) == i + 1 and sol.segment_index(ts, side="left") == i
    assert sol.regime_at(sol.t0, side="left") is segs[0].regime
    assert sol.regime_at(sol.t_end) is segs[-1].regime
    span = sol.t_end - sol.t0
    for bad in (sol.t0 - 1e-9 * span, sol.t_end + 1e-9 * span, math.nextafter(sol.t_end, math.inf)):
        with pytest.raises(ValueError):
            sol(bad)
        with pytest.raises(ValueError):
            sol.regime_at(bad)
    with pytest.raises(ValueError):
        sol(np.array([sol.t0, sol.t_end + 1.0]))


@pytest.mark.parametrize("solver", list(SOLVERS))
def test_cases_reach_their_branches(solver):
    """The named cases do what they are there for (else an invariant above would
    be checked on nothing)."""
    cases = [c for s, c in PARAMS_PAIRS if s == solver]
    r = {c: run(solver, c) for c in cases}
    if "thesis_roll_slip" in r:
        counts = r["thesis_roll_slip"].regime_counts()
        assert counts["slip-"] >= 5 and counts["roll"] >= 5
    if "irregular" in r:
        counts = r["irregular"].regime_counts()
        assert counts["slip+"] >= 2 and counts["slip-"] >= 2 and counts["roll"] >= 2
    if solver not in MAIN:
        return
    assert r["pure_rolling"].n_segments == 1
    assert r["thesis_roll_slip"].n_segments >= (2700 if solver == "solve" else 70)
    assert r["vc0_nonzero"].segments[0].regime is Regime.SLIP_POS
    assert r["above_friction_limit"].segments[0].regime is Regime.SLIP_NEG
    assert r["tie_start_outward"].segments[0].regime is Regime.SLIP_POS
    assert any(s.regime.is_slip for s in r["undamped_resonance"].segments)
    assert any(s.regime.is_slip for s in r["undamped_resonance_low_mu"].segments)
    for c in ("overdamped", "critically_damped", "mu_s_eq_mu_k"):
        assert r[c].n_segments >= 3, c
    for c in ("overdamped_rolling", "critically_damped_rolling", "undamped_slip_resonance"):
        assert r[c].n_segments == 1 and r[c].segments[0].regime is Regime.ROLL, c
    reversals = lambda c: sum(s.end_reason is EndReason.REVERSAL for s in r[c].segments)  # noqa: E731
    assert r["frictionless"].regime_counts()["roll"] == 0 and reversals("frictionless") >= 20
    assert reversals("strong_forcing_reversals") >= 20
    # released outside the cone: it slides back toward x = L, sticks, then rolls
    assert [(s.regime, s.end_reason) for s in r["static_load"].segments] == \
        [(Regime.SLIP_NEG, EndReason.STICK), (Regime.ROLL, EndReason.T_END)]


#: case -> number of leading switches compared at the tight tolerance; the motion
#: is sensitive (an error grows ~3x per slip), so the later ones only at 1e-5 T_c
SENSITIVE = {"irregular": 8}


@pytest.mark.parametrize("case", list(CASES))
def test_the_two_solvers_agree(case):
    """Same regimes and end reasons, segment by segment, and the same switch times
    within 1e-9 T_c, over the shorter of the two horizons (the segments of the
    shorter run that end by a switch, and the regime of its last one):
    solve_ode at rtol 1e-12 places an event within 100 rtol = 1e-10 T_c of the
    exact one (tests/test_golden.py), and 10x that allows for inheritance over
    these runs of at most ~130 switches (measured worst 3.5e-11 T_c,
    undamped_resonance_low_mu).  In a ``SENSITIVE`` case the difference grows ~3x per slip
    (measured on the irregular case: 6.3e-11 T_c at switch 7, 7.7e-8 T_c at switch
    17), so only its first switches are held to 1e-9 T_c and the rest to 1e-5
    T_c, still far too small to change a decision (the regime sequence is
    compared in full)."""
    a, b = run("solve", case), run("solve_ode", case)
    short, long_ = (a, b) if a.t_end <= b.t_end else (b, a)
    n = short.n_segments - 1
    assert [(s.regime, s.end_reason) for s in short.segments[:n]] == \
        [(s.regime, s.end_reason) for s in long_.segments[:n]]
    assert short.segments[-1].regime is long_.segments[n].regime
    p = a.params
    Tc = 2 * math.pi / max(p.omega, p.w_roll)
    dt = np.abs(short.switch_times - long_.switch_times[:n]) / Tc
    k = SENSITIVE.get(case, n)
    assert dt.size == 0 or float(np.max(dt[:k])) <= 1e-9
    assert dt.size == 0 or float(np.max(dt)) <= 1e-5
