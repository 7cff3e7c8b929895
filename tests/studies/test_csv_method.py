"""A shooting sweep's CSV records which method gave each point (``steady_method``,
``orbit_periods``) and reads it back; a long-run sweep's CSV is unchanged.

Runtime: about a second (short fallback runs).
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.studies.metrics import METRIC_NAMES
from rollslip_analytic.studies.points_csv import CSV_COLUMNS, SHOOTING_COLUMNS, read_points_csv
from rollslip_analytic.studies.result import SweepResult
from rollslip_analytic.studies.store import SweepStore
from rollslip_analytic.studies.sweep import sweep

BASE = DiskParams.thesis()
QUICK = dict(periods=60, discard=20, transient_periods=50)
#: A failed point (mu_s < mu_k), a shot orbit, a fallback to the long run, a rolling orbit.
MUS = [0.001, 0.004, 0.01, 10.0]


def _header(path) -> list:
    with open(path, newline="", encoding="utf-8") as fh:
        return next(row for row in csv.reader(fh) if not row[0].startswith("#"))


def test_a_shooting_sweep_round_trips_its_methods(tmp_path):
    shot = sweep(BASE, [0.815], MUS, executor="serial", method="shooting", **QUICK)
    assert shot.steady_method[:, 0].tolist() == ["", "shooting", "long-run", "shooting"]
    path = shot.to_csv(tmp_path / "shot.csv", comment="stamp")
    assert _header(path) == [*CSV_COLUMNS, *SHOOTING_COLUMNS]
    back = SweepResult.from_csv(path)
    assert back.method == "shooting"
    np.testing.assert_array_equal(back.steady_method, shot.steady_method)
    np.testing.assert_array_equal(back.orbit_periods, shot.orbit_periods)
    assert back.orbit_periods.dtype == np.int64 and not back.steady_method.flags.writeable
    for name in METRIC_NAMES:           # exact round trip (repr floats), NaN at the error
        np.testing.assert_array_equal(back.metric(name), shot.metric(name))
    assert dict(back.errors) == dict(shot.errors)


def test_a_long_run_sweep_csv_is_unchanged(tmp_path):
    res = sweep(BASE, [0.815], MUS[1:], periods=60, discard=20, executor="serial")
    path = res.to_csv(tmp_path / "long.csv")
    assert _header(path) == list(CSV_COLUMNS)
    back = SweepResult.from_csv(path)
    assert back.method == "long-run" and back.steady_method is None
    assert back.orbit_periods is None
    assert "steady_method" not in read_points_csv(path)[0]


def test_a_store_csv_says_which_points_were_shot(tmp_path):
    with SweepStore(tmp_path / "s.sqlite") as st:
        sweep(BASE, [0.815], MUS[1:3], executor="serial", store=st, method="shooting", **QUICK)
        sweep(BASE, [0.815], MUS[1:2], periods=60, discard=20, executor="serial", store=st)
        rows = read_points_csv(st.to_csv(tmp_path / "store.csv"))
    got = sorted((r["mu_s"], r["steady_method"], r["orbit_periods"]) for r in rows)
    # the default point at 0.004 is a long run; the shot point there an orbit of period 1
    assert got == [(0.004, "long-run", 0), (0.004, "shooting", 1), (0.01, "long-run", 0)]


def test_half_the_shooting_columns_is_refused(tmp_path):
    res = sweep(BASE, [0.815], [0.004], executor="serial", method="shooting", **QUICK)
    path = res.to_csv(tmp_path / "shot.csv")
    lines = open(path, encoding="utf-8").read().splitlines()
    cut = [line.rsplit(",", 1)[0] for line in lines]           # drop orbit_periods
    (tmp_path / "cut.csv").write_text("\n".join(cut) + "\n", encoding="utf-8")
    with pytest.raises(ValueError, match="steady_method"):
        read_points_csv(tmp_path / "cut.csv")
