"""Figures 3-1 to 3-6 (skipped without matplotlib), their data, and the provenance
every written file states.  The ``figures`` command line is tested in tests/cli.

Runtime: about 10 s on 2 cores.
"""

from __future__ import annotations

import csv
import math
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.studies import provenance as pv
from rollslip_analytic.studies.figures import FIGURE_FILES, slip_cap, time_series_data
from rollslip_analytic.studies.points_csv import read_points_csv, write_points_csv
from rollslip_analytic.studies.result import SweepResult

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
    from PIL import Image            # a dependency of matplotlib
    from rollslip_analytic.studies.figures import make_figures

    out = tmp_path / "figs"
    paths = make_figures(out, n_omega=5, executor="serial", command="rollslip figures --test")
    names = [os.path.basename(p) for p in paths]
    expected = [f"fig3_{i}.{ext}" for i in range(1, 7) for ext in ("png", "csv")] + \
        ["sweep.csv", "PROVENANCE.md"]
    assert names == expected
    commit = pv.git_commit()
    for p in paths:
        assert os.path.getsize(p) > 0
        if p.endswith(".png"):
            with open(p, "rb") as fh:
                assert fh.read(8) == PNG_MAGIC
            with Image.open(p) as im:
                info = dict(im.info)
            assert info["Software"].startswith("rollslip_analytic ")
            assert info["Source"].startswith(f"commit {commit}")
            assert "rollslip figures --test" in info["Comment"]
            assert info["Description"] == FIGURE_FILES[os.path.basename(p)[:-4]]
        elif p.endswith(".csv"):
            with open(p, encoding="utf-8") as fh:
                first = fh.readline()
            assert first.startswith(f"# made by rollslip figures --test at commit {commit}")
    with open(out / "fig3_3.csv") as fh:
        rows = list(csv.reader(pv_lines(fh)))
    assert rows[0] == ["omega", "mu_s=0.004", "mu_s=0.006", "mu_s=0.008", "mu_s=0.01", "mu_s=10"]
    assert len(rows) == 6
    with open(out / "fig3_1.csv") as fh:
        head = next(csv.reader(pv_lines(fh)))
    assert head == ["t", "x", "x_dot", "theta", "theta_dot", "vc", "P", "power", "slip_sign"]
    data = np.loadtxt(out / "fig3_3.csv", delimiter=",", skiprows=2)   # comment + header
    assert data.shape == (5, 6)
    back = SweepResult.from_csv(out / "sweep.csv")          # the stamped sweep reads back
    assert back.omegas.size == 5 and len(back.mu_s_values) == 5
    md = (out / "PROVENANCE.md").read_text()
    assert "`rollslip figures --test`" in md and commit in md
    for name in names[:-1]:
        assert f"| `{name}` | " in md
    assert "Fig. 3-4" in md


def pv_lines(fh):
    """The lines of an open CSV file after its leading '#' comment lines."""
    from rollslip_analytic.studies.points_csv import skip_comment_lines
    return skip_comment_lines(fh)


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


# ------------------------------------------------------------------- provenance
def test_points_csv_comment_line_is_written_and_skipped(tmp_path):
    rows = [{"m": 1.0, "R": 0.5, "k": 1.0, "c": 0.003, "L": 1.0, "F": 0.003, "omega": 0.8,
             "mu_s": 0.01, "mu_k": 0.0075, "I": 0.125, "g": 9.81, "periods": 10, "discard": 5,
             "status": "ok", "rms_displacement": 0.25, "error": None}]
    path = write_points_csv(tmp_path / "p.csv", rows, comment="made by a test")
    with open(path, encoding="utf-8") as fh:
        assert fh.readline() == "# made by a test\n"
    back = read_points_csv(path)
    assert len(back) == 1 and back[0]["rms_displacement"] == 0.25 and back[0]["omega"] == 0.8
    assert read_points_csv(write_points_csv(tmp_path / "q.csv", rows)) == back   # no comment
    with pytest.raises(ValueError, match="one line"):
        write_points_csv(tmp_path / "r.csv", rows, comment="two\nlines")
    # a stamped SweepResult CSV reads back exactly
    res = SweepResult.from_csv(pv.prepend_line(
        write_points_csv(tmp_path / "s.csv", rows), "# made by x at commit y (z)"))
    assert res.rms_displacement[0, 0] == 0.25


def test_command_line_forms():
    assert pv.command_line(["/usr/bin/rollslip", "figures", "--out", "a b"]) == \
        "rollslip figures --out 'a b'"
    main = os.path.join("/x", "rollslip_analytic", "__main__.py")
    assert pv.command_line([main, "figures", "--workers", "2"]) == \
        "python -m rollslip_analytic figures --workers 2"
    assert pv.is_rollslip_command([main, "figures"])
    assert not pv.is_rollslip_command(["/usr/bin/pytest", "-q"])
    assert pv.command_line(["benchmarks/bench_sweep.py", "--quick"]) == \
        "python benchmarks/bench_sweep.py --quick"


def test_stamp_and_comment_say_dirty_with_the_files():
    clean = {"version": "0.1.0", "commit": "a" * 40, "short": "a" * 12, "dirty": False,
             "modified": [], "command": "rollslip figures", "date": "2026-01-01T00:00:00Z"}
    assert pv.stamp_line(clean) == ("rollslip_analytic 0.1.0 @ aaaaaaaaaaaa \u2014 rollslip "
                                    "figures \u2014 2026-01-01T00:00:00Z")
    assert pv.csv_comment(clean) == ("# made by rollslip figures at commit " + "a" * 40 +
                                     " (2026-01-01T00:00:00Z), rollslip_analytic 0.1.0")
    dirty = {**clean, "dirty": True, "modified": ["rollslip_analytic/x.py", "y.py"]}
    assert "(dirty: 2 modified files)" in pv.stamp_line(dirty)
    assert "(dirty: rollslip_analytic/x.py, y.py)" in pv.csv_comment(dirty)


def test_git_commit_is_the_checkouts_head_or_unknown(tmp_path):
    sha = pv.git_commit()
    assert sha == "unknown" or re.fullmatch(r"[0-9a-f]{40}", sha)
    if sha != "unknown" and shutil.which("git"):
        head = subprocess.run(["git", "-C", pv._ROOT, "rev-parse", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
        assert sha == head
        prov = pv.provenance("cmd", exclude=[str(tmp_path), pv._ROOT + "/docs/figures"])
        assert prov["short"] == sha[:12] and prov["dirty"] in (True, False)
        assert all(not f.startswith("docs/figures") for f in prov["modified"])
        assert prov["dirty"] == bool(prov["modified"])
        assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", prov["date"])


def test_git_commit_outside_a_checkout_is_unknown(monkeypatch, tmp_path):
    monkeypatch.setattr(pv, "_ROOT", str(tmp_path))       # no git work tree here
    assert pv.git_commit() == "unknown"
    assert pv.modified_files() is None
    prov = pv.provenance("cmd")
    assert prov["commit"] == prov["short"] == "unknown" and prov["dirty"] is None
    assert "@ unknown \u2014" in pv.stamp_line(prov)
