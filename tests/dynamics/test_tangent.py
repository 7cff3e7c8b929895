"""Segment transition matrices and saltation matrices of the tangent dynamics.

Checked against an independent matrix exponential, against central differences of
the exact flow across each kind of switch, and against the identity
``det S = hdot+ / hdot-``.
"""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.dynamics.tangent import (contact_gradient, flow_matrix,
                                                impulse_direction, roll_embedding,
                                                saltation_reversal, saltation_roll_slip,
                                                saltation_slip_roll, segment_matrices,
                                                switch_saltation)
from rollslip_analytic.model.forces import (applied_force, rolling_force_and_rate,
                                            slip_velocity_rate)
from rollslip_analytic.model.switching import EndReason, slip_onset_regime

from dyn_cases import CHAOS, PURE_SLIP, ROLLSLIP, reduce_state


def _generator(params, code):
    """The constant matrix ``A`` of ``z' = A z + b(t)`` in ``(x, v, W)``."""
    M = params.m_eff if code == 0 else params.m
    A = np.zeros((3, 3))
    A[0, 1] = 1.0
    A[1, 0], A[1, 1] = -params.k / M, -params.c / M
    if code == 0:
        A[2] = A[1] / params.R          # W' = x''/R while rolling
    return A


@pytest.mark.parametrize("c", [0.003, 1.0, 2.0 * math.sqrt(1.0 * 1.5), 5.0])
@pytest.mark.parametrize("code", [0, 1, 2])
def test_segment_matrix_is_the_exponential_of_the_generator(c, code):
    """Under-, critically (rolling, c = 2 sqrt(k m_eff)) and overdamped: the matrix
    built from the closed form's 2x2 matrix equals scipy's expm(A D).  Tolerance
    1e-13 relative to the largest entry: both are accurate to tens of ulps."""
    params = DiskParams.thesis(omega=0.815, mu_s=0.004, c=c)
    sm = segment_matrices(params)
    for D in (0.0, 0.01, 1.3, 7.7, 40.0):
        ref = expm(_generator(params, code) * D)
        got = sm.matrix(code, D)
        assert np.abs(got - ref).max() <= 1e-13 * max(1.0, np.abs(ref).max()), (D, got, ref)


def test_stick_saltation_is_the_oblique_projection():
    p = CHAOS
    S = saltation_slip_roll(p)
    g, n = p.gamma, impulse_direction(p)
    expected = np.array([[1, 0, 0], [0, g, (1 - g) * p.R], [0, g / p.R, 1 - g]])
    np.testing.assert_allclose(S, expected, rtol=0, atol=1e-15)   # rounding of the entries
    np.testing.assert_allclose(S @ S, S, atol=1e-15)              # a projection ...
    np.testing.assert_allclose(S @ n, 0.0, atol=1e-15)            # ... along n ...
    np.testing.assert_allclose(contact_gradient(p) @ S, 0.0, atol=1e-15)  # ... onto vc = 0
    L = np.array([0.0, p.m * p.R, p.I])                            # m R v + I W conserved
    np.testing.assert_allclose(L @ S, L, atol=1e-15)
    np.testing.assert_allclose(np.sort(np.abs(np.linalg.eigvals(S))), [0, 1, 1], atol=1e-14)
    np.testing.assert_allclose(S @ roll_embedding(p), roll_embedding(p), atol=1e-15)


def test_reversal_saltation_eigenvalue_along_n():
    p = PURE_SLIP
    t, x, v, s = 1.0, p.L + 0.3, 0.0, 1
    P, _ = rolling_force_and_rate(p, t, x, v)
    assert P < -p.static_limit      # a reversal of slip+ needs P_r below -mu_s m g
    S = saltation_reversal(p, t, x, v, s)
    n = impulse_direction(p)
    ratio = (abs(P) - p.kinetic_force) / (abs(P) + p.kinetic_force)
    np.testing.assert_allclose(S @ n, ratio * n, rtol=1e-14)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(S).real), sorted([ratio, 1, 1]),
                               rtol=1e-13)


# ---------------------------------------------------------------------- det S = hdot+/hdot-
def _slip_rate_of_P(params, t, x, v, s):
    """``dP_r/dt`` along the slip ``s`` (``m x'' = Q - s mu_k m g``)."""
    Q = applied_force(params, t, x, v)
    acc = (Q - s * params.kinetic_force) / params.m
    return params.one_minus_gamma * (params.F * params.omega * math.cos(params.omega * t)
                                     - params.c * acc - params.k * v)


def _switches(params, periods, kinds):
    """The first switch of each (end reason, regime) kind of a run from rest."""
    sol = solve(params, periods * params.period)
    tb = sol.table
    found = {}
    for i in range(len(tb) - 1):
        key = (int(tb.end_reason[i]), int(tb.regime[i]))
        if key in kinds and key not in found and tb.t_start[i] > 20 * params.period:
            found[key] = i
    return sol, found


def test_det_identity_at_every_kind_of_switch():
    """det S = hdot+ / hdot- with the rates written independently here; 1e-12
    relative: both sides are a few roundings of the same force terms."""
    checked = 0
    for params in (CHAOS, PURE_SLIP):
        sol, found = _switches(params, 300, {(0, 0), (1, 1), (1, 2), (2, 1), (2, 2)})
        tb = sol.table
        for (why, code), i in found.items():
            t, (x, v) = float(tb.t_end[i]), tb.y_end[i][:2]
            S = switch_saltation(params, code, why, t, tb.y_end[i])
            if why == 0:
                s = slip_onset_regime(params, t, x, v).sign
                hm = s * rolling_force_and_rate(params, t, x, v)[1]
                hp = s * _slip_rate_of_P(params, t, x, v, s)
            else:
                s = 1 if code == 1 else -1
                hm = slip_velocity_rate(params, s, t, x, v)
                hp = 0.0 if why == 1 else slip_velocity_rate(params, -s, t, x, v)
            assert np.linalg.det(S) == pytest.approx(hp / hm, rel=1e-12, abs=1e-14)
            checked += 1
    assert checked >= 5   # onset, stick from both slips, reversal (both directions in slip)


# ---------------------------------------------------------------------- FD across a switch
def _local_case(params, i, sol):
    """A short run across the switch at the end of segment ``i`` of ``sol``."""
    tb = sol.table
    t_sw = float(tb.t_end[i])
    ta = t_sw - min(0.3 * (t_sw - tb.t_start[i]), 0.5)
    tb_ = t_sw + min(0.3 * (tb.t_end[i + 1] - t_sw), 0.5)
    y = np.array(sol(ta), dtype=float)
    rolling = int(tb.regime[i]) == 0
    if rolling:
        y[3] = y[1] / params.R
    return ta, tb_, y, rolling


def _end(params, ta, tb_, z, rolling):
    y = (z[0], z[1], 0.0, z[1] / params.R if rolling else z[2])
    return reduce_state(solve(params, tb_, y0=y, t0=ta).table.y_end[-1])


@pytest.mark.parametrize("which", ["onset", "stick", "reversal"])
def test_saltation_matches_central_differences_across_the_switch(which):
    """The flow's derivative across one switch, Phi_after S Phi_before, equals central
    differences of the exact flow at second order: the error falls by ~4 when the
    step halves (3 to 5.5 allowed: the next term of the expansion)."""
    params, key = {"onset": (ROLLSLIP, (0, 0)), "stick": (ROLLSLIP, (1, 2)),
                   "reversal": (PURE_SLIP, (2, 1))}[which]
    sol, found = _switches(params, 100, {key})
    i = found[key]
    ta, tb_, y, rolling = _local_case(params, i, sol)
    run = solve(params, tb_, y0=y, t0=ta)
    assert len(run.table) == 2 and int(run.table.end_reason[0]) == key[0]
    M, sticks = flow_matrix(run)
    assert sticks == (1 if which == "stick" else 0)
    E = roll_embedding(params) if rolling else np.eye(3)
    J = M @ E
    z = reduce_state(y)
    errs = []
    for h in (2e-4, 1e-4):
        cols = []
        for j in range(E.shape[1]):
            zp, zm = z + h * E[:, j], z - h * E[:, j]
            cols.append((_end(params, ta, tb_, zp, rolling)
                         - _end(params, ta, tb_, zm, rolling)) / (2 * h))
        errs.append(np.abs(np.column_stack(cols) - J).max())
    # at h = 1e-4 the central difference is within 2e-4 of |J| (measured: 5.5e-5 at
    # the onset, whose second derivative is the largest, 2e-7 at the stick, 3e-8 at the
    # reversal); a wrong saltation matrix would be off by O(|J|)
    assert errs[1] < 2e-4 * np.abs(J).max()
    assert 3.0 < errs[0] / errs[1] < 5.5, errs


def test_tangential_switches_raise():
    p = ROLLSLIP
    with pytest.raises(FloatingPointError, match="tangential"):
        # P_r rate exactly zero: F = c = 0 and x' = 0
        saltation_roll_slip(p.replace(F=0.0, c=0.0), 0.0, p.L + 0.1, 0.0, 1)
    with pytest.raises(FloatingPointError, match="tangential"):
        # P_r = s mu_k m g exactly: no force at rest at x = L, and mu_k = 0
        saltation_reversal(p.replace(F=0.0, mu_k=0.0), 0.0, p.L, 0.0, 1)
    assert switch_saltation(p, 0, EndReason.T_END, 0.0, (1.0, 0.0, 0.0, 0.0)) is None
    with pytest.raises(ValueError, match="end_reason"):
        switch_saltation(p, 0, 7, 0.0, (1.0, 0.0, 0.0, 0.0))


def test_flow_matrix_over_a_sub_span_composes():
    """flow_matrix over [a, c] is flow_matrix over [b, c] times that over [a, b], for a
    b inside a segment and a and c cutting segments too (1e-12 relative: products of
    the same exact factors, one segment split)."""
    sol = solve(ROLLSLIP, 60 * ROLLSLIP.period)
    T = ROLLSLIP.period
    a, b, c = 20.3 * T, 31.7 * T, 45.1 * T
    whole, n_whole = flow_matrix(sol, a, c)
    first, n1 = flow_matrix(sol, a, b)
    second, n2 = flow_matrix(sol, b, c)
    np.testing.assert_allclose(whole, second @ first, rtol=0,
                               atol=1e-12 * np.abs(whole).max())
    assert n_whole == n1 + n2 > 0
