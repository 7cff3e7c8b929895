"""The harmonic kernel's layout and the single-harmonic model's untouched path.

The single-harmonic model never enters the harmonic code (``RC[r, RC_NH] == 0``): its
segment lists are bit for bit those of the kernel before the harmonics
(``tests/test_golden.py``, ``tests/test_nojit.py``).  Two statements of the plain kernel
are written out twice for speed (``_core.core`` / ``core_parts``, ``_bounds.probe`` /
``_window_bounds``); with zero-amplitude harmonics the harmonic path runs through the
second copies and must give the first's numbers bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.exact import _bounds, _core, _harm
from rollslip_analytic.exact.closed_form import ClosedForm
from rollslip_analytic.exact.layout import (CF_HARM, CB_N, HB_N, MAX_BLOCKS, N_CF, N_LBIN, N_RC,
                                            RC_NH, regime_table)
from rollslip_analytic.model.regimes import Regime

T = DiskParams.thesis(omega=0.815, mu_s=0.004)
CASES = {
    "underdamped": T,
    "overdamped": T.replace(c=3.0 * 2.0 * np.sqrt(T.k * T.m)),
    "resonant_dd": T.replace(c=0.0, omega=np.sqrt(T.k / T.m)),
}


def test_layout():
    assert regime_table(T).shape == (3, N_RC) and not regime_table(T)[:, RC_NH].any()
    p = T.replace(harmonics=[(2, 0.001, 0.0), (3, 0.001, 0.0)], normal_harmonics=[(2, 1.0, 0.0)])
    assert regime_table(p).shape == (3, N_RC + 2 * HB_N + N_LBIN)
    assert (regime_table(p)[:, RC_NH] == 2).all()
    assert N_CF == CF_HARM + CB_N * MAX_BLOCKS


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("regime", list(Regime))
def test_the_written_out_copies_agree_bit_for_bit(name, regime):
    plain = CASES[name]
    zero = plain.replace(harmonics=[(2, 0.0, 0.3)], normal_harmonics=[(3, 0.0, 0.1)])
    y0 = (plain.L + 0.3, 0.05, 0.2, 0.05 / plain.R if regime is Regime.ROLL else -0.1)
    a = ClosedForm(plain, regime, 12.25, y0)
    b = ClosedForm(zero, regime, 12.25, y0)
    for sig in (0.0, 0.37, 3.1, 25.0, 4.0e3):
        parts = _core.core_parts(a._row, a._cf, sig, False)
        assert parts[:5] == _core.core(a._row, a._cf, sig, False)
        assert _core.core_parts(a._row, a._cf, sig, True)[:5] == _core.core(a._row, a._cf, sig,
                                                                            True)
        # the harmonic path with zero amplitudes: the same numbers
        assert _harm.core_x(b._row, b._cf, sig, False)[:5] == _core.core(a._row, a._cf, sig,
                                                                         False)
        pa = _bounds.probe(a._row, a._cf, sig, 0.4)
        pb = _bounds.probe_x(b._row, b._cf, sig, 0.4)
        assert pb[:5] == pa and pb[5:] == (0.0, 0.0, 0.0)
        assert _harm.state_x(b._row, b._cf, sig) == _core.state(a._row, a._cf, sig)


def test_a_slip_starting_with_vc_vanishing_to_fourth_order():
    # frictionless, from rest at the equilibrium, with F(t) = A (sin wt - sin 2wt / 2):
    # F, F', F'' vanish at t = 0, so vc ~ t^4 / 24 F'''(0) / m: the slip's first interval
    # is proven by the high-order start (_scan._high_order_start, with the harmonics'
    # forcing rates), not refused as an immediate end
    from test_harmonics import _check_segments
    p = DiskParams.thesis(omega=0.815, mu_s=0.0, mu_k=0.0).replace(
        F=0.0, harmonics=[(1, 0.003, 0.0), (2, -0.0015, 0.0)])
    sol = solve(p, 3 * p.period)
    first = sol.segments[0]
    assert first.regime is Regime.SLIP_POS and first.t_end > 1.0
    _check_segments(p, sol, n_inner=2)


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("regime", list(Regime))
def test_closed_form_probe_bounds_the_harmonic_exit_functions(name, regime):
    """``ClosedForm.probe`` of a segment with shear harmonics and a varying normal load
    is the harmonic probe (``_bounds.probe_x``; it used to call the single-harmonic
    ``probe``, whose bounds leave the harmonics out), and its ``M2``, ``M3`` bound the
    second and third rates of every exit function on the window: rolling, both
    ``+-P_r - mu_s N(t)``; slipping, ``s vc``.  Checked densely, the third rate by
    differencing the second (mean-value points: each difference is a value of it)."""
    p = CASES[name].replace(harmonics=[(2, 0.0006, 0.3), (3, 0.0004, -1.0)],
                            normal_harmonics=[(2, 0.8, 0.5), (4, 0.3, 0.0)])
    y0 = (p.L + 0.01, 0.02, 0.0, 0.02 / p.R if regime is Regime.ROLL else -0.05)
    cf = ClosedForm(p, regime, 17.0, y0)
    H = 1.7
    for s0 in (0.0, 0.9, 13.0):
        probe = cf.probe(s0, H)
        assert probe == _bounds.probe_x(cf._row, cf._cf, s0, H)[:5]
        M2, M3 = probe[3:]
        ss = np.linspace(s0, s0 + H, 4001)
        d2 = np.array([cf.exit3(s)[2] for s in ss])
        l2 = np.array([cf.moving_limit(s)[2] for s in ss])
        for f2 in ((d2 - l2, -d2 - l2) if regime is Regime.ROLL else (d2,)):
            assert np.max(np.abs(f2)) <= M2
            assert np.max(np.abs(np.diff(f2) / np.diff(ss))) <= M3


def test_coefficients_list_each_harmonic():
    """``ClosedForm.coefficients`` lists one entry per distinct ``j`` (shear and normal
    load merged), with the regime's amplitude ``c_j``, its response ``Z_j``, the phased
    amplitude at the start ``K = c_j e^{i j omega t0}`` and ``W = K / Z_j``; rounding:
    a few ulps of the products (1e-14 relative asserted)."""
    p = T.replace(harmonics=[(2, 0.0006, 0.3), (3, 0.0004, -1.0)],
                  normal_harmonics=[(2, 0.8, 0.5), (4, 0.3, 0.0)])
    t0 = 12.25
    assert "harmonics" not in ClosedForm(T, Regime.ROLL, t0, (T.L, 0.0, 0.0, 0.0)).coefficients
    roll = ClosedForm(p, Regime.ROLL, t0, (p.L, 0.0, 0.0, 0.0)).coefficients
    slip = ClosedForm(p, Regime.SLIP_POS, t0, (p.L, 0.1, 0.0, 0.0)).coefficients
    assert [h["j"] for h in roll["harmonics"]] == [2, 3, 4]
    shear = {j: a * np.exp(1j * ph) for j, a, ph in p.harmonics}
    normal = {j: b * np.exp(1j * ps) for j, b, ps in p.normal_harmonics}
    for h, g in zip(roll["harmonics"], slip["harmonics"]):
        j = h["j"]
        assert h["c"] == pytest.approx(shear.get(j, 0) / p.m_eff, rel=1e-14, abs=0)
        assert g["c"] == pytest.approx((shear.get(j, 0) - p.mu_k * normal.get(j, 0)) / p.m,
                                       rel=1e-14, abs=0)
        for e in (h, g):
            assert e["K"] == pytest.approx(e["c"] * np.exp(1j * j * p.omega * t0), rel=1e-14,
                                           abs=1e-300)
            if e["form"] == "particular+homogeneous" and e["c"] != 0:
                assert e["particular_W"] == pytest.approx(e["K"] / e["Z"], rel=1e-14)
