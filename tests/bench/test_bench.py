"""Smoke test of the benchmark (rollslip_analytic.bench.core) on a miniature configuration.

No timing assertions: only the structure of the result and of the JSON file, and
that the exact solver misses no switch against the ODE check run.
"""

import json

import numpy as np
import pytest

from rollslip_analytic.bench.core import add_bench_parser, match_switches, run_benchmark


@pytest.fixture(scope="module")
def mini(tmp_path_factory):
    out_dir = tmp_path_factory.mktemp("bench")
    res = run_benchmark(repeats=1, out_dir=str(out_dir), plot=False, verbose=False, _mini=True)
    return res, out_dir


def test_json_structure(mini):
    res, out_dir = mini
    doc = json.loads((out_dir / "bench_vs_ode.json").read_text())
    assert set(doc) >= {"meta", "scenarios", "scaling", "files"}
    assert (out_dir / "bench_vs_ode.md").read_text().startswith("Analytic solver vs DOP853")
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


def test_match_switches_alignment():
    # a periodic sequence with one slip (two switches) missing: alignment by time, not by
    # the first equal block of kind strings
    kinds = ["roll>slip-", "slip->roll", "roll>slip+", "slip+>roll"] * 3
    t = np.arange(12.0)
    keep = [i for i in range(12) if i not in (2, 3)]
    pairs = match_switches(t, kinds, t[keep], [kinds[i] for i in keep], tol=0.25)
    assert len(pairs) == 10 and all(t[i] == t[keep][j] for i, j in pairs)


def test_parser_sets_func():
    import argparse
    ap = argparse.ArgumentParser()
    add_bench_parser(ap.add_subparsers(dest="command"))
    args = ap.parse_args(["bench", "--repeats", "2", "--out", "x", "--no-plot"])
    assert callable(args.func) and args.repeats == 2 and args.no_plot and not args.full
