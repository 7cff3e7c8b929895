"""Each extra harmonic resonates on its own: exact (undamped) resonance and 1e-6 from it,
in slip (``j omega = w_n``) and in rolling (``j omega = w_roll``), against an independent
DOP853 integration (``harmonic_reference.py``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from harmonic_reference import Loading
from rollslip_analytic import DiskParams, solve
from rollslip_analytic.exact.closed_form import ClosedForm
from rollslip_analytic.exact.layout import HB_DD, HB_N, N_RC, regime_table
from rollslip_analytic.model.regimes import Regime
from test_harmonics import _check_segments

T = DiskParams.thesis()
W_N = math.sqrt(T.k / T.m)                   # the slip regimes' natural frequency
W_ROLL = math.sqrt(T.k / T.m_eff)            # the rolling one

#: name -> (parameters, regime, harmonic number that resonates)
RESONANT = {
    "slip_exact": (T.replace(c=0.0, omega=W_N / 2, mu_s=0.004,
                             harmonics=[(2, 0.002, 0.4)], normal_harmonics=[(2, 1.5, -0.7)]),
                   Regime.SLIP_POS, 2),
    "slip_1e-6": (T.replace(c=1e-7, omega=W_N * (1 + 1e-6) / 2, mu_s=0.004,
                            harmonics=[(2, 0.002, 0.4)], normal_harmonics=[(3, 1.0, 0.2)]),
                  Regime.SLIP_NEG, 2),
    "roll_exact": (T.replace(c=0.0, omega=W_ROLL / 3, mu_s=0.004, harmonics=[(3, 0.002, 1.1)],
                             normal_harmonics=[(1, 2.0, 0.0)]), Regime.ROLL, 3),
    "roll_1e-6": (T.replace(c=1e-7, omega=W_ROLL * (1 - 1e-6) / 3, mu_s=0.004,
                            harmonics=[(3, 0.002, 1.1), (2, 0.001, 0.0)]), Regime.ROLL, 3),
    # the base harmonic at resonance too (its divided-difference form with harmonics added)
    "slip_base_and_j2": (T.replace(c=0.0, omega=W_N, mu_s=0.004, harmonics=[(2, 0.001, 0.3)],
                                   normal_harmonics=[(1, 1.0, 0.5)]), Regime.SLIP_POS, 1),
}
#: Relative to the state's largest size over the span: DOP853 at rtol 1e-12 over 80
#: periods of secular growth is accurate to ~1e-10 (measured: 1.3e-11 to 1.9e-10 over
#: these cases); a resonant harmonic written in the wrong form is off by O(1).
TOL = 1e-8


def _block_dd(p: DiskParams, regime: Regime, j: int) -> bool:
    js = sorted({h[0] for h in p.harmonics} | {h[0] for h in p.normal_harmonics})
    row = regime_table(p)[{Regime.ROLL: 0, Regime.SLIP_POS: 1, Regime.SLIP_NEG: 2}[regime]]
    return row[N_RC + HB_N * js.index(j) + HB_DD] != 0.0


@pytest.mark.parametrize("name", sorted(RESONANT))
def test_a_resonant_harmonic_against_the_reference(name):
    p, regime, j = RESONANT[name]
    if j != 1:
        assert _block_dd(p, regime, j)       # the divided-difference form is in use
    y0 = (p.L + 0.01, 0.02, 0.1, 0.02 / p.R if regime is Regime.ROLL else -0.05)
    t0 = 12.5
    cf = ClosedForm(p, regime, t0, y0)
    span = 80 * 2 * math.pi / p.omega
    us = np.linspace(0.0, span, 9)[1:]
    ref = Loading(p, t0)

    class _Seg:          # a segment-like start for the reference integrator
        t_start, t_end, y_start = t0, t0 + span, y0
    _Seg.regime = regime
    r = ref.integrate(_Seg, u_eval=us)
    ex = np.array([cf.state_scalar(u) for u in us]).T
    size = np.max(np.abs(r.y), axis=1)
    size[0] = max(size[0], 1.0)
    err = np.max(np.abs(ex - r.y) / size[:, None])
    assert err <= TOL, err
    # secular growth is there: the amplitude grows over the span (exact resonance)
    if name.endswith("exact"):
        y = r.y[0] - p.L
        assert np.max(np.abs(y[-3:])) > 3 * np.max(np.abs(y[:2]))


@pytest.mark.parametrize("name", ["slip_exact", "roll_exact", "roll_1e-6", "slip_base_and_j2"])
def test_a_resonant_run_segment_by_segment(name):
    p = RESONANT[name][0]
    sol = solve(p, 15 * p.period, y0=(p.L + 0.3, 0.0, 0.0, 0.0))
    assert sol.n_segments >= 10
    _check_segments(p, sol, n_inner=2)
