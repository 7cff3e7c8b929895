"""``rollslip bifurcation --csv`` and ``rollslip map --csv``: every step or point with its
knee metrics, the library's numbers exactly (``repr`` floats), the path checked before any
work.

Runtime: a few seconds (runs of 40-60 periods).
"""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import rollslip_analytic.cli.global_dynamics as cli_glob
from rollslip_analytic import DiskParams, attractor_map, bifurcation_diagram
from rollslip_analytic.cli.main import main
from rollslip_analytic.cli.study_output import DIAGRAM_COLUMNS
from rollslip_analytic.studies.attractor import MAP_FIELDS
from rollslip_analytic.studies.steps import KNEE_METRICS

from cli_helpers import one_line_fault

BIF = ["bifurcation", "--mu-s", "0.01", "--values", "0.815", "0.825", "3", "--periods", "40",
       "--samples", "5", "--window", "10", "--mode", "both"]
MAP = ["map", "--x", "omega", "0.81", "0.83", "2", "--y", "mu_s", "0.004", "0.01", "2",
       "--transient", "20", "--periods", "40", "--samples", "12", "--max-period", "5"]


def _read(path) -> tuple[list, list]:
    with open(path, newline="", encoding="utf-8") as fh:
        first = fh.readline()
        rows = list(csv.reader(fh))
    assert first.startswith("# made by ") and "rollslip_analytic" in first
    return rows[0], rows[1:]


def test_map_csv_holds_every_point_exactly(tmp_path, capsys):
    path = tmp_path / "map.csv"
    assert main([*MAP, "--csv", str(path)]) == 0
    assert f"wrote {path}" in capsys.readouterr().out
    header, rows = _read(path)
    assert header == ["omega", "mu_s", *MAP_FIELDS, "error"]
    assert set(KNEE_METRICS) < set(header)
    amap = attractor_map(DiskParams.thesis(), {"omega": [0.81, 0.83], "mu_s": [0.004, 0.01]},
                         20, 40, samples=12, max_period=5)
    assert len(rows) == 4
    for row, (i, j) in zip(rows, [(0, 0), (0, 1), (1, 0), (1, 1)]):   # mu_s outer
        got = dict(zip(header, row))
        assert float(got["omega"]) == amap.values[0][j]
        assert float(got["mu_s"]) == amap.values[1][i]
        assert int(got["period"]) == amap.period[i, j] and got["error"] == ""
        for name in MAP_FIELDS[1:]:         # repr floats: read back bit for bit
            assert float(got[name]) == getattr(amap, name)[i, j], name


def test_a_failed_point_is_nan_in_the_csv(tmp_path, capsys, monkeypatch):
    import rollslip_analytic.studies.attractor as attractor_mod
    real = attractor_mod.run_step

    def flaky(base, changes, *args):
        if changes == {"omega": 0.83, "mu_s": 0.004}:
            raise ArithmeticError("planted")
        return real(base, changes, *args)
    monkeypatch.setattr(attractor_mod, "run_step", flaky)
    path = tmp_path / "map.csv"
    assert main([*MAP, "--csv", str(path)]) == 1        # some points failed
    header, rows = _read(path)
    got = dict(zip(header, rows[1]))
    assert got["error"] == "ArithmeticError: planted" and got["period"] == "0"
    assert all(math.isnan(float(got[name])) for name in MAP_FIELDS[1:])


def test_diagram_csv_holds_both_modes_exactly(tmp_path, capsys):
    path = tmp_path / "bif.csv"
    assert main([*BIF, "--csv", str(path)]) == 0
    header, rows = _read(path)
    assert header == ["mode", "omega", *DIAGRAM_COLUMNS]
    base, vals = DiskParams.thesis(mu_s=0.01), np.linspace(0.815, 0.825, 3)
    assert [r[0] for r in rows] == ["up"] * 3 + ["down"] * 3
    for k, mode in enumerate(("up", "down")):
        d = bifurcation_diagram(base, "omega", vals, mode, 40, 5, 10)
        for i in range(3):
            got = dict(zip(header, rows[3 * k + i]))
            assert float(got["omega"]) == d.values[i] and int(got["period"]) == d.period[i]
            for name in ("rms_displacement", "slips_per_period") + KNEE_METRICS:
                assert float(got[name]) == getattr(d, name)[i], (mode, i, name)
            end = [float(got[c]) for c in ("x_end", "x_dot_end", "theta_dot_end")]
            assert end == d.final_states[i].tolist()


@pytest.mark.parametrize("argv", [BIF, MAP])
def test_an_unwritable_csv_is_refused_before_any_work(argv, capsys, monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the arguments were checked")
    for name in ("bifurcation_diagram", "attractor_map"):
        monkeypatch.setattr(cli_glob, name, refuse)
    assert main([*argv, "--csv", "/no/such/dir/out.csv"]) == 2
    one_line_fault(capsys, argv[0], "--csv", "does not exist")
