"""The rolling friction limit's bin table and the envelope skip that walks it.

With a varying normal load the rolling exit is ``|P_r| = mu_s N(t)``; the scan skips a
stretch where a bound ``amp + lip d`` of ``|P_r|`` stays below the limit, and reads the
limit's harmonic part from a table of lower bounds on bins of the forcing phase
(``exact/harm_constants.limit_table``, ``exact/_harm.limit_skip``).  A table entry above
the true minimum of its bin would let the scan skip a slip onset, so the tests compare
every entry with a dense sampling of the limit, and every skip with the limit itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.exact import _harm
from rollslip_analytic.exact.closed_form import ClosedForm
from rollslip_analytic.exact.harm_constants import harmonic_numbers, limit_table
from rollslip_analytic.exact.layout import (CF_PHI, HB_N, LBIN_WIDEN, N_LBIN, N_RC, RC_NH,
                                            regime_table)
from rollslip_analytic.model.regimes import Regime

T = DiskParams.thesis(omega=0.815, mu_s=0.004)
LOADS = {
    "gait": [(1, 1.0, 0.0), (2, 0.8, 0.5), (4, 0.3, 0.0)],
    "one_high_harmonic": [(9, 2.0, -1.2)],
    "near_cancel": [(1, 4.0, 0.0), (3, 4.0 / 9.0, math.pi)],     # a flat minimum
    "many": [(j, 0.5 / j, 0.3 * j) for j in range(1, 8)],
}


def _h(js, xs, theta):
    return sum((x * np.exp(1j * j * theta)).imag for j, x in zip(js, xs))


@pytest.mark.parametrize("name", sorted(LOADS))
def test_every_entry_is_below_its_bin(name):
    p = T.replace(normal_harmonics=LOADS[name])
    js = harmonic_numbers(p)
    normal = {j: b * np.exp(1j * ps) for j, b, ps in p.normal_harmonics}
    xs = [p.mu_s * normal.get(j, 0j) for j in js]
    table = limit_table(js, xs)
    width = 2 * math.pi / N_LBIN
    mag = sum(abs(x) for x in xs)
    for k in range(N_LBIN):
        # 4001 points over the widened bin: the sampled minimum is a (tight) upper bound
        # of the true one, so the entry must not exceed it
        th = np.linspace((k - LBIN_WIDEN) * width, (k + 1 + LBIN_WIDEN) * width, 4001)
        low = _h(js, xs, th).min()
        assert table[k] <= low
        # and it is tight: within the curvature allowance of the 16 samples a bin
        # (|h''| <= sum |X| j^2, samples 1/16 of a bin apart) and the rounding slack
        curv = sum(abs(x) * j * j for j, x in zip(js, xs))
        assert low - table[k] <= curv * (width / 16) ** 2 / 8 * 1.01 + 1e-11 * mag


def test_the_table_sits_in_the_rolling_row_only():
    p = T.replace(normal_harmonics=LOADS["gait"])
    tab = regime_table(p)
    off = N_RC + HB_N * int(tab[0, RC_NH])
    assert tab.shape[1] == off + N_LBIN
    assert tab[0, off:].any() and not tab[1:, off:].any()
    # shear harmonics alone: the limit does not move, its table is zeros
    q = T.replace(harmonics=[(2, 0.001, 0.0)])
    assert not regime_table(q)[:, N_RC + HB_N:].any()


@pytest.mark.parametrize("name", sorted(LOADS))
@pytest.mark.parametrize("t0", [0.0, 3.7, 1.0e4])
def test_a_skip_never_passes_the_limit(name, t0):
    """Every ``d`` in ``[0, w)`` of a skip ``w``: ``amp + lip d`` below the margin times the
    limit ``level + h``, the limit evaluated as the kernel does (``_harm.limit_at``)."""
    p = T.replace(normal_harmonics=LOADS[name])
    seg = ClosedForm(p, Regime.ROLL, t0, (p.L + 0.01, 0.0, 0.0, 0.0))
    rc, cf = seg._row, seg._cf
    level = p.mu_s * p.normal_load
    xmag = sum(abs(b) for _, b, _ in p.normal_harmonics) * p.mu_s
    margin = 1.0 - 1e-9
    rng = np.random.default_rng(7)
    skips = 0
    for _ in range(60):
        sig = float(rng.uniform(0.0, 20.0))
        amp = float(level + xmag * rng.uniform(-1.2, 0.2))
        lip = float(rng.choice([0.0, 1e-6, 1e-3, 0.05]) * level)
        w = _harm.limit_skip(rc, cf[CF_PHI], sig, amp, lip, level, margin, 1e3)
        assert w >= 0.0
        if w == 0.0:
            continue
        skips += 1
        # the start of the skip, and its last periods (where a skip extended by whole
        # periods has the least room); a skip without end (lip = 0) over three periods,
        # the limit being periodic
        ds = np.linspace(0.0, min(w, 3 * p.period), 2001)[:-1]
        if math.isfinite(w) and w > 3 * p.period:
            ds = np.concatenate([ds, np.linspace(w - 2 * p.period, w, 2001)[:-1]])
        for d in ds:
            lim = margin * (level + _harm.limit_at(rc, cf, sig + d)[0])
            assert amp + lip * d < lim
    assert skips >= 10          # the walk does skip (the test would pass with w = 0)


def test_a_skip_walks_a_period_then_adds_the_periods_its_room_allows():
    p = T.replace(normal_harmonics=LOADS["gait"])
    seg = ClosedForm(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0))
    rc, cf = seg._row, seg._cf
    level = p.mu_s * p.normal_load
    margin = 1.0 - 1e-9
    off = N_RC + HB_N * int(rc[RC_NH])
    assert _harm.limit_least(rc) == rc[off:off + N_LBIN].min()
    low = margin * (level + _harm.limit_least(rc))
    assert 0.0 < low < margin * level            # the limit's least bin, below its mean
    # a bound that does not grow, below every bin: the skip has no end
    assert _harm.limit_skip(rc, cf[CF_PHI], 0.0, 0.0, 0.0, level, margin, 1e9) == math.inf
    # growing by lip a second from amp: the walk (a period and at most a bin) leaves at
    # least low - amp - lip d_walk of room at every bin, and each lip T of it buys a period
    amp, lip = 0.5 * low, 1e-6 * low
    w = _harm.limit_skip(rc, cf[CF_PHI], 0.0, amp, lip, level, margin, 1e9)
    d_walk = p.period * (1 + 1.0 / N_LBIN)
    periods = (w - d_walk) / p.period
    assert periods >= math.floor((low - amp - lip * d_walk) / (lip * p.period)) - 1
    assert periods > 60_000                      # ~(low - amp) / (lip T) = 64,900
    # the last two periods of the skip, where the bound is highest, below the limit
    for d in np.linspace(w - 2 * p.period, w, 4001)[:-1]:
        assert amp + lip * d < margin * (level + _harm.limit_at(rc, cf, d)[0])
    # ... and past it the bound meets the limit within a period (the room is used up)
    ds = np.linspace(w, w + p.period, 4001)
    gap = [margin * (level + _harm.limit_at(rc, cf, d)[0]) - amp - lip * d for d in ds]
    assert min(gap) < lip * 2 * p.period


def test_a_skip_stops_at_rem():
    p = T.replace(normal_harmonics=LOADS["gait"])
    seg = ClosedForm(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0))
    rc, cf = seg._row, seg._cf
    level = p.mu_s * p.normal_load
    # a bound far below the limit stops at the first bin end past rem
    w = _harm.limit_skip(rc, cf[CF_PHI], 0.0, 0.0, 0.0, level, 1.0 - 1e-9, 1.0)
    assert 1.0 <= w < 1.0 + p.period / N_LBIN
    # a phase beyond the table's reach: -1, the caller bounds the limit otherwise
    assert _harm.limit_skip(rc, 0.0, 2e6 / p.omega, 0.0, 0.0, level, 1.0, 1.0) == -1.0


def test_a_steady_roll_of_millions_of_periods_is_one_segment():
    """A roll that never exits, far past the table's reach (160,000 periods) and the
    scan's point budget (200,000): one skip per walk of the table once the transient
    has decayed, the least bin's bound beyond it.  (Before: an ``EventSearchError`` after
    200,000 scan points, some 170,000 periods in.)"""
    from rollslip_analytic import solve
    p = T.replace(c=0.05, mu_s=0.5, mu_k=0.4, normal_harmonics=LOADS["gait"])
    sol = solve(p, 3e6 * p.period, y0=(p.L + 0.3, 0.0, 0.0, 0.0))
    assert [s.regime for s in sol.segments] == [Regime.ROLL]
    # and it does roll: |P_r| stays below mu_s N(t) (checked late, over a period)
    a = ClosedForm(p, Regime.ROLL, 0.0, (p.L + 0.3, 0.0, 0.0, 0.0))
    for t in np.linspace(2e6 * p.period, 2e6 * p.period + p.period, 401):
        pr = abs(a.exit_scalar(t)[0])
        assert pr < p.mu_s * p.normal_load + a.moving_limit(t)[0]


def test_late_in_a_long_roll_the_scan_bounds_the_limit_without_the_table():
    """Where a rolling segment's own phase ``omega sigma`` passes ``LBIN_PHASE_MAX`` (a roll
    of some 160,000 periods) the skip bounds the moving limit from its value, rate and
    curvature bound, or from the table's least bin, instead of walking the table.  Scanned from such a late point, a segment must
    find the exit that a segment started there, with the same state, finds through the
    table."""
    from rollslip_analytic.exact.events import ScanStats, find_exit
    p = T.replace(c=0.05, mu_s=0.0024, mu_k=0.0024, normal_harmonics=LOADS["gait"])
    late = 2.0 * _harm.LBIN_PHASE_MAX / p.omega          # [s], local phase 2e6 rad
    a = ClosedForm(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0))
    thr = p.mu_s * p.normal_load
    span = 20 * p.period
    # start where the next exit is furthest (a stretch the envelope skip has to cross)
    best = None
    for off in np.linspace(0.0, p.period, 17)[:-1]:
        b = ClosedForm(p, Regime.ROLL, late + off, a.state_scalar(late + off))
        eb = find_exit(b, span, thr)
        if eb is not None and (best is None or eb > best[1]):
            best = (off, eb)
    assert best is not None and best[1] > p.period / 3     # the steady roll exits, later on
    off, eb = best
    stats = ScanStats()
    ea = find_exit(a, late + off + span, thr, sigma_from=late + off, stats=stats)
    assert ea is not None and stats.n_skip > 0              # it skipped (without the table)
    # the two closed forms agree to the rounding of the late state (|omega late| 1e-16 in
    # the phase, ~1e-10 s); the exit is a crossing, not a graze, so times agree as closely
    assert abs((ea - late - off) - eb) < 1e-7
