"""The exact solver against the plain ``solve_ivp`` loop a user would write, on the thesis cases.

Usage::

    python benchmarks/plain_ivp.py [--quick] [--periods P] [--repeats N] [--cases NAME ...]
                                   [--methods M ...] [--rtols R ...] [--segmentwise]
                                   [--out DIR]

The plain loop (:mod:`rollslip_analytic.check.plain_ivp`): per regime a right-hand
side from the package's physics, terminal events on ``P_r -/+ mu_s m g``
(rolling) and on ``vc`` (slip), a restart at every event with the obvious
regime decision, no grazing scan, no tie band.  Every solver is run
``--repeats`` times (best wall time kept, the same count for all), side by
side with the exact solver ``solve``; each plain run is judged against the
exact solution: final-state errors in ``x, x', theta, theta'``, segments,
missed and spurious switches (:mod:`rollslip_analytic.bench.plain_run`).

Writes ``plain_ivp.json`` and ``plain_ivp.md`` to ``--out`` (default
``benchmarks/out/plain_ivp``; created if missing, its parent must exist),
each stating the commit, this command, the date and the load average.  The
committed results in ``benchmarks/results/plain_ivp`` were made by::

    python benchmarks/plain_ivp.py --out benchmarks/results/plain_ivp

The default horizon is 1000 forcing periods (about 5 minutes with 3 repeats on
an idle 2-core machine); ``--quick`` (20 periods, one run per solver) finishes
in a few seconds.
Exit code 0, or 2 for a bad argument or output folder (one line on stderr).
"""

from __future__ import annotations

import argparse
import os
import sys

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from rollslip_analytic.bench.plain import plain_configs
from rollslip_analytic.bench.plain_run import format_plain_markdown, run_plain_benchmark, \
    thesis_cases
from rollslip_analytic.cli.common import positive_float, positive_int
from rollslip_analytic.studies.provenance import command_line

DEFAULT_OUT = os.path.join("benchmarks", "out", "plain_ivp")
#: Default horizon [forcing periods]: the thesis cases' 1400 would take about 7 minutes
#: on an idle 2-core machine with 3 repeats; 1000 keeps the run near 5 minutes.
DEFAULT_PERIODS = 1000.0
QUICK_PERIODS = 20.0


def parser() -> argparse.ArgumentParser:
    """The command line of the script.

    Returns
    -------
    argparse.ArgumentParser
    """
    names = [s.name for s in thesis_cases()]
    ap = argparse.ArgumentParser(prog="plain_ivp.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help=f"{QUICK_PERIODS:g} periods and one run per solver (a smoke test)")
    ap.add_argument("--periods", type=positive_float, default=None,
                    help=f"horizon in forcing periods (default {DEFAULT_PERIODS:g}; "
                         f"{QUICK_PERIODS:g} with --quick)")
    ap.add_argument("--repeats", type=positive_int, default=None,
                    help="runs per solver, best kept, the same for all (default 3; 1 with "
                         "--quick)")
    ap.add_argument("--cases", nargs="+", choices=names, default=None, metavar="NAME",
                    help="thesis cases to run (default all four: " + ", ".join(names) + ")")
    ap.add_argument("--methods", nargs="+", choices=["DOP853", "RK45"],
                    default=["DOP853", "RK45"], help="solve_ivp methods (default both)")
    ap.add_argument("--rtols", nargs="+", type=positive_float, default=[1e-6, 1e-8, 1e-10],
                    metavar="R", help="relative tolerances (default 1e-6 1e-8 1e-10)")
    ap.add_argument("--segmentwise", action="store_true",
                    help="judge every case segment by segment too (default: only the two "
                         "sensitive ones)")
    ap.add_argument("--out", default=DEFAULT_OUT, metavar="DIR",
                    help=f"output folder (default {DEFAULT_OUT})")
    return ap


def main(argv: list[str] | None = None) -> int:
    """Parse, check the output folder, run, write.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code.
    """
    ap = parser()
    args = ap.parse_args(argv)
    periods = args.periods if args.periods is not None else (QUICK_PERIODS if args.quick
                                                             else DEFAULT_PERIODS)
    repeats = args.repeats if args.repeats is not None else (1 if args.quick else 3)
    given = sys.argv[1:] if argv is None else list(argv)
    command = command_line([os.path.abspath(__file__), *given])
    try:
        doc = run_plain_benchmark(periods=periods, repeats=repeats, cases=args.cases,
                                  configs=plain_configs(args.rtols, args.methods),
                                  out_dir=args.out, segmentwise=True if args.segmentwise
                                  else None, command=command)
    except (ValueError, OSError) as exc:
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2
    print("\n" + format_plain_markdown(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
