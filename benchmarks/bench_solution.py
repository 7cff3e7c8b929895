"""Memory and evaluation speed of the exact solver's Solution (issue 10, struct of arrays).

Usage::

    python benchmarks/bench_solution.py [--periods P] [--eval-periods E] [--repeats N]
                                        [--points M] [--json PATH]

On the thesis case ``omega = 0.815, mu_s = 0.004`` from rest:

* **memory**, over ``P`` forcing periods (default 20000, ~40,000 segments): bytes
  per segment retained by the table-backed Solution of ``solve`` (tracemalloc
  around the run: every Python object and NumPy buffer still alive afterwards),
  the bytes of its arrays, and of its pickle; and, for comparison, the retained
  size of the same solution held as a tuple of ``Segment`` objects with
  ``ClosedForm`` dense outputs (the layout before the table);
* over ``E`` periods (default 1400, 2,775 segments, the issue's reference run):
  **scalar call** ``sol(t)`` for a float ``t``, median over ``N`` rounds of 2000
  calls, at times inside one segment (its closed form cached) and at random
  times (a closed form rebuilt per call); **M points**, ``sol(t)`` on ``M``
  (default 1e6) random times, unsorted and sorted, best of ``N``;
* the same ``M`` points on the long run (the cost of a Python loop per segment
  group shows there).

The issue's targets: at most 200 bytes per segment, 10 us per scalar call, 0.25 s
for 1e6 points (the last after the compiled kernel).  The load average is
printed with the numbers (the machine may be shared).  ``--json PATH`` writes
``{"meta": ..., "rows": ...}``; the folder of ``PATH`` must exist (exit 2).
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import pickle
import shlex
import statistics
import sys
import time
import tracemalloc

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

from rollslip_analytic import DiskParams, Solution, solve
from rollslip_analytic.cli.common import positive_float, positive_int
from rollslip_analytic.bench.provenance import check_out_file, git_commit, machine_info

OMEGA, MU_S = 0.815, 0.004


def _retained(build):
    """``(object, bytes retained)`` of ``build()`` under tracemalloc."""
    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        obj = build()
        gc.collect()
        kept = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    return obj, kept


def memory(p: DiskParams, periods: float) -> tuple[Solution, dict]:
    """The solution and its memory row (module docstring)."""
    solve(p, 10 * p.period)(0.5)     # the compiled kernel loaded first: not per segment
    sol, kept = _retained(lambda: solve(p, periods * p.period))
    n = sol.n_segments
    _, kept_obj = _retained(lambda: Solution(p, tuple(sol.segments), sol.t0, sol.t_end))
    return sol, {
        "segments": n,
        "retained_bytes_per_segment": kept / n,
        "table_bytes_per_segment": sol.table.nbytes / n,
        "pickle_bytes_per_segment": len(pickle.dumps(sol)) / n,
        "object_backed_bytes_per_segment": kept_obj / n,
    }


def scalar(sol: Solution, repeats: int, calls: int = 2000) -> dict:
    """Microseconds per scalar ``sol(t)``: inside one segment, and at random times."""
    rng = np.random.default_rng(1)
    seg = sol.segments[sol.n_segments // 2]
    same = (seg.t_start + seg.duration * rng.uniform(0.1, 0.9, calls)).tolist()
    spread = rng.uniform(sol.t0, sol.t_end, calls).tolist()
    out = {}
    for name, ts in (("scalar_same_segment_us", same), ("scalar_random_us", spread)):
        rounds = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for t in ts:
                sol(t)
            rounds.append((time.perf_counter() - t0) / calls * 1e6)
        out[name] = statistics.median(rounds)
    return out


def points(sol: Solution, repeats: int, m: int) -> dict:
    """Seconds for ``sol(t)`` on ``m`` random times, unsorted and sorted (best of ``repeats``)."""
    t = np.random.default_rng(2).uniform(sol.t0, sol.t_end, m)
    out = {}
    for name, tt in (("points_unsorted_s", t), ("points_sorted_s", np.sort(t))):
        best = float("inf")
        for _ in range(repeats):
            t0 = time.perf_counter()
            sol(tt)
            best = min(best, time.perf_counter() - t0)
        out[name] = best
    return out


def main(argv=None) -> int:
    """Command line: parse, check the output path, run, print, write; returns the exit code."""
    ap = argparse.ArgumentParser(prog="bench_solution.py", description=__doc__.splitlines()[0])
    ap.add_argument("--periods", type=positive_float, default=20000.0,
                    help="horizon in forcing periods (20000)")
    ap.add_argument("--eval-periods", type=positive_float, default=1400.0,
                    help="horizon of the evaluation timings (1400)")
    ap.add_argument("--repeats", type=positive_int, default=5, help="rounds per timing (5)")
    ap.add_argument("--points", type=positive_int, default=10**6, help="times per call (1e6)")
    ap.add_argument("--json", default=None, metavar="PATH",
                    help="write the results as JSON to this path (its folder must exist)")
    args = ap.parse_args(argv)
    if args.json:
        try:
            check_out_file(args.json)
        except ValueError as exc:
            print(f"{ap.prog}: error: {exc}", file=sys.stderr)
            return 2
    argv = sys.argv[1:] if argv is None else list(argv)
    meta = {"commit": git_commit(),
            "command": "python benchmarks/bench_solution.py " + shlex.join(argv),
            **machine_info(), "periods": args.periods, "eval_periods": args.eval_periods,
            "repeats": args.repeats,
            "points": args.points, "load_before": os.getloadavg()}
    p = DiskParams.thesis(omega=OMEGA, mu_s=MU_S)
    long_sol, row = memory(p, args.periods)
    sol = solve(p, args.eval_periods * p.period)
    row["eval_segments"] = sol.n_segments
    sol(np.linspace(sol.t0, sol.t_end, 1000))      # warm up
    row.update(scalar(sol, args.repeats))
    row.update(points(sol, args.repeats, args.points))
    row.update({f"long_{k}": v for k, v in points(long_sol, 1, args.points).items()})
    meta["load_after"] = os.getloadavg()
    print(f"omega={OMEGA}, mu_s={MU_S}, {args.periods:g} periods: {row['segments']} segments; "
          f"load average {meta['load_before'][0]:.2f} before, {meta['load_after'][0]:.2f} after")
    print(f"  memory retained   {row['retained_bytes_per_segment']:8.1f} B/segment "
          f"(arrays {row['table_bytes_per_segment']:.0f}, pickle "
          f"{row['pickle_bytes_per_segment']:.1f}; as Segment objects "
          f"{row['object_backed_bytes_per_segment']:.0f})   target <= 200")
    print(f"  on {args.eval_periods:g} periods, {row['eval_segments']} segments:")
    print(f"  scalar sol(t)     {row['scalar_same_segment_us']:8.2f} us in one segment, "
          f"{row['scalar_random_us']:.2f} us at random times   target <= 10")
    print(f"  {args.points:g} points      {row['points_unsorted_s']:8.3f} s unsorted, "
          f"{row['points_sorted_s']:.3f} s sorted   target <= 0.25 (compiled)")
    print(f"  {args.points:g} points on the {row['segments']}-segment run: "
          f"{row['long_points_unsorted_s']:.3f} s unsorted, {row['long_points_sorted_s']:.3f} s "
          "sorted")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"meta": meta, "rows": [row]}, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
