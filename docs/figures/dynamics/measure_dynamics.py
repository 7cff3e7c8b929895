"""The numbers of docs/dynamics.md: what the dynamics tools say about the thesis's cases.

Run from the repository root (about 2-3 minutes on 2 cores):

    python docs/figures/dynamics/measure_dynamics.py [--quick]

Prints every number the page quotes; ``--quick`` shortens the long runs (a check that
the script works, not the page's numbers).
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import sys
import time

import numpy as np

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.dynamics import (ShootingError, detect_period, find_periodic_orbit,
                                        full_state, lyapunov_exponents, reduce_state)
from rollslip_analytic.dynamics.periodicity import scaled_distance
from rollslip_analytic.studies.metrics import steady_state_metrics
from rollslip_analytic.studies.steady import steady_state

QUICK = "--quick" in sys.argv[1:]
#: The scan of the irregular band at mu_s = 0.01 (rad/s), and its run length.
SCAN = np.round(np.arange(0.8000, 0.83001, 0.0005), 5)
SCAN_PERIODS, SCAN_WINDOW = (1000, 100) if QUICK else (4000, 200)


def stick_slip() -> None:
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    o = find_periodic_orbit(p, 1)
    print("== 0.815 / 0.004")
    print(f"orbit: period {o.periods}, stable {o.stable}, |mu| "
          f"{[float(f'{abs(m):.12g}') for m in o.multipliers]}, slips/period "
          f"{o.slips_per_period}, regimes {' '.join(o.regime_sequence)}, symmetric "
          f"{o.symmetric}, residual {o.residual:.2e}, iterations {o.iterations}")
    q = o.mirror_partner()
    print(f"mirror partner: stable {q.stable}, regimes {' '.join(q.regime_sequence)}, "
          f"|mu| {[float(f'{abs(m):.12g}') for m in q.multipliers]}")
    k, z = detect_period(p, periods=1400, window=100)
    print(f"the thesis run (1400 periods from rest): period {k}; ends on the orbit "
          f"{o.contains(z, 1e-9)}, on its mirror partner {q.contains(z, 1e-9)}")
    for N in (1000, 10000):
        r = lyapunov_exponents(p, periods=N, transient_periods=200)
        print(f"lyapunov N={N}: {r.exponents.tolist()} +- {r.stderr.tolist()}")
    print(f"log|mu|/T: {[math.log(abs(m)) / p.period for m in o.multipliers]}")
    for mu in (0.004, 10.0):
        pp = p.replace(mu_s=mu)
        shot = steady_state(pp)
        long = steady_state_metrics(solve(pp, 1400 * pp.period), periods=(1000, 1400))
        rel = shot.metrics.rms_displacement / long.rms_displacement - 1.0
        print(f"mu_s {mu}: shooting ({shot.method}, period {shot.orbit_periods}) rms(x-L) "
              f"{shot.metrics.rms_displacement:.12g} vs periods 1000-1400 "
              f"{long.rms_displacement:.12g}: relative difference {rel:+.2e}")


def two_trajectory(p: DiskParams, y0, periods: int, d0: float = 1e-9) -> tuple[float, float]:
    """Benettin's two-trajectory estimate of the largest exponent: a reference run and a
    perturbed one put back at scaled distance ``d0`` every period (on the rolling
    manifold when the reference point rolls).  Returns the estimate and its batch-means
    standard error (20 batches)."""
    T = p.period
    scale = np.array([p.L, p.omega * p.L, p.omega * p.L / p.R])
    yr, t = np.array(y0, dtype=float), 0.0
    u = np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)
    logs = np.empty(periods)
    for i in range(periods):
        zr = reduce_state(yr)
        zp = zr + d0 * u * scale
        if abs(zr[1] - p.R * zr[2]) <= 1e-15 * scale[1]:      # rolling: stay on vc = 0
            zp[2] = zp[1] / p.R
        start = np.linalg.norm((zp - zr) / scale)
        ref = solve(p, t + T, y0=yr, t0=t, keep=1).y_end
        per = solve(p, t + T, y0=full_state(zp), t0=t, keep=1).y_end
        diff = (reduce_state(per) - reduce_state(ref)) / scale
        d = np.linalg.norm(diff)
        logs[i] = math.log(d / start)
        u = diff / d
        yr, t = np.array(ref), t + T
    batch = logs.reshape(20, -1).sum(axis=1) / (periods / 20 * T)
    return float(logs.sum() / (periods * T)), float(batch.std(ddof=1) / math.sqrt(20))


def irregular() -> None:
    p = DiskParams.thesis(omega=0.815, mu_s=0.01)
    print("== 0.815 / 0.01")
    for N in ((2000, 20000) if QUICK else (10000, 100000)):
        t0 = time.perf_counter()
        r = lyapunov_exponents(p, periods=N, transient_periods=500)
        print(f"lyapunov N={N} (transient 500): largest {r.largest:.5e} +- {r.stderr[0]:.1e}, "
              f"second {r.exponents[1]:.5e} +- {r.stderr[1]:.1e}, third {r.exponents[2]}; "
              f"collapsed periods {r.collapsed_periods}; {time.perf_counter() - t0:.1f} s")
    n, w, kmax = (10000, 1200, 1000) if QUICK else (50000, 6000, 5000)
    t0 = time.perf_counter()
    k, z = detect_period(p, periods=n, window=w, max_period=kmax)
    print(f"detect_period(periods={n}, window={w}, max_period={kmax}): {k} "
          f"({time.perf_counter() - t0:.1f} s)")
    fails = []
    for kk in (1, 2, 3, 4):
        try:
            o = find_periodic_orbit(p, kk, z0=z)
            fails.append(f"k={kk}: converged (period {o.periods}, stable {o.stable})")
        except ShootingError as exc:
            fails.append(f"k={kk}: ShootingError after {len(exc.residuals)} residuals")
    print("shooting from the end of that run: " + "; ".join(fails))
    y = solve(p, 500 * p.period, keep=1).y_end
    N2 = 400 if QUICK else 4000
    lam, se = two_trajectory(p, y, N2)
    print(f"two-trajectory (d0 = 1e-9 scaled, {N2} periods after 500): {lam:.5e} +- {se:.1e}")
    # two runs from rest that differ by 1e-12 m in x: when do they part?
    T = p.period
    a = solve(p, 3000 * T, keep=3001.0)
    b = solve(p, 3000 * T, y0=(p.L + 1e-12, 0.0, 0.0, 0.0), keep=3001.0)
    ts = np.arange(1, 3001) * T
    za, zb = reduce_state(a(ts).T), reduce_state(b(ts).T)
    dist = np.array([scaled_distance(p, u, v) for u, v in zip(za, zb)])
    for lim in (1e-9, 1e-6, 1e-3, 1e-1):
        hit = np.flatnonzero(dist > lim)
        print(f"  runs from rest 1e-12 m apart: scaled distance > {lim:g} after "
              f"{int(hit[0]) + 1 if hit.size else 'never'} periods")


def _scan_point(omega: float) -> tuple:
    p = DiskParams.thesis(omega=float(omega), mu_s=0.01)
    k, z = detect_period(p, periods=SCAN_PERIODS, window=SCAN_WINDOW)
    if k is None:
        return float(omega), None, None
    o = find_periodic_orbit(p, periods=k, z0=z)
    return float(omega), k, (o.periods, o.stable, float(np.max(np.abs(o.multipliers))),
                             o.slips_per_period, o.symmetric, o.contains(z, 1e-9))


def windows() -> None:
    print(f"== the band at mu_s = 0.01: detect_period({SCAN_PERIODS}, window {SCAN_WINDOW}) "
          f"then shooting")
    with cf.ProcessPoolExecutor(2) as ex:
        for omega, k, info in ex.map(_scan_point, SCAN):
            if k is None:
                print(f"  omega {omega:.4f}: no period <= 20")
            else:
                per, stable, top, slips, sym, on = info
                print(f"  omega {omega:.4f}: period {k}; shot orbit period {per}, stable "
                      f"{stable}, max|mu| {top:.4g}, slips/period {slips:.4g}, symmetric {sym}, "
                      f"run ends on it {on}")


def shooting_sweep() -> None:
    from rollslip_analytic.studies.sweep import sweep
    base = DiskParams.thesis()
    default = sweep(base, SCAN, [0.01], executor=cf.ProcessPoolExecutor(2))
    for K in (4, 16):
        t0 = time.perf_counter()
        r = sweep(base, SCAN, [0.01], executor=cf.ProcessPoolExecutor(2), method="shooting",
                  max_period=K)
        shot = r.steady_method[0] == "shooting"
        periods = sorted(set(r.orbit_periods[0][shot].tolist()))
        rel = np.abs(r.rms_displacement[0] / default.rms_displacement[0] - 1.0)
        print(f"sweep(method='shooting', max_period={K}) over {SCAN.size} omegas at mu_s 0.01: "
              f"{int(shot.sum())} shot (orbit periods {periods}), {int((~shot).sum())} long "
              f"run; {time.perf_counter() - t0:.1f} s; max relative rms(x-L) difference "
              f"to the default: shot points {rel[shot].max():.2e}, long-run points "
              f"{rel[~shot].max():.2e}")


if __name__ == "__main__":
    t_all = time.perf_counter()
    stick_slip()
    irregular()
    windows()
    shooting_sweep()
    print(f"total {time.perf_counter() - t_all:.0f} s")
