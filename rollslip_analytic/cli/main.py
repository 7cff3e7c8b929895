"""The ``rollslip`` command line: the entry point and the dispatch to subcommands.

``rollslip simulate`` runs the exact solver (thesis parameters by default) and
prints a summary; ``sweep`` and ``figures`` reproduce the thesis's frequency
study; ``orbit`` and ``lyapunov`` find periodic orbits with their Floquet
multipliers and the Lyapunov spectrum; ``bifurcation``, ``map`` and ``continue``
draw bifurcation diagrams (from rest or swept up and down), attractor maps over two
parameters and continued branches of periodic orbits; ``verify`` and ``bench`` run the
cross-checks and the benchmark.  Every
subcommand module offers ``add_<name>_parser(subparsers)``, which sets
``func=`` on its parser; :func:`main` runs that ``func`` under the common fault
handling of :func:`rollslip_analytic.cli.common.run_command`: one line on
stderr and exit code 2 for any fault (``rollslip --debug <command> ...``
prints the traceback too), 130 after Ctrl-C.

Examples
--------
::

    rollslip --version
    rollslip simulate --omega 0.815 --mu-s 0.004 --periods 20
    rollslip --debug sweep --n-omega 21 --workers 2
"""

from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence

from .._version import __version__
from .verify import add_verify_parser
from .bench import add_bench_parser
from .common import run_command
from .dynamics import add_lyapunov_parser, add_orbit_parser
from .global_dynamics import add_bifurcation_parser, add_continue_parser, add_map_parser
from .simulate import add_simulate_parser
from .sweep import add_figures_parser, add_sweep_parser

__all__ = ["COMMANDS", "build_parser", "main"]

#: The subcommands, in the order of ``rollslip --help``: each adds its parser to the
#: subparsers object and sets ``func=`` there.
COMMANDS: tuple[Callable, ...] = (add_simulate_parser, add_sweep_parser, add_figures_parser,
                                  add_orbit_parser, add_lyapunov_parser, add_bifurcation_parser,
                                  add_map_parser, add_continue_parser, add_verify_parser,
                                  add_bench_parser)


def build_parser() -> argparse.ArgumentParser:
    """The ``rollslip`` parser with every subcommand of :data:`COMMANDS`.

    Returns
    -------
    argparse.ArgumentParser
    """
    return _build()[0]


def _build() -> tuple[argparse.ArgumentParser, dict]:
    """The parser and ``{command name: its parser}``."""
    ap = argparse.ArgumentParser(prog="rollslip", description="Exact solution of the forced "
                                 "roll-slip disk oscillator (rollslip_analytic).")
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    ap.add_argument("--debug", action="store_true",
                    help="show the traceback of a fault (default: one line on stderr)")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    for add in COMMANDS:
        add(sub)
    for parser in sub.choices.values():
        # Also accept --debug after the subcommand; SUPPRESS keeps the top-level value
        # when it is not given there.  A subcommand that has its own --debug keeps it.
        try:
            parser.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                                help="show the traceback of a fault")
        except argparse.ArgumentError:
            pass
    return ap, dict(sub.choices)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``rollslip`` with ``argv`` (default ``sys.argv[1:]``).

    Parameters
    ----------
    argv : sequence of str, optional

    Returns
    -------
    int
        The exit code: 0 success, 1 partial failure reported by a subcommand
        (e.g. failed sweep points), 2 a fault or bad arguments, 130 Ctrl-C.

    Notes
    -----
    Unrecognised arguments are reported with the usage of the subcommand they
    were given to (``argparse`` alone would show the top-level usage).
    """
    ap, commands = _build()
    args, extra = ap.parse_known_args(argv)
    command = getattr(args, "command", None)
    if extra:
        parser = commands.get(command, ap)
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    if command is None or not getattr(args, "func", None):
        ap.print_help(sys.stderr)
        return 2
    return run_command(command, args.func, args, debug=args.debug)


if __name__ == "__main__":
    sys.exit(main())
