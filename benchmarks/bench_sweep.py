"""Wall time of the thesis's full frequency sweep with 1 and 2 worker processes.

Usage::

    python benchmarks/bench_sweep.py [--quick] [--workers 1 2] [--json PATH]

The sweep is the thesis's: mu_s = 0.004, 0.006, 0.008, 0.01, 10 times 201
frequencies from 0.78 to 0.86 rad/s, each point a 1400-period run from rest
with the metrics averaged over periods 1000 to 1400 (1005 points).  ``--quick``
uses 21 frequencies instead (105 points).  Each worker count runs the whole
sweep once through a ``ProcessPoolExecutor(max_workers=N)`` (pool start-up
included, no store), and the results of every run are checked to be identical.
The table reports points, wall time, points per second and the speedup over
the first worker count; the JSON (stating the commit, the modified files and
the command) goes to ``benchmarks/out/bench_sweep.json`` by default:
``benchmarks/out`` is this script's output folder and is created if missing,
while the folder of an
explicit ``--json PATH`` must exist (checked before any work; exit 2
otherwise).  The target of issue 10 is at most 5 s on 2 workers, pool start-up included.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import os
import platform
import shlex
import sys
import time

import numpy as np

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from rollslip_analytic import DiskParams
from rollslip_analytic.bench.provenance import check_out_file, loadavg, make_out_dir
from rollslip_analytic.cli.common import positive_int
from rollslip_analytic.studies.provenance import git_commit, modified_files
from rollslip_analytic.studies.metrics import METRIC_NAMES
from rollslip_analytic.studies.sweep import sweep
from rollslip_analytic.studies.thesis import (THESIS_DISCARD, THESIS_MU_S, THESIS_OMEGA_RANGE,
                                               THESIS_PERIODS)

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_JSON = os.path.join(HERE, "out", "bench_sweep.json")


def run(n_omega: int, worker_counts, periods: int = THESIS_PERIODS,
        discard: int = THESIS_DISCARD) -> dict:
    """Time the sweep once per worker count; the document written as JSON."""
    base = DiskParams.thesis()
    omegas = np.linspace(*THESIS_OMEGA_RANGE, n_omega)
    rows, reference = [], None
    for n in worker_counts:
        load = (loadavg() or [float("nan")])[0]
        t0 = time.perf_counter()
        with cf.ProcessPoolExecutor(max_workers=n) as ex:
            result = sweep(base, omegas, THESIS_MU_S, periods=periods, discard=discard,
                           executor=ex, progress=False)
        wall = time.perf_counter() - t0
        if reference is None:
            reference = result
        identical = all(np.array_equal(result.metric(k), reference.metric(k), equal_nan=True)
                        for k in METRIC_NAMES)
        points = result.stats["n_points"]
        rows.append({"workers": n, "points": points, "wall_s": wall, "points_per_s": points / wall,
                     "worker_cpu_s": result.stats["cpu_time"], "errors": len(result.errors),
                     "identical_to_first": identical, "load_avg_before": load})
    for row in rows:
        row["speedup"] = rows[0]["wall_s"] / row["wall_s"]
    return {"benchmark": "bench_sweep", "n_omega": n_omega, "mu_s": list(THESIS_MU_S),
            "omega_range": list(THESIS_OMEGA_RANGE), "periods": periods, "discard": discard,
            "python": sys.version.split()[0], "numpy": np.__version__,
            "machine": platform.machine(), "cpu_count": os.cpu_count(), "rows": rows}


def table(doc: dict) -> str:
    """The plain-text table of a :func:`run` document."""
    head = (f"{'workers':>7} {'points':>7} {'wall [s]':>9} {'points/s':>9} {'speedup':>8} "
            f"{'same':>5} {'load before':>12}")
    lines = [f"thesis sweep: {len(doc['mu_s'])} mu_s x {doc['n_omega']} omegas, "
             f"{doc['periods']} periods each ({doc['cpu_count']} CPUs; 'load before' is the "
             f"1-minute load average, other processes included)", head, "-" * len(head)]
    for r in doc["rows"]:
        lines.append(f"{r['workers']:>7d} {r['points']:>7d} {r['wall_s']:>9.2f} "
                     f"{r['points_per_s']:>9.1f} {r['speedup']:>8.2f} "
                     f"{'yes' if r['identical_to_first'] else 'NO':>5} {r['load_avg_before']:>12.2f}")
    return "\n".join(lines)


def main(argv=None) -> int:
    """Command line: parse, check the output path, run, print, write; returns the exit code."""
    ap = argparse.ArgumentParser(prog="bench_sweep.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="21 frequencies instead of 201")
    ap.add_argument("--workers", type=positive_int, nargs="+", default=[1, 2],
                    help="worker counts to time (default 1 2)")
    ap.add_argument("--json", metavar="PATH", default=None,
                    help="where to write the JSON; its folder must exist (default "
                         "benchmarks/out/bench_sweep.json, the folder created if missing)")
    args = ap.parse_args(argv)
    try:
        if args.json is None:
            make_out_dir(os.path.dirname(DEFAULT_JSON))
            args.json = DEFAULT_JSON
        else:
            check_out_file(args.json)
    except (ValueError, OSError) as exc:
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2
    argv = sys.argv[1:] if argv is None else list(argv)
    command = "python benchmarks/bench_sweep.py " + shlex.join(argv)
    meta = {"commit": git_commit(), "modified": modified_files(), "command": command,
            "load_before": loadavg()}
    doc = run(21 if args.quick else 201, args.workers)
    meta["load_after"] = loadavg()
    doc = {"meta": meta, **doc}
    text = table(doc)
    print(text)
    with open(args.json, "w") as fh:
        json.dump(doc, fh, indent=1)
    md = os.path.splitext(args.json)[0] + ".md"
    with open(md, "w") as fh:
        fh.write(f"Produced by `{command}` at commit `{meta['commit']}` (load average "
                 f"{meta['load_before']} before, {meta['load_after']} after; pool start-up "
                 f"included in every wall time).\n\n```\n{text}\n```\n")
    print(f"wrote {args.json} and {md}")
    return 0 if all(r["identical_to_first"] and not r["errors"] for r in doc["rows"]) else 1


if __name__ == "__main__":
    sys.exit(main())
