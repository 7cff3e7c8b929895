"""
A periodic orbit and its Floquet multipliers
============================================

:func:`rollslip_analytic.find_periodic_orbit` finds a fixed point of the stroboscopic
map by Newton shooting on the exact map and its exact Jacobian (segment transition
and saltation matrices).  For the thesis's roll-slip case ``omega = 0.815 rad/s``,
``mu_s = 0.004`` it is a period-1 orbit with one slip per period; its multipliers,
the eigenvalues of the map's Jacobian at the orbit, lie inside the unit circle
(stable).  The stick that ends each slip makes a third multiplier exactly zero; the
orbit reports the other two (``docs/dynamics.md`` section 1).
"""

import matplotlib.pyplot as plt
import numpy as np

from rollslip_analytic import DiskParams, Regime, find_periodic_orbit

p = DiskParams.thesis(omega=0.815, mu_s=0.004)
orbit = find_periodic_orbit(p, periods=1, transient_periods=300)
print(f"period {orbit.periods}, regimes {orbit.regime_sequence}, "
      f"{orbit.iterations} Newton iterations")
print("multipliers:", np.round(orbit.multipliers, 6))
print("|multipliers|:", np.round(np.abs(orbit.multipliers), 6), "stable:", orbit.stable)
print("slips per period:", orbit.slips_per_period, " residual:", orbit.residual)

sol = orbit.solution                  # the exact solution over one orbit period
t = np.linspace(sol.t0, sol.t_end, 4000)
x, x_dot, _, _ = sol(t)
slipping = np.array([sol.regime_at(ti) != Regime.ROLL for ti in t])

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.5), layout="constrained")
ax1.plot(x - p.L, x_dot, color="tab:blue", lw=1, label="rolling")
ax1.plot(np.where(slipping, x - p.L, np.nan), np.where(slipping, x_dot, np.nan),
         color="tab:red", lw=2.5, label="slipping")
ax1.set_xlabel("x - L [m]")
ax1.set_ylabel("x' [m/s]")
ax1.set_title("the orbit over one period")
ax1.legend()
phi = np.linspace(0, 2 * np.pi, 400)
ax2.plot(np.cos(phi), np.sin(phi), "k-", lw=0.8)
mu = np.asarray(orbit.multipliers, dtype=complex)
ax2.plot(mu.real, mu.imag, "o", color="tab:purple", ms=8)
ax2.set_aspect("equal")
ax2.set_xlim(-1.2, 1.2)
ax2.set_ylim(-1.2, 1.2)
ax2.axhline(0, color="0.8", lw=0.5)
ax2.axvline(0, color="0.8", lw=0.5)
ax2.set_title("Floquet multipliers and the unit circle")
plt.show()
