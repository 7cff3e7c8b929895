"""The mpmath twin (``check.highprec``, written without the exact method) confirms
the segment transition matrices and the saltation matrices.

Derivatives of the twin's flow are taken by central differences in mpmath at 50
digits with a step of 1e-18 (truncation ~1e-36, rounding ~1e-32 of the state), so
they are exact far below the float64 matrices' own accuracy; the float64 matrices
must agree to 1e-12 relative to their largest entry.
"""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.check.highprec import HPSegment, hp_event_time
from rollslip_analytic.dynamics.tangent import flow_matrix, roll_embedding, segment_matrices
from rollslip_analytic.model.regimes import REGIME_BY_CODE, Regime

from dyn_cases import PURE_SLIP, ROLLSLIP, reduce_state

DPS = 50
H = mpmath.mpf("1e-18")
TOL = 1e-12


def _mp_jacobian(fun, z0, directions):
    """Central differences of ``fun`` (mp 3-vector -> mp 3-vector) at ``z0`` along
    ``directions`` (columns), at DPS digits; a float array."""
    cols = []
    with mpmath.workdps(DPS):
        z = [mpmath.mpf(v) for v in z0]
        for d in directions.T:
            zp = [a + H * mpmath.mpf(float(b)) for a, b in zip(z, d)]
            zm = [a - H * mpmath.mpf(float(b)) for a, b in zip(z, d)]
            fp, fm = fun(zp), fun(zm)
            cols.append([float((a - b) / (2 * H)) for a, b in zip(fp, fm)])
    return np.array(cols).T


def _hp_state(params, regime, t0, z, t1):
    """Reduced state at ``t1`` of the twin's segment from ``(t0, z)`` (no switch)."""
    seg = HPSegment(params, regime, t0, (z[0], z[1], 0, z[2]), dps=DPS)
    x, v, _, w = seg.state(t1)
    return [x, v, w]


@settings(max_examples=25)
@given(code=st.sampled_from([0, 1, 2]), c=st.sampled_from([0.003, 0.5, 3.0, 8.0]),
       D=st.floats(0.0, 25.0), t0=st.floats(0.0, 100.0),
       y=st.floats(-0.2, 0.2), v=st.floats(-0.3, 0.3), w=st.floats(-0.6, 0.6))
def test_transition_matrix_matches_the_mpmath_twin(code, c, D, t0, y, v, w):
    """Random segments, every damping case of both masses (m_eff = 1.5: rolling is
    critically damped near c = 2.45 and slip near c = 2): the derivative of the twin's
    flow over D seconds equals the 3x3 segment matrix (for rolling, along the rolling
    manifold, where the twin keeps theta' = x'/R)."""
    params = DiskParams.thesis(omega=0.815, mu_s=0.004, c=c)
    regime = REGIME_BY_CODE[code]
    z0 = (params.L + y, v, v / params.R if code == 0 else w)
    E = roll_embedding(params) if code == 0 else np.eye(3)
    ref = _mp_jacobian(lambda z: _hp_state(params, regime, t0, z, t0 + D), z0, E)
    got = segment_matrices(params).matrix(code, D) @ E
    assert np.abs(got - ref).max() <= TOL * max(1.0, np.abs(ref).max()), (got, ref)


def _switch_cases():
    """(params, segment index, kind) of the first switches of each kind in two runs."""
    out = []
    for params, kinds in ((ROLLSLIP, {(0, 0): "onset", (1, 2): "stick"}),
                          (PURE_SLIP, {(2, 1): "reversal+", (2, 2): "reversal-"})):
        tb = solve(params, 60 * params.period).table
        seen = set()
        for i in range(len(tb) - 1):
            key = (int(tb.end_reason[i]), int(tb.regime[i]))
            if key in kinds and key not in seen and tb.t_start[i] > 20 * params.period:
                seen.add(key)
                out.append(pytest.param(params, float(tb.t_start[i]), float(tb.t_end[i]),
                                        float(tb.t_end[i + 1]), int(tb.regime[i]),
                                        int(tb.regime[i + 1]), tuple(tb.y_end[i].tolist()),
                                        id=kinds[key]))
    return out


@pytest.mark.parametrize("params,t_a0,t_sw,t_b0,code,code_next,y_sw", _switch_cases())
def test_saltation_matches_the_mpmath_twin(params, t_a0, t_sw, t_b0, code, code_next, y_sw):
    """Across one switch of each kind, the twin's flow (its own event time by Newton
    in mpmath, then the next regime from the switch state) has the derivative
    Phi_after S Phi_before of the float64 matrices."""
    ta = t_sw - min(0.3 * (t_sw - t_a0), 0.5)
    tb = t_sw + min(0.3 * (t_b0 - t_sw), 0.5)
    r0, r1 = REGIME_BY_CODE[code], REGIME_BY_CODE[code_next]
    direction = r1.sign if code == 0 else 0
    # the float64 start state and run
    y = HPSegment(params, r0, t_sw, y_sw, dps=DPS).state(ta)
    z0 = [float(y[0]), float(y[1]), float(y[3])]
    if code == 0:
        z0[2] = z0[1] / params.R
    run = solve(params, tb, y0=(z0[0], z0[1], 0.0, z0[2]), t0=ta)
    assert [int(c) for c in run.table.regime] == [code, code_next]
    M, _ = flow_matrix(run)
    E = roll_embedding(params) if code == 0 else np.eye(3)
    got = M @ E

    def flow(z):
        y0 = (z[0], z[1], 0, z[2])
        ev = hp_event_time(params, r0, ta, y0, t_guess=run.table.t_end[0],
                           direction=direction, dps=DPS)
        assert ev.converged
        x, v, _, w = HPSegment(params, r0, ta, y0, dps=DPS).state(ev.t)
        nxt = HPSegment(params, r1, ev.t, (x, v, 0, v / params.R if r1 is Regime.ROLL else w),
                        dps=DPS)
        xe, ve, _, we = nxt.state(tb)
        return [xe, ve, we]

    ref = _mp_jacobian(flow, z0, E)
    assert np.abs(got - ref).max() <= TOL * np.abs(ref).max(), (got, ref)
