"""The exact kernel's cost per segment with extra harmonics (issue 13), side by side with
the single-harmonic thesis case, in one process.

Usage::

    python benchmarks/bench_harmonics.py [--repeats N] [--periods P]

Cases (omega = 0.815, mu_s = 0.004, from rest, ``P`` periods, default 1400): the thesis
case; the same with 3 shear harmonics; with a normal load of 3 harmonics; with both
(3 + 3, the target of issue 13: within 1.5x per segment of the thesis case).  Each is
solved once untimed (compile, caches), then ``N`` times (default 7); the best wall time
per segment is reported with the ratio to the thesis case.  Prints a table; writes
nothing.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

try:
    import rollslip_analytic  # noqa: F401
except ImportError:   # run from a source checkout without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from rollslip_analytic import DiskParams, solve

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
    ap.add_argument("--periods", type=float, default=1400.0)
    args = ap.parse_args(argv)
    rows = []
    for name, p in CASES.items():
        t_end = args.periods * p.period
        sol = solve(p, t_end)                       # untimed: compile and caches
        best = float("inf")
        for _ in range(args.repeats):
            w = time.perf_counter()
            solve(p, t_end)
            best = min(best, time.perf_counter() - w)
        rows.append((name, sol.n_segments, sol.stats["n_eval"], best))
    base = rows[0][3] / rows[0][1]
    print(f"{'case':28s} {'segments':>9s} {'evals':>8s} {'best [ms]':>10s} "
          f"{'us/segment':>11s} {'ratio':>6s}")
    for name, n, ev, best in rows:
        per = best / n
        print(f"{name:28s} {n:9d} {ev:8d} {best * 1e3:10.2f} {per * 1e6:11.3f} "
              f"{per / base:6.2f}")
    print(f"load average: {os.getloadavg()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
