"""``rollslip sweep`` and ``rollslip figures``.

:func:`add_sweep_parser` and :func:`add_figures_parser` each add one
subcommand to an ``argparse`` subparsers object and set ``func=`` so that the
dispatcher of :mod:`rollslip_analytic.cli.main` runs it.  Exit codes: 0
success, 1 some points failed (listed), 2 a fault (one line on stderr), 130
interrupted (with the count of saved points and the command that resumes).
The grid defaults are the thesis's (``docs/model.md``, section 8).

Examples
--------
::

    rollslip sweep --n-omega 201 --workers 2 --store thesis.sqlite --csv sweep.csv
    rollslip sweep --store thesis.sqlite --resume          # after an interruption
    rollslip figures --store thesis.sqlite                 # into ./rollslip-figures/
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import math
import shlex
import sys
import time
from typing import cast

import numpy as np

from ..model.params import DiskParams
from ..studies.pool import process_pool
from ..studies.result import SweepResult
from ..studies.steady import SHOOTING_MAX_PERIOD, SHOOTING_TRANSIENT
from ..studies.store import SweepStore, point_key
from ..studies.sweep import sweep
from ..studies.thesis import (THESIS_DISCARD, THESIS_MU_S, THESIS_N_OMEGA, THESIS_OMEGA_RANGE,
                              THESIS_PERIODS)
from .common import (CommandError, check_output_path, finite_float, int_at_least,
                     non_negative_int, positive_int)

__all__ = ["add_sweep_parser", "add_figures_parser", "cmd_sweep", "cmd_figures", "summary_table",
           "resume_command", "DEFAULT_FIGURES_DIR"]

#: Where ``rollslip figures`` writes without ``--out``: a folder of its own in the
#: current directory, never the repository's tracked ``docs/figures``.
DEFAULT_FIGURES_DIR = "rollslip-figures"


def _executor_for(workers: int | None) -> cf.Executor | str | None:
    """``--workers``: omitted -> the default process pool, 1 -> in-process."""
    if workers is None:
        return None
    if workers == 1:
        return "serial"
    return process_pool(workers)


def _release(store: SweepStore | None, executor: cf.Executor | str | None) -> None:
    """Close the store and shut down a pool made by :func:`_executor_for` (the command's
    own resources: ``None`` and ``"serial"`` hold none)."""
    if store is not None:
        store.close()
    if executor not in (None, "serial"):
        cast(cf.Executor, executor).shutdown(wait=True, cancel_futures=True)  # made by _executor_for


def _add_common(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--workers", type=positive_int, default=None,
                    help="worker processes, >= 1 (default: all cores; 1 = in this process)")
    ap.add_argument("--store", metavar="FILE", default=None,
                    help="SQLite file recording every finished point (resumable; its directory "
                         "must exist)")
    bar = ap.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="always show a progress bar (needs tqdm)")
    bar.add_argument("--no-progress", dest="progress", action="store_false",
                     help="never show a progress bar")


def add_sweep_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``sweep`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_sweep``).
    """
    lo, hi = THESIS_OMEGA_RANGE
    ap = subparsers.add_parser(
        "sweep", help="steady-state metrics over a grid of omega and mu_s",
        description=f"Run the thesis's frequency sweep (or any grid): one {THESIS_PERIODS}-period "
                    f"run from rest per (mu_s, omega) point, RMS metrics over the last "
                    f"{THESIS_PERIODS - THESIS_DISCARD} periods.  Prints a summary table per mu_s.")
    g = ap.add_argument_group("grid")
    g.add_argument("--omega-min", type=finite_float, default=lo, help=f"lowest omega [rad/s] ({lo})")
    g.add_argument("--omega-max", type=finite_float, default=hi, help=f"highest omega [rad/s] ({hi})")
    g.add_argument("--n-omega", type=positive_int, default=THESIS_N_OMEGA,
                   help=f"omega points, >= 1 ({THESIS_N_OMEGA})")
    g.add_argument("--mu-s", type=finite_float, nargs="+", default=list(THESIS_MU_S), metavar="MU",
                   help="static friction values (default " + " ".join(f"{m:g}" for m in THESIS_MU_S)
                        + ")")
    g.add_argument("--periods", type=positive_int, default=THESIS_PERIODS,
                   help=f"run length in forcing periods, >= 1 ({THESIS_PERIODS})")
    g.add_argument("--discard", type=non_negative_int, default=THESIS_DISCARD,
                   help=f"leading periods excluded from the averages, < --periods ({THESIS_DISCARD})")
    g.add_argument("--method", choices=("long-run", "shooting"), default="long-run",
                   help="steady state per point: the run from rest averaged after --discard "
                        "(default), or the periodic orbit found by shooting after a short "
                        "transient, falling back to the long run where none is found")
    _add_common(ap)
    ap.add_argument("--resume", action="store_true",
                    help="reuse the points already in --store (without it, a store that already "
                         "holds points of this sweep is refused)")
    ap.add_argument("--csv", metavar="PATH", default=None,
                    help="write every point as CSV (its directory must exist)")
    ap.set_defaults(func=cmd_sweep)
    return ap


def add_figures_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``figures`` to ``subparsers``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_figures``).
    """
    ap = subparsers.add_parser(
        "figures", help="reproduce the thesis's Figs. 3-1 to 3-6 (PNG + CSV)",
        description="Write fig3_1..fig3_6 as PNG with their data as CSV, and sweep.csv, to DIR. "
                    "Needs matplotlib.")
    ap.add_argument("--out", metavar="DIR", default=DEFAULT_FIGURES_DIR,
                    help=f"output directory, created if missing when its parent exists (default "
                         f"./{DEFAULT_FIGURES_DIR}; existing files of the same names are replaced)")
    lo, hi = THESIS_OMEGA_RANGE
    ap.add_argument("--n-omega", type=int_at_least(2), default=THESIS_N_OMEGA,
                    help=f"frequency points on {lo}..{hi} rad/s, >= 2 ({THESIS_N_OMEGA}; e.g. 21 "
                         "for a quick look)")
    _add_common(ap)
    ap.set_defaults(func=cmd_figures)
    return ap


def _fmt(v: float | None, spec: str = ".4g") -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def summary_table(result: SweepResult) -> str:
    """A text table of a sweep, one row per ``mu_s``.

    Parameters
    ----------
    result : SweepResult

    Returns
    -------
    str
        Per ``mu_s``: the peak RMS displacement and its omega, the slipping
        band, the largest RMS slip velocity and power, and the failed points.
    """
    head = (f"{'mu_s':>8} {'peak rms(x-L)':>14} {'at omega':>9} {'slip band omega':>19} "
            f"{'#slip':>6} {'max rms vc':>11} {'max rms P vc':>13} {'errors':>6}")
    lines = [head, "-" * len(head)]
    for row in result.summary_rows():
        band = ("-" if math.isnan(row["slip_band_low"])
                else f"{row['slip_band_low']:.4f}-{row['slip_band_high']:.4f}")
        lines.append(f"{row['mu_s']:>8g} {_fmt(row['peak_rms_displacement']):>14} "
                     f"{_fmt(row['omega_at_peak'], '.4f'):>9} {band:>19} {row['n_slipping']:>6d} "
                     f"{_fmt(row['max_rms_slip_velocity']):>11} {_fmt(row['max_rms_power']):>13} "
                     f"{row['n_errors']:>6d}")
    return "\n".join(lines)


def resume_command(args: argparse.Namespace) -> str:
    """The exact ``rollslip sweep`` command line that resumes the sweep of ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Of ``rollslip sweep`` with ``--store``.

    Returns
    -------
    str
        Shell-quoted; floats are written with ``repr`` so that the resumed
        grid is bit for bit the interrupted one.
    """
    words = ["rollslip", "sweep", "--omega-min", repr(args.omega_min),
             "--omega-max", repr(args.omega_max), "--n-omega", str(args.n_omega),
             "--mu-s", *map(repr, args.mu_s), "--periods", str(args.periods),
             "--discard", str(args.discard), "--store", args.store, "--resume"]
    if args.workers is not None:
        words += ["--workers", str(args.workers)]
    if args.csv:
        words += ["--csv", args.csv]
    if args.progress is not None:
        words.append("--progress" if args.progress else "--no-progress")
    return shlex.join(words)


def _check_grid(args: argparse.Namespace) -> None:
    if args.omega_min < 0 or args.omega_max < args.omega_min:
        raise CommandError(f"need 0 <= --omega-min <= --omega-max, got {args.omega_min} "
                           f"and {args.omega_max}")
    if not args.discard < args.periods:
        raise CommandError(f"need 0 <= --discard < --periods, got {args.discard} and "
                           f"{args.periods}")
    if args.resume and not args.store:
        raise CommandError("--resume needs --store FILE")


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run ``rollslip sweep``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_sweep_parser`.

    Returns
    -------
    int
        0, or 1 when some points failed, or 130 after Ctrl-C (the message gives
        the points saved and :func:`resume_command`).  Faults (bad grid,
        unwritable ``--csv``, an unusable ``--store``) are raised before any
        point is computed, for the common handler.
    """
    _check_grid(args)
    check_output_path("--csv", args.csv)
    check_output_path("--store", args.store)
    base = DiskParams.thesis()
    omegas = np.linspace(args.omega_min, args.omega_max, args.n_omega)
    spec = None
    if args.method == "shooting":
        spec = {"method": "shooting", "max_period": SHOOTING_MAX_PERIOD,
                "transient_periods": SHOOTING_TRANSIENT}
    keys = [point_key({**base.to_dict(), "omega": float(w), "mu_s": float(mu)},
                      args.periods, args.discard, spec) for mu in args.mu_s for w in omegas]
    store = SweepStore(args.store) if args.store else None
    executor = None
    try:
        if store is not None and not args.resume:
            found = len(store.get(keys))
            if found:
                raise CommandError(f"{args.store} already holds {found} points of this sweep; "
                                   "pass --resume to continue it, or use another file")
        executor = _executor_for(args.workers)
        t0 = time.perf_counter()
        try:
            result = sweep(base, omegas, args.mu_s, periods=args.periods, discard=args.discard,
                           executor=executor, store=store, progress=args.progress,
                           method=args.method)
        except KeyboardInterrupt:
            print(f"\nrollslip sweep: interrupted; {_saved_message(args, store, keys)}",
                  file=sys.stderr)
            return 130
    finally:
        _release(store, executor)
    wall = time.perf_counter() - t0
    _report(args, result, wall)
    if args.csv:
        print(f"\nwrote {result.to_csv(args.csv)}")
    return 1 if result.errors else 0


def _saved_message(args: argparse.Namespace, store: SweepStore | None, keys: list) -> str:
    if store is None:
        return "nothing was saved (no --store was given); rerun with --store FILE to make the " \
               "sweep resumable"
    saved = len(store.get(keys))
    return (f"{saved} of {len(set(keys))} points are saved in {args.store}; resume with: "
            f"{resume_command(args)}")


def _report(args: argparse.Namespace, result: SweepResult, wall: float) -> None:
    st = result.stats
    print(f"sweep: {len(args.mu_s)} mu_s x {args.n_omega} omegas "
          f"({args.omega_min:g}..{args.omega_max:g} rad/s), {args.periods} periods, "
          f"averaged over {args.discard}..{args.periods}")
    print(f"{st['n_points']} points: {st['n_computed']} computed, {st['n_reused']} from the store, "
          f"{st['n_errors']} failed; {wall:.2f} s wall on {st['executor']}")
    print()
    print(summary_table(result))
    if result.errors:
        print()
        for (i, j), text in list(result.errors.items())[:10]:
            print(f"failed: mu_s={result.mu_s_values[i]:g} omega={result.omegas[j]:.6g}: {text}")
        if len(result.errors) > 10:
            print(f"... and {len(result.errors) - 10} more")


def cmd_figures(args: argparse.Namespace) -> int:
    """Run ``rollslip figures``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_figures_parser`.

    Returns
    -------
    int
        0.  A missing matplotlib, a missing parent of ``--out`` or an unusable
        ``--store`` is raised before any computation, for the common handler.
    """
    from ..studies.figures import make_figures, require_matplotlib

    require_matplotlib()
    check_output_path("--out", args.out.rstrip("/\\") or args.out, dir_ok=True)
    check_output_path("--store", args.store)
    store = SweepStore(args.store) if args.store else None
    executor = _executor_for(args.workers)
    t0 = time.perf_counter()
    try:
        paths = make_figures(args.out, n_omega=args.n_omega, executor=executor, store=store,
                             progress=args.progress)
    finally:
        _release(store, executor)
    for path in paths:
        print(path)
    print(f"{len(paths)} files in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0
