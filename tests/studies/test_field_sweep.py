"""The generalised sweep: any one or two fields, an optional start state, store and
executor support; from rest it is today's sweep."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.studies.bifurcation import bifurcation_diagram
from rollslip_analytic.studies.field_sweep import sweep_fields
from rollslip_analytic.studies.metrics import METRIC_NAMES
from rollslip_analytic.studies.store import SweepStore
from rollslip_analytic.studies.sweep import sweep

BASE = DiskParams.thesis()
OMEGAS = [0.80, 0.815, 0.83]
MUS = [0.004, 0.01]


def test_from_rest_it_is_the_sweep():
    s = sweep(BASE, OMEGAS, MUS, periods=300, discard=200, executor="serial")
    f = sweep_fields(BASE, {"omega": OMEGAS, "mu_s": MUS}, periods=300, discard=200,
                     executor="serial")
    # the same worker computation, point for point: bit-identical
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(getattr(f, name), getattr(s, name))
    assert f.rms_displacement.shape == (2, 3)


def test_one_axis_of_any_field_on_a_thread_pool():
    axes = {"k": [0.9, 1.0, 1.1]}
    base = DiskParams.thesis(omega=0.83, mu_s=0.01)
    serial = sweep_fields(base, axes, periods=200, discard=100, executor="serial")
    with cf.ThreadPoolExecutor(2) as ex:
        par = sweep_fields(base, axes, periods=200, discard=100, executor=ex)
    assert serial.rms_displacement.shape == (3,)
    np.testing.assert_array_equal(serial.rms_displacement, par.rms_displacement)
    # k = 1.0 is the base value: the same as a plain one-point sweep
    one = sweep(base, [0.83], [0.01], periods=200, discard=100, executor="serial")
    assert serial.rms_displacement[1] == one.rms_displacement[0, 0]


def test_a_start_state_selects_the_coexisting_attractor():
    # at omega = 0.824, mu_s = 0.01 the rest run rolls; started from the up sweep's
    # roll-slip state the same run keeps slipping (the coexistence band)
    base = DiskParams.thesis(mu_s=0.01)
    up = bifurcation_diagram(base, "omega", np.round(np.arange(0.819, 0.82405, 0.0005), 5),
                             mode="up")
    z = up.final_states[-1]
    y0 = (z[0], z[1], 0.0, z[2])
    rest = sweep_fields(base, {"omega": [0.824]}, periods=400, discard=300, executor="serial")
    carried = sweep_fields(base, {"omega": [0.824]}, periods=400, discard=300, y0=y0,
                           executor="serial")
    assert rest.slips_per_period[0] == 0.0
    assert carried.slips_per_period[0] > 0.1       # 2 slips per 11 periods
    assert carried.y0 == y0


def test_store_resumes(tmp_path):
    path = tmp_path / "s.sqlite"
    axes = {"omega": [0.80, 0.81], "c": [0.003, 0.006]}
    first = sweep_fields(BASE, axes, periods=200, discard=100, executor="serial", store=path)
    again = sweep_fields(BASE, axes, periods=200, discard=100, executor="serial", store=path)
    assert first.stats["n_computed"] == 4 and again.stats["n_reused"] == 4
    assert again.stats["n_computed"] == 0
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(first.metrics[name], again.metrics[name])
    with SweepStore(path) as st:
        assert len(st) == 4


@pytest.mark.parametrize("kwargs, name", [
    (dict(axes={}), "axes"), (dict(axes={"omega": [0.8], "mu_s": [0.01], "k": [1.0]}), "axes"),
    (dict(axes={"spring": [1.0]}), "axes"), (dict(axes={"omega": []}), "axes"),
    (dict(periods=10, discard=10), "discard"), (dict(y0=[1.0]), "y0"),
    (dict(y0=[1.0, 0.0, 0.0, 0.0], store="x.sqlite"), "store"),
    (dict(axes={"mu_s": [0.001]}), "mu_s|mu_k"),
])
def test_bad_arguments_are_named(kwargs, name):
    args = dict(base_params=BASE, axes={"omega": [0.8]}, periods=20, discard=10,
                executor="serial")
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        sweep_fields(**args)
