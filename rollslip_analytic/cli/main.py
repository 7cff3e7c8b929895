"""The ``rollslip`` command line.

``rollslip simulate`` runs the exact solver (thesis parameters by default) and
prints a summary; ``--json``/``--csv`` write the segment list.  Other
subcommands (``verify``, ``bench``, ``sweep``, ``figures``) are registered
when their modules are available.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time

from ..model.params import DiskParams
from ..exact.solver import solve

_THESIS = dict(m=1.0, R=0.5, k=1.0, c=0.003, L=1.0, F=0.003, omega=0.815, mu_s=0.01,
               mu_k=0.003, g=9.81)


def _add_param_options(ap: argparse.ArgumentParser) -> None:
    g = ap.add_argument_group("disk parameters (SI units; defaults: the thesis's set)")
    helps = {"m": "mass [kg]", "R": "radius [m]", "k": "spring stiffness [N/m]",
             "c": "viscous damping [N s/m]", "L": "unstretched spring length [m]",
             "F": "forcing amplitude [N]", "omega": "forcing frequency [rad/s]",
             "mu_s": "static friction coefficient", "mu_k": "kinetic friction coefficient",
             "g": "gravity [m/s^2]"}
    for name, default in _THESIS.items():
        flag = "--" + name.replace("_", "-")
        g.add_argument(flag, dest=name, type=float, default=default,
                       help=f"{helps[name]} (default {default:g})")
    g.add_argument("--I", dest="I", type=float, default=None,
                   help="moment of inertia [kg m^2] (default: uniform disk m R^2/2)")


def params_from_args(args) -> DiskParams:
    return DiskParams(**{k: getattr(args, k) for k in list(_THESIS) + ["I"]})


def _add_simulate(sub) -> None:
    ap = sub.add_parser("simulate", help="run the exact solver and summarise the segments",
                        description="Run the exact piecewise solver and print a summary.")
    _add_param_options(ap)
    span = ap.add_argument_group("time span")
    h = span.add_mutually_exclusive_group()
    h.add_argument("--periods", type=float, default=None,
                   help="horizon in forcing periods (default 1400)")
    h.add_argument("--t-end", type=float, default=None, help="horizon in seconds")
    span.add_argument("--t0", type=float, default=0.0, help="start time [s] (default 0)")
    span.add_argument("--y0", type=float, nargs=4, default=None,
                      metavar=("X", "XDOT", "THETA", "THETADOT"),
                      help="initial state (default: rest at x = L, rolling)")
    out = ap.add_argument_group("output")
    out.add_argument("--json", metavar="PATH", help="write the segment list as JSON ('-' for stdout)")
    out.add_argument("--csv", metavar="PATH", help="write the segment list as CSV ('-' for stdout)")
    out.add_argument("--show", type=int, default=6, help="segments listed in the summary (default 6)")
    ap.set_defaults(func=cmd_simulate)


def _write(path: str, writer) -> None:
    if path == "-":
        writer(sys.stdout)
    else:
        with open(path, "w", newline="") as fh:
            writer(fh)


def _csv_writer(sol):
    def w(fh):
        cw = csv.writer(fh)
        cw.writerow(["index", "regime", "t_start", "t_end", "end_reason",
                     "x_start", "x_dot_start", "theta_start", "theta_dot_start",
                     "x_end", "x_dot_end", "theta_end", "theta_dot_end"])
        for i, s in enumerate(sol.segments):
            cw.writerow([i, s.regime.value, repr(s.t_start), repr(s.t_end), s.end_reason.value,
                         *map(repr, s.y_start), *map(repr, s.y_end)])
    return w


def cmd_simulate(args) -> int:
    try:
        params = params_from_args(args)
        if args.t_end is not None:
            t_end = args.t_end
        else:
            periods = 1400.0 if args.periods is None else args.periods
            if params.omega == 0.0:
                raise ValueError("omega = 0 has no forcing period: give --t-end in seconds")
            t_end = args.t0 + periods * params.period
        wall = time.perf_counter()
        sol = solve(params, t_end, y0=args.y0, t0=args.t0)
        wall = time.perf_counter() - wall
    except ValueError as exc:
        print(f"rollslip simulate: error: {exc}", file=sys.stderr)
        return 2
    quiet = args.json == "-" or args.csv == "-"
    if args.json:
        _write(args.json, lambda fh: fh.write(sol.to_json(indent=1) + "\n"))
    if args.csv:
        _write(args.csv, _csv_writer(sol))
    if not quiet:
        print(summary(sol, wall, args.show))
    return 0


def summary(sol, wall: float, show: int = 6) -> str:
    p = sol.params
    counts = sol.regime_counts()
    lines = [
        f"roll-slip disk: m={p.m:g} R={p.R:g} I={p.I:g} k={p.k:g} c={p.c:g} L={p.L:g} "
        f"F={p.F:g} omega={p.omega:g} mu_s={p.mu_s:g} mu_k={p.mu_k:g} g={p.g:g}",
        f"time span [{sol.t0:g}, {sol.t_end:.6g}] s"
        + (f" = {(sol.t_end - sol.t0) / p.period:.6g} forcing periods" if p.omega > 0 else ""),
        f"{sol.n_segments} segments: " + ", ".join(f"{k} {v}" for k, v in counts.items()),
        f"wall time {wall * 1e3:.2f} ms ({wall / sol.n_segments * 1e6:.1f} us per segment)",
        "",
        f"{'#':>5} {'regime':>6} {'t_start [s]':>16} {'t_end [s]':>16} {'ends by':>10}",
    ]
    segs = sol.segments
    idx = list(range(min(show, len(segs))))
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


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="rollslip", description="Exact solution of the forced "
                                 "roll-slip disk oscillator (rollslip_analytic).")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    _add_simulate(sub)
    _optional_commands(sub)
    return ap


def _optional_commands(sub) -> None:
    """Register subcommands that live in other modules."""
    try:
        from .sweep import add_figures_parser, add_sweep_parser
    except ImportError:
        pass
    else:
        add_sweep_parser(sub)
        add_figures_parser(sub)
    try:
        from ..check.verify import add_verify_parser
    except ImportError:
        pass
    else:
        add_verify_parser(sub)
    try:
        from .bench import add_bench_parser
    except ImportError:
        pass
    else:
        add_bench_parser(sub)


def main(argv=None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    if not getattr(args, "func", None):
        ap.print_help()
        return 2
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
