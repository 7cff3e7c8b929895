"""Attractor maps over two parameters: orientation, agreement with the sweep, the shot
orbit's multipliers and the rolling decay rate, executors."""

from __future__ import annotations

import concurrent.futures as cf
import functools
import math
import pickle

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import find_periodic_orbit
from rollslip_analytic.studies.attractor import MAP_FIELDS, attractor_map, attractor_point
from rollslip_analytic.studies.sweep import sweep

BASE = DiskParams.thesis()
AXES = {"omega": [0.80, 0.815], "mu_s": [10.0, 0.004]}
RUN = dict(transient_periods=1000, periods=200, samples=50, max_period=10)


@functools.lru_cache(maxsize=None)
def small_map():
    return attractor_map(BASE, AXES, **RUN)


def test_orientation_and_kinds():
    m = small_map()
    assert m.names == ("omega", "mu_s")
    for name in MAP_FIELDS:
        assert getattr(m, name).shape == (2, 2)      # (len(mu_s), len(omega))
    assert not m.errors
    # mu_s = 10 never slips; at (0.815, 0.004) the thesis's periodic roll-slip orbit
    assert m.slips_per_period[0].tolist() == [0.0, 0.0]
    # (a count times T over the window span: exact up to the rounding of n T)
    assert m.slips_per_period[1, 1] == pytest.approx(1.0, rel=1e-14) and m.period[1, 1] == 1
    assert m.stats["n_points"] == 4


def test_lyapunov_matches_the_shot_orbit_and_the_rolling_decay():
    m = small_map()
    p = BASE.replace(omega=0.815, mu_s=0.004)
    o = find_periodic_orbit(p, transient_periods=1000)
    # on a settled period-1 orbit the per-period QR exponents are log|mu| / T up to the
    # orbit's convergence (0.9^1000 after the transient) and rounding: 1e-9 s^-1
    assert m.lyapunov[1, 1] == pytest.approx(math.log(abs(o.multipliers[0])) / p.period,
                                             abs=1e-9)
    # pure rolling decays at c / (2 m_eff) = 1e-3 s^-1; over 200 periods the finite-time
    # estimate of the complex pair oscillates about it (measured within 15%)
    rate = BASE.c / (2 * BASE.m_eff)
    assert m.lyapunov[0] == pytest.approx([-rate, -rate], rel=0.2)


def test_metrics_reproduce_the_sweep():
    m = small_map()
    s = sweep(BASE, AXES["omega"], AXES["mu_s"], periods=1200, discard=1000,
              executor="serial")
    # the same runs from rest and the same window [1000 T, 1200 T]; only segments before
    # the window are dropped: a few ulps
    np.testing.assert_allclose(m.rms_displacement, s.rms_displacement, rtol=1e-13)
    np.testing.assert_array_equal(m.slips_per_period, s.slips_per_period)


def test_any_two_fields_on_a_thread_pool():
    axes = {"k": [0.9, 1.1], "c": [0.2, 0.3]}
    base = DiskParams.thesis(omega=0.83, mu_s=10.0)
    run = dict(transient_periods=200, periods=50, samples=20, max_period=5)
    serial = attractor_map(base, axes, **run)
    with cf.ThreadPoolExecutor(2) as ex:
        par = attractor_map(base, axes, executor=ex, **run)
    # strongly damped rolling: settled period-1 linear responses.  Still underdamped
    # (k / m_eff > c^2 / (4 m_eff^2)): a complex pair of multipliers of equal moduli, so
    # the largest exponent is the decay rate c / (2 m_eff); measured within 2% over 50
    # periods (the finite-time QR estimate of a complex pair oscillates about it)
    assert serial.period.tolist() == [[1, 1], [1, 1]]
    rate = np.array([0.2, 0.3])[:, None] / (2 * base.m_eff)
    np.testing.assert_allclose(serial.lyapunov, -rate * np.ones((1, 2)), rtol=0.02)
    for name in MAP_FIELDS:
        np.testing.assert_array_equal(getattr(serial, name), getattr(par, name))


def test_worker_is_plain_data():
    # what a process pool or a Dask executor needs
    assert pickle.loads(pickle.dumps(attractor_point)) is attractor_point
    out = attractor_point(BASE.to_dict(), {"omega": 0.815, "mu_s": 0.004}, 100, 20, 10, 5)
    assert set(out) == set(MAP_FIELDS)
    assert all(isinstance(v, (int, float)) for v in out.values())


def test_on_a_process_pool():
    with cf.ProcessPoolExecutor(2) as ex:
        par = attractor_map(BASE, AXES, executor=ex, **RUN)
    ref = small_map()
    # the same computation in another process: bit-identical (no BLAS in the path)
    for name in MAP_FIELDS:
        np.testing.assert_array_equal(getattr(ref, name), getattr(par, name))


@pytest.mark.parametrize("kwargs, name", [
    (dict(axes={"omega": [0.8]}), "axes"), (dict(axes={"omega": [0.8], "spring": [1]}), "axes"),
    (dict(axes={"omega": [], "mu_s": [0.01]}), "axes"), (dict(axes=[0.8, 0.01]), "axes"),
    (dict(transient_periods=-1), "transient_periods"), (dict(periods=1), "periods"),
    (dict(samples=5, max_period=5), "samples"), (dict(max_period=0), "max_period"),
    (dict(samples=300, periods=200), "samples"), (dict(tol=0.0), "tol"),
    (dict(axes={"omega": [0.8], "mu_s": [0.001]}), "mu_s|mu_k"),
    (dict(axes={"omega": [0.0], "mu_s": [0.01]}), "omega"),
])
def test_bad_arguments_are_named(kwargs, name):
    args = dict(base_params=BASE, axes=AXES, **RUN)
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        attractor_map(**args)
