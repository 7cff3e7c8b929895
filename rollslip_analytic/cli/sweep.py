"""``rollslip sweep`` and ``rollslip figures``: argparse pieces for the main CLI.

:func:`add_sweep_parser` and :func:`add_figures_parser` each add one
subcommand to an ``argparse`` subparsers object and set ``func=`` so that
``args.func(args)`` runs it and returns an exit code (0 success, 1 some points
failed, 2 bad arguments or a missing optional dependency, 130 interrupted).

Examples
--------
::

    rollslip sweep --n-omega 201 --workers 2 --store thesis.sqlite --csv sweep.csv
    rollslip sweep --store thesis.sqlite --resume          # after an interruption
    rollslip figures --out figs --store thesis.sqlite
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

from ..studies.analysis import THESIS_MU_S, sweep
from ..model.params import DiskParams
from ..studies.store import SweepStore, point_key

__all__ = ["add_sweep_parser", "add_figures_parser", "cmd_sweep", "cmd_figures", "summary_table",
           "main"]


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {value}")
    return value


def _executor_for(workers: int | None):
    """``--workers``: omitted -> the default process pool, 1 -> in-process."""
    if workers is None:
        return None
    if workers == 1:
        return "serial"
    import concurrent.futures as cf

    from ..studies.analysis import _ignore_sigint
    return cf.ProcessPoolExecutor(max_workers=workers, initializer=_ignore_sigint)


def _add_common(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--workers", type=_positive_int, default=None,
                    help="worker processes (default: all cores; 1 = in this process)")
    ap.add_argument("--store", metavar="FILE", default=None,
                    help="SQLite file recording every finished point (resumable)")
    bar = ap.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="always show a progress bar (needs tqdm)")
    bar.add_argument("--no-progress", dest="progress", action="store_false",
                     help="never show a progress bar")


def add_sweep_parser(subparsers) -> argparse.ArgumentParser:
    """Add ``sweep`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    ap = subparsers.add_parser(
        "sweep", help="steady-state metrics over a grid of omega and mu_s",
        description="Run the thesis's frequency sweep (or any grid): one 1400-period run from "
                    "rest per (mu_s, omega) point, RMS metrics over the last 400 periods.  "
                    "Prints a summary table per mu_s.")
    g = ap.add_argument_group("grid")
    g.add_argument("--omega-min", type=float, default=0.78, help="lowest omega [rad/s] (0.78)")
    g.add_argument("--omega-max", type=float, default=0.86, help="highest omega [rad/s] (0.86)")
    g.add_argument("--n-omega", type=_positive_int, default=201, help="omega points (201)")
    g.add_argument("--mu-s", type=float, nargs="+", default=list(THESIS_MU_S), metavar="MU",
                   help="static friction values (default 0.004 0.006 0.008 0.01 10)")
    g.add_argument("--periods", type=_positive_int, default=1400,
                   help="run length in forcing periods (1400)")
    g.add_argument("--discard", type=int, default=1000,
                   help="leading periods excluded from the averages (1000)")
    _add_common(ap)
    ap.add_argument("--resume", action="store_true",
                    help="reuse the points already in --store (without it, a store that already "
                         "holds points of this sweep is refused)")
    ap.add_argument("--csv", metavar="PATH", default=None, help="write every point as CSV")
    ap.set_defaults(func=cmd_sweep)
    return ap


def add_figures_parser(subparsers) -> argparse.ArgumentParser:
    """Add ``figures`` to ``subparsers``."""
    ap = subparsers.add_parser(
        "figures", help="reproduce the thesis's Figs. 3-1 to 3-6 (PNG + CSV)",
        description="Write fig3_1..fig3_6 as PNG with their data as CSV, and sweep.csv, to DIR. "
                    "Needs matplotlib.")
    ap.add_argument("--out", metavar="DIR", required=True, help="output directory")
    ap.add_argument("--n-omega", type=_positive_int, default=201,
                    help="frequency points on 0.78..0.86 rad/s (201; e.g. 21 for a quick look)")
    _add_common(ap)
    ap.set_defaults(func=cmd_figures)
    return ap


def _fmt(v: float, spec: str = ".4g") -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def summary_table(result) -> str:
    """A text table: per ``mu_s`` the peak RMS displacement and its omega, the slipping
    band, the largest RMS slip velocity and power, and failed points."""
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


def _err(cmd: str, msg: str) -> int:
    print(f"rollslip {cmd}: error: {msg}", file=sys.stderr)
    return 2


def cmd_sweep(args) -> int:
    """Run ``rollslip sweep``; returns the exit code."""
    if not (math.isfinite(args.omega_min) and math.isfinite(args.omega_max)) \
            or args.omega_min < 0 or args.omega_max < args.omega_min:
        return _err("sweep", f"need 0 <= --omega-min <= --omega-max, got {args.omega_min} "
                             f"and {args.omega_max}")
    if not 0 <= args.discard < args.periods:
        return _err("sweep", f"need 0 <= --discard < --periods, got {args.discard} and {args.periods}")
    if args.resume and not args.store:
        return _err("sweep", "--resume needs --store FILE")
    base = DiskParams.thesis()
    omegas = np.linspace(args.omega_min, args.omega_max, args.n_omega)
    store = None
    if args.store:
        store = SweepStore(args.store)
        if not args.resume:
            keys = [point_key({**base.to_dict(), "omega": float(w), "mu_s": float(mu)},
                              args.periods, args.discard) for mu in args.mu_s for w in omegas]
            found = len(store.get(keys))
            if found:
                store.close()
                return _err("sweep", f"{args.store} already holds {found} points of this sweep; "
                                     "pass --resume to continue it, or use another file")
    executor = _executor_for(args.workers)
    t0 = time.perf_counter()
    try:
        result = sweep(base, omegas, args.mu_s, periods=args.periods, discard=args.discard,
                       executor=executor, store=store, progress=args.progress)
    except KeyboardInterrupt:
        print("\nrollslip sweep: interrupted" + (f"; finished points are in {args.store}, "
              "rerun with --resume" if args.store else ""), file=sys.stderr)
        return 130
    finally:
        if store is not None:
            store.close()
        if executor not in (None, "serial"):
            executor.shutdown(wait=True, cancel_futures=True)
    wall = time.perf_counter() - t0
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
    if args.csv:
        print(f"\nwrote {result.to_csv(args.csv)}")
    return 1 if result.errors else 0


def cmd_figures(args) -> int:
    """Run ``rollslip figures``; returns the exit code."""
    try:
        from ..studies.figures import _require_matplotlib, make_figures
        _require_matplotlib()
    except ImportError as exc:
        return _err("figures", str(exc))
    executor = _executor_for(args.workers)
    t0 = time.perf_counter()
    try:
        paths = make_figures(args.out, n_omega=args.n_omega, executor=executor,
                             store=args.store, progress=args.progress)
    except KeyboardInterrupt:
        print("\nrollslip figures: interrupted", file=sys.stderr)
        return 130
    finally:
        if executor not in (None, "serial"):
            executor.shutdown(wait=True, cancel_futures=True)
    for path in paths:
        print(path)
    print(f"{len(paths)} files in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


def main(argv=None) -> int:
    """Stand-alone entry point: ``python -m rollslip_analytic.cli_sweep sweep ...``."""
    ap = argparse.ArgumentParser(prog="rollslip")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)
    add_sweep_parser(sub)
    add_figures_parser(sub)
    args = ap.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
