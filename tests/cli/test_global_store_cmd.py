"""``rollslip bifurcation --store`` and ``rollslip map --store``: an interrupted command
run again with the same file prints the same numbers, computing only what was missing; a
file made with other settings (or not a study store) is one line on stderr, exit code 2,
before any work.

Runtime: about a second (runs of 40 periods).
"""

from __future__ import annotations

import pytest

import rollslip_analytic.studies.attractor as attractor_mod
import rollslip_analytic.studies.bifurcation as bif_mod
from rollslip_analytic.cli.main import main
from rollslip_analytic.studies.store import SweepStore
from rollslip_analytic.studies.study_store import StudyStore

from cli_helpers import one_line_fault

BIF = ["bifurcation", "--mu-s", "0.01", "--values", "0.815", "0.825", "3", "--periods", "40",
       "--samples", "5", "--window", "10", "--mode", "both"]
MAP = ["map", "--x", "omega", "0.81", "0.83", "2", "--y", "mu_s", "0.004", "0.01", "2",
       "--transient", "20", "--periods", "40", "--samples", "12", "--max-period", "5"]


def _table(out: str) -> list:
    """The printed numbers: every line but the timings and the store's line."""
    return [line for line in out.splitlines()
            if not line.startswith(("wall time", "store ", "points: "))]


def _interrupt_after(monkeypatch, module, name, k):
    real = getattr(module, name)
    calls = []

    def wrapper(*args, **kwargs):
        if len(calls) >= k:
            raise KeyboardInterrupt
        calls.append(1)
        return real(*args, **kwargs)
    monkeypatch.setattr(module, name, wrapper)


@pytest.mark.parametrize("argv, module, name, k, total, what", [
    (BIF, bif_mod, "run_step", 4, 6, "steps"),            # mid-way through the down chain
    (MAP, attractor_mod, "attractor_point", 1, 4, "points"),
])
def test_interrupted_then_resumed_prints_the_same_numbers(tmp_path, capsys, monkeypatch,
                                                         argv, module, name, k, total, what):
    assert main(argv) == 0
    reference = capsys.readouterr().out
    store = str(tmp_path / "study.sqlite")
    with monkeypatch.context() as m:
        _interrupt_after(m, module, name, k)
        assert main([*argv, "--store", store]) == 130
    err = capsys.readouterr().err
    assert f"interrupted; {k} {what} are saved in {store}; run the same command again" in err
    assert "Traceback" not in err
    assert main([*argv, "--store", store]) == 0
    out = capsys.readouterr().out
    assert f"store {store}: {k} of {total} {what} read from it, {total - k} computed" in out
    assert _table(out) == _table(reference)


def test_a_store_of_other_settings_is_one_line(tmp_path, capsys, monkeypatch):
    store = str(tmp_path / "map.sqlite")
    assert main([*MAP, "--store", store]) == 0
    capsys.readouterr()
    other = [*MAP[:-6], "--periods", "41", *MAP[-4:], "--store", store]
    assert main(other) == 2
    one_line_fault(capsys, "map", store, "other settings", "periods: 40 in the store, 41 now")
    # a diagram cannot use the map's file
    assert main([*BIF, "--store", store]) == 2
    one_line_fault(capsys, "bifurcation", "holds an attractor map, not a bifurcation diagram")
    with StudyStore(store) as st:
        assert len(st) == 4                      # nothing was added or changed


@pytest.mark.parametrize("command", [BIF, MAP])
def test_unusable_store_files_are_refused_before_any_work(tmp_path, capsys, monkeypatch,
                                                          command):
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the store was checked")
    monkeypatch.setattr(bif_mod, "run_step", refuse)
    monkeypatch.setattr(attractor_mod, "attractor_point", refuse)
    with SweepStore(tmp_path / "sweep.sqlite"):
        pass
    assert main([*command, "--store", str(tmp_path / "sweep.sqlite")]) == 2
    one_line_fault(capsys, command[0], "a sweep store", "not a study store")
    notes = tmp_path / "notes.txt"
    notes.write_text("notes " * 200)
    assert main([*command, "--store", str(notes)]) == 2
    one_line_fault(capsys, command[0], "not an SQLite database")
    assert main([*command, "--store", "/no/such/dir/s.sqlite"]) == 2
    one_line_fault(capsys, command[0], "--store", "does not exist")
    assert main([*command, "--store", str(tmp_path)]) == 2
    one_line_fault(capsys, command[0], "--store")
