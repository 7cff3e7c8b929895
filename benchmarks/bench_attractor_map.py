"""Cost of the attractor map over the thesis's ranges at the issue's run lengths.

Usage::

    python benchmarks/bench_attractor_map.py [--quick] [--workers 2] [--json PATH]

The map is ``attractor_map`` over omega = 201 values in [0.78, 0.86] times mu_s = 5
values in [0.004, 0.01] (1005 points), each point ``transient_periods=3000`` periods
from rest followed by ``periods=10000`` measured ones (the stroboscopic period, the
largest Lyapunov exponent, slips per period and the RMS of ``x - L``), on a
``ProcessPoolExecutor(max_workers=N)`` (pool start-up included) with a ``StudyStore``
in a temporary folder.  ``--quick`` uses 11 x 2 points and 300 + 1000 periods.  The
JSON (commit, modified files, command, load averages before and after) records the
wall and CPU times, the errors, and per mu_s how many points have a largest exponent
above 1e-4 /s and which periods were found.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import os
import shlex
import sys
import tempfile
import time

import numpy as np

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from rollslip_analytic import DiskParams, attractor_map
from rollslip_analytic.bench.provenance import check_out_file, loadavg, make_out_dir
from rollslip_analytic.cli.common import positive_int
from rollslip_analytic.exact.warmup import compile_kernel
from rollslip_analytic.studies.provenance import git_commit, modified_files

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_JSON = os.path.join(HERE, "out", "bench_attractor_map.json")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="11 x 2 points, 300 + 1000 periods")
    ap.add_argument("--workers", type=positive_int, default=2)
    ap.add_argument("--json", default=None, help=f"output file (default {DEFAULT_JSON})")
    args = ap.parse_args(argv)
    out = args.json or DEFAULT_JSON
    if args.json is None:
        make_out_dir(os.path.dirname(out))
    check_out_file(out)
    if args.quick:
        omegas, mus, run = np.linspace(0.80, 0.84, 11), np.array([0.004, 0.01]), (300, 1000)
    else:
        omegas, mus, run = np.linspace(0.78, 0.86, 201), np.linspace(0.004, 0.01, 5), (3000, 10000)
    compile_kernel()
    load0 = loadavg()
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        with cf.ProcessPoolExecutor(max_workers=args.workers) as pool:
            amap = attractor_map(DiskParams.thesis(), {"omega": omegas, "mu_s": mus},
                                 transient_periods=run[0], periods=run[1], executor=pool,
                                 store=os.path.join(tmp, "map.sqlite"))
        wall = time.perf_counter() - t0
    load1 = loadavg()
    per_mu = {}
    for i, mu in enumerate(mus):
        lyap = np.asarray(amap.lyapunov[i])
        per = np.asarray(amap.period[i])
        per_mu[f"{mu:g}"] = {
            "positive_exponent": int(np.count_nonzero(lyap > 1e-4)),
            "largest_exponent": float(np.nanmax(lyap)),
            "periods_found": sorted({int(v) for v in per if np.isfinite(v)}),
            "slipping_points": int(np.count_nonzero(np.asarray(amap.slips_per_period[i]) > 0)),
        }
    command = "python benchmarks/bench_attractor_map.py " + shlex.join(
        sys.argv[1:] if argv is None else list(argv))
    meta = {"commit": git_commit(), "modified": modified_files(), "command": command,
            "load_before": load0, "load_after": load1}
    doc = {
        "meta": meta,
        "grid": [len(mus), len(omegas)], "transient_periods": run[0], "periods": run[1],
        "workers": args.workers, "wall_time_s": wall, "cpu_time_s": amap.stats["cpu_time"],
        "errors": len(amap.errors), "per_mu_s": per_mu,
    }
    with open(out, "w") as f:
        json.dump(doc, f, indent=2)
    lines = [f"{len(mus)} x {len(omegas)} points, {run[0]} + {run[1]} periods, {args.workers} "
             f"workers: wall {wall:.1f} s, cpu {amap.stats['cpu_time']:.1f} s, "
             f"{len(amap.errors)} errors"]
    for mu, d in per_mu.items():
        lines.append(f"  mu_s={mu}: {d['positive_exponent']} points with exponent > 1e-4 "
                     f"(largest {d['largest_exponent']:.3g} /s), {d['slipping_points']} "
                     f"slipping, periods {d['periods_found']}")
    text = "\n".join(lines)
    print(text)
    md = os.path.splitext(out)[0] + ".md"
    with open(md, "w") as fh:
        fh.write(f"Produced by `{command}` at commit `{meta['commit']}` (load average "
                 f"{load0} before, {load1} after; pool start-up included).\n\n"
                 f"```\n{text}\n```\n")
    print(f"wrote {out} and {md}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
