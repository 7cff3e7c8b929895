"""``verify()`` and ``rollslip verify`` (rollslip_analytic.cli.verify), on small runs.

Example counts are tiny and the properties cheap ones, so this file runs in
seconds; the property suite itself is exercised by ``test_properties.py``.
"""

from __future__ import annotations

import json
import sys

import pytest

from rollslip_analytic import solve
from rollslip_analytic.check import verify as V
from rollslip_analytic.check.properties import HypothesisMissing, Method
from rollslip_analytic.cli import verify as CV

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")
CHEAP = ["continuity", "rolling_constraint"]


def _half_span_solve(params, t_end, y0=None, t0=0.0):
    """A wrong method: it stops halfway."""
    return solve(params, t0 + 0.5 * (t_end - t0), y0=y0, t0=t0)


def test_verify_runs_and_reports():
    rep = V.verify(examples=3, seed=4, properties=CHEAP, progress=False, method=solve)
    assert rep.ok and rep.exit_code == 0
    assert [s.examples for s in rep.properties.values()] == [3, 3]
    assert rep.properties["continuity"].notes["switches"] >= 0
    text = rep.format()
    assert "all properties held" in text and "continuity" in text and "seed 4" in text
    doc = rep.to_dict()
    assert doc["ok"] and set(doc["properties"]) == set(CHEAP)
    json.dumps(doc, default=str)


def test_same_seed_same_examples():
    a = V.verify(examples=3, seed=9, properties=["continuity"], progress=False, method=solve)
    b = V.verify(examples=3, seed=9, properties=["continuity"], progress=False,
                 method=Method(solve))
    sa, sb = a.properties["continuity"], b.properties["continuity"]
    assert (sa.worst_call, sa.notes) == (sb.worst_call, sb.notes)


def test_verify_in_two_processes():
    rep = V.verify(examples=2, seed=1, properties=CHEAP, progress=False, jobs=2, method=solve)
    assert rep.ok and list(rep.properties) == CHEAP
    assert all(s.examples == 2 for s in rep.properties.values())


def test_verify_in_two_processes_under_a_budget():
    # a budget the run never reaches: the shares and the grants (through the
    # manager process) are made, and no example is lost to them
    rep = V.verify(examples=2, seed=1, properties=CHEAP + ["slip_sign"], progress=False,
                   jobs=2, time_budget=3600.0, method=solve)
    assert rep.ok and list(rep.properties) == CHEAP + ["slip_sign"]
    assert all(s.examples == 2 and not s.budget_exhausted for s in rep.properties.values())


def test_regrant_gives_running_properties_their_share_of_what_is_left():
    # 80 s left at t = 20 s, to the deadline at 100 s
    assert V._regrant({"a": 30.0, "b": 50.0}, 20.0, 100.0, 4, 2) == {"a": 60.0, "b": 60.0}
    # a stop time later than the fair share is kept, never moved earlier
    assert V._regrant({"a": 90.0}, 20.0, 100.0, 4, 2) == {"a": 90.0}
    # the last property running gets all that is left, and never more
    assert V._regrant({"a": 30.0}, 20.0, 100.0, 1, 2) == {"a": 100.0}
    # past the deadline nothing is granted
    assert V._regrant({"a": 30.0}, 120.0, 100.0, 2, 2) == {"a": 120.0}


def test_granted_time_lets_a_property_run_past_its_budget():
    asked = []

    def plenty() -> float:
        asked.append(1)
        return 1e6

    # 1 ms: gone before the first example (test_time_budget_stops_early)
    ran = V.run_property("continuity", 4, 3, 1e-3, method=solve, extra_time=plenty)
    assert ran.examples == 4 and not ran.budget_exhausted and asked
    cut = V.run_property("continuity", 4, 3, 1e-3, method=solve, extra_time=lambda: 0.0)
    assert cut.budget_exhausted and cut.examples < 4


def test_a_worker_reads_its_grant_from_the_manager():
    from multiprocessing import Manager
    with Manager() as mgr:
        granted = mgr.dict({"continuity": 1e6})
        ran = V._worker(("continuity", 3, 3, 1e-3, Method(solve), False, granted))
    assert ran.examples == 3 and not ran.budget_exhausted


def test_time_budget_stops_early(capsys):
    rep = V.verify(examples=1000, seed=0, time_budget=1e-3, properties=CHEAP, progress=True,
                   method=solve)
    assert rep.ok
    assert all(s.budget_exhausted and s.examples < 1000 for s in rep.properties.values())
    assert "ok (budget)" in rep.format() and "budget 0.001 s" in rep.format()
    capsys.readouterr()


def test_a_wrong_method_fails_with_a_runnable_counterexample(capsys):
    """The suite can fail: a method that stops halfway breaks ``continuity``."""
    rep = V.verify(examples=5, seed=2, properties=["continuity"], progress=True,
                   method=Method(_half_span_solve, "half"))
    capsys.readouterr()
    st = rep.properties["continuity"]
    assert not rep.ok and rep.exit_code == 1 and st.failure and "run covers" in st.failure
    assert "FAILED continuity" in rep.format() and "FAILURES" in rep.format()
    ns = {}
    exec(st.counterexample, ns)   # valid Python; with the real solver the property holds
    assert ns["sol"].t_end > ns["sol"].t0


@pytest.mark.parametrize("kwargs, match", [
    (dict(properties=["no_such_property"]), "unknown properties"),
    (dict(examples=0), "examples must be >= 1"),
    (dict(jobs=0), "jobs must be >= 1"),
    (dict(time_budget=0.0), "time_budget must be positive"),
])
def test_bad_arguments_are_value_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        V.verify(progress=False, method=solve, **kwargs)


def test_method_must_be_callable():
    with pytest.raises(TypeError, match="method"):
        V.verify(examples=1, properties=["continuity"], progress=False, method=42)


def test_without_hypothesis_a_clear_import_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "hypothesis", None)   # import hypothesis -> ImportError
    with pytest.raises(HypothesisMissing, match=r'pip install "rollslip_analytic\[test\]"') as exc:
        V.verify(examples=1, properties=["continuity"], progress=False, method=solve)
    assert isinstance(exc.value, ImportError) and "hypothesis" in str(exc.value)


# ---------------------------------------------------------------------------- command line
def test_cli_runs_and_writes_json(tmp_path, capsys):
    out = tmp_path / "report.json"
    code = CV.main(["--examples", "2", "--seed", "3", "--property", "continuity",
                    "--no-progress", "--json", str(out)])
    assert code == 0
    assert "all properties held" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert doc["properties"]["continuity"]["examples"] == 2
    # the report states the code and the command that made it
    assert doc["meta"]["commit"] and doc["meta"]["command"] and doc["meta"]["version"]


def test_cli_missing_output_directory_is_refused_before_any_work(tmp_path, capsys,
                                                                  monkeypatch):
    def no_work(**kwargs):
        raise AssertionError("verify ran although the output path is bad")
    monkeypatch.setattr(CV, "verify", no_work)
    bad = tmp_path / "missing" / "report.json"
    assert CV.main(["--examples", "2", "--json", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad.parent) in err[0] and "does not exist" in err[0]
    assert CV.main(["--json", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--examples", "-1"], ["--examples", "0"], ["--jobs", "0"],
                                  ["--seed", "-3"], ["--budget", "-5"], ["--budget", "nan"],
                                  ["--examples", "x"], ["--property", "nope"]])
def test_cli_rejects_bad_counts(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        CV.main(argv)
    assert exc.value.code == 2
    assert "Traceback" not in capsys.readouterr().err


def test_cli_without_hypothesis_one_line_exit_2(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "hypothesis", None)
    assert CV.main(["--examples", "1", "--property", "continuity", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'pip install "rollslip_analytic[test]"' in err[0]


def test_cli_registers_on_a_parent_parser():
    import argparse
    ap = argparse.ArgumentParser(prog="rollslip")
    sub = ap.add_subparsers(dest="command")
    CV.add_verify_parser(sub)
    args = ap.parse_args(["verify", "--examples", "7", "--property", "mirror"])
    assert args.func is CV.cmd_verify and args.examples == 7 and args.properties == ["mirror"]
