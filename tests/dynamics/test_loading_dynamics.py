"""The exact dynamics under the general loading: the stroboscopic map's Jacobian with a
moving friction limit (saltation matrices with mu_s N(t), mu_k N(t) and the gap's rate),
periodic orbits, and the mirror symmetry only where the loading has it."""

import numpy as np
import pytest

from rollslip_analytic import DiskParams, find_periodic_orbit
from rollslip_analytic.dynamics.periodicity import has_mirror_symmetry

from dyn_cases import fd_errors, section_point

STEPS = (2e-4, 1e-4, 5e-5)
BASE = DiskParams.thesis(omega=0.815, mu_s=0.004)
#: a normal load at 2 omega (the mirror symmetry kept) and an even shear harmonic (lost)
NORMAL_2W = BASE.replace(normal_harmonics=[(2, 2.0, 0.4)])
GAIT = BASE.replace(harmonics=[(2, 0.0008, 0.3), (3, 0.0004, -1.0)], F_mean=0.0002,
                    N_mean=9.0, normal_harmonics=[(1, 3.0, 0.2), (2, 1.5, -0.7)])


def _second_order(errs, J):
    """As in test_poincare_jacobian.py: error / 4 per halving, the finest a small part
    of |J| (a saltation matrix with the constant limit's jump would leave O(1e-2 |J|))."""
    for a, b in zip(errs, errs[1:]):
        assert 3.0 < a / b < 5.5, errs
    assert errs[-1] < 1e-4 * np.abs(J).max(), errs


@pytest.mark.parametrize("params", [NORMAL_2W, GAIT], ids=["normal_2w", "gait"])
def test_map_jacobian_under_a_varying_load_is_second_order_exact(params):
    pm, z, n = section_point(params, 300, 0.0)
    res = pm.jacobian(z, n)
    assert "roll" in res.regimes and any(r.startswith("slip") for r in res.regimes)
    manifold = res.manifold
    _second_order(fd_errors(pm, z, n, res.J, manifold, STEPS), res.J)


def test_a_periodic_orbit_under_gait_loading_and_its_mirror():
    z0 = section_point(GAIT, 300, 0.0)[1]
    orbit = find_periodic_orbit(GAIT, 1, z0=z0)
    assert orbit.residual < 1e-10 and orbit.slips_per_period > 0
    assert not has_mirror_symmetry(GAIT) and orbit.mirror is None and not orbit.symmetric
    with pytest.raises(ValueError, match="no mirror symmetry"):
        orbit.mirror_partner()
    assert has_mirror_symmetry(NORMAL_2W) and has_mirror_symmetry(BASE)
    assert not has_mirror_symmetry(BASE.replace(F_mean=1e-4))
    assert not has_mirror_symmetry(BASE.replace(normal_harmonics=[(1, 1.0, 0.0)]))
    assert has_mirror_symmetry(BASE.replace(harmonics=[(3, 1e-3, 0.0)]))
