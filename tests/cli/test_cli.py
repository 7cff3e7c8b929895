"""The ``rollslip`` front door: dispatch, version, usage per subcommand, and the
common fault handling (one line on stderr, exit 2, no traceback; --debug shows it).

Runtime: a few seconds.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import json
import subprocess
import sys

import pytest

import rollslip_analytic
from rollslip_analytic.model.params import LOAD_FIELDS
from rollslip_analytic import DiskParams
from rollslip_analytic._version import __version__
from rollslip_analytic.cli import common
from rollslip_analytic.cli.main import build_parser, main
from rollslip_analytic.model.errors import EventSearchError, SegmentLimitError
from rollslip_analytic.studies.store import StoreError

from cli_helpers import one_line_fault


# ====================================================================== the old behaviour kept
def test_simulate_summary(capsys):
    assert main(["simulate", "--omega", "0.815", "--mu-s", "0.004", "--periods", "20"]) == 0
    out = capsys.readouterr().out
    assert "segments" in out and "slip-" in out and "final state" in out and "wall time" in out


def test_simulate_json_and_csv(tmp_path):
    j, c = tmp_path / "s.json", tmp_path / "s.csv"
    assert main(["simulate", "--periods", "30", "--mu-s", "0.004", "--json", str(j), "--csv", str(c)]) == 0
    doc = json.loads(j.read_text())
    rows = list(csv.DictReader(io.StringIO(c.read_text())))
    assert len(rows) == len(doc["segments"]) > 1
    assert float(rows[1]["t_start"]) == doc["segments"][1]["t_start"]   # repr round-trips


def test_simulate_csv_to_stdout_is_quiet(capsys):
    assert main(["simulate", "--t-end", "20", "--csv", "-"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("index,regime,t_start") and "final state" not in out


def test_bad_parameter_exits_2(capsys):
    assert main(["simulate", "--m", "-1"]) == 2
    one_line_fault(capsys, "simulate", "m must be > 0")


def test_python_dash_m_entry_point():
    r = subprocess.run([sys.executable, "-m", "rollslip_analytic", "simulate", "--t-end", "50",
                        "--json", "-"], capture_output=True, text=True, check=True)
    assert json.loads(r.stdout)["t_end"] == 50.0


# ====================================================================== version, usage, dispatch
def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"rollslip {__version__}"
    assert __version__ == rollslip_analytic.__version__


@pytest.mark.parametrize("command", ["simulate", "sweep", "figures", "orbit", "lyapunov",
                                     "bifurcation", "map", "continue", "verify", "bench"])
def test_unknown_option_shows_that_subcommands_usage(command, capsys):
    with pytest.raises(SystemExit) as exc:
        main([command, "--bogus", "3"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"usage: rollslip {command} "), err
    assert f"rollslip {command}: error: unrecognized arguments: --bogus 3" in err


def test_no_command_prints_help_and_exits_2(capsys):
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().err


def test_every_subcommand_is_registered():
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert set(sub.choices) == {"simulate", "sweep", "figures", "orbit", "lyapunov",
                                "bifurcation", "map", "continue", "verify", "bench"}


# ====================================================================== defaults from one place
def test_parameter_options_are_the_dataclass_fields_with_thesis_defaults():
    # one option per scalar field; the loading fields (LOAD_FIELDS: harmonics, normal
    # load) are sequences, not one number each, and are not options of their own
    fields = [f.name for f in dataclasses.fields(DiskParams)
              if f.init and f.name not in LOAD_FIELDS]
    assert list(common.param_fields()) == fields
    args = build_parser().parse_args(["simulate"])
    thesis = DiskParams.thesis()
    assert common.params_from_args(args) == thesis
    for name in fields:
        # I: None is the uniform disk; F: None until resolved (a --load file may set it)
        expected = None if name in ("I", "F") else getattr(thesis, name)
        assert getattr(args, name) == expected, name
    # I follows m and R (uniform disk) unless given
    assert common.params_from_args(build_parser().parse_args(["simulate", "--m", "2"])).I == \
        pytest.approx(0.25, rel=1e-15)


# ====================================================================== faults answered before work
def test_json_into_a_missing_directory_is_refused_before_solving(capsys, monkeypatch, tmp_path):
    import rollslip_analytic.cli.simulate as sim

    monkeypatch.setattr(sim, "solve", _must_not_run)
    target = tmp_path / "no" / "such" / "x.json"
    assert main(["simulate", "--json", str(target)]) == 2
    one_line_fault(capsys, "simulate", "--json", "does not exist")
    assert not (tmp_path / "no").exists()
    assert main(["simulate", "--csv", str(tmp_path)]) == 2       # a directory
    one_line_fault(capsys, "simulate", "is a directory")
    assert main(["simulate", "--csv", ""]) == 2
    one_line_fault(capsys, "simulate", "empty path")
    assert main(["simulate", "--csv", "-", "--json", "-"]) == 2
    one_line_fault(capsys, "simulate", "stdout")


def _must_not_run(*args, **kwargs):
    raise AssertionError("work was started before the arguments were checked")


@pytest.mark.parametrize("argv,needle", [
    (["simulate", "--show", "-1"], "argument --show: expected an integer >= 0, got -1"),
    (["simulate", "--periods", "-5"], "argument --periods: expected a number > 0"),
    (["simulate", "--periods", "0"], "argument --periods: expected a number > 0"),
    (["simulate", "--t-end", "nan"], "argument --t-end: expected a finite number"),
    (["simulate", "--F", "abc"], "argument --F: expected a number"),
    (["sweep", "--n-omega", "0"], "argument --n-omega: expected an integer >= 1, got 0"),
    (["sweep", "--periods", "-3"], "argument --periods: expected an integer >= 1"),
    (["sweep", "--discard", "-1"], "argument --discard: expected an integer >= 0"),
    (["sweep", "--workers", "0"], "argument --workers: expected an integer >= 1"),
    (["sweep", "--n-omega", "2.5"], "argument --n-omega: expected an integer, got '2.5'"),
    (["figures", "--n-omega", "1"], "argument --n-omega: expected an integer >= 2"),
    (["figures", "--workers", "-2"], "argument --workers: expected an integer >= 1"),
])
def test_bad_counts_are_rejected_by_argparse(argv, needle, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"usage: rollslip {argv[0]} ") and needle in err, err


def test_huge_forcing_is_one_line(capsys):
    # F = 1e300 N: the event search cannot resolve the motion and says so; whatever the
    # library raises (ValueError or a SolverError), the CLI gives one line and exit 2.
    assert main(["simulate", "--F", "1e300", "--periods", "1"]) == 2
    one_line_fault(capsys, "simulate")


def test_omega_zero_needs_t_end(capsys):
    assert main(["simulate", "--omega", "0"]) == 2
    one_line_fault(capsys, "simulate", "--t-end")


# ====================================================================== the handler itself
@pytest.mark.parametrize("exc,needle", [
    (ValueError("bad value\nsecond line"), "bad value second line"),
    (SegmentLimitError("too many segments"), "SegmentLimitError: too many segments"),
    (EventSearchError("no progress"), "EventSearchError: no progress"),
    (StoreError("x.sqlite: not a store"), "x.sqlite: not a store"),
    (FileNotFoundError(2, "No such file or directory", "/a/b"), "/a/b: No such file or directory"),
    (ImportError("needs matplotlib"), "needs matplotlib"),
    (common.CommandError("worded"), "worded"),
    (ZeroDivisionError("boom"), "unexpected ZeroDivisionError: boom (rerun with --debug"),
])
def test_every_fault_is_one_line_exit_2(exc, needle, capsys):
    def func(args):
        raise exc
    assert common.run_command("demo", func, argparse.Namespace()) == 2
    one_line_fault(capsys, "demo", needle)


def test_debug_shows_the_traceback(capsys):
    def func(args):
        raise ValueError("with traceback")
    assert common.run_command("demo", func, argparse.Namespace(), debug=True) == 2
    err = capsys.readouterr().err
    assert "Traceback" in err and err.strip().endswith("rollslip demo: error: with traceback")


@pytest.mark.parametrize("argv", [["--debug", "simulate", "--m", "-1"],
                                  ["simulate", "--m", "-1", "--debug"]])
def test_debug_flag_reaches_the_handler(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" in err and "m must be > 0" in err


@pytest.mark.parametrize("debug", [False, True])
def test_ctrl_c_is_exit_130(debug, capsys):
    def func(args):
        raise KeyboardInterrupt
    assert common.run_command("demo", func, argparse.Namespace(), debug=debug) == 130
    assert capsys.readouterr().err.strip().endswith("rollslip demo: interrupted")


def test_return_codes_pass_through():
    assert common.run_command("demo", lambda a: None, argparse.Namespace()) == 0
    assert common.run_command("demo", lambda a: 1, argparse.Namespace()) == 1


def test_broken_pipe_is_quiet():
    # `rollslip simulate --json - | head -c 10`: the reader leaves early; no traceback.
    r = subprocess.run(f"{sys.executable} -m rollslip_analytic simulate --periods 200 "
                       f"--json - | head -c 10", shell=True, capture_output=True, text=True)
    assert "Traceback" not in r.stderr and "Exception ignored" not in r.stderr, r.stderr


def test_output_path_check_unit(tmp_path):
    common.check_output_path("--x", None)
    common.check_output_path("--x", "-", stdout_ok=True)
    common.check_output_path("--x", str(tmp_path / "new.csv"))
    common.check_output_path("--out", str(tmp_path), dir_ok=True)
    common.check_output_path("--out", str(tmp_path / "new"), dir_ok=True)
    (tmp_path / "f").write_text("")
    with pytest.raises(common.CommandError, match="not a directory"):
        common.check_output_path("--out", str(tmp_path / "f"), dir_ok=True)
    with pytest.raises(common.CommandError, match="does not exist"):
        common.check_output_path("--out", str(tmp_path / "no" / "new"), dir_ok=True)


# ====================================================================== the real front door
def _front_door(*argv: str) -> subprocess.CompletedProcess:
    """``python -m rollslip_analytic ARGV`` in a subprocess importing this tree's package."""
    import os
    from pathlib import Path

    root = str(Path(rollslip_analytic.__file__).resolve().parent.parent)
    env = dict(os.environ)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return subprocess.run([sys.executable, "-m", "rollslip_analytic", *argv], env=env,
                          capture_output=True, text=True, timeout=120)


def test_version_from_the_command_line():
    r = _front_door("--version")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == f"rollslip {__version__}" and r.stderr == ""


def test_the_console_script_is_main():
    """``rollslip`` (pyproject's [project.scripts]) names ``cli.main:main``, the
    function ``test_version`` and ``python -m rollslip_analytic`` (above) run."""
    import importlib
    from pathlib import Path

    tomllib = pytest.importorskip("tomllib")
    pyproject = Path(rollslip_analytic.__file__).resolve().parent.parent / "pyproject.toml"
    if not pyproject.is_file():
        pytest.skip("no source checkout")
    target = tomllib.loads(pyproject.read_text())["project"]["scripts"]["rollslip"]
    module, _, attr = target.partition(":")
    assert getattr(importlib.import_module(module), attr) is main


def test_debug_traceback_from_the_command_line(tmp_path):
    """A fault through the real entry point: exit 2 and one line on stderr; with
    ``--debug`` the traceback, then the same line."""
    bad = tmp_path / "notes.sqlite"
    bad.write_text("not a database\n" * 20)
    argv = ["sweep", "--n-omega", "2", "--mu-s", "0.004", "--periods", "20", "--discard", "10",
            "--workers", "1", "--no-progress", "--store", str(bad)]
    plain = _front_door(*argv)
    assert plain.returncode == 2
    lines = plain.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in plain.stderr, plain.stderr
    assert lines[0].startswith("rollslip sweep: error: ") and "not an SQLite database" in lines[0]
    debug = _front_door("--debug", *argv)
    assert debug.returncode == 2
    assert debug.stderr.startswith("Traceback (most recent call last):"), debug.stderr
    assert "StoreError" in debug.stderr
    assert debug.stderr.strip().splitlines()[-1] == lines[0]
    assert bad.read_text().startswith("not a database")                 # untouched


def test_the_first_run_says_once_that_it_compiles(capsys, monkeypatch):
    # a fresh environment: the kernel is neither compiled in this process nor cached
    monkeypatch.setattr(common, "kernel_cached", lambda harmonics=False: False)
    assert main(["simulate", "--periods", "3", "--show", "0"]) == 0
    err = capsys.readouterr().err
    assert err.count("compiling the exact kernel") == 1 and err.startswith("rollslip simulate:")
    monkeypatch.setattr(common, "kernel_cached", lambda harmonics=False: True)
    assert main(["simulate", "--periods", "3", "--show", "0"]) == 0
    assert "compiling" not in capsys.readouterr().err


def test_a_harmonic_run_says_when_only_the_harmonic_loop_compiles(capsys, monkeypatch):
    # the single-harmonic kernel cached, the harmonic run loop not: a run with a shear
    # harmonic says it compiles that one; a run without harmonics says nothing
    monkeypatch.setattr(common, "kernel_cached", lambda harmonics=False: not harmonics)
    harm = ["simulate", "--periods", "3", "--show", "0", "--harmonic", "2", "0.0005", "0"]
    assert main(harm) == 0
    err = capsys.readouterr().err
    assert err.count("compiling the harmonic kernel") == 1, err
    assert main(["simulate", "--periods", "3", "--show", "0"]) == 0
    assert "compiling" not in capsys.readouterr().err
