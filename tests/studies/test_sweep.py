"""Sweeps: the thesis's conclusions (Chapter 3) on a coarse grid, executors (serial,
threads, the default process pool, Dask), failed points, progress bar, CSV round trip.

Runtime: about 10-20 s on 2 cores (the coarse thesis sweep is ~75 full 1400-period runs).
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import math

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.studies.metrics import METRIC_NAMES, steady_state_metrics
from rollslip_analytic.studies.result import SweepResult
from rollslip_analytic.studies.sweep import sweep, sweep_point
from rollslip_analytic.studies.thesis import THESIS_MU_S
from rollslip_analytic.studies.figures import slip_cap

from studies_helpers import SQRT2, rolling_amplitude, run


# ====================================================================== the thesis's conclusions
FID_OMEGAS = np.round(np.arange(0.800, 0.8351, 0.0025), 6)     # 15 points across resonance


@pytest.fixture(scope="module")
def thesis_grid():
    with cf.ProcessPoolExecutor(max_workers=2) as ex:
        return sweep(DiskParams.thesis(), FID_OMEGAS, THESIS_MU_S, executor=ex, progress=False)


def test_sweep_result_shape_and_metadata(thesis_grid):
    r = thesis_grid
    assert r.shape == (5, len(FID_OMEGAS))
    for name in METRIC_NAMES:
        arr = r.metric(name)
        assert arr.shape == r.shape and np.isfinite(arr).all()
        assert not arr.flags.writeable
    assert r.periods == 1400 and r.discard == 1000 and not r.errors
    assert r.stats["n_computed"] == r.stats["n_points"] == 5 * len(FID_OMEGAS)
    # a grid point equals a direct computation
    i, j = 3, 6
    direct = steady_state_metrics(run(r.point_params(i, j))).to_dict()
    assert {k: r.metric(k)[i, j] for k in METRIC_NAMES} == direct


def test_mu_s_10_never_slips_and_is_the_linear_rolling_response(thesis_grid):
    r = thesis_grid
    i = list(r.mu_s_values).index(10.0)
    assert (r.slip_fraction[i] == 0).all() and (r.rms_power[i] == 0).all()
    expected = np.array([rolling_amplitude(r.point_params(i, j)) / SQRT2
                         for j in range(len(r.omegas))])
    # Not exactly X/sqrt(2): at the thesis's c = 0.003 the transient from rest has decayed by
    # exp(-c t/(2 m_eff)) ~ exp(-7.6) ~ 5e-4 at period 1000, and its beat with the forced
    # response moves the RMS by about that fraction of the (comparable) transient amplitude.
    np.testing.assert_allclose(r.rms_displacement[i], expected, rtol=5e-3)


def test_lower_mu_s_caps_the_resonance_peak(thesis_grid):
    r = thesis_grid
    peaks = r.rms_displacement.max(axis=1)          # rows in THESIS_MU_S order (ascending)
    assert np.all(np.diff(peaks) > 0), peaks
    for i, mu in enumerate(r.mu_s_values):
        if mu >= 1.0:
            continue
        j = int(np.argmax(r.rms_displacement[i]))
        cap = float(slip_cap(r.point_params(i, j), r.omegas[j]))
        # The cap mu_s g (m R^2/I)/omega^2/sqrt(2) bounds a *harmonic* rolling orbit; the
        # capped orbit is not harmonic (it slips, and one-sided slips offset its mean), and the
        # grid samples the plateau.  Observed ratios are 0.96-1.01; 10% still rejects every
        # plausible mistake: no cap (4x higher), a missing sqrt(2) (41%), mu_k instead of mu_s
        # (>= 33%), I/(mR^2) instead of mR^2/I (4x).
        assert r.rms_displacement[i, j] == pytest.approx(cap, rel=0.10), (mu, r.omegas[j])
        # ... and the plateau is flat: the capped curve stays within 10% of its peak wherever
        # that mu_s slips.
        slipping = r.slip_fraction[i] > 0
        assert slipping.sum() >= 2
        assert r.rms_displacement[i][slipping].min() >= 0.85 * r.rms_displacement[i, j]


def test_slipping_band_widens_as_mu_s_falls(thesis_grid):
    r = thesis_grid
    finite = [i for i, mu in enumerate(r.mu_s_values) if mu < 1.0]   # ascending mu_s
    widths, counts = [], []
    for i in finite:
        w = r.omegas[r.slip_fraction[i] > 0]
        assert w.size, r.mu_s_values[i]
        widths.append(w.max() - w.min())
        counts.append(w.size)
    # non-increasing with mu_s on the grid (0.0025 rad/s resolution), strictly over the range
    assert all(a >= b for a, b in zip(widths, widths[1:])), widths
    assert all(a >= b for a, b in zip(counts, counts[1:])), counts
    assert widths[0] > widths[-1] and counts[0] > counts[-1]
    # the bands are nested: a frequency that slips at some mu_s slips at every lower one
    for lo, hi in zip(finite, finite[1:]):
        assert np.all((r.slip_fraction[hi] > 0) <= (r.slip_fraction[lo] > 0))


def test_lower_mu_s_lowers_slip_velocity_and_power(thesis_grid):
    # Figs. 3-5 and 3-6: the slip velocity and the contact power near resonance fall with mu_s.
    r = thesis_grid
    finite = [i for i, mu in enumerate(r.mu_s_values) if mu < 1.0]
    vmax = [r.rms_slip_velocity[i].max() for i in finite]
    pmax = [r.rms_power[i].max() for i in finite]
    assert np.all(np.diff(vmax) > 0), vmax
    assert np.all(np.diff(pmax) > 0), pmax


# ====================================================================== sweep mechanics
def test_sweep_serial_equals_pool_and_point_function():
    base = DiskParams.thesis()
    omegas, mus = [0.81, 0.8165, 0.83], [0.004, 10.0]
    serial = sweep(base, omegas, mus, executor="serial")
    also_serial = sweep(base, omegas, mus, executor=False)
    with cf.ThreadPoolExecutor(2) as ex:
        threaded = sweep(base, omegas, mus, executor=ex)
    pooled = sweep(base, omegas, mus)               # default process pool
    for other in (also_serial, threaded, pooled):
        for name in METRIC_NAMES:
            np.testing.assert_array_equal(other.metric(name), serial.metric(name))
    point = sweep_point(base.to_dict(), 0.8165, 0.004, 1400, 1000)
    assert point == {k: serial.metric(k)[0, 1] for k in METRIC_NAMES}
    assert serial.stats["executor"] == "serial" and pooled.stats["executor"].startswith("Process")


def test_sweep_duplicates_and_short_runs():
    base = DiskParams.thesis()
    r = sweep(base, [0.82, 0.82, 0.83], [0.01], periods=60, discard=20, executor="serial")
    assert r.stats["n_points"] == 2
    np.testing.assert_array_equal(r.rms_displacement[0, 0], r.rms_displacement[0, 1])
    p = base.replace(omega=0.83, mu_s=0.01)
    direct = steady_state_metrics(solve(p, 60 * p.period), periods=(20, 60))
    assert r.rms_displacement[0, 2] == direct.rms_displacement


def test_sweep_argument_errors():
    base = DiskParams.thesis()
    with pytest.raises(ValueError, match="discard"):
        sweep(base, [0.8], [0.01], periods=100, discard=100)
    with pytest.raises(ValueError, match="integers"):
        sweep(base, [0.8], [0.01], periods=100.5, discard=10)
    with pytest.raises(TypeError, match="DiskParams"):
        sweep(base.to_dict(), [0.8], [0.01])
    with pytest.raises(ValueError, match="empty"):
        sweep(base, [], [0.01])
    with pytest.raises(ValueError, match="finite"):
        sweep(base, [0.8, float("nan")], [0.01])
    with pytest.raises(TypeError, match="executor"):
        sweep(base, [0.8], [0.01], executor="threads")


def test_invalid_points_are_recorded_not_raised():
    base = DiskParams.thesis()
    r = sweep(base, [0.0, 0.83], [0.001, 0.01], periods=40, discard=10, executor="serial")
    # mu_s = 0.001 < mu_k = 0.003 fails in DiskParams; omega = 0 has no forcing period
    assert set(r.errors) == {(0, 0), (0, 1), (1, 0)}
    assert "mu_s must be >= mu_k" in r.errors[(0, 1)]
    assert r.errors[(1, 0)].startswith("ValueError")
    for name in METRIC_NAMES:
        arr = r.metric(name)
        assert np.isnan(arr[0]).all() and np.isnan(arr[1, 0]) and np.isfinite(arr[1, 1])
    assert r.stats["n_errors"] == 3


def test_progress_bar_falls_back_silently(monkeypatch, capsys):
    import sys
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    r = sweep(DiskParams.thesis(), [0.83], [10.0], periods=20, discard=10, executor="serial",
              progress=True)
    assert np.isfinite(r.rms_displacement).all()
    assert capsys.readouterr().err == ""


def test_sweep_result_csv_round_trip(tmp_path):
    base = DiskParams.thesis()
    r = sweep(base, [0.815, 0.83], [0.001, 0.01], periods=60, discard=20, executor="serial")
    path = r.to_csv(tmp_path / "grid.csv")
    back = SweepResult.from_csv(path)
    np.testing.assert_array_equal(back.omegas, r.omegas)
    np.testing.assert_array_equal(back.mu_s_values, r.mu_s_values)
    for name in METRIC_NAMES:
        # bit-exact (floats are written with repr), NaN where the points failed
        np.testing.assert_array_equal(back.metric(name), r.metric(name))
    assert dict(back.errors) == dict(r.errors)
    assert (back.periods, back.discard) == (60, 20)
    for f in ("m", "R", "k", "c", "L", "F", "mu_k", "I", "g"):
        assert getattr(back.base_params, f) == getattr(base, f)
    assert back.point_params(1, 0) == base.replace(omega=0.815, mu_s=0.01)


# starts a LocalCluster of two worker processes: ~3-4 s idle, 6-8 s loaded
@pytest.mark.slow
def test_dask_distributed_executor():
    # Runs whenever the `dask` extra is installed (skipped otherwise).  Two worker
    # processes of one thread each: the points are computed in other processes, whose
    # metrics must still be bit-identical to the serial run (see studies/metrics.py on
    # BLAS-free sums).  ":0": any free port for the dashboard, so no port warning.
    distributed = pytest.importorskip("dask.distributed")
    base = DiskParams.thesis()
    omegas, mus = [0.81, 0.83], [0.004, 0.01]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        r = sweep(base, omegas, mus, executor=client.get_executor())
    ref = sweep(base, omegas, mus, executor="serial")
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(r.metric(name), ref.metric(name))


def test_points_go_to_workers_in_chunks():
    from rollslip_analytic.studies import sweep as sweep_mod
    todo = [(0.004, 0.78 + 0.001 * i) for i in range(1005)]
    chunks = sweep_mod._chunks(todo, 2)
    assert [pt for c in chunks for pt in c] == todo           # every point once, in order
    assert len(chunks) == 16 and max(map(len, chunks)) == 63  # ~8 tasks per worker
    assert sweep_mod._chunks(todo[:3], 2) == [[p] for p in todo[:3]]
