"""The exact solver's table dense output ("closed-form"): the table reproduces the
solver's own closed forms bit for bit, and the registry finds it."""


import numpy as np
import pytest

from rollslip_analytic import DiskParams, Regime, solve
from rollslip_analytic.dense import register_table_dense, table_dense
from rollslip_analytic.exact import solver as solver_mod
from rollslip_analytic.exact import table_dense as td
from rollslip_analytic.exact.closed_form import ClosedForm

P = DiskParams.thesis(omega=0.815, mu_s=0.004)


@pytest.fixture(scope="module")
def run():
    """A solution, and each of its segments computed again on its own by the kernel
    (``advance_segment``: the record the scan worked with, as a ClosedForm)."""
    sol = solve(P, 60 * P.period, y0=(P.L, 0.05, 0.0, 0.0))  # slip+, then roll, slip-
    own = []
    for k, seg in enumerate(sol.segments):
        vc = 0.0 if (seg.regime.is_slip and k > 0) else None     # a slip after a switch
        own.append(solver_mod.advance_segment(P, seg.regime, seg.t_start, seg.y_start,
                                              sol.t_end, vc_start=vc))
    return sol, own


def test_registered_by_name():
    assert table_dense("closed-form") is td.CLOSED_FORM
    assert td.CLOSED_FORM.coef_names == td.COEF_NAMES and td.COEF_NAMES[0] == "vc_start"
    # the stored columns are ClosedForm slots
    cf = ClosedForm(DiskParams.thesis(), "slip+", 1.0, (0.2, 0.1, 0.0, 0.0))
    assert all(isinstance(getattr(cf, name), float) for name in td.COEF_NAMES)


def test_table_reproduces_the_solvers_closed_forms(run):
    sol, segs = run
    assert len(segs) == sol.n_segments > 20
    regimes = set()
    for i, seg in enumerate(segs):
        cf = seg.dense
        assert isinstance(cf, ClosedForm)
        # the segment computed on its own ends where the run's segment ends
        assert (seg.t_end, seg.y_end) == (sol.segments[i].t_end, sol.segments[i].y_end)
        assert sol.table.coef[i].tolist() == [getattr(cf, n) for n in td.COEF_NAMES]
        tt = seg.t_start + seg.duration * np.linspace(0.0, 1.0, 9)
        idx = np.full(tt.size, i)
        # bit for bit: the rebuilt closed form is the solver's, the same arithmetic
        assert np.array_equal(td.CLOSED_FORM.evaluate(P, sol.table, idx, tt), cf(tt))
        assert np.array_equal(td.CLOSED_FORM.segment_dense(P, sol.table, i)(tt), cf(tt))
        assert np.array_equal(sol(tt[1:-1]), cf(tt[1:-1]))
        regimes.add(seg.regime)
    assert regimes == set(Regime)            # every regime's closed form went through


def test_evaluate_groups_and_scalars(run):
    sol, segs = run
    tab = sol.table
    i, j = 3, 4
    ti = segs[i].t_start + segs[i].duration * np.array([0.7, 0.1, 0.4])   # unsorted in a group
    tj = segs[j].t_start + segs[j].duration * np.array([0.5, 0.2])
    idx = np.array([i, i, i, j, j])
    got = td.CLOSED_FORM.evaluate(P, tab, idx, np.concatenate([ti, tj]))
    assert np.array_equal(got, np.concatenate([segs[i].dense(ti), segs[j].dense(tj)], axis=1))
    one = td.CLOSED_FORM.evaluate(P, tab, np.array([j]), tj[:1])          # the scalar path
    assert one.shape == (4, 1) and np.array_equal(one[:, 0], segs[j].dense(tj)[:, 0])
    assert td.CLOSED_FORM.evaluate(P, tab, np.array([], dtype=np.int64),
                                   np.array([])).shape == (4, 0)


def test_register_rejects_what_is_not_a_table_dense():
    with pytest.raises(ValueError, match="needs name, coef_names, evaluate and segment_dense"):
        register_table_dense(object())

    class Nameless(td.ClosedFormTable):
        name = ""

    with pytest.raises(ValueError, match="non-empty str"):
        register_table_dense(Nameless())
    assert table_dense("closed-form") is td.CLOSED_FORM
