"""Regenerate the figures of docs/global_dynamics.md and print every number on that page.

Run from the repository root, with the package importable::

    python docs/figures/global/make_global.py            # about 5 minutes on 2 cores

Writes into docs/figures/global/: attractor_map.png (+ .csv), bifurcation_001.png,
bifurcation_0004.png, response_001.png, response_0004.png (and their _zoom), map_omega_c.png,
sweep_omega_k.png.  The run lengths are reduced from the issue's (stated on the page).
"""

from __future__ import annotations

import csv
import os
import sys
import time

import numpy as np

from rollslip_analytic import (DiskParams, attractor_map, bifurcation_diagram,
                               find_periodic_orbit, sweep_fields)
from rollslip_analytic.cli.study_output import write_map_csv
from rollslip_analytic.dynamics.continuation import continue_orbit
from rollslip_analytic.dynamics.orbits import ShootingError
from rollslip_analytic.studies.global_figures import (branch_rms, plot_attractor_map,
                                                      plot_bifurcation, plot_branches)
from rollslip_analytic.studies.pool import process_pool

OUT = os.path.dirname(os.path.abspath(__file__))
SWEEP_CSV = os.path.join(OUT, "..", "sweep.csv")
OMEGA_MAP = np.linspace(0.78, 0.86, 201)            # the thesis sweep's grid
MU_MAP = np.linspace(0.004, 0.01, 5)
MAP_RUN = dict(transient_periods=1000, periods=2000, samples=200, max_period=50)
OMEGA_BIF = np.round(np.linspace(0.80, 0.84, 161), 6)
BIF_RUN = dict(periods=1000, samples=50, window=100)
THESIS = DiskParams.thesis()
if os.environ.get("GLOBAL_QUICK"):         # a smoke run of the script itself, into /tmp
    OUT = os.environ["GLOBAL_QUICK"]
    OMEGA_MAP, MU_MAP = np.linspace(0.80, 0.84, 9), np.array([0.004, 0.01])
    MAP_RUN = dict(transient_periods=50, periods=100, samples=40, max_period=10)
    OMEGA_BIF = np.round(np.linspace(0.81, 0.83, 21), 6)
    BIF_RUN = dict(periods=200, samples=20, window=50)


def _t(label: str, t0: float) -> None:
    print(f"  [{label}: {time.perf_counter() - t0:.1f} s]", flush=True)


def the_map(pool) -> object:
    t0 = time.perf_counter()
    amap = attractor_map(THESIS, {"omega": OMEGA_MAP, "mu_s": MU_MAP}, executor=pool,
                         **MAP_RUN)
    _t(f"attractor map {len(MU_MAP)} x {len(OMEGA_MAP)}, wall {amap.stats['wall_time']:.1f} s, "
       f"cpu {amap.stats['cpu_time']:.1f} s, errors {len(amap.errors)}", t0)
    plot_attractor_map(amap, os.path.join(OUT, "attractor_map.png"),
                       title=f"omega x mu_s, {MAP_RUN['transient_periods']} periods of "
                             f"transient from rest, {MAP_RUN['periods']} measured")
    # every field of the map, the knee metrics included, as `rollslip map --csv` writes it
    write_map_csv(amap, os.path.join(OUT, "attractor_map.csv"))
    for i, mu in enumerate(MU_MAP):
        per, ly, sl = amap.period[i], amap.lyapunov[i], amap.slips_per_period[i]
        slip = OMEGA_MAP[sl > 0]
        chaos = OMEGA_MAP[(per == 0) & (ly > 1e-4)]
        print(f"mu_s={mu:.4g}: slipping attractors omega {slip.min() if slip.size else '-'}"
              f"..{slip.max() if slip.size else '-'} ({slip.size} pts); period 1: "
              f"{int(np.sum(per == 1))}, period >1: {int(np.sum(per > 1))} "
              f"{sorted(set(per[per > 1].tolist()))}, none: {int(np.sum(per == 0))}; "
              f"lyap > 1e-4/s: {int(np.sum(ly > 1e-4))} pts, omega "
              f"{chaos.min() if chaos.size else '-'}..{chaos.max() if chaos.size else '-'}, "
              f"max {np.nanmax(ly):.3e}")
    return amap


def the_diagrams(mu_s: float, tag: str, pool) -> dict:
    base = THESIS.replace(mu_s=mu_s)
    t0 = time.perf_counter()
    futs = {m: pool.submit(bifurcation_diagram, base, "omega", OMEGA_BIF, m, **BIF_RUN)
            for m in ("rest", "up", "down")}
    d = {m: f.result() for m, f in futs.items()}
    _t(f"bifurcation diagrams mu_s={mu_s}", t0)
    plot_bifurcation([d["up"], d["down"], d["rest"]],
                     os.path.join(OUT, f"bifurcation_{tag}.png"))
    up, dn = d["up"].rms_displacement, d["down"].rms_displacement
    differ = np.abs(up - dn) > 0.02 * np.maximum(up, dn)
    band = OMEGA_BIF[differ]
    print(f"mu_s={mu_s}: up and down differ by > 2 % at {band.size} values: "
          f"{band.tolist()}")
    for m in ("up", "down", "rest"):
        sl = OMEGA_BIF[d[m].slips_per_period > 0]
        print(f"  {m:>4}: slipping omega {sl.min() if sl.size else '-'}.."
              f"{sl.max() if sl.size else '-'}; periods {sorted(set(d[m].period.tolist()))}")
    d["band"] = band
    return d


def confirm(mu_s: float, d: dict) -> None:
    """Shoot both orbits at one omega inside the coexistence band."""
    band = d["band"]
    if band.size == 0:
        print(f"mu_s={mu_s}: no coexistence band to confirm")
        return
    om = float(band[band.size // 2])
    i = int(np.argmin(np.abs(OMEGA_BIF - om)))
    p = THESIS.replace(mu_s=mu_s, omega=om)
    for m in ("up", "down"):
        slipping = bool(d[m].slips_per_period[i] > 0)
        ks = [int(d[m].period[i])] if d[m].period[i] > 0 else list(range(1, 13))
        for k in ks:     # the first orbit that slips (or not) as the sweep's state does
            try:
                o = find_periodic_orbit(p, k, z0=d[m].final_states[i], transient_periods=0)
            except ShootingError as exc:
                print(f"  omega={om}: {m} shooting (k={k}) failed: {str(exc)[:90]}")
                continue
            if (o.slips_per_period > 0) != slipping:
                print(f"  omega={om}: {m} shooting (k={k}) found a different orbit (slips "
                      f"{o.slips_per_period:g}/period)")
                continue
            print(f"  omega={om}: {m} orbit period {o.periods}, stable {o.stable}, max |mu| "
                  f"{np.max(np.abs(o.multipliers)):.5f}, slips/period "
                  f"{o.slips_per_period:.4g}, RMS(sweep) {d[m].rms_displacement[i]:.5f} m, "
                  f"sweep period {int(d[m].period[i])}")
            break


def _stability(b) -> None:
    """Where a branch is stable, and the multipliers on both sides of each change."""
    v, st = np.asarray(b.values), np.asarray(b.stable)
    if st.any():
        print(f"    stable for {b.param} in {v[st].min():.8f}..{v[st].max():.8f}")
    for j in np.flatnonzero(st[1:] != st[:-1]):
        print(f"    stability changes between {v[j]:.8f} (max |mu| "
              f"{np.max(np.abs(b.multipliers[j])):.5f}, {b.multipliers[j].round(5).tolist()}) "
              f"and {v[j + 1]:.8f} (max |mu| {np.max(np.abs(b.multipliers[j + 1])):.5f}, "
              f"{b.multipliers[j + 1].round(5).tolist()})")


def the_branches(mu_s: float, tag: str, d: dict) -> None:
    t0 = time.perf_counter()
    branches = []
    for start, stop in ((0.78, 0.86), (0.86, 0.78)):
        o = find_periodic_orbit(THESIS.replace(mu_s=mu_s, omega=start))
        b = continue_orbit(o, "omega", stop)
        branches.append(b)
        print(f"mu_s={mu_s} rolling branch {start}->{stop}: {len(b)} points, events "
              f"{[(round(v, 10), k) for v, k in b.events]}")
        for note in b.notes:
            print(f"    {note[:160]}")
        _stability(b)
    # the roll-slip orbit of the up sweep inside the band, continued both ways
    band = d["band"]
    if band.size:
        om = float(band[band.size // 2])
        i = int(np.argmin(np.abs(OMEGA_BIF - om)))
        k = int(d["up"].period[i])
        if 1 <= k <= 16:
            try:
                o = find_periodic_orbit(THESIS.replace(mu_s=mu_s, omega=om), k,
                                        z0=d["up"].final_states[i], transient_periods=0)
                for stop in (0.84, 0.80):
                    b = continue_orbit(o, "omega", stop, max_points=300)
                    branches.append(b)
                    print(f"mu_s={mu_s} roll-slip branch (period {k}) {om}->{stop}: "
                          f"{len(b)} points, stable {int(np.sum(b.stable))}, events "
                          f"{[(round(v, 8), kk) for v, kk in b.events]}")
                    _stability(b)
                    for note in b.notes:
                        print(f"    {note[:160]}")
            except ShootingError as exc:
                print(f"mu_s={mu_s}: roll-slip orbit at {om} (k={k}) not shot: {exc}")
    rms = [branch_rms(b) for b in branches]
    for suffix, xlim in (("", None), ("_zoom", (0.805, 0.832))):
        plot_branches(branches, os.path.join(OUT, f"response_{tag}{suffix}.png"), rms=rms,
                      diagrams=[d["up"], d["down"], d["rest"]], xlim=xlim,
                      title=f"mu_s = {mu_s}: RMS of x - L, sweeps up/down/from rest and "
                            f"continued branches")
    _t(f"branches mu_s={mu_s}", t0)


def windows(amap) -> None:
    """The periodic windows (period > 1) and the positive exponents of the map."""
    for i, mu in enumerate(MU_MAP):
        per, ly = amap.period[i], amap.lyapunov[i]
        print(f"mu_s={mu:.4g}: period > 1 at " + ", ".join(
            f"{OMEGA_MAP[j]:.4f}:{per[j]}" for j in np.flatnonzero(per > 1)))
        print(f"   exponent > 1e-4/s at " + ", ".join(
            f"{OMEGA_MAP[j]:.4f}:{ly[j]:.2e}" for j in np.flatnonzero(ly > 1e-4)))


def jumps(amap, dias: dict) -> None:
    """The points of the thesis sweep (1400 periods from rest) off their neighbours."""
    rows = [r for r in csv.DictReader(line for line in open(SWEEP_CSV)
                                      if not line.startswith("#"))]
    for mu_s in (0.004, 0.01):
        pts = sorted((float(r["omega"]), float(r["rms_displacement"]), float(
            r["slips_per_period"])) for r in rows if abs(float(r["mu_s"]) - mu_s) < 1e-12)
        om = np.array([p[0] for p in pts])
        rms = np.array([p[1] for p in pts])
        i_mu = int(np.argmin(np.abs(MU_MAP - mu_s)))
        off = []
        for j in range(1, len(om) - 1):
            ref = 0.5 * (rms[j - 1] + rms[j + 1])
            if abs(rms[j] - ref) > 0.05 * ref:
                off.append(j)
        print(f"mu_s={mu_s}: {len(off)} thesis-sweep points off their neighbours' mean "
              f"by > 5 %")
        for j in off:
            jm = int(np.argmin(np.abs(OMEGA_MAP - om[j])))
            per, ly = int(amap.period[i_mu, jm]), float(amap.lyapunov[i_mu, jm])
            rm = float(amap.rms_displacement[i_mu, jm])
            kind = ("chaotic" if per == 0 and ly > 1e-4 else
                    f"period {per}" if per > 1 else
                    "period 1" if per == 1 else "no period, exponent <= 1e-4")
            trans = abs(rm - rms[j]) > 0.01 * rm
            print(f"  omega={om[j]:.4f} rms(1400 from rest)={rms[j]:.4f} neighbours "
                  f"{rms[j - 1]:.4f}/{rms[j + 1]:.4f}; map: {kind}, lyap {ly:+.2e}, "
                  f"rms(3000 from rest) {rm:.4f}{' (still changing: transient)' if trans else ''}")


def window_scatter() -> None:
    """How much the thesis's 400-period statistics of a chaotic run vary from window to
    window: ten consecutive windows after the thesis's 1000 discarded periods."""
    from rollslip_analytic import solve, steady_state_metrics
    for om in (0.8160, 0.8216):
        p = THESIS.replace(omega=om, mu_s=0.01)
        sol = solve(p, 5000 * p.period)
        vals = np.array([[getattr(steady_state_metrics(sol, periods=(a, a + 400)), name)
                          for name in ("rms_displacement", "rms_slip_velocity",
                                       "slips_per_period")]
                         for a in range(1000, 5000, 400)])
        mean, sd = vals.mean(axis=0), vals.std(axis=0, ddof=1)
        print(f"omega={om}, mu_s=0.01, ten 400-period windows from 1000 to 5000: "
              f"rms(x-L) {mean[0]:.4f} +- {sd[0]:.4f}, rms slip velocity {mean[1]:.5f} +- "
              f"{sd[1]:.5f} ({100 * sd[1] / mean[1]:.1f} %), slips/period {mean[2]:.4f} +- "
              f"{sd[2]:.4f}")


def k_and_c(pool) -> None:
    t0 = time.perf_counter()
    base = THESIS.replace(mu_s=0.01)
    cmap = attractor_map(base, {"omega": np.linspace(0.80, 0.84, 41),
                                "c": [0.0015, 0.003, 0.006, 0.012, 0.024]},
                         executor=pool, **MAP_RUN)
    plot_attractor_map(cmap, os.path.join(OUT, "map_omega_c.png"),
                       title="mu_s = 0.01, omega x c: 1000 periods of transient, 2000 measured")
    for i, c in enumerate(cmap.values[1]):
        sl = cmap.values[0][cmap.slips_per_period[i] > 0]
        print(f"c={c:g}: slipping omega {sl.min() if sl.size else '-'}.."
              f"{sl.max() if sl.size else '-'}, lyap>1e-4 at "
              f"{int(np.sum(cmap.lyapunov[i] > 1e-4))} of 41, periods "
              f"{sorted(set(cmap.period[i].tolist()))}, max rms "
              f"{np.nanmax(cmap.rms_displacement[i]):.4f}")
    _t("omega x c map", t0)
    t0 = time.perf_counter()
    ks = [0.7, 0.85, 1.0, 1.15, 1.3]
    res = sweep_fields(base, {"omega": np.linspace(0.64, 1.0, 361), "k": ks}, executor=pool)
    _t(f"omega x k sweep, {res.stats['n_points']} points", t0)
    from rollslip_analytic.studies.figures import require_matplotlib
    Figure, Canvas = require_matplotlib()
    fig = Figure(figsize=(7.2, 4.6), dpi=110)
    Canvas(fig)
    ax = fig.subplots()
    om = res.values[0]
    m_eff = base.m + base.I / base.R ** 2
    for i, k in enumerate(ks):
        r = res.rms_displacement[i]
        ax.plot(om, r, marker=".", ms=3, lw=0.8, label=f"k = {k:g} N/m "
                f"(omega_n = {np.sqrt(k / m_eff):.3f})")
        sl = om[res.slips_per_period[i] > 0]
        w_pk = om[int(np.nanargmax(r))]
        cap = base.mu_s * base.g * (base.m * base.R ** 2 / base.I) / w_pk ** 2 / np.sqrt(2)
        print(f"k={k:g}: omega_n {np.sqrt(k / m_eff):.4f}, peak rms {np.nanmax(r):.4f} at "
              f"{w_pk:.3f} (slip cap there {cap:.4f}), slipping omega "
              f"{sl.min() if sl.size else '-'}..{sl.max() if sl.size else '-'} "
              f"({sl.size} points)")
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("RMS of x - L [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("mu_s = 0.01: RMS of x - L (periods 1000-1400 from rest) for five k", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "sweep_omega_k.png"))


def main() -> int:
    t_all = time.perf_counter()
    with process_pool(2) as pool:
        amap = the_map(pool)
        dias = {}
        for mu_s, tag in ((0.01, "001"), (0.004, "0004")):
            dias[mu_s] = the_diagrams(mu_s, tag, pool)
            confirm(mu_s, dias[mu_s])
        for mu_s, tag in ((0.01, "001"), (0.004, "0004")):
            the_branches(mu_s, tag, dias[mu_s])
        windows(amap)
        jumps(amap, dias)
        window_scatter()
        k_and_c(pool)
    _t("all", t_all)
    return 0


if __name__ == "__main__":
    sys.exit(main())
