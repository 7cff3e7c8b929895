"""The compiled kernel: time per segment, against the same source interpreted, and its
compile and cached-load times.

Usage::

    python benchmarks/bench_kernel.py [--repeats N] [--out DIR]

* **per segment**: on the three thesis roll-slip cases (omega/mu_s = 0.815/0.004,
  0.815/0.01, 0.83/0.004; 1400 periods from rest), ``solve`` is run ``N`` times
  (default 7) after one untimed run; the best and median wall time per segment are
  reported, with the kernel's own share (``stats["wall_time"]``);
* **interpreted**: the same runs in a subprocess with ``NUMBA_DISABLE_JIT=1`` (the
  same source as plain Python, best of 3), and the ratio;
* **compile / load**: a subprocess with an empty ``NUMBA_CACHE_DIR`` imports the
  package and runs :func:`rollslip_analytic.exact.warmup.compile_kernel` (the first
  compile of every kernel function it uses), then a second subprocess with the same
  cache does it again (the cached load); import time included in both.  Then the same
  two for the harmonic run loop (``compile_kernel(harmonics=True)``) on top of that
  cache: its first compile and the load of both loops.

Targets (issue 10): <= 2 us per segment (best) on the three cases and >= 20x the
interpreted path; first compile <= 15 s, cached load <= 1 s.  Writes
``bench_kernel.json`` and ``bench_kernel.md`` (commit, command, date, load averages)
to ``DIR`` (default ``benchmarks/out``; its parent must exist).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.bench.provenance import loadavg, machine_info
from rollslip_analytic.studies.outputs import make_output_dir
from rollslip_analytic.studies.provenance import command_line, provenance
from rollslip_analytic.studies.thesis import THESIS_PERIODS

CASES = ((0.815, 0.004), (0.815, 0.01), (0.83, 0.004))
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

_TIMING = textwrap.dedent("""
    import json, sys, time
    from rollslip_analytic import DiskParams, solve
    out = []
    for omega, mu in %r:
        p = DiskParams.thesis(omega=omega, mu_s=mu)
        t_end = %d * p.period
        sol = solve(p, t_end)
        best = min(_t for _t in (__import__("timeit").timeit(lambda: solve(p, t_end), number=1)
                                 for _ in range(%d)))
        out.append({"omega": omega, "mu_s": mu, "segments": sol.n_segments, "best_s": best})
    print(json.dumps(out))
""")

_COMPILE = textwrap.dedent("""
    import json, time
    t0 = time.perf_counter()
    import rollslip_analytic
    from rollslip_analytic.exact.warmup import compile_kernel, kernel_cached
    t1 = time.perf_counter()
    cached = kernel_cached(harmonics=%r)
    run = compile_kernel(harmonics=%r)
    print(json.dumps({"import_s": t1 - t0, "compile_s": run, "total_s": time.perf_counter() - t0,
                      "cached_before": cached}))
""")


def _subprocess(code: str, **env: str) -> dict | list:
    full = dict(os.environ, **env)
    full["PYTHONPATH"] = os.pathsep.join([ROOT, full.get("PYTHONPATH", "")])
    run = subprocess.run([sys.executable, "-c", code], env=full, capture_output=True,
                         text=True, check=True, timeout=1800)
    return json.loads(run.stdout.strip().splitlines()[-1])


def per_segment(repeats: int) -> list[dict]:
    """Best and median wall time per segment of the compiled solver on :data:`CASES`."""
    rows = []
    for omega, mu in CASES:
        p = DiskParams.thesis(omega=omega, mu_s=mu)
        t_end = THESIS_PERIODS * p.period
        sol = solve(p, t_end)                       # compile / load, untimed
        walls, kernel = [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            s = solve(p, t_end)
            walls.append(time.perf_counter() - t0)
            kernel.append(s.stats["wall_time"])
        n = sol.n_segments
        rows.append({"omega": omega, "mu_s": mu, "segments": n, "best_s": min(walls),
                     "median_s": statistics.median(walls),
                     "best_us_per_segment": 1e6 * min(walls) / n,
                     "median_us_per_segment": 1e6 * statistics.median(walls) / n,
                     "kernel_us_per_segment": 1e6 * min(kernel) / n})
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=7, help="timed runs per case (default 7)")
    ap.add_argument("--out", default=os.path.join("benchmarks", "out"),
                    help="output folder (created; its parent must exist)")
    args = ap.parse_args(argv)
    if args.repeats < 1:
        print("bench_kernel: error: --repeats must be >= 1", file=sys.stderr)
        return 2
    try:
        make_output_dir(args.out)
    except OSError as exc:
        print(f"bench_kernel: error: {exc}", file=sys.stderr)
        return 2
    prov = provenance(command_line())
    load0 = loadavg()
    with tempfile.TemporaryDirectory() as cache:
        plain, harm = _COMPILE % (False, False), _COMPILE % (True, True)
        first = _subprocess(plain, NUMBA_CACHE_DIR=cache)
        again = _subprocess(plain, NUMBA_CACHE_DIR=cache)
        # then the harmonic run loop, on top of the cached single-harmonic kernel
        harm_first = _subprocess(harm, NUMBA_CACHE_DIR=cache)
        harm_again = _subprocess(harm, NUMBA_CACHE_DIR=cache)
    compiled = per_segment(args.repeats)
    interp = _subprocess(_TIMING % (CASES, THESIS_PERIODS, 3), NUMBA_DISABLE_JIT="1")
    for row, other in zip(compiled, interp):
        row["interpreted_best_us_per_segment"] = 1e6 * other["best_s"] / other["segments"]
        row["speedup_vs_interpreted"] = other["best_s"] / row["best_s"]
        assert other["segments"] == row["segments"]
    doc = {"meta": {**prov, "machine": machine_info(), "load_before": load0,
                    "load_after": loadavg(), "repeats": args.repeats},
           "compile_first": first, "compile_cached": again,
           "compile_harmonic_first": harm_first, "compile_harmonic_cached": harm_again,
           "per_segment": compiled}
    with open(os.path.join(args.out, "bench_kernel.json"), "w", encoding="utf-8") as fh:
        json.dump(doc, fh, indent=1)
    lines = [f"Produced by `{prov['command']}` at commit `{prov['commit']}` on {prov['date']}; "
             f"load average {load0} before, {doc['meta']['load_after']} after (2 cores).", "",
             "| omega | mu_s | segments | best us/seg | median us/seg | kernel us/seg | "
             "interpreted us/seg | compiled / interpreted |", "|---|---|---|---|---|---|---|---|"]
    for r in compiled:
        lines.append(f"| {r['omega']} | {r['mu_s']} | {r['segments']} | "
                     f"{r['best_us_per_segment']:.2f} | {r['median_us_per_segment']:.2f} | "
                     f"{r['kernel_us_per_segment']:.2f} | "
                     f"{r['interpreted_best_us_per_segment']:.1f} | "
                     f"{r['speedup_vs_interpreted']:.0f}x |")
    lines += ["", f"First compile (empty cache, import included): {first['total_s']:.1f} s "
              f"(import {first['import_s']:.2f} s); cached load: {again['total_s']:.2f} s "
              f"(import {again['import_s']:.2f} s; cached before: {again['cached_before']}).",
              "", f"The harmonic run loop (shear harmonics, a varying normal load), compiled on "
              f"top of the cached single-harmonic kernel: {harm_first['total_s']:.1f} s "
              f"(cached before: {harm_first['cached_before']}); then loaded with both from the "
              f"cache: {harm_again['total_s']:.2f} s (cached before: "
              f"{harm_again['cached_before']})."]
    with open(os.path.join(args.out, "bench_kernel.md"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
