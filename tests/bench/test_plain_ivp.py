"""The plain solve_ivp competitor (check.plain_ivp), its switch counting (bench.plain) and
its script (benchmarks/plain_ivp.py), on tiny horizons.  No timing assertions."""

import importlib.util
import json
import pathlib

import numpy as np
import pytest

from rollslip_analytic import solve
from rollslip_analytic.bench.compare import state_error, switch_list
from rollslip_analytic.bench.config import scenario
from rollslip_analytic.bench.plain import PlainConfig, count_switches, match_tolerance
from rollslip_analytic.bench.plain_run import format_plain_markdown, plain_segmentwise, \
    run_plain_benchmark
from rollslip_analytic.check.plain_ivp import decide_at_rest, plain_solve_ivp
from rollslip_analytic.model.regimes import Regime

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "benchmarks" / "plain_ivp.py"
CASE = "thesis_w0.815_mu0.004"     # periodic roll-slip: 14 switches in 20 periods


@pytest.fixture(scope="module")
def ref20():
    p = scenario(CASE).params()
    ref = solve(p, 20 * p.period)
    t, k = switch_list(ref)
    assert t.size >= 10       # the constructed examples below need a few switches
    return p, ref, t, k


# ---------------------------------------------------------------- counting on constructed lists
def test_one_removed_switch_is_one_missed(ref20):
    p, _, t, k = ref20
    tol = match_tolerance(t, k, p.period)
    for drop in (0, t.size // 2, t.size - 1):
        tr = np.delete(t, drop)
        kr = [x for i, x in enumerate(k) if i != drop]
        c = count_switches(t, k, tr, kr, tol)
        assert (c["missed"], c["spurious"], c["n_matched"]) == (1, 0, t.size - 1), drop
        assert c["n_agree"] == drop
        assert c["t_diverge"] == t[drop]


def test_shifted_extra_and_wrong_kind(ref20):
    p, _, t, k = ref20
    tol = match_tolerance(t, k, p.period)
    # every time moved by half the tolerance: all matched, dt reported
    c = count_switches(t, k, t + 0.5 * tol, k, tol)
    assert (c["missed"], c["spurious"], c["n_agree"]) == (0, 0, t.size)
    assert c["dt_max"] == pytest.approx(0.5 * tol, rel=1e-9)   # times of order 100 s
    # moved by more than the tolerance: each is a miss and a spurious switch
    c = count_switches(t, k, t + 1.5 * tol, k, tol)
    assert c["missed"] == c["spurious"] == t.size
    # an extra switch between two others is spurious, the rest still match
    te = np.insert(t, 3, 0.5 * (t[2] + t[3]))
    ke = k[:3] + ["roll>slip+"] + k[3:]
    c = count_switches(t, k, te, ke, tol)
    assert (c["missed"], c["spurious"]) == (0, 1)
    # a switch of the wrong kind at the right time: one missed and one spurious
    kw = list(k)
    kw[4] = "slip+>slip-" if k[4] != "slip+>slip-" else "slip->slip+"
    c = count_switches(t, k, t, kw, tol)
    assert (c["missed"], c["spurious"]) == (1, 1)


def test_match_tolerance_is_half_the_shortest_same_kind_gap():
    kinds = ["roll>slip+", "slip+>roll", "roll>slip+", "slip+>roll"]
    times = [10.0, 11.0, 13.0, 13.5]
    # same-kind gaps: 3.0 (roll>slip+) and 2.5 (slip+>roll); period 100 -> T/4 = 25
    assert match_tolerance(times, kinds, 100.0) == 1.25
    assert match_tolerance(times, kinds, 4.0) == 1.0          # T/4 is smaller
    assert match_tolerance([5.0], ["roll>slip+"], 8.0) == 2.0  # no kind twice: T/4


# ---------------------------------------------------------------- the plain loop itself
def test_decision_at_rest():
    p = scenario(CASE).params()
    assert decide_at_rest(p, 0.0, (p.L, 0.0, 0.0, 0.0)) is Regime.ROLL   # P_r = 0
    # spring stretched far beyond mu_s m g / ((1 - gamma) k): P_r < -mu_s m g, slip-
    x = p.L + 10 * p.static_limit / (p.one_minus_gamma * p.k)
    assert decide_at_rest(p, 0.0, (x, 0.0, 0.0, 0.0)) is Regime.SLIP_NEG
    assert decide_at_rest(p, 0.0, (2 * p.L - x, 0.0, 0.0, 0.0)) is Regime.SLIP_POS


def test_plain_loop_at_a_tight_tolerance_follows_the_exact_run(ref20):
    p, ref, t, k = ref20
    run = plain_solve_ivp(p, ref.t_end, "RK45", 1e-8)
    c = count_switches(t, k, run.switch_times, run.switch_kinds, match_tolerance(t, k, p.period))
    assert (c["missed"], c["spurious"]) == (0, 0)
    assert run.n_segments == ref.n_segments and run.n_zero == 0
    # rtol 1e-8 over 20 periods and 14 restarts: seen 4e-9 m; 1e-6 m leaves a wide margin
    # and is still far below a missed switch's error (1e-3 m)
    assert state_error(p, ref.y_end, run.y_end)["state"] < 1e-6
    # no slip segment runs with the wrong sign of vc (the loop's own consistency)
    assert all(a != b for a, b in zip(run.regimes[:-1], run.regimes[1:]))


def test_plain_loop_rejects_bad_span():
    p = scenario(CASE).params()
    with pytest.raises(ValueError, match="t_end"):
        plain_solve_ivp(p, 0.0)
    with pytest.raises(ValueError, match="rtol"):
        plain_solve_ivp(p, 1.0, rtol=0.0)


def test_segmentwise_counts_agree_with_a_clean_run(ref20):
    _, ref, _, _ = ref20
    g = plain_segmentwise(ref, PlainConfig("RK45", 1e-8), 0.25 * ref.params.period)
    assert g["n_segments"] == ref.n_segments
    assert (g["missed"], g["spurious"], g["wrong"]) == (0, 0, 0)
    assert g["n_matched"] == ref.n_segments - 1


# ---------------------------------------------------------------- runner and script
def test_runner_writes_json_and_markdown_with_provenance(tmp_path):
    out = tmp_path / "plain"     # missing: created
    doc = run_plain_benchmark(periods=3, repeats=1, cases=[CASE],
                              configs=[PlainConfig("DOP853", 1e-6)], out_dir=str(out),
                              segmentwise=True, command="plain test", verbose=False)
    js = json.loads((out / "plain_ivp.json").read_text())
    assert js["meta"]["command"] == "plain test" and js["meta"]["commit"]
    assert js["meta"]["repeats"] == 1 and len(js["meta"]["load_start"] or [0, 0, 0]) == 3
    (case,) = js["cases"]
    assert case["name"] == CASE and case["exact"]["n_segments"] >= 1
    (row,) = case["runs"]
    assert "failed" not in row
    assert set(row["final"]) >= {"x", "x_dot", "theta", "theta_dot"}
    assert {"missed", "spurious", "n_agree"} <= set(row["switches"]) and row["local"]
    md = (out / "plain_ivp.md").read_text()
    assert md == format_plain_markdown(doc)
    assert md.startswith("Produced by `plain test` at commit `")
    assert "plain DOP853 1e-06" in md and "Failed configurations: none." in md


def test_runner_rejects_bad_input_before_work(tmp_path):
    with pytest.raises(ValueError, match="repeats"):
        run_plain_benchmark(repeats=0, verbose=False)
    with pytest.raises(ValueError, match="periods"):
        run_plain_benchmark(periods=-1.0, verbose=False)
    with pytest.raises(ValueError, match="unknown scenario"):
        run_plain_benchmark(cases=["nope"], verbose=False)
    with pytest.raises(ValueError, match="does not exist"):
        run_plain_benchmark(out_dir=str(tmp_path / "a" / "b"), verbose=False)


def _script():
    spec = importlib.util.spec_from_file_location("plain_ivp_script", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.skipif(not SCRIPT.is_file(), reason="no source checkout")
def test_script_quick_run_and_faults(tmp_path, capsys):
    mod = _script()
    with pytest.raises(SystemExit) as ex:
        mod.main(["--help"])
    assert ex.value.code == 0 and "--quick" in capsys.readouterr().out
    out = tmp_path / "q"
    assert mod.main(["--quick", "--periods", "2", "--cases", CASE, "--methods", "RK45",
                     "--rtols", "1e-6", "--out", str(out)]) == 0
    meta = json.loads((out / "plain_ivp.json").read_text())["meta"]
    assert meta["command"].endswith(f"--rtols 1e-6 --out {out}")
    assert "plain_ivp.py --quick --periods 2" in meta["command"]
    capsys.readouterr()
    assert mod.main(["--quick", "--out", str(tmp_path / "x" / "y")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("plain_ivp.py: error:")


def test_runaway_switching_is_a_segment_limit_error(ref20):
    from rollslip_analytic.model.errors import SegmentLimitError
    p, ref, t, _ = ref20
    with pytest.raises(SegmentLimitError, match="more than 3 events"):
        plain_solve_ivp(p, ref.t_end, "RK45", 1e-8, max_events=3)   # the run has 14


def test_a_failing_configuration_is_recorded_not_raised(monkeypatch, tmp_path):
    from rollslip_analytic.bench import plain_run
    from rollslip_analytic.model.errors import IntegrationError

    def broken(*args, **kwargs):
        raise IntegrationError("planted failure")
    monkeypatch.setattr(plain_run, "plain_solve_ivp", broken)
    doc = run_plain_benchmark(periods=2, repeats=1, cases=[CASE],
                              configs=[PlainConfig("RK45", 1e-6)], out_dir=str(tmp_path / "f"),
                              verbose=False)
    (row,) = doc["cases"][0]["runs"]
    assert row["failed"] == "IntegrationError: planted failure"
    assert doc["cases"][0]["summary"]["n_clean"] == 0
    md = (tmp_path / "f" / "plain_ivp.md").read_text()
    assert "Failed configurations: thesis_w0.815_mu0.004 plain RK45 1e-06." in md
