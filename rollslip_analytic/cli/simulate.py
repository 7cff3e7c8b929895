"""``rollslip simulate``: run the exact solver and summarise (or write) the segments.

Examples
--------
::

    rollslip simulate --omega 0.815 --mu-s 0.004 --periods 20
    rollslip simulate --t-end 50 --json -             # the segment list on stdout
    rollslip simulate --csv run.csv --show 0
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from typing import Callable, TextIO

from ..exact.solver import solve
from ..exact.warmup import compile_kernel
from ..solution import Solution
from ..studies.thesis import THESIS_PERIODS
from ..model.params import DiskParams
from .common import (CommandError, add_param_options, check_output_path, finite_float,
                     non_negative_int, params_from_args, positive_float)

__all__ = ["add_simulate_parser", "cmd_simulate", "summary"]

_CSV_HEADER = ["index", "regime", "t_start", "t_end", "end_reason",
               "x_start", "x_dot_start", "theta_start", "theta_dot_start",
               "x_end", "x_dot_end", "theta_end", "theta_dot_end"]


def add_simulate_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``simulate`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_simulate``).
    """
    ap = subparsers.add_parser("simulate", help="run the exact solver and summarise the segments",
                               description="Run the exact piecewise solver and print a summary.")
    add_param_options(ap)
    span = ap.add_argument_group("time span")
    h = span.add_mutually_exclusive_group()
    h.add_argument("--periods", type=positive_float, default=None,
                   help=f"horizon in forcing periods, > 0 (default {THESIS_PERIODS})")
    h.add_argument("--t-end", type=finite_float, default=None, help="horizon in seconds")
    span.add_argument("--t0", type=finite_float, default=0.0, help="start time [s] (default 0)")
    span.add_argument("--y0", type=finite_float, nargs=4, default=None,
                      metavar=("X", "XDOT", "THETA", "THETADOT"),
                      help="initial state (default: rest at x = L, rolling)")
    out = ap.add_argument_group("output")
    out.add_argument("--json", metavar="PATH", help="write the segment list as JSON ('-' for stdout)")
    out.add_argument("--csv", metavar="PATH", help="write the segment list as CSV ('-' for stdout)")
    out.add_argument("--show", type=non_negative_int, default=6,
                     help="segments listed in the summary, >= 0 (default 6)")
    ap.set_defaults(func=cmd_simulate)
    return ap


def _progress_line() -> Callable[[float | None], None]:
    """A progress callback for :func:`solve` that keeps one updated line on stderr once a
    run has taken more than a second (``None`` ends the line)."""
    start = time.perf_counter()
    shown = [False]

    def show(done: float | None) -> None:
        if done is None:
            if shown[0]:
                print(file=sys.stderr)
            return
        if shown[0] or time.perf_counter() - start > 1.0:
            shown[0] = True
            print(f"\rsolving: {100.0 * done:5.1f} % of the time span", end="",
                  file=sys.stderr, flush=True)
    return show


def _write(path: str, writer: Callable[[TextIO], object]) -> None:
    if path == "-":
        writer(sys.stdout)
    else:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            writer(fh)


def _csv_writer(sol: Solution) -> Callable[[TextIO], None]:
    def write(fh: TextIO) -> None:
        cw = csv.writer(fh)
        cw.writerow(_CSV_HEADER)
        for i, s in enumerate(sol.segments):
            cw.writerow([i, s.regime.value, repr(s.t_start), repr(s.t_end), s.end_reason.value,
                         *map(repr, s.y_start), *map(repr, s.y_end)])
    return write


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run ``rollslip simulate``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_simulate_parser`.

    Returns
    -------
    int
        0.  Faults are raised (``CommandError``, ``ValueError``, ``SolverError``)
        for the common handler, every one of them before any output is written;
        the output paths are checked before the solver runs.
    """
    if args.json == "-" and args.csv == "-":
        raise CommandError("--json - and --csv - cannot both write to stdout")
    check_output_path("--json", args.json, stdout_ok=True)
    check_output_path("--csv", args.csv, stdout_ok=True)
    params = params_from_args(args)
    if args.t_end is not None:
        t_end = args.t_end
    else:
        periods = THESIS_PERIODS if args.periods is None else args.periods
        if params.omega == 0.0:
            raise CommandError("omega = 0 has no forcing period: give --t-end in seconds")
        t_end = args.t0 + periods * params.period
    # loaded (or compiled) first: the wall time below is the solve's
    compile_kernel(harmonics=bool(params.harmonics or params.normal_harmonics))
    wall = time.perf_counter()
    progress = _progress_line() if sys.stderr.isatty() else None
    sol = solve(params, t_end, y0=args.y0, t0=args.t0, progress=progress)
    if progress is not None:
        progress(None)
    wall = time.perf_counter() - wall
    quiet = args.json == "-" or args.csv == "-"
    if args.json:
        _write(args.json, lambda fh: fh.write(sol.to_json(indent=1) + "\n"))
    if args.csv:
        _write(args.csv, _csv_writer(sol))
    if not quiet:
        print(summary(sol, wall, args.show))
    return 0


def summary(sol: Solution, wall: float, show: int = 6) -> str:
    """A text summary of a run.

    Parameters
    ----------
    sol : Solution
    wall : float
        Wall time of the solve [s].
    show : int
        Segments listed from the start (the last one is always listed).

    Returns
    -------
    str
        Parameters, time span, regime counts, wall time, the segment table and
        the final state.
    """
    p = sol.params
    counts = sol.regime_counts()
    lines = [
        f"roll-slip disk: m={p.m:g} R={p.R:g} I={p.I:g} k={p.k:g} c={p.c:g} L={p.L:g} "
        f"F={p.F:g} omega={p.omega:g} mu_s={p.mu_s:g} mu_k={p.mu_k:g} g={p.g:g}",
        *_loading_lines(p),
        f"time span [{sol.t0:g}, {sol.t_end:.6g}] s"
        + (f" = {(sol.t_end - sol.t0) / p.period:.6g} forcing periods" if p.omega > 0 else ""),
        f"{sol.n_segments} segments: " + ", ".join(f"{k} {v}" for k, v in counts.items()),
        f"wall time {wall * 1e3:.2f} ms ({wall / sol.n_segments * 1e6:.1f} us per segment)",
        "",
        f"{'#':>5} {'regime':>6} {'t_start [s]':>16} {'t_end [s]':>16} {'ends by':>10}",
    ]
    segs = sol.segments
    idx: list[int | None] = list(range(min(show, len(segs))))
    if len(segs) > show:
        idx += [None, len(segs) - 1]
    for i in idx:
        if i is None:
            lines.append(f"{'...':>5}")
            continue
        s = segs[i]
        lines.append(f"{i:5d} {s.regime.value:>6} {s.t_start:16.9f} {s.t_end:16.9f} "
                     f"{s.end_reason.value:>10}")
    x, xd, th, thd = sol.y_end
    lines += ["", f"final state: x={x:.12g} m, x_dot={xd:.12g} m/s, theta={th:.12g} rad, "
                  f"theta_dot={thd:.12g} rad/s"]
    return "\n".join(lines)


def _loading_lines(p: DiskParams) -> list[str]:
    """The loading beyond the single sinusoid, one line each (none for the default)."""
    out = []
    if p.F_mean != 0.0:
        out.append(f"shear preload F_mean={p.F_mean:g} N")
    for j, a, ph in p.harmonics:
        out.append(f"shear harmonic {a:g} sin({_arg(j, ph)}) N")
    if p.N_mean is not None or p.normal_harmonics:
        terms = "".join(f" + {b:g} sin({_arg(j, ps)})" for j, b, ps in p.normal_harmonics)
        out.append(f"normal load N(t) = {p.normal_load:g}{terms} N")
    return out


def _arg(j: int, phase: float) -> str:
    """``j omega t + phase`` as text."""
    lead = "omega t" if j == 1 else f"{j} omega t"
    if phase == 0.0:
        return lead
    return f"{lead} {'-' if phase < 0 else '+'} {abs(phase):g}"
