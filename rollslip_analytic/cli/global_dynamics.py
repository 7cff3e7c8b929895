"""``rollslip bifurcation``, ``rollslip map`` and ``rollslip continue``: bifurcation
diagrams with hysteresis, attractor maps over two parameters, and continued branches of
periodic orbits.

All three take the disk parameters of ``rollslip simulate`` (the thesis's by default; the
field a command varies takes its values from the command's own options) and an optional
``--figure PATH`` (PNG, needs matplotlib: the ``figures`` extra), checked with every
other argument before any work.

Examples
--------
::

    rollslip bifurcation --param omega --values 0.80 0.84 81 --mode both --figure bif.png
    rollslip map --x omega 0.78 0.86 41 --y mu_s 0.004 0.01 4 --workers 2 --figure map.png
    rollslip map --x omega 0.78 0.86 41 --y mu_s 0.004 0.01 4 --store map.sqlite  # resumable
    rollslip continue --omega 0.86 --mu-s 0.01 --param omega --stop 0.78 --figure br.png

``--store PATH`` (bifurcation, map: a :class:`~rollslip_analytic.studies.study_store.StudyStore`)
makes a run resumable: run the same command again to compute only what is missing.
``--csv PATH`` (bifurcation, map) writes every step or point with its knee metrics
(:mod:`rollslip_analytic.cli.study_output`); the printed tables leave them out.
"""

from __future__ import annotations

import argparse
import contextlib
import time
from typing import Any, Iterator

import numpy as np

from ..dynamics.continuation import Branch, continue_orbit
from ..dynamics.orbits import find_periodic_orbit
from ..studies.attractor import AttractorMap, attractor_map
from ..studies.bifurcation import BifurcationDiagram, bifurcation_diagram
from ..studies.pool import process_pool
from .common import (CommandError, add_param_options, check_output_path, figure_option,
                     finite_float, int_at_least, non_negative_int, param_fields,
                     params_from_args, positive_int)
from .study_output import (csv_option, interrupted, store_option, write_diagram_csv,
                           write_map_csv)

__all__ = ["add_bifurcation_parser", "add_map_parser", "add_continue_parser",
           "cmd_bifurcation", "cmd_map", "cmd_continue", "parse_axis", "diagram_report",
           "map_report", "branch_report"]


# ---------------------------------------------------------------------- shared pieces
def _workers_option(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--workers", type=positive_int, default=1, metavar="N",
                    help="worker processes, >= 1 (default 1: in this process)")


def _field(option: str, name: str) -> str:
    if name not in param_fields():
        raise CommandError(f"{option}: {name!r} is not a DiskParams field; one of "
                           f"{', '.join(param_fields())}")
    return name


def parse_axis(option: str, words: list[str], named: bool) -> tuple[str | None, np.ndarray]:
    """An axis given on the command line: ``[NAME] START STOP COUNT``.

    Parameters
    ----------
    option : str
        The option, for the messages (``"--x"``).
    words : list of str
        Its words: four with ``named`` (the field first), else three.
    named : bool
        Whether the first word names a :class:`~rollslip_analytic.DiskParams` field.

    Returns
    -------
    (str or None, numpy.ndarray)
        The field (``None`` without ``named``) and ``COUNT`` values evenly spaced from
        ``START`` to ``STOP`` (both included).

    Raises
    ------
    CommandError
        For an unknown field, a bound that is not a finite number, a count that is not an
        integer ``>= 1``, or ``COUNT = 1`` with ``START != STOP``.
    """
    name = _field(option, words[0]) if named else None
    start, stop, count = words[1:] if named else words
    try:
        lo, hi = finite_float(start), finite_float(stop)
        n = int_at_least(1)(count)
    except argparse.ArgumentTypeError as err:
        raise CommandError(f"{option}: {err}") from None
    if n == 1 and lo != hi:
        raise CommandError(f"{option}: a count of 1 needs START == STOP, got {lo:g} and {hi:g}")
    return name, np.linspace(lo, hi, n)


def _before_work(args: argparse.Namespace, fields: tuple[str, ...] = ()) -> Any:
    """The base parameters, the figure and store paths, checked (and matplotlib found)
    before any work; every value of the varied ``fields`` is checked by the library itself
    (the store's settings too, before it computes anything)."""
    check_output_path("--figure", args.figure)
    check_output_path("--store", getattr(args, "store", None))
    check_output_path("--csv", getattr(args, "csv", None))
    if args.figure:
        from ..studies.figures import require_matplotlib
        require_matplotlib()
    return params_from_args(args)


@contextlib.contextmanager
def _executor(workers: int) -> Iterator[Any]:
    if workers <= 1:
        yield "serial"
        return
    pool = process_pool(workers)
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _range(values: np.ndarray) -> str:
    if values.size == 0:
        return "none"
    return f"{values.min():.6g} to {values.max():.6g} ({values.size} values)"


# ---------------------------------------------------------------------- bifurcation
def add_bifurcation_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``bifurcation`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_bifurcation``).
    """
    ap = subparsers.add_parser(
        "bifurcation", help="a bifurcation diagram in one parameter, from rest or swept up/down",
        description="Step one DiskParams field through evenly spaced values; at each, run "
                    "PERIODS forcing periods and keep the last stroboscopic states, the RMS "
                    "of x - L and the slips per period over the last WINDOW periods and the "
                    "least period.  --mode up/down carries the final state of each step into "
                    "the next (hysteresis); rest starts each from rest; both runs up and down.")
    add_param_options(ap)
    g = ap.add_argument_group("diagram")
    g.add_argument("--param", default="omega", metavar="NAME",
                   help="the DiskParams field stepped (default omega)")
    g.add_argument("--values", nargs=3, default=["0.80", "0.84", "41"],
                   metavar=("START", "STOP", "COUNT"),
                   help="COUNT evenly spaced values from START to STOP (default 0.80 0.84 41)")
    g.add_argument("--mode", choices=("rest", "up", "down", "both"), default="rest",
                   help="rest: every value from rest; up/down: carry the state; both: up "
                        "and down (default rest)")
    g.add_argument("--periods", type=int_at_least(2), default=1000, metavar="N",
                   help="forcing periods per value, >= 2 (default 1000)")
    g.add_argument("--samples", type=int_at_least(2), default=50, metavar="N",
                   help="stroboscopic states kept per value, 2..PERIODS (default 50)")
    g.add_argument("--window", type=positive_int, default=100, metavar="N",
                   help="periods at the end averaged for RMS, slips, knee metrics (default 100)")
    _workers_option(g)
    store_option(g, "step (resumable; up and down share one file)")
    csv_option(g, "mode and value")
    figure_option(ap, "the stroboscopic samples of x - L and the RMS against the parameter")
    ap.set_defaults(func=cmd_bifurcation)
    return ap


def diagram_report(diagrams: list[BifurcationDiagram]) -> str:
    """A text table of one or more diagrams of the same values.

    Parameters
    ----------
    diagrams : list of BifurcationDiagram
        All over the same ``values`` (e.g. up and down).

    Returns
    -------
    str
        One row per value: for each diagram its period, slips per period and RMS of
        ``x - L``; then, for two diagrams, the values where their RMS differ by more
        than 2 % (coexisting attractors).
    """
    d0 = diagrams[0]
    head = f"{d0.param:>12}" + "".join(f" | {d.mode:>4}: {'period':>6} {'slips/T':>8} "
                                       f"{'RMS(x-L) [m]':>13}" for d in diagrams)
    lines = [f"bifurcation diagram in {d0.param}: {d0.periods} periods per value, last "
             f"{d0.samples.shape[1]} sampled, RMS and slips over the last {d0.window}", head]
    for i, v in enumerate(d0.values):
        lines.append(f"{v:>12.6g}" + "".join(
            f" | {'':>4}  {int(d.period[i]):>6} {d.slips_per_period[i]:>8.4g} "
            f"{d.rms_displacement[i]:>13.6g}" for d in diagrams))
    if len(diagrams) == 2:
        a, b = (d.rms_displacement for d in diagrams)
        differ = np.abs(a - b) > 0.02 * np.maximum(np.abs(a), np.abs(b))
        lines.append(f"{diagrams[0].mode} and {diagrams[1].mode} differ (RMS by > 2 %) at "
                     f"{d0.param} = {_range(d0.values[differ])}")
    return "\n".join(lines)


def cmd_bifurcation(args: argparse.Namespace) -> int:
    """Run ``rollslip bifurcation``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_bifurcation_parser`.

    Returns
    -------
    int
        0, or 130 after Ctrl-C (the finished steps are in ``--store``).  Faults (a bad
        field or range, bad parameters, a ``--samples`` or ``--window`` above
        ``--periods``, an unwritable ``--figure`` or ``--store``, a ``--store`` made
        with other settings, a missing matplotlib) are raised for the common handler
        before any work.
    """
    param = _field("--param", args.param)
    _, values = parse_axis("--values", args.values, named=False)
    base = _before_work(args)
    for name, n in (("--samples", args.samples), ("--window", args.window)):
        if n > args.periods:
            raise CommandError(f"{name} must be <= --periods={args.periods}, got {n}")
    modes = ("up", "down") if args.mode == "both" else (args.mode,)
    wall = time.perf_counter()
    try:
        with _executor(args.workers) as ex:
            diagrams = [bifurcation_diagram(base, param, values, m, args.periods,
                                            args.samples, args.window, ex, store=args.store)
                        for m in modes]
    except KeyboardInterrupt:
        return interrupted("bifurcation", args.store, "steps")
    wall = time.perf_counter() - wall
    print(diagram_report(diagrams))
    print(f"wall time {wall:.2f} s")
    if args.store:
        reused = sum(d.stats["n_reused"] for d in diagrams)
        total = sum(d.stats["n_steps"] for d in diagrams)
        print(f"store {args.store}: {reused} of {total} steps read from it, "
              f"{total - reused} computed")
    if args.csv:
        print(f"wrote {write_diagram_csv(diagrams, args.csv)}")
    if args.figure:
        from ..studies.global_figures import plot_bifurcation
        print(f"wrote {plot_bifurcation(diagrams, args.figure)}")
    return 0


# ---------------------------------------------------------------------- map
def add_map_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``map`` to ``subparsers``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_map``).
    """
    ap = subparsers.add_parser(
        "map", help="an attractor map over two parameters: period, Lyapunov exponent, slips",
        description="Run from rest at every pair of values of two DiskParams fields; after "
                    "TRANSIENT periods measure PERIODS more: the least period of the "
                    "stroboscopic samples, the largest Lyapunov exponent, the slips per "
                    "period and the RMS of x - L.")
    add_param_options(ap)
    g = ap.add_argument_group("map")
    g.add_argument("--x", nargs=4, default=["omega", "0.80", "0.84", "21"],
                   metavar=("NAME", "START", "STOP", "COUNT"),
                   help="the first axis (across; default omega 0.80 0.84 21)")
    g.add_argument("--y", nargs=4, default=["mu_s", "0.004", "0.01", "3"],
                   metavar=("NAME", "START", "STOP", "COUNT"),
                   help="the second axis (down; default mu_s 0.004 0.01 3)")
    g.add_argument("--transient", type=non_negative_int, default=3000, metavar="N",
                   help="forcing periods discarded, >= 0 (default 3000)")
    g.add_argument("--periods", type=int_at_least(2), default=10000, metavar="N",
                   help="forcing periods measured, >= 2 (default 10000)")
    g.add_argument("--samples", type=int_at_least(2), default=200, metavar="N",
                   help="stroboscopic samples searched for a period (default 200)")
    g.add_argument("--max-period", type=positive_int, default=50, metavar="K",
                   help="longest period looked for, < SAMPLES (default 50)")
    _workers_option(g)
    store_option(g, "point (resumable)")
    csv_option(g, "point")
    figure_option(ap, "images of the period, the largest exponent and the slips per period")
    ap.set_defaults(func=cmd_map)
    return ap


def map_report(amap: AttractorMap) -> str:
    """A text table of an attractor map, one row per point.

    Parameters
    ----------
    amap : AttractorMap

    Returns
    -------
    str
        The two axis values, the period (0: none found), the largest exponent, slips per
        period and RMS of ``x - L`` of every point (second axis outer), then the points
        that failed and the cost.
    """
    n1, n2 = amap.names
    lines = [f"attractor map over {n1} x {n2}: {amap.transient_periods} periods of transient "
             f"from rest, {amap.periods} measured (period 0: none up to {amap.max_period})",
             f"{n1:>12} {n2:>12} {'period':>6} {'largest [1/s]':>14} {'slips/T':>8} "
             f"{'RMS(x-L) [m]':>13}"]
    for i, v2 in enumerate(amap.values[1]):
        for j, v1 in enumerate(amap.values[0]):
            lines.append(f"{v1:>12.6g} {v2:>12.6g} {int(amap.period[i, j]):>6} "
                         f"{amap.lyapunov[i, j]:>+14.4e} {amap.slips_per_period[i, j]:>8.4g} "
                         f"{amap.rms_displacement[i, j]:>13.6g}")
    ly = np.asarray(amap.lyapunov)
    lines.append(f"points: {amap.stats['n_points']}; positive exponent (> 1e-4 /s): "
                 f"{int(np.sum(ly > 1e-4))}; failed: {len(amap.errors)}; wall time "
                 f"{amap.stats['wall_time']:.2f} s, cpu {amap.stats['cpu_time']:.2f} s")
    for idx, text in sorted(amap.errors.items()):
        lines.append(f"  failed at {idx}: {text}")
    return "\n".join(lines)


def cmd_map(args: argparse.Namespace) -> int:
    """Run ``rollslip map``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_map_parser`.

    Returns
    -------
    int
        0, 1 when some points failed (they are listed), 130 after Ctrl-C (the finished
        points are in ``--store``).  Argument faults (a ``--store`` made with other
        settings included) are raised for the common handler before any work.
    """
    n1, v1 = parse_axis("--x", args.x, named=True)
    n2, v2 = parse_axis("--y", args.y, named=True)
    if n1 == n2:
        raise CommandError(f"--x and --y must name different fields, both are {n1!r}")
    base = _before_work(args)
    if args.samples > args.periods:
        raise CommandError(f"--samples must be <= --periods={args.periods}, got {args.samples}")
    if args.max_period >= args.samples:
        raise CommandError(f"--max-period must be < --samples={args.samples}, got "
                           f"{args.max_period}")
    try:
        with _executor(args.workers) as ex:
            amap = attractor_map(base, {n1: v1, n2: v2}, args.transient, args.periods, ex,
                                 samples=args.samples, max_period=args.max_period,
                                 store=args.store)
    except KeyboardInterrupt:
        return interrupted("map", args.store, "points")
    print(map_report(amap))
    if args.store:
        print(f"store {args.store}: {amap.stats['n_reused']} of {amap.stats['n_points']} "
              f"points read from it, {amap.stats['n_computed']} computed")
    if args.csv:
        print(f"wrote {write_map_csv(amap, args.csv)}")
    if args.figure:
        from ..studies.global_figures import plot_attractor_map
        print(f"wrote {plot_attractor_map(amap, args.figure)}")
    return 1 if amap.errors else 0


# ---------------------------------------------------------------------- continue
def add_continue_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``continue`` to ``subparsers``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_continue``).
    """
    ap = subparsers.add_parser(
        "continue", help="continue a periodic orbit in one parameter (folds, grazing, ...)",
        description="Shoot a periodic orbit at the given parameters, then follow it by "
                    "pseudo-arclength continuation in one DiskParams field to STOP; print "
                    "the branch's events (fold, branch_point, period_doubling, torus, grazing, "
                    "end) with "
                    "their parameter values.")
    add_param_options(ap)
    g = ap.add_argument_group("continuation")
    g.add_argument("--param", default="omega", metavar="NAME",
                   help="the DiskParams field continued (default omega)")
    g.add_argument("--stop", type=finite_float, default=None, metavar="VALUE",
                   help="the parameter value to continue to (required)")
    g.add_argument("--max-step", type=finite_float, default=None, metavar="H",
                   help="largest step in parameter units, > 0 (default |STOP - start| / 50)")
    g.add_argument("--max-points", type=positive_int, default=2000, metavar="N",
                   help="largest number of branch points (default 2000)")
    g.add_argument("--periods-k", type=positive_int, default=1, metavar="K",
                   help="the orbit's period in forcing periods (default 1)")
    g.add_argument("--transient", type=non_negative_int, default=200, metavar="N",
                   help="forcing periods from rest before shooting the start (default 200)")
    g.add_argument("--no-jump", action="store_true",
                   help="end the branch where the orbit does not persist past a graze "
                        "(default: go on from the orbit the motion settles on)")
    figure_option(ap, "the branch's RMS of x - L against the parameter, stable solid, "
                   "unstable dashed, events marked")
    ap.set_defaults(func=cmd_continue)
    return ap


def branch_report(branch: Branch, wall: float | None = None) -> str:
    """A text report of a branch: its extent, stability and events.

    Parameters
    ----------
    branch : Branch
    wall : float, optional
        Wall time of the continuation [s], printed when given.

    Returns
    -------
    str
    """
    v = np.asarray(branch.values)
    lines = [f"branch in {branch.param}: {len(branch)} points from {v[0]:.10g} to "
             f"{v[-1]:.10g} (period {branch.periods} T, {int(branch.pieces[-1]) + 1} "
             f"piece(s)); stable at {int(np.sum(branch.stable))} points",
             f"events ({len(branch.events)}):"]
    for (value, kind), note in zip(branch.events, branch.notes):
        lines.append(f"  {kind:<16} {branch.param} = {value:.12g}   {note}")
    seqs: list[tuple[str, ...]] = []
    for s in branch.sequences:
        if not seqs or seqs[-1] != s:
            seqs.append(s)
    lines.append("segment sequences in order: " + "; ".join(" ".join(s) for s in seqs[:8])
                 + (f"; ... ({len(seqs) - 8} more)" if len(seqs) > 8 else ""))
    if wall is not None:
        lines.append(f"wall time {wall:.2f} s")
    return "\n".join(lines)


def cmd_continue(args: argparse.Namespace) -> int:
    """Run ``rollslip continue``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_continue_parser`.

    Returns
    -------
    int
        0.  Argument faults (a bad field, a ``--stop`` equal to the start or not valid
        for the field, a ``--max-step <= 0``, an unwritable ``--figure``, a missing
        matplotlib) are raised for the common handler before any work; shooting that does
        not converge after it.
    """
    param = _field("--param", args.param)
    if args.stop is None:
        raise CommandError("--stop VALUE is required: the parameter value to continue to")
    base = _before_work(args)
    if not base.omega > 0.0:
        raise CommandError(f"--omega must be > 0 (a forcing period), got {base.omega:g}")
    start = float(getattr(base, param))
    if args.stop == start:
        raise CommandError(f"--stop must differ from the start {param}={start:g}")
    if args.max_step is not None and not args.max_step > 0.0:
        raise CommandError(f"--max-step must be > 0, got {args.max_step:g}")
    if param == "omega" and not args.stop > 0.0:
        raise CommandError(f"--stop must be > 0 for omega, got {args.stop:g}")
    base.replace(**{param: args.stop})          # a stop the parameters reject: ValueError
    wall = time.perf_counter()
    orbit = find_periodic_orbit(base, args.periods_k, transient_periods=args.transient)
    branch = continue_orbit(orbit, param, args.stop, args.max_step,
                            max_points=args.max_points, jump=not args.no_jump)
    wall = time.perf_counter() - wall
    print(f"start: {param}={start:g}, period {orbit.periods} T, "
          f"{'stable' if orbit.stable else 'unstable'}, slips per period "
          f"{orbit.slips_per_period:g}, sequence {' '.join(orbit.regime_sequence)}")
    print(branch_report(branch, wall))
    if args.figure:
        from ..studies.global_figures import plot_branches
        print(f"wrote {plot_branches([branch], args.figure)}")
    return 0
