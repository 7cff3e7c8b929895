"""The exact solver against the plain ``solve_ivp`` loop: run, judge, write.

:func:`run_plain_benchmark` runs, per thesis case (``docs/model.md``,
section 8), the exact solver :func:`rollslip_analytic.solve` and every
:class:`~rollslip_analytic.bench.plain.PlainConfig` of the plain loop
(:func:`~rollslip_analytic.check.plain_ivp.plain_solve_ivp`) side by side, and
judges every plain run against the exact solution:

* wall time, best of ``repeats`` runs, the same ``repeats`` for every solver
  (the exact solver is called once untimed first, so that one-off costs such
  as imports or compilation are not timed); CPU time too;
* the final-state error in each of ``x``, ``x'``, ``theta``, ``theta'``;
* the number of segments;
* missed and spurious switches over the whole run, matched within the
  tolerance of :func:`~rollslip_analytic.bench.plain.match_tolerance`, and the
  number of leading switches on which the two runs agree;
* for the *sensitive* cases (their regime sequence is decided by rounding
  after some point, see :mod:`rollslip_analytic.bench`), where the full-run
  counts mix event detection with trajectory divergence, also segment by
  segment (:func:`plain_segmentwise`): the plain loop started from every exact
  segment's start state, its first event compared with the exact exit.

:func:`format_plain_markdown` renders the result, first line the provenance
(command, commit, date, load average).
"""

from __future__ import annotations

import json
import math
import os
import time
from typing import Callable, Sequence, cast

from ..exact.solver import solve
from ..solution import Solution
from ..studies.provenance import commit_text, provenance
from .compare import state_error, switch_list
from .config import SCENARIOS, Scenario, scenario
from ..check.plain_ivp import PlainRun, plain_first_event, plain_solve_ivp
from .plain import PlainConfig, count_switches, match_tolerance, plain_configs
from .provenance import check_out_dir, json_default, loadavg, machine_info, make_out_dir, timed

__all__ = ["run_plain_benchmark", "plain_segmentwise", "format_plain_markdown",
           "thesis_cases", "JSON_NAME", "MD_NAME"]

JSON_NAME, MD_NAME = "plain_ivp.json", "plain_ivp.md"


def thesis_cases() -> list[Scenario]:
    """The four thesis cases of :data:`~rollslip_analytic.bench.config.SCENARIOS`."""
    return [s for s in SCENARIOS if s.thesis]


def plain_segmentwise(ref: Solution, cfg: PlainConfig, tol: float) -> dict:
    """Start the plain loop from every exact segment's start state and compare its first event.

    Parameters
    ----------
    ref : Solution
        The exact run.
    cfg : PlainConfig
    tol : float
        Exit times further apart than this [s] are different events.

    Returns
    -------
    dict
        ``n_segments``; ``missed`` (no event, or one more than ``tol`` after
        the exact exit), ``spurious`` (an event more than ``tol`` before it, or
        any event in the last segment), ``wrong`` (on time, but into another
        regime), ``n_matched`` and ``dt_max`` [s] over the matched exits.
    """
    from ..check.numeric import default_atol
    p = ref.params
    segs = ref.segments
    atol = default_atol(p, segs[0].y_start, cfg.rtol)   # as the full run from the same start
    missed = spurious = wrong = 0
    dts = []
    for i, s in enumerate(segs):
        last = i == len(segs) - 1
        t_max = ref.t_end if last else s.t_end + 0.5 * p.period
        te, new = plain_first_event(p, s.regime, s.t_start, s.y_start, t_max, cfg.method,
                                    cfg.rtol, atol)
        if last:
            spurious += te is not None
        elif te is None or te > s.t_end + tol:
            missed += 1
        elif te < s.t_end - tol:
            spurious += 1
        elif new is not segs[i + 1].regime:
            wrong += 1
        else:
            dts.append(abs(te - s.t_end))
    return {"n_segments": len(segs), "missed": missed, "spurious": spurious, "wrong": wrong,
            "n_matched": len(dts), "dt_max": max(dts) if dts else None}


def _timing(walls: list[float], cpus: list[float], n_segments: int) -> dict:
    return {"wall_best": min(walls), "walls": walls, "cpu_best": min(cpus),
            "us_per_segment": 1e6 * min(walls) / n_segments}


def _run_case(sc: Scenario, periods: float, configs: Sequence[PlainConfig], repeats: int,
              segmentwise: bool, log: Callable[..., object]) -> dict:
    p = sc.params()
    t_end = periods * p.period
    load0 = loadavg()
    solve(p, t_end)                       # untimed: one-off costs (imports, compilation)
    ref, walls, cpus = timed(lambda: solve(p, t_end), repeats, math.inf, force=True)
    exact = {"n_segments": ref.n_segments, **_timing(walls, cpus, ref.n_segments)}
    tr, kr = switch_list(ref)
    tol = match_tolerance(tr, kr, p.period)
    log(f"\n== {sc.name}: {periods:g} periods, t_end = {t_end:.6g} s; exact: "
        f"{ref.n_segments} segments, best {1e3 * exact['wall_best']:.2f} ms; "
        f"match tolerance {tol:.3g} s")
    runs = []
    for cfg in configs:
        row = cfg.to_dict()
        try:
            run, walls, cpus = timed(lambda: plain_solve_ivp(p, t_end, cfg.method, cfg.rtol),
                                     repeats, math.inf, force=True)
        except Exception as exc:   # recorded: a failing competitor is a result
            row["failed"] = f"{type(exc).__name__}: {exc}"
            log(f"   {cfg.name:20s} FAILED: {row['failed']}")
            runs.append(row)
            continue
        run = cast(PlainRun, run)
        row.update(_timing(walls, cpus, run.n_segments))
        row.update(time_ratio=row["wall_best"] / exact["wall_best"],
                   cpu_ratio=row["cpu_best"] / exact["cpu_best"],
                   n_segments=run.n_segments, n_events=run.n_events, n_zero=run.n_zero,
                   nfev=run.nfev, n_steps=run.n_steps,
                   final=state_error(p, ref.y_end, run.y_end),
                   switches=count_switches(tr, kr, run.switch_times, run.switch_kinds, tol))
        row["local"] = plain_segmentwise(ref, cfg, tol) if segmentwise else None
        sw = row["switches"]
        log(f"   {cfg.name:20s} {row['wall_best']:8.3f} s  x{row['time_ratio']:8.1f}  "
            f"segs {run.n_segments:5d}  missed/spurious {sw['missed']}/{sw['spurious']}  "
            f"agree {sw['n_agree']}/{sw['n_ref']}  final err {row['final']['state']:.1e} m"
            + (f"  local m/s/w {row['local']['missed']}/{row['local']['spurious']}/"
               f"{row['local']['wrong']}" if segmentwise else ""))
        runs.append(row)
    return {"name": sc.name, "label": sc.label, "params": p.to_dict(), "periods": periods,
            "t_end": t_end, "period": p.period, "sensitive": sc.sensitive, "match_tol": tol,
            "exact": exact, "runs": runs, "summary": _summary(runs),
            "load_start": load0, "load_end": loadavg()}


def _clean(row: dict) -> bool:
    """No missed or spurious switch: segment by segment where judged so, else over the run."""
    g = row.get("local")
    if g:
        return g["missed"] + g["spurious"] + g["wrong"] == 0
    return row["switches"]["missed"] + row["switches"]["spurious"] == 0


def _summary(runs: list[dict]) -> dict:
    """Time ratios over the plain runs, the most missed switches, and the fastest clean run."""
    ok = [r for r in runs if "failed" not in r]
    clean = sorted((r for r in ok if _clean(r)), key=lambda r: r["wall_best"])
    best = clean[0] if clean else None
    return {"ratio_min": min((r["time_ratio"] for r in ok), default=None),
            "ratio_max": max((r["time_ratio"] for r in ok), default=None),
            "missed_max": max((r["switches"]["missed"] for r in ok), default=None),
            "missed_local_max": max((r["local"]["missed"] + r["local"]["wrong"]
                                     for r in ok if r.get("local")), default=None),
            "n_clean": len(clean), "n_runs": len(runs),
            "fastest_clean": best["name"] if best else None,
            "fastest_clean_ratio": best["time_ratio"] if best else None,
            "fastest_clean_error": best["final"]["state"] if best else None}


def run_plain_benchmark(periods: float | None = None, repeats: int = 3,
                        cases: Sequence[str] | None = None,
                        configs: Sequence[PlainConfig] | None = None,
                        out_dir: str | None = None, segmentwise: bool | None = None,
                        command: str = "run_plain_benchmark()", verbose: bool = True) -> dict:
    """Time and judge the plain loop against the exact solver on the thesis cases.

    Parameters
    ----------
    periods : float or None
        Horizon [forcing periods]; default each case's full-run horizon
        (``Scenario.periods_full``, 1400).
    repeats : int
        Runs per solver, ``>= 1``, the same for every solver; the best wall
        time is kept.
    cases : sequence of str or None
        Scenario names (default the four thesis cases).
    configs : sequence of PlainConfig or None
        Default :func:`~rollslip_analytic.bench.plain.plain_configs` (DOP853
        and RK45 at rtol 1e-6, 1e-8, 1e-10).
    out_dir : str or None
        Where ``plain_ivp.json`` and ``plain_ivp.md`` go (created if missing;
        its parent must exist, checked before any work); ``None`` writes nothing.
    segmentwise : bool or None
        Judge segment by segment too; default only the sensitive cases; ``True``
        every case (about doubles the work, untimed).
    command : str
        The command recorded in the outputs.
    verbose : bool
        Print progress.

    Returns
    -------
    dict
        ``meta`` (provenance, machine, load averages, repeats, total wall
        time), ``cases`` (one dict per case: ``exact``, ``runs``, ``match_tol``)
        and ``files``.

    Raises
    ------
    ValueError
        Before any work: ``repeats < 1``, ``periods <= 0``, an unknown case or
        an unusable ``out_dir``.
    """
    if isinstance(repeats, bool) or not isinstance(repeats, int) or repeats < 1:
        raise ValueError(f"repeats must be an integer >= 1, got {repeats!r}")
    if periods is not None and not (math.isfinite(periods) and periods > 0):
        raise ValueError(f"periods must be finite and > 0, got {periods!r}")
    chosen = thesis_cases() if cases is None else [scenario(n) for n in cases]
    cfgs = plain_configs() if configs is None else list(configs)
    if out_dir is not None:
        check_out_dir(out_dir)
    log: Callable[..., object] = print if verbose else (lambda *a, **k: None)
    prov = provenance(command, exclude=[out_dir] if out_dir else ())
    meta = {**machine_info(), **prov, "repeats": repeats,
            "timing": f"best of {repeats} runs per solver, the same for every solver",
            "atol": "rtol times default_atol's per-component scales (as solve_ode)"}
    wall0 = time.perf_counter()
    results = [_run_case(sc, periods if periods is not None else sc.periods_full, cfgs, repeats,
                         sc.sensitive if segmentwise is None else segmentwise, log)
               for sc in chosen]
    meta["load_end"] = loadavg()
    meta["total_wall_s"] = time.perf_counter() - wall0
    files: dict[str, str] = {}
    doc = {"meta": meta, "cases": results, "files": files}
    if out_dir is not None:
        make_out_dir(out_dir)
        files["json"] = os.path.join(out_dir, JSON_NAME)
        files["markdown"] = os.path.join(out_dir, MD_NAME)
        with open(files["markdown"], "w") as fh:
            fh.write(format_plain_markdown(doc))
        with open(files["json"], "w") as fh:
            json.dump(doc, fh, indent=1, default=json_default)
        log(f"\nJSON: {files['json']}\nmarkdown: {files['markdown']}")
    return doc


def _e(v: float | None) -> str:
    return "-" if v is None else f"{v:.1e}"


def _load(v: list[float] | None) -> str:
    return "n/a" if not v else " ".join(f"{x:.2f}" for x in v)


def format_plain_markdown(doc: dict) -> str:
    """The markdown report of :func:`run_plain_benchmark`.

    Parameters
    ----------
    doc : dict
        Its result.

    Returns
    -------
    str
        A provenance line, then one table of every solver on every case and,
        when there are any, the segment-by-segment counts.
    """
    m = doc["meta"]
    lines = [f"Produced by `{m['command']}` at commit `{commit_text(m)}` on {m['date']} "
             f"({m['cpu_count']} cores; load average {_load(m['load_start'])} at the start, "
             f"{_load(m['load_end'])} at the end; {m['total_wall_s']:.0f} s in all).", "",
             f"The exact solver `solve` against a plain `scipy.integrate.solve_ivp` event loop "
             f"(terminal events on `P_r -/+ mu_s m g` and `vc`, restart at each event, no "
             f"grazing scan, no tie band: `rollslip_analytic.check.plain_ivp`). Timing: "
             f"{m['timing']}. Errors are absolute, of the final state against the exact "
             f"solution (x, x' in m and m/s, theta, theta' in rad and rad/s). A switch is "
             f"matched if a switch of the same kind lies within the case's tolerance; "
             f"'agree' counts the leading switches matched in order.", ""]
    lines += ["Summary per case: the plain runs' wall time over the exact solver's (range), the "
              "most switches a plain run missed (full run; segment by segment in parentheses "
              "where judged so), and the fastest plain run with no missed, spurious or wrong "
              "switch (segment by segment where judged so, else over the full run), with its "
              "final-state error `max(|dx|, |dx'|/w)` [m] (not shown for the two sensitive "
              "cases, whose final state no two runs reproduce; their segment-by-segment "
              "table is below):", "",
              "| case | exact segments | exact wall [s] | t/t_exact | most missed | "
              "clean runs | fastest clean run | its t/t_exact | its error [m] |",
              "|---|---|---|---|---|---|---|---|---|"]
    for c in doc["cases"]:
        sm, ex = c["summary"], c["exact"]
        loc = "" if sm["missed_local_max"] is None else f" ({sm['missed_local_max']})"
        rng = ("-" if sm["ratio_min"] is None
               else f"{sm['ratio_min']:.0f} - {sm['ratio_max']:.0f}")
        lines.append(f"| {c['name']} | {ex['n_segments']} | {ex['wall_best']:.3g} | {rng} | "
                     f"{sm['missed_max']}{loc} | {sm['n_clean']}/{sm['n_runs']} | "
                     f"{sm['fastest_clean'] or 'none'} | "
                     + ("-" if sm["fastest_clean_ratio"] is None
                        else f"{sm['fastest_clean_ratio']:.0f}") + " | "
                     + ("(sensitive)" if c["sensitive"] and sm["fastest_clean"]
                        else _e(sm["fastest_clean_error"])) + " |")
    lines += ["", "Every solver on every case:", ""]
    lines += ["| case | solver | wall [s] | t/t_exact | segments | missed | spurious | agree "
              "| ev dt max [s] | err x | err x' | err theta | err theta' |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in doc["cases"]:
        ex = c["exact"]
        lines.append(f"| {c['name']} | exact `solve` | {ex['wall_best']:.3g} | 1 | "
                     f"{ex['n_segments']} | - | - | - | - | - | - | - | - |")
        for r in c["runs"]:
            if "failed" in r:
                lines.append(f"| {c['name']} | {r['name']} | failed: {r['failed']} "
                             + "| " * 10 + "|")
                continue
            s, f = r["switches"], r["final"]
            lines.append(f"| {c['name']} | {r['name']} | {r['wall_best']:.3g} | "
                         f"{r['time_ratio']:.0f} | {r['n_segments']} | {s['missed']} | "
                         f"{s['spurious']} | {s['n_agree']}/{s['n_ref']} | {_e(s['dt_max'])} | "
                         f"{_e(f['x'])} | {_e(f['x_dot'])} | {_e(f['theta'])} | "
                         f"{_e(f['theta_dot'])} |")
    lines += ["", "Match tolerance per case (the smaller of T/4 and half the shortest time "
              "between two reference switches of the same kind): "
              + ", ".join(f"{c['name']} {c['match_tol']:.3g} s" for c in doc["cases"]) + "."]
    local = [(c, r) for c in doc["cases"] for r in c["runs"] if r.get("local")]
    if local:
        lines += ["", "Segment by segment (the plain loop started from every exact segment's "
                  "start state; separates event detection from trajectory divergence, which "
                  "decides the full-run counts of the sensitive cases):", "",
                  "| case | solver | segments | missed | spurious | wrong regime | "
                  "exit dt max [s] |", "|---|---|---|---|---|---|---|"]
        for c, r in local:
            g = r["local"]
            lines.append(f"| {c['name']} | {r['name']} | {g['n_segments']} | {g['missed']} | "
                         f"{g['spurious']} | {g['wrong']} | {_e(g['dt_max'])} |")
    failed = [f"{c['name']} {r['name']}" for c in doc["cases"] for r in c["runs"]
              if "failed" in r]
    lines += ["", "Failed configurations: " + (", ".join(failed) if failed else "none") + "."]
    return "\n".join(lines) + "\n"
