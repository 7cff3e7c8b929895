"""find_periodic_orbit rejects fixed points on the map's discontinuity at the rolling
manifold (rollslip_analytic.dynamics.orbits, find_periodic_orbit Notes)."""

from __future__ import annotations

import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import ShootingError, find_periodic_orbit, poincare_map

#: The stick-slip orbit at omega = 0.815 continued down in mu_s grazes at
#: mu_s = 0.0038149113411 (a slip onset becomes tangential) and does not persist.  Just
#: above it, shooting from next to the orbit's section point converges onto a point a
#: rounding error off the rolling manifold that starts a finite slip (the continuation's
#: shot past the graze found it; the continuation rejects it by its regime times).
MU_S, Z0 = 0.003814911335845478, (0.91048468, 0.05757337, 0.1151467)


def test_fixed_point_on_the_discontinuity_is_rejected():
    p = DiskParams.thesis(omega=0.815, mu_s=MU_S)
    with pytest.raises(ShootingError, match="discontinuity") as info:
        find_periodic_orbit(p, z0=Z0)
    err = info.value
    assert err.at_discontinuity
    # Newton had converged: the residual was below the default tolerance (1e-11)
    assert err.residuals[-1] < 1e-11
    assert "contact velocity" in str(err)


def test_the_rejected_point_is_not_a_periodic_motion():
    """What the check sees, done by hand: the slipping start near Z0 returns to the
    section rolling, and the next period from that rolling state is another motion: it
    rolls on at the section (no slip+ there), the sequence of the old, grazed orbit."""
    p = DiskParams.thesis(omega=0.815, mu_s=MU_S)
    pm = poincare_map(p)
    z = (Z0[0], Z0[1], Z0[1] / p.R - 1e-9)     # a hair off the manifold (vc > 0): it slips
    mj = pm.jacobian(z)
    assert mj.manifold == "slip" and mj.regimes == ("slip+", "roll", "slip-", "roll")
    back = pm.jacobian(mj.z_next)
    assert back.manifold == "roll" and back.regimes == ("roll", "slip-", "roll")


def test_genuine_stick_slip_orbit_still_found():
    o = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.0039))
    assert o.regime_sequence == ("roll", "slip-", "roll") and o.stable
    assert o.residual < 1e-11
