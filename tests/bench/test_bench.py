"""The benchmark (rollslip_analytic.bench) on a miniature configuration, and its command line.

No timing assertions: the structure of the result and of the files, that the
exact solver misses no switch against the ODE check run, that a failing
configuration is reported (not a crash), the provenance of every output, and
the command line's argument and output-folder checks.
"""

import argparse
import ast
import json
import pathlib

import numpy as np
import pytest

import rollslip_analytic
from rollslip_analytic.bench import format_markdown, format_tables, match_switches, \
    run_benchmark
from rollslip_analytic.bench import run as bench_run
from rollslip_analytic.cli import bench as cli_bench
from rollslip_analytic.cli.bench import add_bench_parser

BENCH_SRC = pathlib.Path(rollslip_analytic.__file__).parent / "bench"
RESULTS = pathlib.Path(__file__).resolve().parents[2] / "benchmarks" / "results"


@pytest.fixture(scope="module")
def mini(tmp_path_factory):
    out_dir = tmp_path_factory.mktemp("bench") / "out"   # missing: the run creates it
    res = run_benchmark(repeats=1, out_dir=str(out_dir), plot=False, verbose=False, _mini=True,
                        command="rollslip bench --mini")
    return res, out_dir


def test_json_structure(mini):
    res, out_dir = mini
    doc = json.loads((out_dir / "bench_vs_ode.json").read_text())
    assert set(doc) >= {"meta", "scenarios", "scaling", "files"}
    assert "Analytic solver vs DOP853" in (out_dir / "bench_vs_ode.md").read_text()
    names = [s["name"] for s in doc["scenarios"]]
    assert len(names) == 7 and sum(s["thesis"] for s in doc["scenarios"]) == 4
    for sc in doc["scenarios"]:
        a = sc["analytic"]
        assert a["n_segments"] >= 1 and a["wall_best"] > 0 and a["error_estimate"] > 0
        assert sc["runs"], sc["name"]
        for r in sc["runs"]:
            assert "failed" not in r, (sc["name"], r)
            assert {"name", "method", "rtol", "wall_best", "us_per_segment", "error",
                    "missed", "spurious", "switches"} <= set(r)
            assert r["missed"] >= 0 and r["spurious"] >= 0
        if sc["thesis"]:
            assert sc["summary"]["speedup"] > 0
    sens = [s for s in doc["scenarios"] if s["sensitive"]]
    assert len(sens) == 2 and all(s["thesis"] for s in sens)
    assert all("segmentwise" in r and "rms" in r for s in sens for r in s["runs"])
    rows = doc["scaling"]["rows"]
    assert len(rows) >= 2 and doc["scaling"]["slope_analytic"] is not None


def test_outputs_state_commit_and_command(mini):
    res, out_dir = mini
    meta = json.loads((out_dir / "bench_vs_ode.json").read_text())["meta"]
    assert meta["command"] == "rollslip bench --mini"
    commit = meta["commit"]
    assert commit == "unknown" or (len(commit) == 40 and int(commit, 16) >= 0)
    first = (out_dir / "bench_vs_ode.md").read_text().splitlines()[0]
    assert first.startswith("Produced by `rollslip bench --mini` at commit `" + commit + "`")
    assert "failed configurations: none" in format_tables(res)


def test_analytic_misses_no_switch(mini):
    res, _ = mini
    n_switches = 0
    for sc in res["scenarios"]:
        a = sc["analytic"]
        assert a["missed_vs_check"] == 0 and a["spurious_vs_check"] == 0, sc["name"]
        assert a["missed_vs_check_run"] == 0, sc["name"]
        assert a["differ_vs_brentq_local"] == 0, sc["name"]
        n_switches += a["n_segments"] - 1
    assert n_switches > 20   # the miniature still has switches to miss


@pytest.mark.parametrize("where", ["comparison", "solver"])
def test_failing_headline_is_reported(monkeypatch, tmp_path, where):
    """The headline configuration (DOP853 rtol 1e-10) fails: recorded, reported, no crash
    (it used to raise KeyError when its comparison failed)."""
    if where == "comparison":
        real = bench_run._judge

        def judge(row, sc, cfg, *args):
            if cfg.is_headline:
                raise RuntimeError("injected comparison failure")
            return real(row, sc, cfg, *args)
        monkeypatch.setattr(bench_run, "_judge", judge)
    else:
        from rollslip_analytic.check import numeric
        real = numeric.solve_ode

        def solve_ode(p, t_end, **kw):
            if kw.get("method") == "DOP853" and kw.get("rtol") == 1e-10 \
                    and kw.get("detect_grazing"):
                raise RuntimeError("injected solver failure")
            return real(p, t_end, **kw)
        monkeypatch.setattr(numeric, "solve_ode", solve_ode)
    res = run_benchmark(repeats=1, out_dir=str(tmp_path), plot=False, verbose=False,
                        _mini=True, scenarios=["thesis_w0.815_mu0.004"], scaling=False)
    sc, = res["scenarios"]
    head, = [r for r in sc["runs"] if r["headline"]]
    assert f"injected {where} failure" in head["failed"]
    assert f"injected {where} failure" in sc["summary"]["failed"]
    others = [r for r in sc["runs"] if not r["headline"]]
    assert others and all("failed" not in r for r in others)   # the rest still ran
    md = (tmp_path / "bench_vs_ode.md").read_text()
    assert f"| thesis_w0.815_mu0.004 | FAILED |" in md
    assert f"| thesis_w0.815_mu0.004 | DOP853 1e-10 | " in md and f"injected {where}" in md
    assert md == format_markdown(res)
    text = format_tables(res)
    assert "failed configurations (recorded" in text and f"injected {where} failure" in text


def test_match_switches_alignment():
    # a periodic sequence with one slip (two switches) missing: alignment by time, not by
    # the first equal block of kind strings
    kinds = ["roll>slip-", "slip->roll", "roll>slip+", "slip+>roll"] * 3
    t = np.arange(12.0)
    keep = [i for i in range(12) if i not in (2, 3)]
    pairs = match_switches(t, kinds, t[keep], [kinds[i] for i in keep], tol=0.25)
    assert len(pairs) == 10 and all(t[i] == t[keep][j] for i, j in pairs)


@pytest.mark.parametrize("kwargs, word", [
    (dict(repeats=0), "repeats"), (dict(repeats=-1), "repeats"), (dict(budget=0.0), "budget"),
    (dict(scenarios=["nope"]), "nope"), (dict(out_dir="/nonexistent-parent/out"), "parent"),
])
def test_run_benchmark_rejects_bad_input_before_work(monkeypatch, kwargs, word):
    def boom(*a, **k):
        raise AssertionError("work started")
    monkeypatch.setattr(bench_run, "_run_scenario", boom)
    with pytest.raises(ValueError, match=word):
        run_benchmark(**{"verbose": False, "out_dir": None, **kwargs})


# ---------------------------------------------------------------- command line
def _parser():
    ap = argparse.ArgumentParser(prog="rollslip")
    add_bench_parser(ap.add_subparsers(dest="command"))
    return ap


def test_parser_sets_func():
    args = _parser().parse_args(["bench", "--repeats", "2", "--out", "x", "--no-plot"])
    assert callable(args.func) and args.repeats == 2 and args.no_plot and not args.full
    assert cli_bench._command(args) == "rollslip bench --repeats 2 --out x --no-plot"


@pytest.mark.parametrize("value", ["0", "-3", "two"])
def test_bad_repeats_rejected_with_the_subcommands_usage(capsys, value):
    with pytest.raises(SystemExit) as exc:
        _parser().parse_args(["bench", "--repeats", value])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: rollslip bench") and "--repeats" in err


@pytest.fixture
def no_run(monkeypatch):
    def boom(**kwargs):
        raise AssertionError("the benchmark started")
    monkeypatch.setattr(cli_bench, "run_benchmark", boom)


def test_out_is_a_file(tmp_path, capsys, no_run):
    f = tmp_path / "file.txt"
    f.write_text("")
    assert cli_bench.main(["--out", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(f) in err and "not a directory" in err


def test_out_parent_missing(tmp_path, capsys, no_run):
    out = tmp_path / "missing" / "out"
    args = _parser().parse_args(["bench", "--out", str(out)])
    assert args.func(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("rollslip bench: error:") and err.count("\n") == 1 and str(out) in err
    assert not (tmp_path / "missing").exists()


def test_cli_records_the_command(tmp_path, monkeypatch):
    seen = {}
    monkeypatch.setattr(cli_bench, "run_benchmark", lambda **kw: seen.update(kw))
    out = tmp_path / "new"
    assert cli_bench.main(["--full", "--repeats", "4", "--out", str(out)]) == 0
    assert seen["command"] == f"python benchmarks/bench_vs_ode.py --full --repeats 4 --out {out}"
    assert seen["full"] and seen["repeats"] == 4 and seen["out_dir"] == str(out)


# ---------------------------------------------------------------- rules on the source
def test_bench_has_no_physics_of_its_own():
    """Forces and switching rules come from model.forces / model.switching only."""
    physics_attrs = {"mu_s", "mu_k", "static_limit", "kinetic_force", "one_minus_gamma"}
    found = []
    for path in sorted(BENCH_SRC.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute) and node.attr in physics_attrs | {"sin", "cos"}:
                found.append((path.name, node.lineno, node.attr))
            elif isinstance(node, ast.Name) and node.id in {"TIE_BAND", "sin", "cos"}:
                found.append((path.name, node.lineno, node.id))
    assert not found


def _result_folders():
    return [RESULTS] + sorted(d for d in RESULTS.iterdir() if d.is_dir()) if RESULTS.is_dir() else []


@pytest.mark.skipif(not RESULTS.is_dir(), reason="no source checkout")
@pytest.mark.parametrize("folder", _result_folders(), ids=lambda d: d.name)
def test_committed_results_state_commit_and_command(folder):
    """Every committed result (benchmarks/results and each run folder in it) states the
    commit and the command that made it."""
    files = sorted(f for f in folder.iterdir() if f.is_file())
    assert files
    for f in files:
        assert f.suffix in {".json", ".md", ".png"}, f.name
    for js in folder.glob("*.json"):
        meta = json.loads(js.read_text())["meta"]
        assert meta.get("commit") and meta.get("command"), js.name
    for md in folder.glob("*.md"):
        first = md.read_text().splitlines()[0]
        assert first.startswith("Produced by `") and "at commit `" in first, md.name
    for png in folder.glob("*.png"):   # its producing command: in the markdown next to it
        assert any(png.name in md.read_text() for md in folder.glob("*.md")), png.name


def test_plot_carries_provenance(mini, tmp_path):
    pytest.importorskip("matplotlib")
    from rollslip_analytic.bench import plot_work_precision
    res, _ = mini
    png = tmp_path / "wp.png"
    assert plot_work_precision(res, str(png))
    data = png.read_bytes()
    assert data.startswith(b"\x89PNG") and b"Description" in data
    assert b"rollslip bench --mini" in data
