"""The invariants every solution must satisfy, for both solvers, in one place.

Each check runs over the two implementations (``solve``, ``solve_ode``) and a
handful of named cases chosen to reach every branch of the model: the thesis
roll-slip and pure rolling runs, overdamped, critically damped and undamped
resonant motion, ``mu_s == mu_k``, a start with ``vc0 != 0``, a start
outside the friction cone and a start exactly on it (the tie rule).  Forces,
contact velocity and the tie band come from the package's model
(``model.forces``, ``model.switching``); nothing is re-derived here.  A last
check asks the two solvers to agree with each other on every case.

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

#: solve_ode's relative tolerance here: the tightest routinely used setting.
ODE_RTOL = 1e-12

SOLVERS = {
    "solve": lambda p, t_end, **kw: solve(p, t_end, **kw),
    "solve_ode": lambda p, t_end, **kw: solve_ode(p, t_end, rtol=ODE_RTOL, **kw),
}

_SQ15 = math.sqrt(1.5)          # m_eff = 1.5 for the thesis disk
#: name -> (DiskParams.thesis overrides, t_end [s], y0 or None (rest at x = L))
CASES = {
    "thesis_roll_slip": (dict(omega=0.815, mu_s=0.004), 160.0, None),
    "pure_rolling": (dict(omega=0.83, mu_s=0.01), 230.0, None),
    "overdamped": (dict(c=5.0, F=10.0, omega=2.0, mu_s=0.05, mu_k=0.02), 60.0, None),
    "undamped_resonance": (dict(c=0.0, omega=math.sqrt(2 / 3), mu_s=0.01), 300.0, None),
    "critically_damped": (dict(c=2 * _SQ15, F=2.0, mu_s=0.02), 100.0, None),
    "mu_s_eq_mu_k": (dict(mu_s=0.004, mu_k=0.004), 200.0, None),
    "vc0_nonzero": (dict(omega=0.815, mu_s=0.01), 60.0, "vc0"),
    "above_friction_limit": (dict(omega=0.815, mu_s=0.01), 60.0, "outside"),
    "tie_start_outward": (dict(omega=0.815, mu_s=0.01), 60.0, "edge"),
}

#: (solver, case) parametrisations known to fail; each is strict, so a fix shows.
KNOWN = {}


def _params_y0(case):
    over, t_end, start = CASES[case]
    p = DiskParams.thesis(**over)
    if start == "vc0":
        y0 = (p.L, 0.1, 0.0, 0.0)                  # vc0 = +0.1 m/s: slip+ first
    elif start == "outside":
        y0 = (p.L + 0.5, 0.0, 0.0, 0.0)            # |P_r| = 0.167 N > mu_s m g = 0.098 N
    elif start == "edge":
        # |P_r| = mu_s m g exactly (to rounding) at vc = 0 with P_r > 0 growing: the
        # tie rule starts a slip+ at once
        y0 = (p.L - p.static_limit / (p.one_minus_gamma * p.k), 0.0, 0.0, 0.0)
    else:
        y0 = None
    return p, t_end, y0


@functools.lru_cache(maxsize=None)
def run(solver: str, case: str):
    p, t_end, y0 = _params_y0(case)
    return SOLVERS[solver](p, t_end, y0=y0)


def _params_list():
    out = []
    for solver in SOLVERS:
        for case in CASES:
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


def _dense(sol, seg, per_period: int = 200) -> np.ndarray:
    """Sample times over a segment, ends included: ``per_period`` per shortest period."""
    p = sol.params
    T = 2 * math.pi / max(p.omega, p.w_roll)
    n = max(50, int(math.ceil(per_period * (seg.t_end - seg.t_start) / T)) + 1)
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
    """At each switch the rolling force says what the rules say (docs/model.md
    section 6): |P_r| = mu_s m g at a slip onset, with the slip in the direction
    sign(P_r); |P_r| <= mu_s m g at a stick and >= at a reversal, up to the tie
    band (inside it the tie rule decides, so either side is allowed there).
    The onset's 1e-9 relative is TIE_BAND: both solvers locate |P_r| = mu_s m g
    to ~1e-15 relative (exact) or to their rtol (1e-12), well inside it."""
    sol = run(solver, case)
    p = sol.params
    lim = p.static_limit
    for a, b in zip(sol.segments[:-1], sol.segments[1:]):
        t = a.t_end
        P = float(rolling_force_array(p, t, a.y_end[0], a.y_end[1]))
        if a.end_reason is EndReason.SLIP_ONSET:
            assert abs(abs(P) / lim - 1.0) <= TIE_BAND, f"onset at t={t!r}: |P_r|/lim={abs(P) / lim!r}"
            assert b.regime.sign == (1 if P > 0 else -1)
        elif a.end_reason is EndReason.STICK:
            assert abs(P) <= lim * (1 + TIE_BAND)
        elif a.end_reason is EndReason.REVERSAL:
            assert abs(P) >= lim * (1 - TIE_BAND)


# ------------------------------------------------------------------ continuity
@solver_case
def test_state_is_continuous_at_every_breakpoint(solver, case):
    """``x, x', theta`` carry over exactly (both solvers start the next segment
    from the stored end state); ``theta'`` may be reset to ``x'/R`` (a switch is
    at ``vc = 0``), which changes it by the located ``vc/R``: at most 1e-10 of the
    velocity scale (an event time located to rtol = 1e-12 of the time scale
    leaves ``vc`` ~1e-12 of its slope times T_c; 100x margin)."""
    sol = run(solver, case)
    p = sol.params
    V = _velocity_scale(sol)
    for a, b in zip(sol.segments[:-1], sol.segments[1:]):
        ya, yb = np.array(a.y_end), np.array(b.y_start)
        assert np.all(ya[:3] == yb[:3]), f"t={a.t_end!r}: {ya} -> {yb}"
        assert p.R * abs(ya[3] - yb[3]) <= 1e-10 * V
    # the same through Solution: left and right limits at the switch times; the
    # dense outputs at a common instant differ by their own evaluation error
    # (closed form: a few ulps; scipy's dense output: ~rtol of the state), 1e-10
    # of the scale allows 100 rtol
    tb = sol.switch_times
    if tb.size:
        left, right = sol(tb, side="left"), sol(tb, side="right")
        xs = max(float(np.max(np.abs(left[0] - p.L))), 1e-6)
        assert np.max(np.abs(left[0] - right[0])) <= 1e-10 * xs + 4 * EPS * p.L
        assert np.max(np.abs(left[1] - right[1])) <= 1e-10 * V
        assert np.max(np.abs(p.R * (left[3] - right[3]))) <= 1e-10 * V


# ------------------------------------------------------------------ physics inside segments
@solver_case
def test_rolling_segments_keep_vc_zero_inside_the_friction_cone(solver, case):
    """Rolling: ``vc = x' - R theta' = 0`` and ``|P_r| <= mu_s m g (1 + TIE_BAND)``,
    sampled at 200 points per period, ends included.  The exact closed form sets
    ``theta' = x'/R`` (vc exactly 0 up to the rounding of R theta', 2 eps); the
    ODE integrates ``theta'' = x''/R``, so ``vc`` drifts by the integrator's
    rounding and error (1e-10 of the velocity scale allows ~100 rtol).  The cone
    bound: ``|P_r|`` beyond the tie band would be a missed slip onset."""
    sol = run(solver, case)
    p = sol.params
    V = _velocity_scale(sol)
    lim = p.static_limit
    vc_tol = 2 * EPS * V if solver == "solve" else 1e-10 * V
    n_roll = 0
    for seg in sol.segments:
        if seg.regime is not Regime.ROLL:
            continue
        n_roll += 1
        t = _dense(sol, seg)
        y = seg(t)
        vc = contact_velocity_array(p, y[1], y[3])
        v_here = max(float(np.max(np.abs(y[1]))), p.R * float(np.max(np.abs(y[3]))))
        assert np.max(np.abs(vc)) <= vc_tol * max(1.0, v_here / V), f"roll segment at t={seg.t_start!r}"
        P = rolling_force_array(p, t, y[0], y[1])
        worst = float(np.max(np.abs(P)))
        assert worst <= lim * (1 + TIE_BAND), (
            f"roll segment [{seg.t_start!r}, {seg.t_end!r}]: |P_r|/lim = {worst / lim!r} at "
            f"t={t[np.argmax(np.abs(P))]!r}")
    if case != "above_friction_limit" and case != "vc0_nonzero":
        assert n_roll >= 1


@solver_case
def test_slip_segments_slide_in_their_direction(solver, case):
    """Slip ``s``: ``sign(vc) == s`` strictly inside the segment, away from its
    ends (where ``vc`` starts/returns to 0: 2 % of the duration is left out at
    each end, so rounding at the ends cannot flip the sign)."""
    sol = run(solver, case)
    p = sol.params
    for seg in sol.segments:
        if not seg.regime.is_slip:
            continue
        d = seg.t_end - seg.t_start
        t = _dense(sol, seg)
        t = t[(t >= seg.t_start + 0.02 * d) & (t <= seg.t_end - 0.02 * d)]
        if t.size == 0:
            continue
        y = seg(t)
        vc = contact_velocity_array(p, y[1], y[3])
        wrong = np.flatnonzero(np.sign(vc) != seg.regime.sign)
        assert wrong.size == 0, (f"{seg.regime.value} segment [{seg.t_start!r}, {seg.t_end!r}]: "
                                 f"vc={vc[wrong[0]]!r} at t={t[wrong[0]]!r}")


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
    r = {c: run(solver, c) for c in CASES}
    assert r["pure_rolling"].n_segments == 1
    assert r["thesis_roll_slip"].regime_counts()["slip-"] >= 5
    assert r["vc0_nonzero"].segments[0].regime is Regime.SLIP_POS
    assert r["above_friction_limit"].segments[0].regime is Regime.SLIP_NEG
    assert r["tie_start_outward"].segments[0].regime is Regime.SLIP_POS
    assert any(s.regime.is_slip for s in r["undamped_resonance"].segments)
    for c in ("overdamped", "critically_damped", "mu_s_eq_mu_k"):
        assert r[c].n_segments >= 3, c


@pytest.mark.parametrize("case", list(CASES))
def test_the_two_solvers_agree(case):
    """Same regimes and end reasons, segment by segment, and the same switch times
    within 1e-9 T_c: solve_ode at rtol 1e-12 places an event within 100 rtol =
    1e-10 T_c of the exact one (tests/test_golden.py), and 10x that allows for
    inheritance over these runs of at most ~50 switches, none of them sensitive
    (measured worst 9.7e-12 T_c, overdamped)."""
    a, b = run("solve", case), run("solve_ode", case)
    assert [(s.regime, s.end_reason) for s in a.segments] == \
        [(s.regime, s.end_reason) for s in b.segments]
    p = a.params
    Tc = 2 * math.pi / max(p.omega, p.w_roll)
    dt = np.abs(a.switch_times - b.switch_times)
    assert dt.size == 0 or float(np.max(dt)) <= 1e-9 * Tc
