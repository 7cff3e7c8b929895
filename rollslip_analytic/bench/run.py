"""The benchmark run: every scenario against every competitor, then the scaling study.

:func:`run_benchmark` times the exact solver (:func:`rollslip_analytic.solve`)
and every ODE configuration on every scenario, confirms the reference
(:mod:`rollslip_analytic.bench.reference`), judges every run against it
(:mod:`rollslip_analytic.bench.compare`), times both solvers over growing
horizons, and writes the JSON, the markdown tables and the plot.

Timing
------
Each configuration is run up to ``repeats`` times and the best wall time is
kept; a run is not repeated once the runs so far took more than ``budget``
seconds, except the headline configuration (DOP853, rtol 1e-10), which always
gets ``repeats`` runs.  The exact solver gets at least five.  CPU time is
recorded too: on a shared machine it is less disturbed by other processes.
The load average is recorded at the start and the end.

Failures
--------
A competitor that raises, or whose comparison raises, is recorded in its row
as ``failed`` (with the exception) and the run goes on; when that competitor is
the headline, the scenario's ``summary`` is ``{"failed": ...}`` and the report
says so.
"""

from __future__ import annotations

import json
import os
import sys
import time
from typing import Any, Callable, Sequence

import numpy as np

from ..exact.solver import solve
from ..model.params import DiskParams
from ..solution import EndReason, Solution
from .compare import compare_switches, rms_displacement, segmentwise_analytic, \
    segmentwise_ode, state_error
from .config import HEADLINE, SCENARIOS, Config, Scenario, full_configs, mini_configs, \
    scenario, small_configs
from .provenance import check_out_dir, git_commit, json_default, loadavg, machine_info, \
    make_out_dir, modified_files, timed
from .reference import analytic_error, highprec_chain, highprec_check

__all__ = ["run_benchmark"]

JSON_NAME, MD_NAME, PNG_NAME = "bench_vs_ode.json", "bench_vs_ode.md", "work_precision.png"
_PARTIAL_NAME = "bench_vs_ode.partial.json"

#: A progress printer: ``print`` or a silent stand-in.
_Log = Callable[..., object]


def _judge(row: dict, sc: Scenario, cfg: Config, ref: Solution, sol: Solution, conf: dict,
           periods: float, rms_window: float, tol: float, agree_tol: float,
           segmentwise_all: bool) -> None:
    """Fill ``row`` with the accuracy measures of ``sol`` against the reference ``ref``."""
    p = ref.params
    row["switches"] = compare_switches(ref, sol, tol, agree_tol)
    row["final"] = state_error(p, ref.y_end, sol.y_end)   # informative only if sensitive
    if sc.sensitive:
        row["rms"] = rms_displacement(sol, periods, rms_window)
        row["rms_rel_diff"] = abs(row["rms"] - conf["rms_ref"]) / conf["rms_ref"]
    local = sc.sensitive or segmentwise_all
    if local:
        row["segmentwise"] = segmentwise_ode(ref, cfg, tol)
    row["error"] = (row["segmentwise"]["err_max"] if sc.sensitive
                    else row["final"]["state"])
    sw = row["switches"]
    row["missed_run"], row["spurious_run"] = sw["missed"], sw["spurious"]
    if local:
        sg = row["segmentwise"]
        row["missed_local"] = sg["missed"] + sg["wrong"]
        row["spurious_local"] = sg["spurious"] + sg["wrong"]
        row["missed"], row["spurious"] = row["missed_local"], row["spurious_local"]
    else:
        row["missed_local"] = row["spurious_local"] = None
        row["missed"], row["spurious"] = row["missed_run"], row["spurious_run"]


def _timing(walls: list, cpus: list, sol: Solution) -> dict:
    """The timing record of a solver's repeated runs of one scenario (best wall and CPU
    time, every wall time, and the best wall time per segment of the run ``sol``)."""
    wall_b = min(walls)
    return {"wall_best": wall_b, "walls": walls, "cpu_best": min(cpus), "n_repeats": len(walls),
            "n_segments": sol.n_segments, "us_per_segment": 1e6 * wall_b / sol.n_segments}


def _time_analytic(p: DiskParams, t_end: float, repeats: int,
                   budget: float) -> tuple[Solution, dict]:
    ref, walls, cpus = timed(lambda: solve(p, t_end), max(5, repeats), budget, force=True)
    ana = {**_timing(walls, cpus, ref),
           "regime_counts": ref.regime_counts(),
           "end_reasons": {r.value: sum(1 for s in ref.segments if s.end_reason is r)
                           for r in EndReason},
           "y_end": list(map(float, ref.y_end))}
    return ref, ana


def _confirm(sc: Scenario, p: DiskParams, ref: Solution, t_end: float, periods: float,
             rms_window: float, tol: float, agree_tol: float) -> dict:
    w0 = time.perf_counter()
    ref_b = solve(p, t_end, refine="brentq")
    conf = {"brentq_wall": time.perf_counter() - w0, "brentq_n_segments": ref_b.n_segments,
            "brentq_final": state_error(p, ref.y_end, ref_b.y_end),
            "brentq_switches": compare_switches(ref, ref_b, tol, agree_tol),
            "brentq_segmentwise": segmentwise_analytic(ref, tol)}
    if sc.sensitive:
        conf["rms_window_periods"] = rms_window
        conf["rms_ref"] = rms_displacement(ref, periods, rms_window)
        conf["rms_brentq"] = rms_displacement(ref_b, periods, rms_window)
    conf["highprec"] = highprec_check(p, ref)
    conf["highprec_chain"] = highprec_chain(p, ref)
    return conf


def _run_competitor(cfg: Config, sc: Scenario, p: DiskParams, ref: Solution, ana: dict,
                    conf: dict, t_end: float, periods: float, repeats: int, budget: float,
                    rms_window: float, tol: float, agree_tol: float, segmentwise_all: bool,
                    log: _Log) -> dict:
    from ..check.numeric import solve_ode

    def job() -> Solution:
        return solve_ode(p, t_end, **cfg.solver_options())
    row = cfg.to_dict()
    try:
        sol, walls, cpus = timed(job, repeats, budget, force=cfg.is_headline)
    except Exception as exc:   # recorded in the row: a failing competitor is a result
        row["failed"] = f"{type(exc).__name__}: {exc}"
        log(f"   {cfg.name:22s} FAILED: {row['failed']}")
        return row
    row.update(_timing(walls, cpus, sol))
    wb = row["wall_best"]
    row.update(n_steps=sol.stats["n_steps"], nfev=sol.stats["nfev"],
               n_hidden_crossings=sol.stats["n_hidden_crossings"],
               time_ratio=wb / ana["wall_best"], cpu_ratio=min(cpus) / ana["cpu_best"])
    try:
        _judge(row, sc, cfg, ref, sol, conf, periods, rms_window, tol, agree_tol,
               segmentwise_all)
    except Exception as exc:   # recorded in the row: a long run must not end here
        row["failed"] = f"comparison failed: {type(exc).__name__}: {exc}"
        log(f"   {cfg.name:22s} {row['failed']}")
        return row
    sw = row["switches"]
    local = row["missed_local"] is not None
    log(f"   {cfg.name:22s} {wb:8.3f} s  x{row['time_ratio']:9.1f}  err {row['error']:.2e}"
        f"  missed/spurious: " + (f"local {row['missed_local']}/{row['spurious_local']}, "
                                  if local else "")
        + f"full run {sw['missed']}/{sw['spurious']} "
        f"(difflib {sw['seq_missed']}/{sw['seq_spurious']})")
    return row


def _summary(runs: list, ana: dict, ref: Solution, t_end: float) -> dict | None:
    """The headline comparison; ``None`` if the headline was not run, ``{"failed": ...}``
    if it (or its comparison) failed."""
    head = next((r for r in runs if r.get("headline")), None)
    if head is None:
        return None
    if "failed" in head:
        return {"failed": f"{head['name']}: {head['failed']}"}
    bound = ana["error_bound"]
    return {"speedup": head["time_ratio"], "cpu_speedup": head["cpu_ratio"],
            "ode_us_per_segment": head["us_per_segment"],
            "analytic_us_per_segment": ana["us_per_segment"],
            "ode_error": head["error"], "analytic_error": ana["error_estimate"],
            "accuracy_ratio": head["error"] / ana["error_estimate"],
            "accuracy_ratio_lower_bound": (head["error"] / bound if bound else None),
            "analytic_missed": ana.get("missed_vs_check"),
            "ode_missed": head["missed"], "ode_spurious": head["spurious"],
            "rolling_time_fraction": sum(s.duration for s in ref.segments
                                         if not s.regime.is_slip) / t_end}


def _run_scenario(sc: Scenario, periods: float, configs: Sequence[Config], repeats: int,
                  budget: float, rms_window: float, segmentwise_all: bool, log: _Log) -> dict:
    p = sc.params()
    T = p.period
    t_end = periods * T
    tol = 0.25 * T          # switches further apart than a quarter period are different ones
    agree_tol = 1e-4 * T
    load0 = loadavg()
    log(f"\n== {sc.name}: {sc.label}; {periods:g} periods (t_end = {t_end:.6g} s)")
    ref, ana = _time_analytic(p, t_end, repeats, budget)
    log(f"   analytic: {ref.n_segments} segments, best {1e3 * ana['wall_best']:.2f} ms "
        f"({ana['us_per_segment']:.1f} us/segment)")
    conf = _confirm(sc, p, ref, t_end, periods, rms_window, tol, agree_tol)
    runs = [_run_competitor(cfg, sc, p, ref, ana, conf, t_end, periods, repeats, budget,
                            rms_window, tol, agree_tol, segmentwise_all, log)
            for cfg in configs]

    # the analytic solver's own error, its bound and its switch check
    ok = [r for r in runs if "failed" not in r and r["method"] == "DOP853"
          and r["detect_grazing"]]
    tight = min(ok, key=lambda r: r["rtol"]) if ok else None
    ana.update(analytic_error(p, ref, sc.sensitive, conf, tight))
    if tight:
        # the check run's spurious switches are switches the analytic solver missed
        ana["missed_vs_check"] = tight["spurious"]
        ana["spurious_vs_check"] = tight["missed"]
        ana["missed_vs_check_run"] = tight["spurious_run"]
        ana["spurious_vs_check_run"] = tight["missed_run"]
    # segments whose exit the analytic solver and its brentq variant disagree on
    ana["differ_vs_brentq_local"] = conf["brentq_segmentwise"]["n_differ"]
    ana["differ_vs_brentq_run"] = (conf["brentq_switches"]["missed"]
                                   + conf["brentq_switches"]["spurious"])
    return {"name": sc.name, "label": sc.label, "params": p.to_dict(), "periods": periods,
            "t_end": t_end, "period": T, "thesis": sc.thesis, "sensitive": sc.sensitive,
            "match_tol": tol, "agree_tol": agree_tol, "load_start": load0,
            "load_end": loadavg(), "analytic": ana, "confirmation": conf, "runs": runs,
            "summary": _summary(runs, ana, ref, t_end)}


def _run_scaling(sc: Scenario, horizons: Sequence[float], cfg: Config, repeats: int,
                 budget: float, log: _Log) -> dict:
    from ..check.numeric import solve_ode
    p = sc.params()
    rows = []
    log(f"\n== scaling on {sc.name} ({cfg.name} vs analytic)")
    for h in horizons:
        t_end = h * p.period
        sol, wa, _ = timed(lambda: solve(p, t_end), max(5, repeats), budget)
        n = sol.n_segments
        _, wo, _ = timed(lambda: solve_ode(p, t_end, **cfg.solver_options()), repeats, budget)
        rows.append({"periods": h, "n_segments": n, "analytic_wall": min(wa),
                     "ode_wall": min(wo), "ratio": min(wo) / min(wa)})
        log(f"   {h:8g} periods {n:6d} segments  analytic {1e3 * min(wa):9.2f} ms  "
            f"ODE {min(wo):8.3f} s")

    def slope(key: str, lo: float = 0.0) -> float | None:
        sel = [r for r in rows if r["periods"] >= lo]
        if len(sel) < 2:
            return None
        x = np.log([r["periods"] for r in sel])
        y = np.log([r[key] for r in sel])
        return float(np.polyfit(x, y, 1)[0])

    return {"scenario": sc.name, "ode_config": cfg.name, "rows": rows,
            "slope_analytic": slope("analytic_wall"), "slope_ode": slope("ode_wall"),
            "slope_analytic_ge100": slope("analytic_wall", 100.0),
            "slope_ode_ge100": slope("ode_wall", 100.0)}


def _call_text(kwargs: dict) -> str:
    args = ", ".join(f"{k}={v!r}" for k, v in kwargs.items())
    return f"python -c 'from rollslip_analytic.bench import run_benchmark; run_benchmark({args})'"


def _write_json(path: str, doc: dict) -> None:
    with open(path, "w") as fh:
        json.dump(doc, fh, indent=1, default=json_default)


def run_benchmark(full: bool = False, repeats: int = 3, out_dir: str | None = "benchmarks/out",
                  plot: bool = True, budget: float | None = None,
                  scenarios: Sequence[str] | None = None,
                  configs: Sequence[Config] | None = None, scaling: bool = True,
                  segmentwise_all: bool | None = None, verbose: bool = True,
                  command: str | None = None, _mini: bool = False) -> dict:
    """Run the benchmark and write its outputs.

    Parameters
    ----------
    full : bool
        The issue's full matrix (1400 periods for the thesis cases, 400 for the
        others, every competitor, scaling to 10,000 periods).  Default: a small
        run (100/50 periods, a subset of competitors, scaling to 300 periods).
    repeats : int
        Runs per configuration, ``>= 1`` (best wall time kept; see the module
        docstring).
    out_dir : str or None
        Where ``bench_vs_ode.json``, ``bench_vs_ode.md`` and
        ``work_precision.png`` go; ``None`` writes nothing.  The folder is
        created if it is missing, but its parent must exist (checked before any
        work; see :mod:`rollslip_analytic.bench.provenance`).
    plot : bool
        Write the PNG (when matplotlib is importable).
    budget : float or None
        Seconds after which a configuration is not repeated (default 30 for
        the full run, 10 otherwise).
    scenarios : sequence of str or None
        Scenario names to run (default all of :data:`~rollslip_analytic.bench.config.SCENARIOS`).
    configs : sequence of Config or None
        Competitors (default :func:`~rollslip_analytic.bench.config.full_configs`
        or :func:`~rollslip_analytic.bench.config.small_configs`).
    scaling : bool
        Run the scaling study.
    segmentwise_all : bool or None
        Judge every scenario segment by segment (the sensitive ones always are);
        this roughly doubles the ODE work.  Default: ``full``.
    verbose : bool
        Print progress and the tables.
    command : str or None
        The command line that asked for this run, recorded in every output
        (``rollslip bench`` passes its own); default: the equivalent Python call.
    _mini : bool
        The test suite's miniature (a few periods, three competitors).

    Returns
    -------
    dict
        ``meta`` (machine, load, ``commit``, ``modified``, ``command``, ...),
        ``scenarios`` (one dict per scenario: ``analytic``, ``confirmation``,
        ``runs``, ``summary``), ``scaling`` and ``files``; the same structure is
        written as JSON.

    Raises
    ------
    ValueError
        Before any work: ``repeats < 1``, a non-positive ``budget``, an unknown
        scenario name, or an unusable ``out_dir`` (named in the message).
    """
    from .plot import plot_work_precision
    from .report import format_markdown, format_tables

    if isinstance(repeats, bool) or not isinstance(repeats, (int, np.integer)) or repeats < 1:
        raise ValueError(f"repeats must be an integer >= 1, got {repeats!r}")
    if budget is not None and not budget > 0:
        raise ValueError(f"budget must be > 0 seconds, got {budget!r}")
    if scenarios is not None:
        wanted = {scenario(n).name for n in scenarios}   # ValueError for an unknown name
    chosen = [s for s in SCENARIOS if scenarios is None or s.name in wanted]
    if out_dir is not None:
        check_out_dir(out_dir)
    if command is None:
        call: dict[str, object] = {"full": full, "repeats": repeats, "out_dir": out_dir,
                                   "plot": plot}
        extra = {"budget": budget, "scenarios": scenarios, "configs": configs,
                 "scaling": scaling, "segmentwise_all": segmentwise_all, "_mini": _mini}
        defaults = {"budget": None, "scenarios": None, "configs": None, "scaling": True,
                    "segmentwise_all": None, "_mini": False}
        call.update({k: v for k, v in extra.items() if v != defaults[k]})
        command = _call_text(call)
    log: _Log = print if verbose else (lambda *a, **k: None)
    if budget is None:
        budget = 30.0 if full else 10.0
    repeats = int(repeats)
    if segmentwise_all is None:
        segmentwise_all = bool(full)
    periods_of: dict[str, float]
    rms_frac: float | None
    if _mini:
        cfgs = list(configs) if configs is not None else mini_configs()
        periods_of = {s.name: (45 if s.sensitive else 20 if s.thesis else 4) for s in SCENARIOS}
        horizons = [5, 20]
        rms_frac = 0.5
    else:
        cfgs = list(configs) if configs is not None else (full_configs() if full
                                                          else small_configs())
        periods_of = {s.name: (s.periods_full if full else s.periods_small) for s in SCENARIOS}
        horizons = [10, 30, 100, 300, 1000, 3000, 10000] if full else [10, 30, 100, 300]
        rms_frac = None

    meta = {"commit": git_commit(), "modified": modified_files(), "command": command,
            "argv": list(sys.argv), **machine_info(),
            "full": bool(full), "mini": bool(_mini), "repeats": repeats, "budget_s": budget}
    wall0 = time.perf_counter()
    # warm-up (imports, caches) so that the first timed configuration is not penalised
    from ..check.numeric import solve_ode
    pw = scenario("thesis_w0.815_mu0.004").params()
    solve(pw, 20 * pw.period)
    solve_ode(pw, 2 * pw.period, method="DOP853", rtol=1e-8)
    if out_dir is not None:
        make_out_dir(out_dir)
    results = []
    for sc in chosen:
        periods = periods_of[sc.name]
        window = (rms_frac * periods if rms_frac else
                  (400.0 if periods >= 1000 else 0.4 * periods))
        results.append(_run_scenario(sc, periods, cfgs, repeats, budget, window,
                                     segmentwise_all, log))
        if out_dir is not None:   # checkpoint: a long run that dies keeps what it measured
            _write_json(os.path.join(out_dir, _PARTIAL_NAME),
                        {"meta": meta, "scenarios": results, "partial": True})
    scal = None
    if scaling:
        sc = scenario("thesis_w0.815_mu0.004")
        scal = _run_scaling(sc, horizons, HEADLINE if not _mini else cfgs[0], repeats,
                            budget, log)
    meta["load_end"] = loadavg()
    meta["total_wall_s"] = time.perf_counter() - wall0
    hp = [r["confirmation"]["highprec"] for r in results]
    if any(h and h.get("used") for h in hp):
        meta["reference"] = (
            "the analytic solution; every segment re-computed in mpmath from its own start "
            "state by rollslip_analytic.check.highprec.confirm_segment (event time, end state), "
            "and cross-checked by the analytic solver with refine='brentq' and by the tightest "
            "DOP853 run")
    else:
        meta["reference"] = (
            "the analytic solution; rollslip_analytic.check.highprec not available, so "
            "confirmed by the analytic solver with refine='brentq' (error estimate) and by the "
            "tightest DOP853 run (upper bound)")
    files: dict[str, str] = {}
    out = {"meta": meta, "scenarios": results, "scaling": scal, "files": files}

    log("\n" + format_tables(out))
    if out_dir is not None:
        jpath = os.path.join(out_dir, JSON_NAME)
        mpath = os.path.join(out_dir, MD_NAME)
        files["json"] = jpath
        files["markdown"] = mpath
        if plot:
            png = os.path.join(out_dir, PNG_NAME)
            if plot_work_precision(out, png):
                files["png"] = png
                log(f"work-precision plot: {png}")
            else:
                log("matplotlib not installed: no plot")
        with open(mpath, "w") as fh:
            fh.write(format_markdown(out))
        _write_json(jpath, out)
        partial = os.path.join(out_dir, _PARTIAL_NAME)
        if os.path.exists(partial):
            os.remove(partial)
        log(f"JSON: {jpath}\nmarkdown: {mpath}")
    return out
