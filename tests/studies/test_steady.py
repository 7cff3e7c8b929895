"""``sweep(method="shooting")`` and ``studies.steady``: shot orbits against the linear
steady state and the long run, the fallback bit for bit, store keys and the upgrade of a
version-1 store, executors.

Runtime: a few seconds on 2 cores (short fallback runs, one small process pool).
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
import sqlite3

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import find_periodic_orbit, reduce_state
from rollslip_analytic.dynamics.periodicity import scaled_distance
from rollslip_analytic.studies.metrics import METRIC_NAMES, steady_state_metrics
from rollslip_analytic.studies.steady import steady_state, shooting_point
from rollslip_analytic.studies.store import SweepStore, point_key
from rollslip_analytic.studies.sweep import sweep, sweep_point

from studies_helpers import SQRT2, rolling_amplitude, run

BASE = DiskParams.thesis()
#: Short runs: the fallback long run is the default sweep's computation whatever its length.
QUICK = dict(periods=60, discard=20, transient_periods=50)


def _must_not_run(params, omega, mu_s, periods, discard):
    raise AssertionError("a stored point was recomputed")


def test_a_rolling_point_is_the_linear_steady_state():
    p = BASE.replace(omega=0.815, mu_s=10.0)
    st = steady_state(p, 60, 20, transient_periods=10)
    assert st.method == "shooting" and st.orbit_periods == 1 and st.reason == ""
    m = st.metrics
    # the shot orbit is the linear steady state: the Gauss-Legendre quadrature is converged
    # to rounding (studies/metrics.py), so 1e-12 relative leaves room for a few ulps only
    assert m.rms_displacement == pytest.approx(rolling_amplitude(p) / SQRT2, rel=1e-12)
    assert m.slip_fraction == 0.0 and m.slips_per_period == 0.0
    assert abs(m.theta_drift) < 1e-12            # theta' = x'/R: no drift over one period
    assert m.t_end - m.t_start == pytest.approx(p.period, rel=1e-15)
    # ... while 60 periods from rest are still far from it (decay rate c/(2 m_eff) = 1e-3/s)
    long = steady_state_metrics(run(p, 60), periods=(20, 60))
    assert abs(long.rms_displacement / m.rms_displacement - 1.0) > 0.1


def test_the_thesis_stick_slip_orbit_matches_the_long_run():
    p = BASE.replace(omega=0.815, mu_s=0.004)
    st = steady_state(p, transient_periods=100)
    assert st.method == "shooting" and st.orbit_periods == 1 and st.orbit.stable
    long = steady_state_metrics(run(p), periods=(1000, 1400))
    # Largest multiplier ~0.90: after 1000 periods the long run's transient is ~1e-45 of
    # its start, so the two differ only by quadrature rounding over 1 vs 400 periods.
    for name in ("rms_displacement", "rms_slip_velocity", "rms_power", "mean_power",
                 "slip_fraction"):
        assert getattr(st.metrics, name) == pytest.approx(getattr(long, name), rel=1e-9), name
    assert st.metrics.slips_per_period == 1.0 and long.slips_per_period == pytest.approx(1.0)


def test_no_stable_orbit_falls_back_to_the_long_run_bit_for_bit():
    p = BASE.replace(omega=0.815, mu_s=0.01)           # irregular: no orbit of period <= 4
    st = steady_state(p, 60, 20, max_period=2, transient_periods=50)
    assert st.method == "long-run" and st.orbit_periods == 0 and st.orbit is None
    assert "period 1" in st.reason and "period 2" in st.reason
    default = sweep_point(BASE.to_dict(), 0.815, 0.01, 60, 20)
    assert st.metrics.to_dict() == default                      # the same computation
    point = shooting_point(BASE.to_dict(), 0.815, 0.01, 60, 20, max_period=2,
                           transient_periods=50)
    assert point == {**default, "steady_method": "long-run", "orbit_periods": 0}


def test_shooting_sweep_records_the_method_and_keeps_the_default_unchanged(tmp_path):
    omegas, mus = [0.815], [0.004, 0.01, 10.0]
    store = tmp_path / "s.sqlite"
    shot = sweep(BASE, omegas, mus, executor="serial", store=store, method="shooting", **QUICK)
    assert shot.method == "shooting" and "method='shooting'" in repr(shot)
    assert shot.steady_method[:, 0].tolist() == ["shooting", "long-run", "shooting"]
    assert shot.orbit_periods[:, 0].tolist() == [1, 0, 1]
    assert not shot.steady_method.flags.writeable
    default = sweep(BASE, omegas, mus, periods=60, discard=20, executor="serial", store=store)
    assert default.stats["n_computed"] == 3          # shot points have keys of their own
    assert default.method == "long-run" and default.steady_method is None
    np.testing.assert_array_equal(shot.rms_displacement[1], default.rms_displacement[1])
    assert shot.rms_displacement[2, 0] != default.rms_displacement[2, 0]
    again = sweep(BASE, omegas, mus, executor="serial", store=store, method="shooting",
                  worker=_must_not_run, **QUICK)     # resumed from the store, exactly
    assert again.stats["n_reused"] == 3
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(again.metric(name), shot.metric(name))
    np.testing.assert_array_equal(again.steady_method, shot.steady_method)
    np.testing.assert_array_equal(again.orbit_periods, shot.orbit_periods)
    other = sweep(BASE, omegas, mus[:1], executor="serial", store=store, method="shooting",
                  periods=60, discard=20, transient_periods=40)
    assert other.stats["n_computed"] == 1            # other options: another point
    with SweepStore(store) as st:
        recs = list(st.records())
    assert len(recs) == 7
    methods = sorted(json.dumps(r.method, sort_keys=True) for r in recs)
    assert methods.count("null") == 3
    spec = {"method": "shooting", "max_period": 4, "transient_periods": 50}
    key = point_key({**BASE.to_dict(), "omega": 0.815, "mu_s": 0.004}, 60, 20, spec)
    assert key != point_key({**BASE.to_dict(), "omega": 0.815, "mu_s": 0.004}, 60, 20)
    with SweepStore(store) as st:
        rec = st.get([key])[key]
    assert rec.method == spec and rec.steady_method == "shooting" and rec.orbit_periods == 1


def test_a_failed_shooting_point_is_recorded():
    r = sweep(BASE, [0.815], [0.001, 10.0], executor="serial", method="shooting", **QUICK)
    assert set(r.errors) == {(0, 0)} and "mu_s must be >= mu_k" in r.errors[(0, 0)]
    assert r.steady_method[0, 0] == "" and r.orbit_periods[0, 0] == 0
    assert r.steady_method[1, 0] == "shooting"


def test_shooting_argument_errors():
    with pytest.raises(ValueError, match="method must be one of"):
        sweep(BASE, [0.8], [0.01], method="newton")
    with pytest.raises(ValueError, match="max_period must be an integer >= 1, got 0"):
        sweep(BASE, [0.8], [0.01], method="shooting", max_period=0)
    with pytest.raises(ValueError, match="transient_periods"):
        sweep(BASE, [0.8], [0.01], method="shooting", transient_periods=-1)
    with pytest.raises(ValueError, match="omegas > 0"):
        sweep(BASE, [0.0, 0.8], [0.01], method="shooting")
    with pytest.raises(ValueError, match="omega > 0"):
        steady_state(BASE.replace(omega=0.0))
    with pytest.raises(ValueError, match="shooting sweep"):
        point_key(BASE.to_dict(), 60, 20, {"method": "long-run"})


_V1_TABLE = """CREATE TABLE points (key TEXT PRIMARY KEY, params TEXT NOT NULL, omega REAL NOT NULL,
mu_s REAL NOT NULL, periods INTEGER NOT NULL, discard INTEGER NOT NULL, status TEXT NOT NULL,
{metrics}, error TEXT, traceback TEXT, elapsed REAL, created TEXT NOT NULL)"""


def test_a_version_1_store_is_upgraded_in_place(tmp_path, monkeypatch):
    path = tmp_path / "v1.sqlite"
    d = BASE.replace(omega=0.815, mu_s=10.0).to_dict()
    v1_metrics = METRIC_NAMES[:7]                    # schema 1 had the seven sweep metrics
    from rollslip_analytic.studies import keys
    with monkeypatch.context() as mp:
        mp.setattr(keys, "METRICS_VERSION", 1)
        key = point_key(d, 60, 20)                   # the key version 1 wrote
    assert key != point_key(d, 60, 20)
    with sqlite3.connect(path) as conn:
        conn.execute("CREATE TABLE meta (name TEXT PRIMARY KEY, value TEXT NOT NULL)")
        conn.execute("INSERT INTO meta VALUES ('schema_version', '1')")
        conn.execute(_V1_TABLE.format(metrics=", ".join(f"{n} REAL" for n in v1_metrics)))
        conn.execute(f"INSERT INTO points VALUES ({', '.join('?' * (11 + len(v1_metrics)))})",
                     [key, json.dumps(d), 0.815, 10.0, 60, 20, "ok",
                      *[0.5] * len(v1_metrics), None, None, 0.1, "2026-01-01"])
    with SweepStore(path) as st:
        rec = st.get([key])[key]
        assert rec.ok and rec.metrics["rms_displacement"] == 0.5 and rec.method is None
        assert rec.steady_method is None and rec.orbit_periods is None
        assert math.isnan(rec.metrics["wear_index"])      # not computed by version 1
    with sqlite3.connect(path) as conn:
        assert conn.execute("SELECT value FROM meta").fetchone()[0] == "3"
    # the old row lacks the knee metrics: its point is computed again, not reused
    r = sweep(BASE, [0.815], [10.0], periods=60, discard=20, executor="serial", store=path)
    assert r.stats["n_computed"] == 1 and r.rms_displacement[0, 0] != 0.5
    assert r.wear_index[0, 0] == 0.0                     # mu_s = 10: it only rolls


def test_shooting_sweep_on_a_process_pool_equals_serial():
    omegas, mus = [0.81, 0.815], [0.004, 10.0]
    serial = sweep(BASE, omegas, mus, executor="serial", method="shooting", **QUICK)
    with cf.ProcessPoolExecutor(2) as ex:
        pooled = sweep(BASE, omegas, mus, executor=ex, method="shooting", **QUICK)
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(pooled.metric(name), serial.metric(name))
    np.testing.assert_array_equal(pooled.steady_method, serial.steady_method)
    np.testing.assert_array_equal(pooled.orbit_periods, serial.orbit_periods)


def test_a_coexisting_rolling_orbit_is_not_taken_for_the_attractor():
    """omega 0.8225, mu_s 0.01: Newton from the 200th period converges to the stable
    rolling orbit, but the run from rest settles on a period-6 roll-slip orbit (one
    slip onset in 6 periods).  The attractor check rejects the rolling orbit: with
    periods up to 4 the point falls back to the long run; with up to 6 it is shot."""
    p = BASE.replace(omega=0.8225, mu_s=0.01)
    st = steady_state(p, 1400, 1000)
    assert st.method == "long-run" and "not the transient's attractor" in st.reason
    st6 = steady_state(p, 1400, 1000, max_period=6)
    assert st6.method == "shooting" and st6.orbit_periods == 6
    assert st6.metrics.slips_per_period == pytest.approx(1 / 6, rel=1e-12)
    # the long run averages 66 2/3 orbit periods and what is left of its transient:
    # 1e-3 is far above that difference and far below the rolling orbit's 28 % lower RMS
    assert st6.metrics.rms_displacement == pytest.approx(st.metrics.rms_displacement,
                                                         rel=1e-3)
    direct = find_periodic_orbit(p, 1, transient_periods=200)
    assert direct.stable and direct.slips_per_period == 0.0       # the coexisting orbit


def test_the_orbit_or_its_mirror_partner_nearer_the_transient():
    p = BASE.replace(omega=0.815, mu_s=0.004)
    st = steady_state(p, transient_periods=200)
    z = reduce_state(run(p, 200).y_end)
    partner = st.orbit.mirror_partner()
    assert not st.orbit.symmetric
    near = min(scaled_distance(p, z, pt) for pt in st.orbit.points)
    assert near < min(scaled_distance(p, z, pt) for pt in partner.points)
    # mirror partners: the same metrics but for the sign of theta_drift
    other = steady_state_metrics(partner.solution, periods=(0, 1))
    assert other.rms_displacement == pytest.approx(st.metrics.rms_displacement, rel=1e-12)
    assert other.theta_drift == pytest.approx(-st.metrics.theta_drift, rel=1e-9)
