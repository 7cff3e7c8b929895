"""``rollslip verify``: the property suite from the command line.

Registers the subcommand (:func:`add_verify_parser`) and runs it
(:func:`cmd_verify`): :func:`rollslip_analytic.check.verify.verify` on the exact
solver, ``rollslip_analytic.exact.solver.solve``, injected here (the suite itself
never imports it).  Usage::

    rollslip verify --examples 10000 --seed 1 --budget 3600 [--property NAME ...] [--jobs 2]
                    [--json PATH]

Exits 0 when every property held, 1 on a failure, 2 on bad arguments, a missing
output directory or a missing test dependency (one line on stderr, never a
traceback).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

from ..check.properties import PROPERTIES, HypothesisMissing
from ..check.verify import verify
from ..exact.solver import solve

__all__ = ["add_verify_parser", "cmd_verify", "main"]


def _count(minimum: int):
    """An argparse type: an integer of at least ``minimum``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {value}")
        return value
    parse.__name__ = f"integer >= {minimum}"
    return parse


def _positive_seconds(text: str) -> float:
    """An argparse type: a positive, finite number of seconds."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not (0.0 < value < float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return value


def add_verify_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``rollslip verify`` on an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``ArgumentParser.add_subparsers``.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser (its ``func`` default is :func:`cmd_verify`).
    """
    ap = subparsers.add_parser(
        "verify", help="run the property-based verification (hypothesis)",
        description="Run the property suite of rollslip_analytic.check.properties through "
                    "hypothesis on the exact solver: agreement with the independent ODE "
                    "solver, mpmath confirmation, physics and symmetries.  Exits 1 on a "
                    "failure, 2 on bad arguments.")
    ap.add_argument("--examples", type=_count(1), default=100,
                    help="examples per property (default 100)")
    ap.add_argument("--seed", type=_count(0), default=0, help="hypothesis seed (default 0)")
    ap.add_argument("--budget", type=_positive_seconds, default=None, metavar="SECONDS",
                    help="total wall-clock budget (default: none)")
    ap.add_argument("--property", dest="properties", action="append", default=None,
                    metavar="NAME", choices=list(PROPERTIES),
                    help="run only this property (repeatable); one of: " + ", ".join(PROPERTIES))
    ap.add_argument("--jobs", type=_count(1), default=1,
                    help="properties run in parallel (default 1)")
    ap.add_argument("--no-progress", dest="progress", action="store_false",
                    help="no progress display")
    ap.add_argument("--json", metavar="PATH", default=None, help="also write the report as JSON")
    ap.set_defaults(func=cmd_verify)
    return ap


def _output_problem(path: str | None) -> str | None:
    """Why ``path`` cannot be written (checked before any work), or ``None``."""
    if path is None:
        return None
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        return f"--json {path}: directory {folder} does not exist"
    if os.path.isdir(path):
        return f"--json {path}: is a directory"
    return None


def cmd_verify(args) -> int:
    """Run ``rollslip verify`` for parsed arguments.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_verify_parser`.

    Returns
    -------
    int
        The exit code: 0 all properties held, 1 a failure, 2 bad arguments, an
        unwritable ``--json`` path or hypothesis missing.
    """
    problem = _output_problem(args.json)
    if problem:
        print(f"rollslip verify: error: {problem}", file=sys.stderr)
        return 2
    try:
        report = verify(examples=args.examples, seed=args.seed, time_budget=args.budget,
                        properties=args.properties, progress=args.progress, jobs=args.jobs,
                        method=solve)
    except (ValueError, HypothesisMissing) as exc:
        print(f"rollslip verify: error: {exc}", file=sys.stderr)
        return 2
    print(report.format())
    if args.json:
        try:
            with open(args.json, "w") as fh:
                json.dump(report.to_dict(), fh, indent=1, default=str)
        except OSError as exc:
            print(f"rollslip verify: error: cannot write --json {args.json}: {exc.strerror}",
                  file=sys.stderr)
            return 2
    return report.exit_code


def main(argv=None) -> int:
    """``python -m rollslip_analytic.cli.verify [options]``: the same as ``rollslip verify``.

    Parameters
    ----------
    argv : list of str, optional
        The options (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code (argparse errors exit 2 through ``SystemExit``).
    """
    ap = argparse.ArgumentParser(prog="rollslip")
    sub = ap.add_subparsers(dest="command")
    add_verify_parser(sub)
    args = ap.parse_args(["verify"] + list(sys.argv[1:] if argv is None else argv))
    return args.func(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
