"""Print the numbers of docs/global_dynamics.md on branch points and the period-2 branch.

Run from the repository root, with the package importable::

    python docs/figures/global/make_branching.py        # a few seconds

The branch point of the symmetric period-11 orbit at mu_s = 0.01 (section 2 of the page)
and the asymmetric pair switched onto there; the period doubling of the stick-slip orbit at
mu_s = 0.004 (both), the period-2 orbits switched onto there, their branches.
"""

from __future__ import annotations

import time

import numpy as np

from rollslip_analytic import DiskParams, continue_orbit, find_periodic_orbit, switch_branch
from rollslip_analytic.dynamics import poincare_map
from rollslip_analytic.dynamics.periodicity import scaled_distance

#: The period-11 orbit's section point at omega = 0.8235, from the final state of the up
#: sweep of make_global.py (tests/dynamics/test_branching.py uses the same seed).
P11_Z = (0.7520913408418141, 0.08602628751205396, 0.17205257502410792)


def _events(b) -> str:
    return ", ".join(f"{k} {v:.10f}" for v, k in b.events)


def _mults(m) -> str:
    return "[" + ", ".join(f"{complex(x).real:.5f}" if complex(x).imag == 0 else
                           f"{complex(x):.5f}" for x in m) + "]"


def branch_point() -> None:
    o = find_periodic_orbit(DiskParams.thesis(omega=0.8235, mu_s=0.01), 11, z0=P11_Z)
    b = continue_orbit(o, "omega", 0.8225, max_step=2e-4)
    print(f"period-11 orbit from 0.8235 down: {_events(b)}")
    print(f"    {b.notes[0]}")
    v_bp = b.events[0][0]
    i = int(np.flatnonzero(b.values > v_bp)[-1])
    for j in (i, i + 1):
        print(f"    omega {b.values[j]:.8f}: multipliers {_mults(b.multipliers[j])}, "
              f"symmetric {b.orbit(j).symmetric}")
    for side in (1, -1):
        a = switch_branch(b, b.events[0], side=side)
        print(f"  switch side {side:+d}: asymmetric orbit at omega {a.params.omega:.10f} "
              f"(+{a.params.omega - v_bp:.2e}), multipliers {_mults(a.multipliers)}, "
              f"symmetric {a.symmetric}")
        if side == 1:
            up = continue_orbit(a, "omega", 0.8240, max_step=1e-4)
            print(f"    continued up: {_events(up)}")
            for note in up.notes:
                print(f"      {note[:150]}")
            dn = continue_orbit(a, "omega", 0.8225, max_step=1e-4)
            print(f"    continued down: {_events(dn)}; last point multipliers "
                  f"{_mults(dn.multipliers[-1])} (the symmetric orbit's: "
                  f"{_mults(b.multipliers[-1])})")


def period_two() -> None:
    o = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004))
    br = continue_orbit(o, "omega", 0.8124)
    pd = [e for e in br.events if e[1] == "period_doubling"][0]
    print(f"stick-slip orbit at mu_s=0.004 from 0.815 down: {_events(br)}")
    o2 = switch_branch(br, pd)
    d = scaled_distance(o2.params, o2.points[0], o2.points[1])
    print(f"  switch: period {o2.periods}, omega {o2.params.omega:.10f} "
          f"(+{o2.params.omega - pd[0]:.3e}), sequence {o2.regime_sequence}, multipliers "
          f"{_mults(o2.multipliers)}, stable {o2.stable}, distance of its two section "
          f"points {d:.4e} (d^2 / (omega - omega_PD) = {d * d / (o2.params.omega - pd[0]):.5f})")
    up = continue_orbit(o2, "omega", 0.8135, max_step=2e-5)
    print(f"  period-2 branch up: {len(up)} points, {_events(up)}")
    for note in up.notes:
        print(f"    {note[:150]}")
    for j in list(range(0, len(up), max(1, len(up) // 8))) + [len(up) - 1]:
        p = up.params_at(j)
        dj = scaled_distance(p, up.z[j], poincare_map(p)(up.z[j]))
        print(f"    omega {up.values[j]:.8f}: multipliers {_mults(up.multipliers[j])}, "
              f"d {dj:.4e}, stable {up.stable[j]}")
    dn = continue_orbit(o2, "omega", 0.8124, max_step=2e-5)
    p = dn.params_at(len(dn) - 1)
    print(f"  period-2 branch down: {_events(dn)}; at {dn.values[-1]}: d = "
          f"{scaled_distance(p, dn.z[-1], poincare_map(p)(dn.z[-1])):.1e} (the period-1 "
          f"orbit), multipliers {_mults(dn.multipliers[-1])}")


def period_two_at_the_fold() -> None:
    o = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004))
    br = continue_orbit(o, "omega", 0.83)
    pd = [e for e in br.events if e[1] == "period_doubling"][0]
    print(f"stick-slip orbit at mu_s=0.004 from 0.815 up: {_events(br)}")
    i = int(np.flatnonzero(br.values > 0.8292)[0]) - 1     # the last point below the turn
    for w in (0.829305, 0.8293095):      # the stable side's orbit on either side of the PD
        q = find_periodic_orbit(br.base.replace(omega=w), z0=br.z[i])
        print(f"    stable side at omega {w}: multipliers {_mults(q.multipliers)}")
    o2 = switch_branch(br, pd)
    print(f"  switch: period {o2.periods}, omega {o2.params.omega:.10f} "
          f"({o2.params.omega - pd[0]:+.3e}), multipliers {_mults(o2.multipliers)}")
    for step in (1e-4, 2.5e-5):
        q = switch_branch(br, pd, step=step)
        d = scaled_distance(q.params, q.points[0], q.points[1])
        print(f"    step {step}: d^2 / (omega_PD - omega) = "
              f"{d * d / (pd[0] - q.params.omega):.5f}")
    b2 = continue_orbit(o2, "omega", 0.8290, max_step=1e-5)
    print(f"  period-2 branch down: {_events(b2)}; largest multiplier at its last point "
          f"{abs(b2.multipliers[-1][0]):.3g}")


if __name__ == "__main__":
    t0 = time.perf_counter()
    branch_point()
    period_two()
    period_two_at_the_fold()
    print(f"[{time.perf_counter() - t0:.1f} s]")
