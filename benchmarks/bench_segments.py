"""Time per segment of the exact solver on the thesis roll-slip cases.

Usage::

    python benchmarks/bench_segments.py [--repeats N] [--periods P] [--json PATH]

For each case the whole run (1400 forcing periods from rest) is repeated
``N`` times; the table reports the segment count, the median and best wall
time of a run, and the median time per segment (run time / segments), with
the number of closed-form evaluations per segment.  The issue's target is a
median of at most 25 us per segment.  ``--json PATH`` writes ``{"meta": ...,
"rows": [...]}``, the meta stating the commit and the command; the folder of
``PATH`` must exist (checked before any work; exit 2 otherwise).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import statistics
import sys
import time

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.cli.common import positive_float, positive_int
from rollslip_analytic.studies.thesis import THESIS_PERIODS
from rollslip_analytic.bench.provenance import check_out_file, git_commit, machine_info

CASES = [(0.815, 0.004), (0.815, 0.01), (0.83, 0.004), (0.83, 0.01)]


def run(repeats: int, periods: float) -> list[dict]:
    """Time the exact solver on every thesis case; one dict per case (see the module docstring)."""
    rows = []
    for omega, mu_s in CASES:
        p = DiskParams.thesis(omega=omega, mu_s=mu_s)
        t_end = periods * p.period
        times, segs, evals = [], [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            sol = solve(p, t_end)
            times.append(time.perf_counter() - t0)
            segs.append(sol.n_segments)
            evals.append(sol.stats["n_eval"] + sol.stats["n_refine"])
        per_seg = [t / n for t, n in zip(times, segs)]
        rows.append({
            "omega": omega, "mu_s": mu_s, "periods": periods,
            "segments": int(statistics.median(segs)),
            "run_median_s": statistics.median(times), "run_best_s": min(times),
            "us_per_segment_median": 1e6 * statistics.median(per_seg),
            "us_per_segment_best": 1e6 * min(per_seg),
            "evals_per_segment": statistics.median(evals) / statistics.median(segs),
        })
    return rows


def main(argv=None) -> int:
    """Command line: parse, check the output path, run, print, write; returns the exit code."""
    ap = argparse.ArgumentParser(prog="bench_segments.py", description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=positive_int, default=15, help="runs per case (15)")
    ap.add_argument("--periods", type=positive_float, default=THESIS_PERIODS,
                    help="horizon in forcing periods (1400)")
    ap.add_argument("--json", default=None, metavar="PATH",
                    help="write the rows as JSON to this path (its folder must exist)")
    args = ap.parse_args(argv)
    if args.json:
        try:
            check_out_file(args.json)
        except ValueError as exc:
            print(f"{ap.prog}: error: {exc}", file=sys.stderr)
            return 2
    argv = sys.argv[1:] if argv is None else list(argv)
    meta = {"commit": git_commit(),
            "command": "python benchmarks/bench_segments.py " + shlex.join(argv),
            **machine_info(), "repeats": args.repeats, "periods": args.periods}
    rows = run(args.repeats, args.periods)
    print(f"python {platform.python_version()} on {platform.machine()}, {os.cpu_count()} cores, "
          f"{args.repeats} repeats, {args.periods:g} forcing periods from rest")
    print(f"{'omega':>6} {'mu_s':>6} {'segments':>8} {'run med [ms]':>12} {'run best [ms]':>13} "
          f"{'us/seg med':>10} {'us/seg best':>11} {'evals/seg':>9}")
    for r in rows:
        print(f"{r['omega']:6.3f} {r['mu_s']:6.3f} {r['segments']:8d} {1e3 * r['run_median_s']:12.2f} "
              f"{1e3 * r['run_best_s']:13.2f} {r['us_per_segment_median']:10.1f} "
              f"{r['us_per_segment_best']:11.1f} {r['evals_per_segment']:9.1f}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"meta": meta, "rows": rows}, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
