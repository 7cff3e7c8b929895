"""Figures 3-1 to 3-6 (skipped without matplotlib) and the sweep/figures command line.

Runtime: about 10 s on 2 cores.
"""

from __future__ import annotations

import argparse
import csv
import math
import os

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.cli.sweep import add_figures_parser, add_sweep_parser
from rollslip_analytic.studies.figures import slip_cap, time_series_data

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _parser():
    ap = argparse.ArgumentParser(prog="rollslip")
    sub = ap.add_subparsers(dest="command")
    add_sweep_parser(sub)
    add_figures_parser(sub)
    return ap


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


def test_figures_command(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    args = _parser().parse_args(["figures", "--out", str(tmp_path / "f"), "--n-omega", "3",
                                 "--workers", "1", "--store", str(tmp_path / "f.sqlite")])
    assert args.func(args) == 0
    out = capsys.readouterr().out.split()
    assert len(out) == 13 and all(os.path.exists(p) for p in out)


def test_sweep_command(tmp_path, capsys):
    ap = _parser()
    csv_path = tmp_path / "s.csv"
    args = ap.parse_args(["sweep", "--omega-min", "0.81", "--omega-max", "0.83", "--n-omega", "3",
                          "--mu-s", "0.004", "10", "--periods", "60", "--discard", "20",
                          "--workers", "1", "--csv", str(csv_path)])
    assert args.func(args) == 0
    out = capsys.readouterr().out
    assert "6 points: 6 computed" in out and "peak rms(x-L)" in out and "0.004" in out
    assert csv_path.exists()
    # a failing mu_s gives exit code 1 and lists the failure
    args = ap.parse_args(["sweep", "--n-omega", "2", "--mu-s", "0.001", "--periods", "20",
                          "--discard", "10", "--workers", "1"])
    assert args.func(args) == 1
    assert "mu_s must be >= mu_k" in capsys.readouterr().out


@pytest.mark.parametrize("argv,message", [
    (["sweep", "--resume"], "--resume needs --store"),
    (["sweep", "--periods", "10", "--discard", "10"], "--discard < --periods"),
    (["sweep", "--omega-min", "0.9", "--omega-max", "0.8"], "--omega-min <= --omega-max"),
])
def test_sweep_command_argument_errors(argv, message, capsys):
    args = _parser().parse_args(argv)
    assert args.func(args) == 2
    assert message in capsys.readouterr().err


def test_workers_must_be_positive():
    with pytest.raises(SystemExit):
        _parser().parse_args(["sweep", "--workers", "0"])
