"""
Gait-like loading: a multi-harmonic shear force and a varying normal load
==========================================================================

Gait is periodic but not sinusoidal: the shear (anterior-posterior) force and the axial
(normal) load of the knee both follow multi-harmonic curves over the cycle.  Here
``gait_like_curves`` gives illustrative curves of that shape (a double-humped axial
load, a shear force that changes sign; not a standard's tables), ``loading_from_waveforms``
fits them by FFT to 6 shear and 6 axial harmonics (with the fit error), and the thesis's
disk is driven by them with the cycle mapped onto the forcing period ``2 pi / omega``:
the shear scaled to a peak of 0.004 N, the axial load to a mean of ``m g``.  The motion
is still solved exactly, segment by segment.  The figure shows the fitted curves, then
over one steady cycle the contact force ``P`` against the moving friction limits
``+-mu_s N(t)`` and the slip velocity; the table compares the knee metrics with the
same shear under a constant normal load ``m g``.
"""

import matplotlib.pyplot as plt
import numpy as np

from rollslip_analytic import (DiskParams, Regime, gait_like_curves, loading_from_waveforms,
                               solve, steady_state_metrics)
from rollslip_analytic.model.forces import normal_load, shear_forcing

base = DiskParams.thesis(omega=0.815, mu_s=0.004)
T = base.period
phase, axial, shear = gait_like_curves(128)
load = loading_from_waveforms(0.004 * shear / np.max(np.abs(shear)),
                              base.m * base.g * axial / axial.mean(), period=T,
                              n_shear=6, n_axial=6)
print(f"fit errors (RMS / range): shear {load.shear.rms_error:.3f}, "
      f"axial {load.axial.rms_error:.4f}")
p = base.replace(**load.params_fields())
constant = p.replace(N_mean=None, normal_harmonics=())      # the same shear, N = m g

runs = {"gait load N(t)": p, "constant N = m g": constant}
metrics = {}
for name, q in runs.items():
    sol = solve(q, 400 * T)
    metrics[name] = (sol, steady_state_metrics(sol, periods=(300, 400)))
    print(f"{name:18s} {sol.n_segments:5d} segments {sol.regime_counts()}")

print(f"\n{'per cycle':28s}" + "".join(f"{n:>20s}" for n in runs))
for label, attr in [("sliding-rolling ratio", "sliding_rolling_ratio"),
                    ("frictional work [J]", "frictional_work"),
                    ("wear index int N|vc| [N m]", "wear_index"),
                    ("peak contact force [N]", "peak_contact_force"),
                    ("slips per period", "slips_per_period")]:
    print(f"{label:28s}" + "".join(f"{getattr(m, attr):20.4g}" for _, m in metrics.values()))

sol, _ = metrics["gait load N(t)"]
t = np.linspace(sol.t_end - T, sol.t_end, 4000)
u = (t - t[0]) / T
P = sol.contact_force(t)
N = normal_load(p, t, np)[0]
vc = sol.contact_velocity(t)
regime = np.array([sol.regime_at(ti) for ti in t])

fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True, layout="constrained")
ax = axes[0]
tc = np.linspace(0.0, T, 400)
ax.plot(phase, axial / axial.mean(), "k.", ms=3, label="axial samples / mean")
ax.plot(tc / T, normal_load(p, tc, np)[0] / p.normal_load, "k-", lw=1, label="axial fit")
ax2 = ax.twinx()
ax2.plot(phase, 0.004 * shear / np.max(np.abs(shear)), "C2.", ms=3)
ax2.plot(tc / T, shear_forcing(p, tc, np)[0], "C2-", lw=1)
ax2.set_ylabel("shear F(t) [N]", color="C2")
ax.set_ylabel("N(t) / N_mean")
ax.legend(loc="upper right", fontsize=8)
ax.set_title("the load curves over one cycle: samples (dots) and their fits")

ax = axes[1]
ax.plot(u, p.mu_s * N, "k--", lw=1, label="+- mu_s N(t)")
ax.plot(u, -p.mu_s * N, "k--", lw=1)
for r, colour in [(Regime.ROLL, "tab:blue"), (Regime.SLIP_POS, "tab:orange"),
                  (Regime.SLIP_NEG, "tab:red")]:
    mask = regime == r
    if mask.any():
        ax.plot(u[mask], P[mask], ".", ms=1.5, color=colour, label=f"P, {r}")
ax.set_ylabel("contact force [N]")
ax.legend(loc="upper right", fontsize=8, markerscale=4)
ax.set_title("a steady cycle: P against the moving friction limit")

ax = axes[2]
ax.plot(u, vc, "C3-", lw=1)
ax.set_ylabel("slip velocity vc [m/s]")
ax.set_xlabel("fraction of the cycle")
plt.show()
