"""``rollslip bench``: the command line of the benchmark (:mod:`rollslip_analytic.bench`).

:func:`add_bench_parser` adds the subcommand to the main ``rollslip`` parser;
:func:`main` is the stand-alone entry point of ``benchmarks/bench_vs_ode.py``.
Both parse the same options and run :func:`cmd_bench`.

Exit codes: 0 success, 2 bad arguments (counts below 1 are rejected by
argparse with the subcommand's usage; an unusable output folder or a file that
cannot be written gives one line on stderr), 130 interrupted.

Output folder: ``--out DIR`` is created if it is missing, but its parent must
exist, and a path that exists and is not a folder is refused, both checked
before any work (the rule of the whole command line: no folder is created
silently except the single output folder the user named).

Examples
--------
::

    rollslip bench                                     # small run -> benchmarks/out/
    rollslip bench --full --out benchmarks/results     # the committed results
"""

from __future__ import annotations

import argparse
import shlex
import sys

from ..bench.provenance import check_out_dir
from ..bench.run import run_benchmark
from .common import positive_int

__all__ = ["add_bench_parser", "cmd_bench", "main"]

#: The command the stand-alone script records in its outputs.
SCRIPT_COMMAND = "python benchmarks/bench_vs_ode.py"


def add_bench_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``bench`` subcommand on an ``argparse`` subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers()`` returned.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.  It sets ``func`` so that ``args.func(args)``
        runs the benchmark and returns an exit code.
    """
    ap = subparsers.add_parser(
        "bench", help="benchmark the exact solver against scipy's ODE integrators",
        description="Benchmark the exact solver against solve_ivp (RK45, DOP853, LSODA, "
                    "Radau, a naive event loop): work-precision, events, scaling.")
    _add_options(ap)
    ap.set_defaults(func=cmd_bench, bench_prog=ap.prog, bench_command=ap.prog)
    return ap


def _add_options(ap: argparse.ArgumentParser) -> None:
    """The options shared by ``rollslip bench`` and ``benchmarks/bench_vs_ode.py``."""
    ap.add_argument("--full", action="store_true",
                    help="the full matrix: 1400 periods, every competitor (1-2 hours)")
    ap.add_argument("--repeats", type=positive_int, default=3, metavar="N",
                    help="runs per configuration, best wall time kept (default 3)")
    ap.add_argument("--out", metavar="DIR", default="benchmarks/out",
                    help="output folder for JSON, markdown and PNG, created if missing "
                         "(its parent must exist; default benchmarks/out)")
    ap.add_argument("--no-plot", action="store_true", help="do not write the PNG")
    ap.add_argument("--mini", action="store_true", help=argparse.SUPPRESS)


def _command(args: argparse.Namespace) -> str:
    """The command line that reproduces this run, every effective option spelled out."""
    parts = [getattr(args, "bench_command", "rollslip bench")]
    if args.full:
        parts.append("--full")
    parts += ["--repeats", str(args.repeats), "--out", shlex.quote(args.out)]
    if args.no_plot:
        parts.append("--no-plot")
    if getattr(args, "mini", False):
        parts.append("--mini")
    return " ".join(parts)


def cmd_bench(args: argparse.Namespace) -> int:
    """Run :func:`~rollslip_analytic.bench.run.run_benchmark` from parsed arguments.

    Parameters
    ----------
    args : argparse.Namespace
        ``full``, ``repeats``, ``out``, ``no_plot`` (and the hidden ``mini``).

    Returns
    -------
    int
        0 on success; 2, after one line on stderr, when the output folder is
        unusable (checked before any work) or a file cannot be written; 130
        when interrupted.
    """
    prog = getattr(args, "bench_prog", "rollslip bench")
    try:
        check_out_dir(args.out)
    except ValueError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    try:
        run_benchmark(full=args.full, repeats=args.repeats, out_dir=args.out,
                      plot=not args.no_plot, command=_command(args),
                      _mini=getattr(args, "mini", False))
    except KeyboardInterrupt:
        print(f"\n{prog}: interrupted", file=sys.stderr)
        return 130
    except OSError as exc:
        where = exc.filename if exc.filename is not None else args.out
        print(f"{prog}: error: cannot write {where!r}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry point (``benchmarks/bench_vs_ode.py``).

    Parameters
    ----------
    argv : list of str or None
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code of :func:`cmd_bench` (argparse exits with 2 itself on
        bad options).
    """
    ap = argparse.ArgumentParser(prog="bench_vs_ode.py",
                                 description="Benchmark the exact solver against solve_ivp.")
    _add_options(ap)
    ap.set_defaults(bench_prog=ap.prog, bench_command=SCRIPT_COMMAND)
    return cmd_bench(ap.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
