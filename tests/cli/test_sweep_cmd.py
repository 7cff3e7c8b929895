"""``rollslip sweep`` and ``rollslip figures``: runs, exit codes, and the faults answered
before any point is computed (output directories, unusable stores).

The figures tests replace the plotting by a stand-in when matplotlib is missing, so the
command line is exercised either way.  Runtime: a few seconds.
"""

from __future__ import annotations

import os
import sqlite3

import pytest

import rollslip_analytic.cli.sweep as cli_sweep
import rollslip_analytic.studies.figures as figures
from rollslip_analytic.cli.main import build_parser, main
from rollslip_analytic.studies.store import SweepStore

from cli_helpers import one_line_fault

QUICK = ["--n-omega", "2", "--mu-s", "10", "--periods", "20", "--discard", "10", "--workers", "1"]


def _no_sweep(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("points were computed before the arguments were checked")
    monkeypatch.setattr(cli_sweep, "sweep", refuse)


# ====================================================================== sweep
def test_sweep_command(tmp_path, capsys):
    csv_path = tmp_path / "s.csv"
    assert main(["sweep", "--omega-min", "0.81", "--omega-max", "0.83", "--n-omega", "3",
                 "--mu-s", "0.004", "10", "--periods", "60", "--discard", "20",
                 "--workers", "1", "--csv", str(csv_path)]) == 0
    out = capsys.readouterr().out
    assert "6 points: 6 computed" in out and "peak rms(x-L)" in out and "0.004" in out
    assert csv_path.exists()
    # a failing mu_s gives exit code 1 and lists the failure
    assert main(["sweep", "--n-omega", "2", "--mu-s", "0.001", "--periods", "20",
                 "--discard", "10", "--workers", "1"]) == 1
    assert "mu_s must be >= mu_k" in capsys.readouterr().out


def test_sweep_with_a_pool_and_a_store(tmp_path, capsys):
    store = str(tmp_path / "s.sqlite")
    argv = ["sweep", "--n-omega", "3", "--mu-s", "10", "--periods", "20", "--discard", "10",
            "--workers", "2", "--store", store]
    assert main(argv) == 0
    assert "3 computed, 0 from the store" in capsys.readouterr().out
    assert main(argv) == 2                                  # refused without --resume
    one_line_fault(capsys, "sweep", "already holds 3 points", "--resume")
    assert main(argv + ["--resume"]) == 0
    assert "0 computed, 3 from the store" in capsys.readouterr().out


@pytest.mark.parametrize("argv,message", [
    (["sweep", "--resume"], "--resume needs --store"),
    (["sweep", "--periods", "10", "--discard", "10"], "--discard < --periods"),
    (["sweep", "--omega-min", "0.9", "--omega-max", "0.8"], "--omega-min <= --omega-max"),
    (["sweep", "--omega-min", "-0.1"], "0 <= --omega-min"),
])
def test_sweep_command_argument_errors(argv, message, capsys, monkeypatch):
    _no_sweep(monkeypatch)
    assert main(argv) == 2
    one_line_fault(capsys, "sweep", message)


def test_sweep_csv_into_a_missing_directory_is_refused_first(tmp_path, capsys, monkeypatch):
    _no_sweep(monkeypatch)
    assert main(["sweep", *QUICK, "--csv", str(tmp_path / "no" / "such" / "a.csv")]) == 2
    one_line_fault(capsys, "sweep", "--csv", "does not exist")
    assert main(["sweep", *QUICK, "--store", str(tmp_path / "no" / "s.sqlite")]) == 2
    one_line_fault(capsys, "sweep", "--store", "does not exist")
    assert not (tmp_path / "no").exists()


def test_store_that_is_not_a_database(tmp_path, capsys, monkeypatch):
    _no_sweep(monkeypatch)
    path = tmp_path / "notes.sqlite"
    path.write_text("just some text, not a database\n" * 20)
    assert main(["sweep", *QUICK, "--store", str(path)]) == 2
    one_line_fault(capsys, "sweep", str(path), "not an SQLite database")
    assert path.read_text().startswith("just some text")          # untouched


def test_store_with_a_foreign_schema(tmp_path, capsys, monkeypatch):
    _no_sweep(monkeypatch)
    path = tmp_path / "other.sqlite"
    with sqlite3.connect(path) as conn:
        conn.execute("CREATE TABLE users (name TEXT)")
    assert main(["sweep", *QUICK, "--store", str(path)]) == 2
    one_line_fault(capsys, "sweep", str(path), "not a sweep store", "users")
    with sqlite3.connect(path) as conn:                             # nothing added
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    assert tables == {"users"}


def test_resume_command_round_trips_through_the_parser(tmp_path):
    store = str(tmp_path / "a b.sqlite")                          # a space: quoted
    args = build_parser().parse_args(["sweep", "--omega-min", "0.1", "--omega-max", "0.3",
                                      "--n-omega", "7", "--mu-s", "0.01", "10", "--store", store,
                                      "--workers", "2", "--csv", "x.csv", "--no-progress"])
    import shlex
    words = shlex.split(cli_sweep.resume_command(args))
    again = build_parser().parse_args(words[1:])
    for name in ("omega_min", "omega_max", "n_omega", "mu_s", "periods", "discard", "store",
                 "workers", "csv", "progress"):
        assert getattr(again, name) == getattr(args, name), name
    assert again.resume


def test_interrupted_sweep_without_a_store_says_nothing_was_saved(monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(cli_sweep, "sweep", interrupted)
    assert main(["sweep", *QUICK]) == 130
    err = capsys.readouterr().err
    assert "interrupted; nothing was saved" in err and "--store" in err


def test_interrupted_sweep_with_a_store_counts_and_gives_the_command(tmp_path, monkeypatch, capsys):
    store = str(tmp_path / "s.sqlite")
    real = cli_sweep.sweep

    def half_then_ctrl_c(base, omegas, mus, **kw):
        real(base, omegas[:1], mus, **kw)                   # one point saved
        raise KeyboardInterrupt
    monkeypatch.setattr(cli_sweep, "sweep", half_then_ctrl_c)
    assert main(["sweep", *QUICK, "--store", store]) == 130
    err = capsys.readouterr().err
    assert f"1 of 2 points are saved in {store}; resume with: rollslip sweep " in err
    assert "--resume" in err


# ====================================================================== figures
@pytest.fixture
def fake_plots(monkeypatch):
    """Stand in for matplotlib: record make_figures' call and write one file where the
    real one would (creating the folder by the same rule)."""
    calls = {}

    def fake_make_figures(out_dir, **kw):
        figures._make_out_dir(os.fspath(out_dir))
        calls.update(out_dir=os.fspath(out_dir), **kw)
        path = os.path.join(out_dir, "fig3_1.png")
        with open(path, "wb") as fh:
            fh.write(b"png")
        return [path]
    monkeypatch.setattr(figures, "require_matplotlib", lambda: None)
    monkeypatch.setattr(figures, "make_figures", fake_make_figures)
    return calls


def test_figures_default_is_a_new_folder_in_the_current_directory(tmp_path, monkeypatch,
                                                                  capsys, fake_plots):
    monkeypatch.chdir(tmp_path)
    assert main(["figures", "--n-omega", "3", "--workers", "1"]) == 0
    assert fake_plots["out_dir"] == cli_sweep.DEFAULT_FIGURES_DIR == "rollslip-figures"
    assert (tmp_path / "rollslip-figures" / "fig3_1.png").exists()
    assert not (tmp_path / "docs").exists()
    assert capsys.readouterr().out.strip() == os.path.join("rollslip-figures", "fig3_1.png")


def test_figures_out_creates_only_the_folder_itself(tmp_path, capsys, fake_plots):
    assert main(["figures", "--out", str(tmp_path / "figs"), "--n-omega", "3",
                 "--workers", "2", "--store", str(tmp_path / "f.sqlite")]) == 0
    assert (tmp_path / "figs").is_dir() and fake_plots["n_omega"] == 3
    assert isinstance(fake_plots["store"], SweepStore)
    capsys.readouterr()
    assert main(["figures", "--out", str(tmp_path / "no" / "figs")]) == 2
    one_line_fault(capsys, "figures", "--out", "does not exist")
    assert not (tmp_path / "no").exists()
    (tmp_path / "file").write_text("")
    assert main(["figures", "--out", str(tmp_path / "file")]) == 2
    one_line_fault(capsys, "figures", "not a directory")


def test_figures_without_matplotlib_is_one_line(monkeypatch, capsys, tmp_path):
    def missing():
        raise ImportError("the figures need matplotlib, an optional dependency")
    monkeypatch.setattr(figures, "require_matplotlib", missing)
    assert main(["figures", "--out", str(tmp_path / "f")]) == 2
    one_line_fault(capsys, "figures", "matplotlib")
    assert not (tmp_path / "f").exists()


def test_sweep_by_shooting_and_its_store_keys(tmp_path, capsys):
    # pure rolling (mu_s = 10): every point's steady state is found by shooting; the store
    # keys of shot points differ from the long-run ones, so a default sweep of the same
    # grid does not reuse them
    store = str(tmp_path / "shoot.sqlite")
    args = ["sweep", "--omega-min", "0.81", "--omega-max", "0.83", "--n-omega", "2",
            "--mu-s", "10", "--periods", "60", "--discard", "20", "--workers", "1",
            "--no-progress", "--store", store]
    assert main(args + ["--method", "shooting"]) == 0
    assert "2 points: 2 computed" in capsys.readouterr().out
    with SweepStore(store) as st:
        assert len(st) == 2
    assert main(args + ["--resume"]) == 0                       # the long-run points: new
    assert "2 points: 2 computed, 0 from the store" in capsys.readouterr().out
    with SweepStore(store) as st:
        assert len(st) == 4
    with pytest.raises(SystemExit) as info:                      # argparse: usage, exit 2
        main(args + ["--method", "bogus"])
    assert info.value.code == 2 and "invalid choice" in capsys.readouterr().err
