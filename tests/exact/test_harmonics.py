"""The exact kernel with shear harmonics and a varying normal load (issue 13), against an
independent DOP853 integration segment by segment (``harmonic_reference.py``), and against
the single-harmonic model where the two must agree."""

from __future__ import annotations

import math

import numpy as np
import pytest

from harmonic_reference import Loading, chained
from rollslip_analytic import DiskParams, solve
from rollslip_analytic.exact.solver import advance_segment
from rollslip_analytic.model.regimes import Regime
from rollslip_analytic.solution import EndReason

BASE = DiskParams.thesis(omega=0.815, mu_s=0.004)
MG = BASE.m * BASE.g
SHEAR3 = [(2, 0.001, 0.3), (3, 0.0005, -1.0), (5, 0.0002, 0.1)]
NORMAL3 = [(1, 2.0, 0.0), (2, 1.0, 0.5), (4, 0.3, 0.0)]
CASES = {
    "shear": BASE.replace(F_mean=0.0003, harmonics=SHEAR3[:2]),
    "normal": BASE.replace(normal_harmonics=NORMAL3[:2]),
    "shear3_normal3": BASE.replace(F_mean=0.0003, harmonics=SHEAR3, N_mean=9.5,
                                   normal_harmonics=NORMAL3),
    # a normal load at omega with its peak on that of P_r: every slip is positive
    "ratchet": BASE.replace(normal_harmonics=[(1, 0.6 * MG, 0.0)]),
}
#: DOP853 at rtol 1e-12 is itself accurate to ~3e-11 of the state's size over these
#: segments (measured: 4e-11; at rtol 1e-13 the two agree to 8e-13), so 1e-9 leaves a
#: margin of 25 while a wrong harmonic term (an amplitude or phase error of 1e-6) fails.
STATE_TOL = 1e-9
#: The reference's exit function at the kernel's switch time, relative to its size
#: (the friction limit rolling, the velocity scale in slip): DOP853's error of ~3e-11 of
#: the state gives ~1e-10 there; 1e-8 fails a switch time off by more than ~1e-7 s.
EXIT_TOL = 1e-8
#: The switch time's distance to the reference's root, ``|e / e'|`` (measured 3e-10 s at
#: most), checked where the exit function crosses with a slope (not at a graze).
TIME_TOL = 1e-8


def _scale(sol) -> np.ndarray:
    s = np.max(np.abs(sol.table.y_end), axis=0)
    s[0] = max(s[0], 1.0)            # x is about L = 1 m
    return s


def _exit(p: DiskParams, ref: Loading, seg, u, y) -> np.ndarray:
    """The regime's exit function on the reference, ``< 0`` inside the regime: rolling
    ``|P_r| - mu_s N(t)``, slip ``-s vc``."""
    if seg.regime.sign == 0:
        return ref.gap(u, y)
    return -seg.regime.sign * (y[1] - p.R * y[3])


def _check_segments(p: DiskParams, sol, n_inner: int = 4) -> None:
    """Every segment's states (at its end and ``n_inner`` interior times) against the
    reference integrated from the segment's own start state; no exit of the reference
    inside the segment (sampled 400 times a period); the reference's exit function at
    the kernel's switch time zero to ``EXIT_TOL`` and, where it crosses with a slope,
    its root within ``TIME_TOL`` of the switch."""
    scale = _scale(sol)
    for seg in sol.segments:
        span = seg.t_end - seg.t_start
        if span == 0.0:
            continue
        ts = np.linspace(seg.t_start, seg.t_end, n_inner + 2)[1:]
        ref_y = chained(p, seg, ts)
        err = np.abs(seg.dense(ts) - ref_y) / scale[:, None]
        assert err.max() <= STATE_TOL, (seg.regime, seg.t_start, err.max(axis=1))
        assert np.max(np.abs(np.asarray(seg.y_end) - ref_y[:, -1]) / scale) <= STATE_TOL
        ref = Loading(p, seg.t_start)
        size = p.mu_s * ref.n_mean if seg.regime.sign == 0 else scale[1]
        us = np.linspace(0.0, span, max(20, int(400 * span / p.period)))
        r = ref.integrate(seg, u_eval=us)
        assert np.max(_exit(p, ref, seg, r.t, r.y)) <= EXIT_TOL * size, (seg.t_start, "missed")
        if seg.end_reason is EndReason.T_END:
            continue
        h = 1e-6
        e_lo, e0, e_hi = (_exit(p, ref, seg, t - seg.t_start, y) for t, y in
                          zip((seg.t_end - h, seg.t_end, seg.t_end + h),
                              chained(p, seg, [seg.t_end - h, seg.t_end, seg.t_end + h]).T))
        assert abs(e0) <= EXIT_TOL * size, (seg.regime, seg.t_start, e0 / size)
        slope = (e_hi - e_lo) / (2 * h)
        if abs(slope) * p.period > 1e-3 * size:
            assert abs(e0 / slope) <= TIME_TOL, (seg.regime, seg.t_start, e0 / slope)


@pytest.mark.parametrize("name", sorted(CASES))
def test_segments_agree_with_an_independent_integration(name):
    p = CASES[name]
    sol = solve(p, 20 * p.period)
    assert sol.n_segments >= 10            # a roll-slip motion, not a plain roll
    _check_segments(p, sol)


def test_segments_agree_at_large_times():
    # phases of j omega t at t ~ 1e5 s (the reference reduces them in 40 digits)
    p = CASES["shear3_normal3"]
    y0 = tuple(solve(p, 20 * p.period).table.y_end[-1])     # a state of the roll-slip motion
    t0 = 1.0e5
    sol = solve(p, t0 + 12 * p.period, y0, t0=t0)
    assert sol.n_segments >= 8
    _check_segments(p, sol, n_inner=2)


def test_the_ratchet_slips_one_way_and_theta_drifts():
    p = CASES["ratchet"]
    sol = solve(p, 60 * p.period)
    tab = sol.table
    late = tab.t_start > 20 * p.period
    assert set(tab.regime[late].tolist()) == {0, 1}         # roll and slip+ only
    # theta - x/R changes only while slipping, by -(1/R) int vc dt < 0 in a slip+
    drift = tab.y_end[:, 2] - tab.y_end[:, 0] / p.R
    slips = np.flatnonzero(late & (tab.regime == 1))
    assert np.all(np.diff(drift[slips]) < 0.0)
    assert drift[-1] < drift[slips[0]] - 1.0


def test_a_2omega_load_on_the_peaks_of_the_rolling_force_segment_by_segment():
    # |P_r| peaks twice a period (near 0.91 T and 0.41 T in the thesis case's steady
    # state); a 2 omega load phased to peak there makes the onsets hinge on the
    # load's crest: compare every segment with the reference
    t_peak = 0.906 * BASE.period
    psi = math.pi / 2.0 - 2.0 * BASE.omega * t_peak
    p = BASE.replace(normal_harmonics=[(2, 0.3 * MG, psi)])
    sol = solve(p, 40 * p.period)
    assert sol.n_segments >= 20
    _check_segments(p, sol, n_inner=2)


def test_a_j1_harmonic_is_the_plain_forcing():
    # (1, F, 0) in place of F: the same motion to rounding (the amplitude enters as
    # c_1 W_1 instead of A W, a different rounding); event times within the refinement's
    # tolerance 4 eps t of each other, grown over 100 periods (measured 2.3e-13 s)
    p = BASE.replace(F=0.0, harmonics=[(1, BASE.F, 0.0)])
    a, b = solve(BASE, 100 * BASE.period), solve(p, 100 * BASE.period)
    ta, tb = a.table, b.table
    assert ta.t_end.size == tb.t_end.size
    assert np.array_equal(ta.regime, tb.regime) and np.array_equal(ta.end_reason, tb.end_reason)
    assert np.max(np.abs(ta.t_end - tb.t_end)) <= 1e-11
    assert np.max(np.abs(ta.y_end - tb.y_end) / _scale(a)) <= 1e-11


def test_zero_amplitude_harmonics_are_the_model_without_them():
    # the harmonic path with zero amplitudes: the same segments to rounding (not bit for
    # bit: the step cap follows the highest harmonic, so the scan's points and the
    # refinement's last iterate differ), bounds as in test_a_j1_harmonic_is_the_plain_forcing
    p = BASE.replace(harmonics=[(2, 0.0, 0.3)], normal_harmonics=[(3, 0.0, 0.1)])
    a, b = solve(BASE, 100 * BASE.period), solve(p, 100 * BASE.period)
    ta, tb = a.table, b.table
    assert ta.t_end.size == tb.t_end.size
    assert np.array_equal(ta.regime, tb.regime) and np.array_equal(ta.end_reason, tb.end_reason)
    assert np.max(np.abs(ta.t_end - tb.t_end)) <= 1e-11
    assert np.max(np.abs(ta.y_end - tb.y_end) / _scale(a)) <= 1e-11


def test_dense_output_advance_segment_and_stored_records_agree_bit_for_bit():
    p = CASES["shear3_normal3"]
    sol = solve(p, 20 * p.period)
    segs = sol.segments
    ts = np.linspace(0.0, sol.t_end, 301)
    # the table's evaluation rebuilds each record from its start: the segment's own
    out = sol(ts)
    idx = np.searchsorted(sol.table.t_start, ts, side="right") - 1
    for j in (0, 77, 150, 299):
        assert np.array_equal(out[:, j], segs[idx[j]].dense(np.array([ts[j]]))[:, 0])
    # advance_segment from a segment's start state reproduces it
    seg = segs[3]
    vc = 0.0 if seg.regime.is_slip else None
    again = advance_segment(p, seg.regime, seg.t_start, seg.y_start, sol.t_end, vc_start=vc)
    assert again.t_end == seg.t_end and again.y_end == seg.y_end
    assert again.end_reason is seg.end_reason


def test_a_varying_load_slip_satisfies_its_equations():
    # theta in slip from the twice-integrated friction harmonics: theta'' = s mu_k N R / I
    # and x'' = (Q - s mu_k N) / m, checked by central differences of the closed form
    # (h = 1e-3 s: truncation ~h^2 x'''' / 12 ~ 1e-8 relative, rounding ~eps/h^2 ~ 1e-10)
    p = CASES["shear3_normal3"]
    sol = solve(p, 20 * p.period)
    seg = next(s for s in sol.segments if s.regime.is_slip and s.t_end - s.t_start > 0.5)
    ref = Loading(p, 0.0)
    h = 1e-3
    for t in np.linspace(seg.t_start + 0.1, seg.t_end - 0.1, 5):
        y = seg.dense(np.array([t - h, t, t + h]))
        s = seg.regime.sign
        n = float(ref.N(t))
        th_dd = (y[2, 2] - 2 * y[2, 1] + y[2, 0]) / h ** 2
        x_dd = (y[0, 2] - 2 * y[0, 1] + y[0, 0]) / h ** 2
        q = float(ref.F(t)) - p.c * y[1, 1] - p.k * (y[0, 1] - p.L)
        assert th_dd == pytest.approx(s * p.mu_k * n * p.R / p.I, rel=1e-6)
        assert x_dd == pytest.approx((q - s * p.mu_k * n) / p.m, rel=1e-6, abs=1e-9)
        assert y[3, 1] == pytest.approx((y[2, 2] - y[2, 0]) / (2 * h), rel=1e-6)


def test_the_transition_matrix_is_the_homogeneous_one():
    # the forcing drops out of the (y, y') variation: two closed forms a perturbation
    # apart differ by M @ (dx, dx') to rounding (the closed form is linear in its start)
    p = CASES["shear3_normal3"]
    from rollslip_analytic.exact.closed_form import ClosedForm
    for regime in (Regime.ROLL, Regime.SLIP_POS):
        y0 = (1.002, 0.01, 0.3, 0.01 / p.R)
        a = ClosedForm(p, regime, 3.0, y0)
        d = (1e-4, -2e-4)
        b = ClosedForm(p, regime, 3.0, (y0[0] + d[0], y0[1] + d[1], y0[2], y0[3]))
        for sig in (0.5, 2.0, 7.0):
            M = a.transition_matrix(sig)
            dy = np.asarray(b.state_scalar(sig)[:2]) - np.asarray(a.state_scalar(sig)[:2])
            assert np.allclose(dy, M @ np.asarray(d), rtol=0, atol=1e-14)
