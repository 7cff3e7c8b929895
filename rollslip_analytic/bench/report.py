"""The benchmark's report: plain-text tables, markdown, provenance and failures.

:func:`format_tables` (printed by ``rollslip bench``) and :func:`format_markdown`
(written as ``bench_vs_ode.md``) render the result of
:func:`~rollslip_analytic.bench.run.run_benchmark`: the headline summary
(the exact solver against DOP853 at rtol 1e-10 on the thesis cases), the
confirmation of the reference, missed switches per configuration, the scaling
study, every solver on every scenario, and the configurations that failed.
Both begin with the provenance line (:func:`provenance_line`): the command that
produced the result and the commit it ran at.
"""

from __future__ import annotations

__all__ = ["format_tables", "format_markdown", "provenance_line", "failed_runs"]


def provenance_line(out: dict) -> str:
    """One line saying which command, at which commit, produced a result.

    Parameters
    ----------
    out : dict
        A result of :func:`~rollslip_analytic.bench.run.run_benchmark`.

    Returns
    -------
    str
        ``Produced by `<command>` at commit `<sha>` on <date>``, followed by the
        files of the checkout modified against that commit, if any.
    """
    m = out["meta"]
    mod = m.get("modified")
    state = ("uncommitted changes: " + ", ".join(mod) if mod else
             "clean checkout" if mod is not None else "checkout state unknown")
    return (f"Produced by `{m.get('command', 'unknown')}` at commit "
            f"`{m.get('commit', 'unknown')}` on {m.get('date', 'unknown date')} ({state}).")


def failed_runs(out: dict) -> list[tuple[str, str, str]]:
    """Every configuration that failed, with the reason.

    Parameters
    ----------
    out : dict
        A result of :func:`~rollslip_analytic.bench.run.run_benchmark`.

    Returns
    -------
    list of (str, str, str)
        ``(scenario, configuration, reason)``, in report order; a failed
        headline configuration appears here like any other.
    """
    return [(sc["name"], r["name"], r["failed"]) for sc in out["scenarios"]
            for r in sc["runs"] if "failed" in r]


def _failed_text(out: dict) -> str:
    rows = failed_runs(out)
    if not rows:
        return "failed configurations: none"
    return "\n".join(["failed configurations (recorded, left out of the other tables):"]
                     + [f"  {s}: {c}: {why}" for s, c, why in rows])


def _f(v: object, fmt: str = "{:.1e}", none: str = "-") -> str:
    return none if v is None else fmt.format(v)


def _text_format(head: list, rows: list, n_left: int) -> str:
    """A ``str.format`` pattern for aligned text columns: each as wide as its widest
    cell (header included), the first ``n_left`` left-aligned, the others right-aligned."""
    widths = [max([len(h)] + [len(r[i]) for r in rows]) for i, h in enumerate(head)]
    return "  ".join(("{:<%d}" if i < n_left else "{:>%d}") % w for i, w in enumerate(widths))


def _text_table(title: str, head: list, rows: list, n_left: int) -> str:
    """``title``, the header line and one line per row, aligned by :func:`_text_format`."""
    fmt = _text_format(head, rows, n_left)
    return "\n".join([title, fmt.format(*head)] + [fmt.format(*r) for r in rows])


def _rows(out: dict) -> list:
    """One list of cells per (scenario, solver) for the tables (columns :data:`_HEAD`)."""
    table = []
    for sc in out["scenarios"]:
        a = sc["analytic"]
        conf = sc["confirmation"]
        sens = sc["sensitive"]
        ev = conf["brentq_segmentwise"] if sens else conf["brentq_switches"]
        rms = (_f(abs(conf["rms_brentq"] - conf["rms_ref"]) / conf["rms_ref"]) if sens else "")
        table.append([sc["name"], "analytic", _f(a["wall_best"], "{:.4f}"),
                      _f(a["us_per_segment"], "{:.1f}"), "1", str(a["n_segments"]), "",
                      _f(a["error_estimate"]) + ("*" if a["error_floored"] else ""),
                      _f(ev["dt_max"]), _f(ev["dt_median"]),
                      _f(conf["highprec"]["event_dt_max"] if conf.get("highprec")
                         and conf["highprec"].get("used")
                         else conf["brentq_segmentwise"]["dt_max"]),
                      _f(a.get("missed_vs_check"), "{}"), _f(a.get("spurious_vs_check"), "{}"),
                      f"{_f(a.get('missed_vs_check_run'), '{}')}/"
                      f"{_f(a.get('spurious_vs_check_run'), '{}')}", rms])
        for r in sc["runs"]:
            if "failed" in r:
                table.append([sc["name"], r["name"], "failed"] + [""] * (len(_HEAD) - 3))
                continue
            d = r["segmentwise"] if sens else r["switches"]
            table.append([sc["name"], r["name"], _f(r["wall_best"], "{:.3f}"),
                          _f(r["us_per_segment"], "{:.0f}"), _f(r["time_ratio"], "{:.0f}"),
                          str(r["n_segments"]), str(r["n_hidden_crossings"]) if
                          r["detect_grazing"] else "-", _f(r["error"]), _f(d["dt_max"]),
                          _f(d["dt_median"]),
                          _f(r["segmentwise"]["dt_max"]) if "segmentwise" in r else "",
                          str(r["missed"]), str(r["spurious"]),
                          f"{r['missed_run']}/{r['spurious_run']}",
                          _f(r.get("rms_rel_diff")) if sens else ""])
    return table


#: Columns of the per-solver table.
_HEAD = ["scenario", "solver", "wall [s]", "us/seg", "t/t_ana", "segs", "hidden", "error",
         "ev dt max", "ev dt med", "loc dt max", "missed", "spur", "run m/s", "RMS rel"]

_NOTES = (
    "wall: best of the repeats; us/seg: wall / segments of that run; t/t_ana: wall / analytic "
    "wall; hidden: crossings found by the grazing scan inside steps (that a step-end check "
    "misses).\n"
    "error: final-state error max(|dx|, |dx_dot|/w) [m] against the analytic reference; for the "
    "sensitive cases the largest per-segment error (each segment started from the analytic "
    "state); analytic row: its estimated error (see the JSON: newton vs brentq, highprec), "
    "* = floored at 1 ulp.\n"
    "ev dt: event-time error [s] over matched switches (full run; sensitive cases: per segment); "
    "analytic row: newton vs brentq.  loc dt max: largest event-time error per segment (each "
    "segment started from the analytic state); analytic row: against highprec.\n"
    "missed/spur: switches missed / spurious, per segment where judged so (every scenario in "
    "--full, the sensitive ones always), else over the full run; run m/s: the same over the full "
    "run (time-constrained alignment, tolerance T/4), which also counts switches shifted by "
    "divergence; analytic row: against the tightest DOP853 run.  RMS rel: relative difference "
    "of RMS(x - L) over the statistics window.")


def format_tables(out: dict) -> str:
    """Plain-text report of a benchmark result.

    Parameters
    ----------
    out : dict
        A result of :func:`~rollslip_analytic.bench.run.run_benchmark`.

    Returns
    -------
    str
        The provenance line, the reference, per scenario and solver the table
        of :data:`_HEAD` columns, the headline summary, the confirmation of the
        reference, missed switches, failed configurations and the scaling study.
    """
    lines = [provenance_line(out), f"reference: {out['meta']['reference']}",
             f"load average start {out['meta']['load_start']}, end {out['meta']['load_end']}; "
             f"{out['meta']['cpu_count']} cores; total {out['meta'].get('total_wall_s', 0):.0f} s",
             _NOTES, ""]
    rows = _rows(out)
    fmt = _text_format(_HEAD, rows, 2)
    lines.append(fmt.format(*_HEAD))
    prev = None
    for r in rows:
        if prev is not None and r[0] != prev:
            lines.append("")
        lines.append(fmt.format(*r))
        prev = r[0]
    lines += ["", _summary_text(out), "", _confirmation_text(out), "", _missed_text(out),
              "", _failed_text(out)]
    if out.get("scaling"):
        lines += ["", _scaling_text(out["scaling"])]
    return "\n".join(lines)


def _confirmation_lines(out: dict) -> tuple[list, list]:
    head = ["scenario", "hp segs", "hp ill-cond", "hp loc dt max", "hp loc err max",
            "chain followed", "chain final err", "chain stop t", "chain dt max",
            "newton-brentq", "tight DOP853 diff", "analytic error"]
    rows = []
    for sc in out["scenarios"]:
        c = sc["confirmation"]
        hp = c.get("highprec") or {}
        ch = c.get("highprec_chain") or {}
        a = sc["analytic"]
        used = hp.get("used")
        rows.append([
            sc["name"], str(hp.get("n_checked", "-")) if used else "-",
            str(hp.get("n_ill_conditioned", "-")) if used else "-",
            _f(hp.get("event_dt_max")) if used else "-",
            _f(hp.get("end_state_max")) if used else "-",
            f"{ch['n_followed']}/{ch['n_switches']}" if ch else "-",
            _f(ch["final"]["state"]) if ch.get("complete") else "-",
            _f((ch.get("stopped_at") or {}).get("t"), "{:.1f}"),
            _f(ch.get("event_dt_max")) if ch else "-",
            _f(c["brentq_final"]["state"]),
            _f(a.get("error_bound")), _f(a["error_estimate"]) + ("*" if a["error_floored"]
                                                                  else "")])
    return head, rows


def _confirmation_text(out: dict) -> str:
    head, rows = _confirmation_lines(out)
    return _text_table("reference confirmation (hp: highprec.confirm_segment on every segment, "
                       "local; chain: the whole run followed in mpmath; errors [m], times [s]):",
                       head, rows, 1)


def _summary_lines(out: dict) -> tuple[list, list]:
    rows = []
    for sc in out["scenarios"]:
        s = sc["summary"]
        if not sc["thesis"] or s is None:
            continue
        if "failed" in s:
            rows.append([sc["name"], "FAILED"] + ["-"] * 8)
            continue
        rows.append([sc["name"], f"{s['speedup']:.0f}", f"{s['cpu_speedup']:.0f}",
                     f"{s['analytic_us_per_segment']:.1f}", f"{s['ode_us_per_segment']:.0f}",
                     f"{s['rolling_time_fraction']:.2f}", f"{s['accuracy_ratio']:.1e}",
                     _f(s["accuracy_ratio_lower_bound"]), str(s["analytic_missed"]),
                     f"{s['ode_missed']}/{s['ode_spurious']}"])
    head = ["thesis scenario", "speedup", "cpu speedup", "ana us/seg", "ode us/seg",
            "roll frac", "acc ratio", "acc ratio >=", "ana missed", "ode miss/spur"]
    return head, rows


def _summary_text(out: dict) -> str:
    head, rows = _summary_lines(out)
    if not rows:
        return ""
    return _text_table("analytic vs DOP853 rtol=1e-10 (with grazing detection):", head, rows, 0)


def _missed_matrix(out: dict) -> tuple[list, list]:
    names = []
    for sc in out["scenarios"]:
        for r in sc["runs"]:
            if r["name"] not in names:
                names.append(r["name"])
    head = ["configuration"] + [sc["name"] for sc in out["scenarios"]]
    rows = []
    for n in names:
        row = [n]
        for sc in out["scenarios"]:
            r = next((r for r in sc["runs"] if r["name"] == n), None)
            if r is None:
                row.append("-")
            elif "failed" in r:
                row.append("failed")
            elif r["missed_local"] is not None:
                row.append(f"{r['missed']}/{r['spurious']} ({r['missed_run']}/{r['spurious_run']})")
            else:
                row.append(f"{r['missed_run']}/{r['spurious_run']} run")
        rows.append(row)
    return head, rows


def _missed_text(out: dict) -> str:
    head, rows = _missed_matrix(out)
    return _text_table("missed/spurious switches per ODE configuration: per segment (full run in "
                       "parentheses; 'run': full run only):", head, rows, 1)


def _scaling_text(s: dict) -> str:
    lines = [f"scaling on {s['scenario']} (analytic vs {s['ode_config']}):",
             f"{'periods':>8} {'segments':>8} {'analytic [s]':>12} {'ODE [s]':>9} {'ratio':>7}"]
    for r in s["rows"]:
        lines.append(f"{r['periods']:8g} {r['n_segments']:8d} {r['analytic_wall']:12.5f} "
                     f"{r['ode_wall']:9.3f} {r['ratio']:7.0f}")
    lines.append(f"fitted log-log slope: analytic {_f(s['slope_analytic'], '{:.2f}')}, ODE "
                 f"{_f(s['slope_ode'], '{:.2f}')} (>= 100 periods: "
                 f"{_f(s['slope_analytic_ge100'], '{:.2f}')}, "
                 f"{_f(s['slope_ode_ge100'], '{:.2f}')})")
    return "\n".join(lines)


def _md_table(head: list, rows: list) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(c.replace("|", "/") for c in r) + " |" for r in rows]
    return "\n".join(out)


def format_markdown(out: dict) -> str:
    """The report of :func:`format_tables` as markdown (``bench_vs_ode.md``).

    Parameters
    ----------
    out : dict
        A result of :func:`~rollslip_analytic.bench.run.run_benchmark`.

    Returns
    -------
    str
        Begins with the provenance line; when the result was written to disk,
        the next line names the files the same command wrote (the JSON and,
        when written, the PNG).
    """
    files = out.get("files") or {}
    parts = [provenance_line(out), ""]
    if files.get("json"):
        made = ["`bench_vs_ode.json`"] + (["`work_precision.png` (the plot)"]
                                          if files.get("png") else [])
        parts += ["The same command wrote " + " and ".join(made) + ".", ""]
    head, rows = _summary_lines(out)
    if rows:
        parts += ["Analytic solver vs DOP853 at rtol 1e-10 (with grazing detection):", "",
                  _md_table(head, rows), ""]
    head, rows = _confirmation_lines(out)
    parts += ["Reference confirmation: `hp` = `highprec.confirm_segment` on every segment (mpmath, "
              "from the segment's own float64 start; local errors), `chain` = the whole run "
              "followed in mpmath event by event (global; stops at a switch that rounding "
              "decides); errors in m, times in s:", "", _md_table(head, rows), ""]
    head, rows = _missed_matrix(out)
    parts += ["Missed/spurious switches per ODE configuration: judged segment by segment (each "
              "segment started from the analytic state), full-run alignment in parentheses "
              "('run': full run only):", "", _md_table(head, rows), ""]
    if out.get("scaling"):
        s = out["scaling"]
        rows = [[f"{r['periods']:g}", str(r["n_segments"]), f"{r['analytic_wall']:.5f}",
                 f"{r['ode_wall']:.3f}", f"{r['ratio']:.0f}"] for r in s["rows"]]
        parts += [f"Scaling on `{s['scenario']}` (analytic vs {s['ode_config']}); fitted log-log "
                  f"slope: analytic {_f(s['slope_analytic'], '{:.2f}')}, ODE "
                  f"{_f(s['slope_ode'], '{:.2f}')}:", "",
                  _md_table(["periods", "segments", "analytic [s]", "ODE [s]", "ratio"], rows), ""]
    fails = failed_runs(out)
    if fails:
        parts += ["Failed configurations (recorded, left out of the other tables):", "",
                  _md_table(["scenario", "configuration", "reason"], [list(f) for f in fails]),
                  ""]
    else:
        parts += ["Failed configurations: none.", ""]
    parts += ["Every solver on every scenario:", "", _md_table(_HEAD, _rows(out)), "",
              _NOTES.replace("\n", "\n\n"), ""]
    return "\n".join(parts)
