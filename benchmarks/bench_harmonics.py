"""The exact kernel's cost per segment with extra harmonics (issue 13), side by side with
the single-harmonic thesis case, in one process.

Usage::

    python benchmarks/bench_harmonics.py [--repeats N] [--periods P]

Cases (omega = 0.815, mu_s = 0.004, from rest, ``P`` periods, default 1400): the thesis
case; the same with 3 shear harmonics; with a normal load of 3 harmonics; with both
(3 + 3, the target of issue 13: within 1.5x per segment of the thesis case).  Each is
solved once untimed (compile, caches), then ``rounds x repeats`` times (default 3 x 7),
the four cases alternating solve by solve.  Reported per case: the best wall time per
segment and its ratio to the thesis case's, and the paired ratio, the median (and
quartiles) over the cycles of the ratio of each cycle's two solves, made one after the
other under the same moment's load (robust to bursts of load from elsewhere, which the
best times are not).  Prints a table; with ``--out DIR`` also writes
``bench_harmonics.json`` and ``.md`` there (commit, command, load averages).
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import sys
import time

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.bench.provenance import check_out_dir, loadavg
from rollslip_analytic.studies.provenance import git_commit, modified_files

BASE = DiskParams.thesis(omega=0.815, mu_s=0.004)
SHEAR = [(2, 0.0006, 0.3), (3, 0.0004, -1.0), (5, 0.0002, 0.1)]
NORMAL = [(1, 1.0, 0.0), (2, 0.8, 0.5), (4, 0.3, 0.0)]
CASES = {
    "thesis (single harmonic)": BASE,
    "3 shear harmonics": BASE.replace(harmonics=SHEAR),
    "3 normal-load harmonics": BASE.replace(normal_harmonics=NORMAL),
    "3 + 3 harmonics, F_mean": BASE.replace(F_mean=0.0002, harmonics=SHEAR,
                                            normal_harmonics=NORMAL),
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--periods", type=float, default=1400.0)
    ap.add_argument("--out", default=None, help="folder for bench_harmonics.json and .md")
    args = ap.parse_args(argv)
    if args.out is not None:
        try:
            check_out_dir(args.out)       # before any work: the folder or its parent exists
            os.makedirs(args.out, exist_ok=True)
        except (OSError, ValueError) as exc:
            print(f"bench_harmonics: error: {exc}", file=sys.stderr)
            return 2
    command = "python benchmarks/bench_harmonics.py " + shlex.join(
        sys.argv[1:] if argv is None else list(argv))
    meta = {"commit": git_commit(), "modified": modified_files(), "command": command,
            "load_before": loadavg()}
    sols = {name: solve(p, args.periods * p.period) for name, p in CASES.items()}   # untimed
    times: dict[str, list[float]] = {name: [] for name in CASES}
    for _ in range(args.rounds * args.repeats):
        for name, p in CASES.items():       # one solve of each case in turn
            t_end = args.periods * p.period
            w = time.perf_counter()
            solve(p, t_end)
            times[name].append(time.perf_counter() - w)
    meta["load_after"] = loadavg()
    first = next(iter(CASES))
    n0 = sols[first].n_segments
    base = min(times[first]) / n0
    rows = []
    for name in CASES:
        n = sols[name].n_segments
        best = min(times[name])
        per = best / n
        # the ratio of each cycle's two solves (the same moment's load), then the median
        paired = sorted((t / n) / (t0 / n0) for t, t0 in zip(times[name], times[first]))
        rows.append({"case": name, "segments": n, "n_eval": sols[name].stats["n_eval"],
                     "best_s": best, "us_per_segment": per * 1e6, "ratio": per / base,
                     "ratio_median_paired": paired[len(paired) // 2],
                     "ratio_paired_quartiles": [paired[len(paired) // 4],
                                                paired[(3 * len(paired)) // 4]]})
    lines = [f"{'case':28s} {'segments':>9s} {'evals':>8s} {'best [ms]':>10s} "
             f"{'us/segment':>11s} {'ratio':>6s} {'paired ratio (quartiles)':>25s}"]
    for r in rows:
        q1, q3 = r["ratio_paired_quartiles"]
        lines.append(f"{r['case']:28s} {r['segments']:9d} {r['n_eval']:8d} "
                     f"{r['best_s'] * 1e3:10.2f} {r['us_per_segment']:11.3f} {r['ratio']:6.2f} "
                     f"{r['ratio_median_paired']:11.2f} ({q1:.2f}-{q3:.2f})")
    text = "\n".join(lines)
    print(text)
    print(f"load average: {meta['load_before']} -> {meta['load_after']}")
    if args.out is not None:
        with open(os.path.join(args.out, "bench_harmonics.json"), "w") as fh:
            json.dump({"meta": meta, "rows": rows}, fh, indent=1)
        with open(os.path.join(args.out, "bench_harmonics.md"), "w") as fh:
            mod = meta["modified"]        # of the package and the scripts; None: not known
            dirty = ("" if mod is None else f"; modified: {', '.join(mod)}" if mod
                     else "; package and scripts unmodified")
            fh.write(f"Produced by `{command}` at commit `{meta['commit']}`{dirty} (load average "
                     f"{meta['load_before']} before, {meta['load_after']} after; best of "
                     f"{args.rounds} x {args.repeats} per case, the cases alternating solve by "
                     f"solve; "
                     f"the paired ratio is the median over the cycles of the ratio of each cycle's "
                     f"solves).\n\n"
                     f"```\n{text}\n```\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
