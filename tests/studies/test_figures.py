"""Figures 3-1 to 3-6 (skipped without matplotlib) and their data.  The ``figures``
command line is tested in tests/cli.

Runtime: about 10 s on 2 cores.
"""

from __future__ import annotations

import csv
import math
import os

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.studies.figures import slip_cap, time_series_data

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_slip_cap_formula():
    p = DiskParams.thesis(mu_s=0.01)
    # uniform disk: m R^2 / I = 2
    assert slip_cap(p, 0.8) == pytest.approx(0.01 * 9.81 * 2 / 0.64 / math.sqrt(2), rel=1e-15)


def test_time_series_data_resolves_slips_and_both_sides_of_switches():
    p = DiskParams.thesis(omega=0.815, mu_s=0.01)
    sol = solve(p, 1400 * p.period)
    a, b = 1000 * p.period, sol.t_end
    d = time_series_data(sol, a, b, samples_per_period=10, samples_per_slip=8)
    t = d["t"]
    assert np.all(np.diff(t) >= 0) and t[0] == a and t[-1] == b
    inside = sol.switch_times[(sol.switch_times > a) & (sol.switch_times < b)]
    assert inside.size > 0
    for ts in inside[:5]:
        rows = np.flatnonzero(t == ts)
        assert rows.size == 2                     # left then right limit
        assert d["slip_sign"][rows[0]] != d["slip_sign"][rows[1]] or \
            d["P"][rows[0]] != d["P"][rows[1]]
    slipping = d["slip_sign"] != 0
    assert slipping.any() and np.all(d["vc"][~slipping] == 0)
    np.testing.assert_allclose(d["power"], d["P"] * d["vc"], rtol=0, atol=1e-18)


def test_make_figures_quick_grid(tmp_path):
    pytest.importorskip("matplotlib")
    from rollslip_analytic.studies.figures import make_figures

    paths = make_figures(tmp_path / "figs", n_omega=5, executor="serial")
    names = [os.path.basename(p) for p in paths]
    expected = [f"fig3_{i}.{ext}" for i in range(1, 7) for ext in ("png", "csv")] + ["sweep.csv"]
    assert names == expected
    for p in paths:
        assert os.path.getsize(p) > 0
        if p.endswith(".png"):
            with open(p, "rb") as fh:
                assert fh.read(8) == PNG_MAGIC
    with open(tmp_path / "figs" / "fig3_3.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["omega", "mu_s=0.004", "mu_s=0.006", "mu_s=0.008", "mu_s=0.01", "mu_s=10"]
    assert len(rows) == 6
    with open(tmp_path / "figs" / "fig3_1.csv") as fh:
        head = next(csv.reader(fh))
    assert head == ["t", "x", "x_dot", "theta", "theta_dot", "vc", "P", "power", "slip_sign"]


def test_make_figures_creates_only_the_folder_itself(tmp_path):
    from rollslip_analytic.studies.figures import _make_out_dir, make_figures

    with pytest.raises((FileNotFoundError, ImportError)):
        make_figures(tmp_path / "no" / "such", n_omega=3, executor="serial")
    assert not (tmp_path / "no").exists()
    _make_out_dir(str(tmp_path / "new"))
    assert (tmp_path / "new").is_dir()
    _make_out_dir(str(tmp_path / "new"))                    # existing: fine
    (tmp_path / "file").write_text("x")
    with pytest.raises(NotADirectoryError):
        _make_out_dir(str(tmp_path / "file"))
    with pytest.raises(FileNotFoundError, match="parent directory"):
        _make_out_dir(str(tmp_path / "no" / "such"))
