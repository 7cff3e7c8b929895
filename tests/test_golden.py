"""Both solvers against the golden mpmath trajectories of ``tests/golden/``.

The golden files (written by ``benchmarks/make_golden.py``; provenance in
``tests/golden/README.md`` and in each file) hold thesis runs chained in
mpmath at 40 significant digits, with their own event location and the
package's switching rulebook.  Every implementation is compared with them field
by field: number of segments, regime and end reason per segment, switch times
and end states.

Errors are measured as
* switch times: ``|t64 - t_mp| / T_c``, ``T_c`` the time scale stored with the
  case (``2 pi / max(omega, sqrt(k/m_eff))``);
* end states: ``|y64 - y_mp(t64)| / S`` per component, ``S`` the component
  scales of :func:`rollslip_analytic.check.highprec.state_scales` over the
  case's golden states, and ``y_mp(t64) = y_mp(t_mp) + y'(t_mp) (t64 - t_mp)``
  (first order in the tiny time error, whose square is far below any
  tolerance here), so that the state comparison measures the closed form or the
  integrator at the same instant and does not count the switch-time error twice.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import mpmath
import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve, solve_ode
from rollslip_analytic.check.highprec import HPSegment, state_scales
from rollslip_analytic.model.regimes import Regime, linear_coefficients

GOLDEN = Path(__file__).parent / "golden"
STEMS = ("thesis_periodic_mu0.004", "thesis_irregular_mu0.01", "thesis_rolling_omega0.83")
THESIS = {"thesis_periodic_mu0.004": dict(omega=0.815, mu_s=0.004),
          "thesis_irregular_mu0.01": dict(omega=0.815, mu_s=0.01),
          "thesis_rolling_omega0.83": dict(omega=0.83, mu_s=0.01)}

#: solve_ode is run at this relative tolerance (DOP853, grazing detection on).
ODE_RTOL = 1e-12

# Tolerances per implementation for one segment started from its golden start:
# (switch time / T_c, state / S).
#
# solve: events.py refines a proven bracket to 4 eps |t| (at most 3e-13 T_c for
# t <= 2700 s) and evaluates the exit function to a few ulps of its largest term;
# the forcing phase omega t itself carries eps omega t (<= 5e-13 rad here).  An
# event of slope s (|f'| T_c / scale, recorded as event_slope, >= 0.08 in these
# files) is then placed within ~1e-13 / s T_c: the documented guarantee of about
# 1e-12 of the time scale for well-conditioned events (docs/model.md section 7)
# holds (measured worst 2.1e-13, at the s = 0.08 graze of the irregular case).
# States: the closed form at a given instant, from a start rounded to float64,
# is good to a few 1e-13 of the scales (measured worst 2.4e-13); 1e-12 is the
# same guarantee applied to the state.
# solve_ode: DOP853's local error per step is below rtol of the state; over one
# segment (up to ~17 periods of rolling, a few hundred steps) the global error
# stays below ~100 rtol (measured worst: time 1.6e-11 T_c, state 2.0e-11).
TOL = {"solve": (1e-12, 1e-12), "solve_ode": (100 * ODE_RTOL, 100 * ODE_RTOL)}

#: Whole runs inherit each segment's error into the next ones: the periodic case
#: damps it, the irregular one amplifies it ~3x per slip (3 slips in its compared
#: prefix, so 3^3 ~ 30 at worst; measured: solve 4.8e-14 / 2.4e-13, solve_ode
#: 8.0e-12 / 5.6e-11 over that prefix).  Whole-run comparisons allow 30x.
INHERITED = 30.0

SOLVERS = {
    "solve": lambda p, t_end, **kw: solve(p, t_end, **kw),
    "solve_ode": lambda p, t_end, **kw: solve_ode(p, t_end, rtol=ODE_RTOL, **kw),
}


# ------------------------------------------------------------------ golden data
@functools.lru_cache(maxsize=None)
def golden(stem: str) -> dict:
    with open(GOLDEN / f"{stem}.json") as fh:
        return json.load(fh)


def params_of(doc: dict) -> DiskParams:
    return DiskParams(**{k: float(v) for k, v in doc["params"].items()})


def mp_state(strings):
    return [mpmath.mpf(v) for v in strings]


def scales_of(doc: dict) -> np.ndarray:
    p = params_of(doc)
    ys = [[float(v) for v in s["y_end"]] for s in doc["segments"]]
    ys += [[float(v) for v in s["y"]] for s in doc.get("samples", [])]
    return state_scales(p, np.array(ys).T)


def start_state(doc: dict, i: int):
    """Float64 start state of golden segment ``i``: the previous end state with
    ``theta' = x'/R`` (every switch is at ``vc = 0``), rounded to float."""
    if i == 0:
        return [float(v) for v in doc["y0"]]
    y = mp_state(doc["segments"][i - 1]["y_end"])
    y[3] = y[1] / mpmath.mpf(doc["params"]["R"])
    return [float(v) for v in y]


def rate(p: DiskParams, regime: Regime, t, y):
    """``dy/dt`` of the state ``y`` (mpf) in ``regime`` at ``t`` (the regime's ODE)."""
    co = linear_coefficients(p, regime)
    xdd = (-co.p * y[1] - co.q * (y[0] - p.L) + co.A * mpmath.sin(co.omega * t) + co.C)
    thdd = xdd / p.R if regime is Regime.ROLL else mpmath.mpf(co.theta_acc)
    return [y[1], xdd, y[3], thdd]


def errors(doc: dict, seg, gs: dict, S) -> tuple[float, np.ndarray]:
    """(switch-time error / T_c, state errors / S) of a float64 segment against the
    golden record ``gs`` (see the module docstring)."""
    p = params_of(doc)
    Tc = float(doc["time_scale"])
    with mpmath.workdps(40):
        t_mp = mpmath.mpf(gs["t_end"])
        y_mp = mp_state(gs["y_end"])
        dt = mpmath.mpf(seg.t_end) - t_mp
        d = rate(p, seg.regime, t_mp, y_mp)
        ref = [a + b * dt for a, b in zip(y_mp, d)]
        dy = np.array([abs(float(mpmath.mpf(a) - b)) for a, b in zip(seg.y_end, ref)]) / S
    return abs(float(dt)) / Tc, dy


def assert_segments(doc, segments, golden_segs, name, S, factor=1.0):
    """Field-by-field comparison (tolerances ``TOL[name]`` times ``factor``);
    returns the worst (time, state) errors."""
    tol_t, tol_y = (factor * v for v in TOL[name])
    worst_t, worst_y = 0.0, 0.0
    for seg, gs in zip(segments, golden_segs):
        where = f"{doc['case']} segment {gs['index']} ({name})"
        assert seg.regime.value == gs["regime"], where
        assert seg.end_reason.value == gs["end_reason"], where
        et, ey = errors(doc, seg, gs, S)
        assert et <= tol_t, f"{where}: switch time off by {et:.3g} T_c"
        assert np.all(ey <= tol_y), f"{where}: end state off by {ey} of the scales"
        worst_t, worst_y = max(worst_t, et), max(worst_y, float(np.max(ey)))
    return worst_t, worst_y


# ------------------------------------------------------------------ the files themselves
@pytest.mark.parametrize("stem", STEMS)
def test_golden_file_provenance_and_parameters(stem):
    doc = golden(stem)
    prov = doc["provenance"]
    for key in ("package_version", "git_commit", "command", "dps", "date", "python", "mpmath"):
        assert prov.get(key), key
    assert prov["dps"] >= 30
    # the stored parameters are the thesis set, repr-exact
    assert doc["params"] == {k: repr(v) for k, v in DiskParams.thesis(**THESIS[stem]).to_dict().items()}
    segs = doc["segments"]
    assert doc["n_segments"] == len(segs) and [s["index"] for s in segs] == list(range(len(segs)))
    assert segs[-1]["end_reason"] == "t_end" and mpmath.mpf(segs[-1]["t_end"]) == float(doc["t_end"])
    for a, b in zip(segs[:-1], segs[1:]):
        assert a["t_end"] == b["t_start"]
    # the golden run has the same structure as the thesis describes (docs/model.md section 8)
    if stem.startswith("thesis_periodic"):
        assert [s["regime"] for s in segs[1::2]] == ["slip-"] * (len(segs) // 2)
    if stem.startswith("thesis_rolling"):
        assert len(segs) == 1 and len(doc["samples"]) >= 20


@pytest.mark.parametrize("stem", ["thesis_periodic_mu0.004", "thesis_irregular_mu0.01"])
def test_golden_events_are_roots_in_the_mpmath_twin(stem):
    """Integrity of the data: from each segment's golden start (in mpmath), the
    twin's exit function vanishes at the golden end time and its state there is
    the golden end state.  The chain refined roots to 1e-35 relative and kept 40
    digits; 1e-28 of the terms' size leaves room for the twin's own ~1e-30."""
    doc = golden(stem)
    p = params_of(doc)
    segs = doc["segments"]
    with mpmath.workdps(40):
        for i, gs in enumerate(segs):
            if gs["end_reason"] == "t_end":
                continue
            if i == 0:
                y0 = mp_state(doc["y0"])
            else:
                y0 = mp_state(segs[i - 1]["y_end"])
                y0[3] = y0[1] / mpmath.mpf(p.R)
            hp = HPSegment(p, gs["regime"], mpmath.mpf(gs["t_start"]), y0, 40)
            t_e = mpmath.mpf(gs["t_end"])
            f, _, scale = hp.exit_function(t_e, 0)
            assert abs(f) <= 1e-28 * scale, f"segment {i}: exit function {f} at its golden end"
            for a, b in zip(hp.state(t_e), mp_state(gs["y_end"])):
                assert abs(a - b) <= mpmath.mpf(10) ** -28 * max(abs(b), 1), f"segment {i}"


def test_golden_files_are_small():
    total = sum((GOLDEN / f"{s}.json").stat().st_size for s in STEMS)
    assert total < 200_000


# ------------------------------------------------------------------ whole runs
@pytest.mark.parametrize("name", list(SOLVERS))
def test_periodic_case_whole_run(name):
    """omega 0.815, mu_s 0.004 over 33 periods: 41 segments, every field."""
    doc = golden("thesis_periodic_mu0.004")
    p = params_of(doc)
    sol = SOLVERS[name](p, float(doc["t_end"]))
    assert sol.n_segments == doc["n_segments"]
    assert_segments(doc, sol.segments, doc["segments"], name, scales_of(doc), INHERITED)


@pytest.mark.parametrize("name", list(SOLVERS))
def test_irregular_case_whole_run_prefix(name):
    """omega 0.815, mu_s 0.01 (Fig. 3-2), a whole run from rest.

    The motion is sensitive: an error grows ~3x per slip, so a float64 run follows
    the golden one only for a while (the exact solver's switch times drift to
    1e-4 T_c by segment 30 and its regimes part at segment 36).  Compared: the first
    6 segments (up to the first near-grazing onset, t < 400 s) field by field with
    the whole-run tolerances, and the regime sequence of the first 20 segments,
    where the inherited error is still below 1e-5 T_c (measured), 1e4 times too
    small to change any decision."""
    doc = golden("thesis_irregular_mu0.01")
    p = params_of(doc)
    # the run from rest, stopped a quarter period after the 20th golden switch
    horizon = float(doc["segments"][19]["t_end"]) + 0.25 * float(doc["time_scale"])
    sol = SOLVERS[name](p, horizon)
    assert_segments(doc, sol.segments[:6], doc["segments"][:6], name, scales_of(doc), INHERITED)
    got = [(s.regime.value, s.end_reason.value) for s in sol.segments[:20]]
    assert got == [(g["regime"], g["end_reason"]) for g in doc["segments"][:20]]


# ------------------------------------------------------------------ segment by segment
@pytest.mark.parametrize("name,stem", [
    ("solve", "thesis_periodic_mu0.004"), ("solve", "thesis_irregular_mu0.01"),
    ("solve_ode", "thesis_periodic_mu0.004"),
    # 40 solve_ode runs, up to 17 periods each: ~2 s idle, > 5 s on a loaded machine
    pytest.param("solve_ode", "thesis_irregular_mu0.01", marks=pytest.mark.slow),
])
def test_every_golden_segment_restarted_from_its_golden_start(name, stem):
    """Each golden segment is recomputed from its own golden start (rounded to
    float64), so only the solver's work on that segment is measured, not the
    error it would inherit through a sensitive run.  The start time's rounding
    (half an ulp of t, <= 4e-15 T_c) is inside the tolerance."""
    doc = golden(stem)
    p = params_of(doc)
    S = scales_of(doc)
    Tc = float(doc["time_scale"])
    t_all = float(doc["t_end"])
    for i, gs in enumerate(doc["segments"]):
        if gs["end_reason"] == "t_end":
            continue
        t0 = float(gs["t_start"])
        horizon = min(float(gs["t_end"]) + 0.25 * Tc, t_all)
        sol = SOLVERS[name](p, horizon, y0=start_state(doc, i), t0=t0)
        assert_segments(doc, sol.segments[:1], [gs], name, S)


# ------------------------------------------------------------------ pure rolling
@pytest.mark.parametrize("name", [
    "solve",
    # 1400 periods of DOP853 at rtol 1e-12: ~6 s idle, ~11 s loaded
    pytest.param("solve_ode", marks=pytest.mark.slow),
])
def test_rolling_case_samples(name):
    """omega 0.83, mu_s 0.01: one rolling segment over all 1400 periods (the
    golden scan's largest |P_r| is 0.56 mu_s m g), and the state at the 20 golden
    sample times, compared at the same instants.

    solve: the closed form is one formula in segment-local time, so the run's
    length adds nothing: the per-segment 1e-12 (measured worst 6.4e-15).
    solve_ode: one segment, but ~80 times longer than the longest segment of the
    other cases; the integrator's global error grows with the number of steps,
    so INHERITED x the per-segment bound (measured worst 2.7e-11)."""
    doc = golden("thesis_rolling_omega0.83")
    p = params_of(doc)
    sol = SOLVERS[name](p, float(doc["t_end"]))
    assert sol.n_segments == 1
    assert_segments_rolling(doc, sol, name, 1.0 if name == "solve" else INHERITED)


def assert_segments_rolling(doc, sol, name, factor):
    """The rolling case: structure, then every sample; returns the worst state error."""
    S = scales_of(doc)
    seg = sol.segments[0]
    gs = doc["segments"][0]
    assert seg.regime.value == gs["regime"] and seg.end_reason.value == gs["end_reason"]
    tol_y = TOL[name][1] * factor
    worst = 0.0
    for smp in doc["samples"]:
        t = float(smp["t"])
        y = sol(t)
        err = np.array([abs(float(mpmath.mpf(a) - mpmath.mpf(b))) for a, b in zip(y, smp["y"])]) / S
        assert np.all(err <= tol_y), f"t={t}: {err}"
        worst = max(worst, float(np.max(err)))
    return worst
