"""The proven scan with a moving friction limit: a graze of ``|P_r| - mu_s N(t)``.

The grazing guarantee (``docs/model.md`` section 7) holds for the exit functions
``+-P_r - mu_s N(t)`` themselves: their derivative bounds include the moving limit's
(``exact/_bounds.py``, ``probe_x``), so every crossing whose overshoot exceeds their
evaluation error is found, wherever the worst margin is.  With ``N(t)`` varying that can
be well after a peak of ``|P_r|``, while ``|P_r|`` falls: a scan of ``P_r`` alone against
the mean limit would not even see it.

Construction: on a steady rolling segment of the thesis case, a ``3 omega`` load
``N(t) = N_mean + 4 sin(3 omega t + 7 pi/6)`` makes ``h(t) = |P_r(t)| - 4 mu_s sin(3
omega t + 7 pi / 6)`` peak 0.12 periods after the peak of ``|P_r|`` (``|P_r|`` falling
there); ``N_mean = (h* - eps) / mu_s`` then makes ``|P_r| - mu_s N(t)`` touch zero with the
overshoot ``eps`` at that point, and only there.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.exact.closed_form import ClosedForm
from rollslip_analytic.model.regimes import Regime
from rollslip_analytic.solution import EndReason

BASE = DiskParams.thesis(omega=0.815, mu_s=0.004)
J, AMP, PSI = 3, 4.0, 7.0 * math.pi / 6.0


def _construction():
    """The rolling segment's start, the local time ``s*`` of the peak of ``h`` over the
    window, ``h*`` and ``h''(s*)``, and the window's length."""
    sol = solve(BASE, 32 * BASE.period)
    seg = next(s for s in sol.segments if s.regime is Regime.ROLL and s.t_start > 30 * BASE.period)
    cf = ClosedForm(BASE, Regime.ROLL, seg.t_start, seg.y_start)
    nu, mu = J * BASE.omega, BASE.mu_s
    window = 0.6 * BASE.period

    def h(s):
        P, dP, d2P = cf.exit3(s)
        a = nu * (seg.t_start + s) + PSI
        sg = math.copysign(1.0, P)
        return (abs(P) - mu * AMP * math.sin(a), sg * dP - mu * AMP * nu * math.cos(a),
                sg * d2P + mu * AMP * nu * nu * math.sin(a))
    grid = np.linspace(0.0, window, 6001)
    s = float(grid[int(np.argmax([h(u)[0] for u in grid]))])
    for _ in range(20):                        # Newton on h' = 0
        _, d1, d2 = h(s)
        s -= d1 / d2
    # the peak of |P_r| before it
    peak = max(grid[grid < s], key=lambda u: abs(cf.exit3(u)[0]))
    return seg, cf, s, h(s)[0], h(s)[2], float(peak), window


@pytest.fixture(scope="module")
def construction():
    return _construction()


def test_the_graze_comes_well_after_the_peak_while_the_rolling_force_falls(construction):
    seg, cf, s_star, h_star, h2, peak, window = construction
    assert 0.05 * BASE.period < s_star - peak        # 0.12 periods after |P_r|'s peak
    P, dP, _ = cf.exit3(s_star)
    assert math.copysign(1.0, P) * dP < 0.0          # |P_r| is falling there
    assert h2 < 0.0 and 0.0 < s_star < window


@pytest.mark.parametrize("eps_rel", [1e-6, 1e-10, 1e-12])
def test_a_thin_overshoot_of_the_moving_limit_is_found(construction, eps_rel):
    seg, _, s_star, h_star, h2, _, window = construction
    eps = eps_rel * h_star
    p = BASE.replace(N_mean=(h_star - eps) / BASE.mu_s, normal_harmonics=[(J, AMP, PSI)])
    sol = solve(p, seg.t_start + window, seg.y_start, t0=seg.t_start)
    first = sol.segments[0]
    assert first.regime is Regime.ROLL and first.end_reason is EndReason.SLIP_ONSET
    # the first crossing is at s* - sqrt(2 eps / |h''|) (the quadratic top of the graze;
    # its cubic term moves it by ~eps/|h''| relative, far below the slack of 10 %)
    half = math.sqrt(2.0 * eps / abs(h2))
    t_cross = seg.t_start + s_star - half
    assert abs(first.t_end - t_cross) <= 0.1 * half + 1e-9
    assert sol.segments[1].regime.is_slip


def test_a_near_miss_of_the_moving_limit_rolls_on(construction):
    seg, _, s_star, h_star, _, _, window = construction
    p = BASE.replace(N_mean=(h_star + 1e-10 * h_star) / BASE.mu_s,
                     normal_harmonics=[(J, AMP, PSI)])
    sol = solve(p, seg.t_start + window, seg.y_start, t0=seg.t_start)
    assert sol.n_segments == 1 and sol.segments[0].end_reason is EndReason.T_END
