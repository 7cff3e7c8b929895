"""
A run's phase portrait, coloured by regime
==========================================

One run of the thesis's roll-slip case (``omega = 0.815 rad/s``, ``mu_s = 0.004``):
the steady state's phase portrait ``(x - L, x')`` sampled densely from the exact
solution, each sample coloured by the regime it is in (rolling, slipping forward,
slipping backward), with the switching points marked.
"""

import matplotlib.pyplot as plt
import numpy as np

from rollslip_analytic import DiskParams, Regime, solve

p = DiskParams.thesis(omega=0.815, mu_s=0.004)
sol = solve(p, 1400 * p.period, keep=20)          # the segments of the last 20 periods
print(sol)

t = np.linspace(sol.t0, sol.t_end, 20_000)
x, x_dot, theta, theta_dot = sol(t)
regime = np.array([sol.regime_at(ti) for ti in t])

fig, ax = plt.subplots(figsize=(6, 4.5), layout="constrained")
for r, colour in [(Regime.ROLL, "tab:blue"), (Regime.SLIP_POS, "tab:orange"),
                  (Regime.SLIP_NEG, "tab:red")]:
    mask = regime == r
    if mask.any():
        ax.plot(x[mask] - p.L, x_dot[mask], ".", ms=1.5, color=colour, label=str(r))
ts = sol.switch_times
ys = sol(ts)
ax.plot(ys[0] - p.L, ys[1], "k+", ms=6, label="switches")
ax.set_xlabel("x - L [m]")
ax.set_ylabel("x' [m/s]")
ax.set_title("omega = 0.815 rad/s, mu_s = 0.004: the last 20 of 1400 periods")
ax.legend(markerscale=4, loc="upper right")
plt.show()
