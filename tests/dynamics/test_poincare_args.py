"""Arguments of the stroboscopic map: every bad one is refused, by name, before any work."""

import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import (MapJacobian, PoincareMap, full_state, poincare_map,
                                        reduce_state)

THESIS = DiskParams.thesis(omega=0.815, mu_s=0.004)


def test_reduce_and_full_state_round_trip():
    y = (1.1, -0.2, 7.0, 0.3)
    z = reduce_state(y)
    assert z.tolist() == [1.1, -0.2, 0.3]
    assert full_state(z, theta=7.0) == y
    assert full_state(z) == (1.1, -0.2, 0.0, 0.3)
    assert reduce_state(np.zeros((5, 4))).shape == (5, 3)


@pytest.mark.parametrize("bad", [(1.0, 2.0), (1.0, 2.0, 3.0, 4.0), (1.0, math.nan, 0.0),
                                 (1.0, math.inf, 0.0), "abc", 3.0, (1.0, "2", 0.0), None])
def test_bad_z_is_refused_by_name(bad):
    pm = poincare_map(THESIS)
    with pytest.raises(ValueError, match="z"):
        pm(bad)
    with pytest.raises(ValueError, match="z"):
        pm.jacobian(bad)


def test_reduce_state_needs_four_components():
    with pytest.raises(ValueError, match="4 components"):
        reduce_state([1.0, 2.0, 3.0])


@pytest.mark.parametrize("kw,name", [({"periods": 0}, "periods"), ({"periods": 1.5}, "periods"),
                                     ({"periods": True}, "periods"), ({"phase": 1.0}, "phase"),
                                     ({"phase": -0.1}, "phase"), ({"phase": math.nan}, "phase"),
                                     ({"phase": "0.5"}, "phase")])
def test_bad_map_arguments_are_refused_by_name(kw, name):
    with pytest.raises(ValueError, match=name):
        poincare_map(THESIS, **kw)


def test_omega_zero_is_refused():
    with pytest.raises(ValueError, match="omega"):
        poincare_map(THESIS.replace(omega=0.0))


def test_params_must_be_disk_params():
    with pytest.raises(ValueError, match="params"):
        poincare_map({"omega": 1.0})


def test_section_times_and_types():
    pm = poincare_map(THESIS, periods=3, phase=0.25)
    assert isinstance(pm, PoincareMap)
    T = 2 * math.pi / THESIS.omega
    assert pm.period == T
    assert pm.t_section(0) == 0.25 * T and pm.t_section(4) == 4.25 * T
    with pytest.raises(ValueError, match="n"):
        pm.t_section(1.5)
    res = pm.jacobian([THESIS.L, 0.0, 0.0])
    assert isinstance(res, MapJacobian)
    assert res.manifold == "roll" and res.J.shape == (2, 2) and res.z_next.shape == (3,)
    # the solution spans exactly the three periods from the section
    assert res.solution.table.t_start[0] == pm.t_section(0)
    assert res.solution.table.t_end[-1] == pytest.approx(pm.t_section(3), rel=1e-15)
    np.testing.assert_array_equal(res.z_next, pm([THESIS.L, 0.0, 0.0]))
