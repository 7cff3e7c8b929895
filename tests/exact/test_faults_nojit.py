"""Fault injection into the compiled kernel: every raise the event search and the run
loop can make, with the message naming where (regime, start time, start state) and why.

The faults cannot happen in a healthy run, so they are injected by replacing functions
and limits of the kernel's modules.  Compiled code binds its callees at compile time,
so these tests run with ``NUMBA_DISABLE_JIT=1`` only, where the same source runs as
Python (``tests/test_nojit.py`` runs this file that way, in a subprocess, as part of
the normal suite).
"""

import math

import pytest

from rollslip_analytic import ClosedForm, DiskParams, EventSearchError, Regime, solve
from rollslip_analytic.exact import _run, _scan
from rollslip_analytic.exact.events import find_exit
from rollslip_analytic.model.jit import JIT_ENABLED

from test_events import (EQUAL_FRICTION_NEAR_CRITICAL, _assert_names_segment,
                          _check_equal_friction_case, steady_rolling)

pytestmark = [pytest.mark.nojit,
              pytest.mark.skipif(JIT_ENABLED, reason="injects faults into the kernel: needs "
                                 "NUMBA_DISABLE_JIT=1 (tests/test_nojit.py runs it so)")]


def test_rounding_level_zeros_of_vc_do_not_end_a_slip(monkeypatch):
    # cripple the proven start step to 1e-9 s, so that the scan of a slip with
    # mu_s == mu_k walks into the stretch where vc (~ s^2) is below its own rounding and
    # meets sign changes of noise; the directional check must pass over them and give
    # the same motion as the normal run
    p = DiskParams(**EQUAL_FRICTION_NEAR_CRITICAL)
    ref = solve(p, 5.993104872348941)
    real = _scan.start_step
    monkeypatch.setattr(_scan, "start_step", lambda *a: min(real(*a), 1e-9))
    sol = solve(p, 5.993104872348941)
    _check_equal_friction_case(sol)
    for a, b in zip(ref.segments, sol.segments):
        # the same events to the refinement tolerance (4 eps |t|, a few 1e-15 s)
        assert abs(a.t_end - b.t_end) <= 1e-12 * max(1.0, abs(a.t_end))


def test_scan_iteration_cap(monkeypatch):
    # a slip started at vc = 10 m/s: friction takes 170 s (181 scan points) to stop it
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    y0 = (p.L, 0.0, 0.0, -10.0 / p.R)
    assert find_exit(ClosedForm(p, Regime.SLIP_POS, 0.0, y0), 1000.0,
                     p.static_limit) == pytest.approx(169.85, abs=0.01)
    monkeypatch.setattr(_scan, "_MAX_ITER", 5)
    with pytest.raises(EventSearchError) as info:
        find_exit(ClosedForm(p, Regime.SLIP_POS, 0.0, y0), 1000.0, p.static_limit)
    msg = str(info.value)
    assert "event scan made no progress after 5 points: at t=" in msg
    _assert_names_segment(msg, "slip+", 0.0, y0)


def test_zero_proven_step_raises_at_once(monkeypatch):
    # the proven step comes out 0 (the scan could only stall)
    monkeypatch.setattr(_scan, "steps", lambda *a: (0.0, math.inf))
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    y0 = (p.L, 0.0, 0.0, -10.0 / p.R)
    with pytest.raises(EventSearchError) as info:
        find_exit(ClosedForm(p, Regime.SLIP_POS, 3.0, y0), 100.0, p.static_limit)
    msg = str(info.value)
    assert "cannot advance: the proven step is 0.0 at t=3.0" in msg
    _assert_names_segment(msg, "slip+", 3.0, y0)
    # the same in the two-sided rolling step (forced: the far side is never cleared by
    # its quadratic bound), in a rolling segment next to resonance (no envelope skips)
    monkeypatch.setattr(_scan, "first_root", lambda *a: -1.0)
    pr = p.replace(c=1e-9, omega=math.sqrt(2 / 3) * (1 - 1e-8))
    yr = (p.L + 0.01, 0.0, 0.0, 0.0)
    with pytest.raises(EventSearchError) as info:
        find_exit(ClosedForm(pr, Regime.ROLL, 3.0, yr), 100.0, pr.static_limit)
    msg = str(info.value)
    assert "proven step of the two-sided rolling scan is 0.0 at t=3.0" in msg
    _assert_names_segment(msg, "roll", 3.0, yr)


@pytest.mark.parametrize("refine", ["newton", "brentq"])
def test_refinement_iteration_cap(monkeypatch, refine):
    p, y0, _ = steady_rolling(delta=1e-2)
    cf = ClosedForm(p, Regime.ROLL, 0.0, y0)
    assert find_exit(cf, 2 * p.period, p.static_limit, refine=refine) is not None
    monkeypatch.setattr(_scan, "_MAX_REFINE", 0)
    with pytest.raises(EventSearchError) as info:
        find_exit(cf, 2 * p.period, p.static_limit, refine=refine)
    msg = str(info.value)
    assert "event refinement did not converge in 0 iterations: bracket [t=" in msg
    _assert_names_segment(msg, "roll", 0.0, y0)


@pytest.mark.parametrize("refine", ["newton", "brentq"])
def test_nan_exit_function_in_refinement(monkeypatch, refine):
    # the exit function (not the scan's probe) turns NaN: the refinement says so
    p, y0, _ = steady_rolling(delta=1e-2)
    monkeypatch.setattr(_scan, "exit3", lambda rc, cf, sig: (math.nan, math.nan, math.nan))
    cf = ClosedForm(p, Regime.ROLL, 0.0, y0)
    with pytest.raises(FloatingPointError) as info:
        find_exit(cf, 2 * p.period, p.static_limit, refine=refine)
    msg = str(info.value)
    assert "the exit function is nan at t=" in msg and "during the event refinement" in msg
    _assert_names_segment(msg, "roll", 0.0, y0)


def test_nan_local_time_in_scan(monkeypatch):
    # a NaN step that slips past the step checks (here: a start step of NaN) is caught
    # when the scan's local time becomes NaN
    monkeypatch.setattr(_scan, "start_step", lambda *a: math.nan)
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    y0 = (p.L + 0.01, 0.02, 0.0, 0.02 / p.R)
    cf = ClosedForm(p, Regime.SLIP_POS, 7.0, y0, vc_start=0.0)
    with pytest.raises(FloatingPointError) as info:
        find_exit(cf, 100.0, p.static_limit)
    msg = str(info.value)
    assert "reached a non-finite local time nan (a NaN exit function or bound)" in msg
    _assert_names_segment(msg, "slip+", 7.0, y0)


def test_chatter_guard_raises_with_time_and_regime(monkeypatch):
    # every event search ends its segment at once, so the rules alternate
    # roll -> slip+ -> roll ... in zero-length segments; the guard stops the ninth in a row
    assert issubclass(EventSearchError, RuntimeError)
    monkeypatch.setattr(_run, "find_exit", lambda *args: (_scan.EVENT, 0.0))
    with pytest.raises(EventSearchError,
                       match=r"^the switching rules chatter: 9 zero-length segments in a row at "
                             r"t=0\.0, last regime (roll|slip\+), state \("):
        solve(DiskParams.thesis(), 10.0)


def test_non_finite_state_raises_floating_point_error(monkeypatch):
    real = _run.state_rate

    def broken(rc, cf, sig):
        y = real(rc, cf, sig)
        return (y[0], math.nan, y[2], y[3], y[4])

    monkeypatch.setattr(_run, "state_rate", broken)
    with pytest.raises(FloatingPointError,
                       match=r"^non-finite state \(.*nan.*\) at t=10\.0 at the end of a roll "
                             r"segment that started at t=0\.0 from \("):
        solve(DiskParams.thesis(omega=0.83, mu_s=0.01), 10.0)
