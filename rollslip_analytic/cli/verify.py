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
import sys
from typing import Sequence

from ..check.properties import PROPERTIES
from ..check.verify import verify
from ..exact.solver import solve
from ..studies.provenance import command_line, provenance
from .common import (CommandError, check_output_path, non_negative_int, positive_float,
                     positive_int, run_command)

__all__ = ["add_verify_parser", "cmd_verify", "main"]


def add_verify_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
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
    ap.add_argument("--examples", type=positive_int, default=100,
                    help="examples per property (default 100)")
    ap.add_argument("--seed", type=non_negative_int, default=0, help="hypothesis seed (default 0)")
    ap.add_argument("--budget", type=positive_float, default=None, metavar="SECONDS",
                    help="total wall-clock budget (default: none)")
    ap.add_argument("--property", dest="properties", action="append", default=None,
                    metavar="NAME", choices=list(PROPERTIES),
                    help="run only this property (repeatable); one of: " + ", ".join(PROPERTIES))
    ap.add_argument("--jobs", type=positive_int, default=1,
                    help="properties run in parallel (default 1)")
    ap.add_argument("--loading", action="store_true",
                    help="draw the examples from the loading strategies (shear harmonics, a "
                         "preload, a varying normal load) instead of the single-harmonic "
                         "ones; needs a solver with harmonics")
    ap.add_argument("--no-progress", dest="progress", action="store_false",
                    help="no progress display")
    ap.add_argument("--json", metavar="PATH", default=None, help="also write the report as JSON (with the commit and command)")
    ap.set_defaults(func=cmd_verify)
    return ap


def cmd_verify(args: argparse.Namespace) -> int:
    """Run ``rollslip verify`` for parsed arguments.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_verify_parser`.

    Returns
    -------
    int
        The exit code: 0 all properties held, 1 a failure.

    Raises
    ------
    CommandError, ValueError, ImportError
        For the common handler (:func:`~rollslip_analytic.cli.common.run_command`:
        one line on stderr, exit code 2): an unusable ``--json`` path (checked
        before any work), a bad argument of the suite, hypothesis missing, a
        report that cannot be written.
    """
    check_output_path("--json", args.json)
    meta = provenance(command_line())     # gathered before the run: the code that ran
    report = verify(examples=args.examples, seed=args.seed, time_budget=args.budget,
                    properties=args.properties, progress=args.progress, jobs=args.jobs,
                    method=solve, loading=args.loading)
    print(report.format())
    if args.json:
        try:
            with open(args.json, "w") as fh:
                json.dump({"meta": meta, **report.to_dict()}, fh, indent=1, default=str)
        except OSError as exc:
            raise CommandError(f"cannot write --json {args.json}: {exc.strerror}") from exc
    return report.exit_code


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m rollslip_analytic.cli.verify [options]``: the same as ``rollslip verify``.

    Parameters
    ----------
    argv : list of str, optional
        The options (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: that of :func:`cmd_verify`, run under the common fault
        handling (2 after a fault, 130 after Ctrl-C); argparse errors exit 2
        through ``SystemExit``.
    """
    ap = argparse.ArgumentParser(prog="rollslip")
    sub = ap.add_subparsers(dest="command")
    add_verify_parser(sub)
    args = ap.parse_args(["verify"] + list(sys.argv[1:] if argv is None else argv))
    return run_command("verify", args.func, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
